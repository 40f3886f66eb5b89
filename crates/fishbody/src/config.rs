//! How a gait table discretises the commands and the body wave.

use std::f64::consts::{FRAC_PI_2, FRAC_PI_6};

use serde::{Deserialize, Serialize};

use crate::error::{FishbodyError, in_range};
use crate::wave::BodyWave;

/// Most joint angles (turn levels x rows x links) a gait table may hold: 2^20, 8 MiB of angles and
/// about a second of fitting. The default table holds 810.
pub const MAX_TABLE_ANGLES: usize = 1 << 20;

/// How a [`crate::GaitTable`] discretises the commands and the body wave.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GaitTableConfig {
    /// Number of speed levels; level 0 is 0 Hz, the last is the robot's `max_frequency`, evenly spaced.
    /// Default 16, the 0..=15 speed codes of the water-polo competition interface.
    pub speed_levels: usize,
    /// Number of turn levels, odd: 0 = sharpest left, `(n - 1) / 2` = straight, `n - 1` = sharpest
    /// right. Default 15 (0..=14, 7 = straight).
    pub turn_levels: usize,
    /// Rows per period, the body-wave resolution M of the paper's eq. 2. Default 18 (20 degrees of
    /// phase per row: smooth servo motion while a 10 Hz controller still sees distinct rows at 2 Hz).
    pub rows: usize,
    /// The body wave. Its frequency is replaced by the robot's `max_frequency` (the table's base wave);
    /// the shape is what matters. Default c1 = 0.1, c2 = 0.6 1/m, lambda = 0.4 m.
    pub wave: BodyWave,
    /// Deflection of the sharpest turn levels (rad), `>= 0` and at most pi/2. Default pi/6 (30 deg):
    /// with the default weights the servo angles stay within about +/-53 deg (swing plus offset), inside the
    /// range of small hobby servos, while the bent tail gives the tight turns of Table I.
    pub max_deflection: f64,
    /// Share of the deflection each joint takes, front to tail, each in [0, 1]; one per link.
    /// Default 0.4 / 0.85 / 1.0: the offset grows toward the tail as on this group's robots, so the
    /// flexible rear bends most and the fore-body stays aligned with the head.
    pub deflection_weights: Vec<f64>,
}

impl Default for GaitTableConfig {
    fn default() -> Self {
        Self {
            speed_levels: 16,
            turn_levels: 15,
            rows: 18,
            wave: BodyWave::default(),
            max_deflection: FRAC_PI_6,
            deflection_weights: vec![0.4, 0.85, 1.0],
        }
    }
}

impl GaitTableConfig {
    /// Checks the configuration for a tail of `link_count` links.
    ///
    /// # Errors
    /// [`FishbodyError::TooFewSpeedLevels`], [`FishbodyError::InvalidTurnLevels`],
    /// [`FishbodyError::TooFewRows`], the errors of [`BodyWave::validate`],
    /// [`FishbodyError::OutOfRange`] / [`FishbodyError::NonFinite`] for the deflection or a weight,
    /// [`FishbodyError::WeightCountMismatch`], and [`FishbodyError::TableTooLarge`] beyond
    /// [`MAX_TABLE_ANGLES`].
    pub fn validate(&self, link_count: usize) -> Result<(), FishbodyError> {
        if self.speed_levels < 2 {
            return Err(FishbodyError::TooFewSpeedLevels {
                levels: self.speed_levels,
            });
        }
        if self.turn_levels.is_multiple_of(2) {
            return Err(FishbodyError::InvalidTurnLevels {
                levels: self.turn_levels,
            });
        }
        if self.rows < 2 {
            return Err(FishbodyError::TooFewRows { rows: self.rows });
        }
        // Every row is fitted and every angle stored: an absurd size must be refused before the
        // product overflows, the allocation aborts or the fitting runs for hours.
        let angles = self
            .turn_levels
            .checked_mul(self.rows)
            .and_then(|n| n.checked_mul(link_count));
        if angles.is_none_or(|n| n > MAX_TABLE_ANGLES) {
            return Err(FishbodyError::TableTooLarge {
                turn_levels: self.turn_levels,
                rows: self.rows,
                links: link_count,
            });
        }
        self.wave.validate()?;
        in_range("max_deflection", self.max_deflection, 0.0, FRAC_PI_2)?;
        if self.deflection_weights.len() != link_count {
            return Err(FishbodyError::WeightCountMismatch {
                links: link_count,
                weights: self.deflection_weights.len(),
            });
        }
        for &weight in &self.deflection_weights {
            in_range("deflection weight", weight, 0.0, 1.0)?;
        }
        Ok(())
    }
}

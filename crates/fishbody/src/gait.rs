//! Gait tables: the fitted joint-angle sequences for every speed and turn command.

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

use crate::config::GaitTableConfig;
use crate::error::{FishbodyError, finite};
use crate::fit::fit_links;
use crate::spec::RobotSpec;
use crate::wave::{BodyWave, TailSample, row_phase};

/// Joint-angle sequences of every gait of one robot.
///
/// A gait is a (speed level, turn level) pair. The speed level only sets the replay rate (the tail-beat
/// frequency), so the `rows x links` relative servo angles are stored once per turn level; the turn
/// level adds `weight_j * deflection` to joint `j` of every row. [`GaitTable::joint_angles_at`]
/// interpolates between rows at any phase, so a simulator advances the phase by `frequency * dt` and
/// reads the servo angles at its own time step.
///
/// Deserialisation checks the table against its own description and rejects inconsistent data with
/// [`FishbodyError::CorruptTable`] (or the spec / config errors), so a loaded table never panics.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "GaitTableData")]
pub struct GaitTable {
    spec: RobotSpec,
    config: GaitTableConfig,
    wave: BodyWave,
    /// Relative servo angles (rad), index `(turn * rows + row) * links + link`.
    angles: Vec<f64>,
}

/// The serialised form of a [`GaitTable`], checked before it becomes one.
#[derive(Deserialize)]
struct GaitTableData {
    spec: RobotSpec,
    config: GaitTableConfig,
    wave: BodyWave,
    angles: Vec<f64>,
}

impl TryFrom<GaitTableData> for GaitTable {
    type Error = FishbodyError;

    fn try_from(data: GaitTableData) -> Result<Self, FishbodyError> {
        data.spec.validate()?;
        data.config.validate(data.spec.link_count())?;
        data.wave.validate()?;
        if data.wave != base_wave(&data.spec, &data.config) {
            return Err(FishbodyError::CorruptTable {
                reason: "the base wave does not match the configuration",
            });
        }
        let expected = data.config.turn_levels * data.config.rows * data.spec.link_count();
        if data.angles.len() != expected {
            return Err(FishbodyError::CorruptTable {
                reason: "the number of joint angles does not match the levels, rows and links",
            });
        }
        if !data.angles.iter().all(|a| a.is_finite() && a.abs() < PI) {
            return Err(FishbodyError::CorruptTable {
                reason: "a joint angle is not finite or beyond +/-pi",
            });
        }
        Ok(Self {
            spec: data.spec,
            config: data.config,
            wave: data.wave,
            angles: data.angles,
        })
    }
}

/// The table's wave: the configured shape at the robot's top frequency.
fn base_wave(spec: &RobotSpec, config: &GaitTableConfig) -> BodyWave {
    BodyWave {
        frequency: spec.max_frequency,
        ..config.wave
    }
}

impl GaitTable {
    /// Fits the tail of `spec` to the `config.rows` rows of the body wave and builds every turn level.
    ///
    /// # Errors
    /// The errors of [`RobotSpec::validate`] and [`GaitTableConfig::validate`], those of
    /// [`BodyWave::validate`] for the wave at the robot's `max_frequency`,
    /// [`FishbodyError::LinkNotFitted`] if a link cannot be fitted on the curve, and
    /// [`FishbodyError::TailFolds`] if a deflected joint would need half a turn or more.
    pub fn new(spec: &RobotSpec, config: &GaitTableConfig) -> Result<Self, FishbodyError> {
        spec.validate()?;
        config.validate(spec.link_count())?;
        let wave = base_wave(spec, config);
        // The robot's top frequency replaces the configured one: it must keep the wave finite too.
        wave.validate()?;
        let links = spec.link_count();
        let rows = config.rows;

        let mut straight = Vec::with_capacity(rows * links);
        for row in 0..rows {
            let fit = fit_links(&wave, &spec.link_lengths, row_phase(row, rows)?)?;
            straight.extend_from_slice(&fit.relative_angles);
        }

        let mut table = Self {
            spec: spec.clone(),
            config: config.clone(),
            wave,
            angles: Vec::with_capacity(config.turn_levels * rows * links),
        };
        for turn in 0..config.turn_levels {
            let deflection = table.deflection(turn);
            for (row, row_angles) in straight.chunks_exact(links).enumerate() {
                for (link, (&angle, &weight)) in row_angles
                    .iter()
                    .zip(&config.deflection_weights)
                    .enumerate()
                {
                    let deflected = angle + weight * deflection;
                    if deflected.abs() >= PI {
                        return Err(FishbodyError::TailFolds {
                            link,
                            row,
                            angle: deflected,
                        });
                    }
                    table.angles.push(deflected);
                }
            }
        }
        Ok(table)
    }

    /// The robot this table was built for.
    pub fn spec(&self) -> &RobotSpec {
        &self.spec
    }

    /// The configuration this table was built from.
    pub fn config(&self) -> &GaitTableConfig {
        &self.config
    }

    /// Number of speed levels.
    pub fn speed_levels(&self) -> usize {
        self.config.speed_levels
    }

    /// Number of turn levels (odd).
    pub fn turn_levels(&self) -> usize {
        self.config.turn_levels
    }

    /// The turn level that swims straight, `(turn_levels - 1) / 2` (7 by default).
    pub fn straight_turn_level(&self) -> usize {
        (self.config.turn_levels - 1) / 2
    }

    /// Rows per period M.
    pub fn rows(&self) -> usize {
        self.config.rows
    }

    /// Number of links of the tail.
    pub fn link_count(&self) -> usize {
        self.spec.link_count()
    }

    /// Link lengths front to tail (m).
    pub fn link_lengths(&self) -> &[f64] {
        &self.spec.link_lengths
    }

    /// Tail-beat frequency of `speed_level` (Hz): `f_max * level / (speed_levels - 1)`, so level 0 is
    /// 0 Hz and the last level is `f_max`. Levels beyond the table are clamped to the last one.
    pub fn frequency(&self, speed_level: usize) -> f64 {
        let last = self.config.speed_levels - 1;
        self.spec.max_frequency * speed_level.min(last) as f64 / last as f64
    }

    /// Deflection of `turn_level` (rad), positive = left: `+max_deflection` at level 0 (sharpest left),
    /// 0 at the straight level, `-max_deflection` at the last level (sharpest right), evenly spaced.
    /// A positive deflection bends the tail toward the fish's left, which yaws it counter-clockwise
    /// (a left turn). Levels beyond the table are clamped to the last one.
    pub fn deflection(&self, turn_level: usize) -> f64 {
        let straight = self.straight_turn_level();
        if straight == 0 {
            return 0.0;
        }
        let level = turn_level.min(self.config.turn_levels - 1);
        self.config.max_deflection * (straight as f64 - level as f64) / straight as f64
    }

    /// The turn level whose deflection is nearest `deflection` (rad, positive = left), clamped to the
    /// table; a non-finite deflection gives the straight level.
    pub fn turn_level_for_deflection(&self, deflection: f64) -> usize {
        let straight = self.straight_turn_level();
        if straight == 0 || self.config.max_deflection == 0.0 || !deflection.is_finite() {
            return straight;
        }
        let offset = (deflection / self.config.max_deflection * straight as f64).round();
        let level = straight as f64 - offset.clamp(-(straight as f64), straight as f64);
        level as usize
    }

    /// Per-joint share of the deflection, front to tail.
    pub fn deflection_weights(&self) -> &[f64] {
        &self.config.deflection_weights
    }

    /// The base body wave, at the robot's top frequency `f_max`.
    pub fn wave(&self) -> &BodyWave {
        &self.wave
    }

    /// The body wave of `speed_level`: the base shape at [`GaitTable::frequency`].
    pub fn wave_at(&self, speed_level: usize) -> BodyWave {
        BodyWave {
            frequency: self.frequency(speed_level),
            ..self.wave
        }
    }

    /// The stored relative servo angles (rad) of `row` of `turn_level`, front to tail. Levels and rows
    /// beyond the table are clamped.
    pub fn row_angles(&self, turn_level: usize, row: usize) -> &[f64] {
        let turn = turn_level.min(self.config.turn_levels - 1);
        let row = row.min(self.config.rows - 1);
        let links = self.link_count();
        let start = (turn * self.config.rows + row) * links;
        &self.angles[start..start + links]
    }

    /// `phase` (cycles) advanced by `dt` (s) at the tail-beat frequency of `speed_level`, wrapped to [0, 1).
    pub fn advance_phase(&self, phase: f64, speed_level: usize, dt: f64) -> f64 {
        wrap_phase(phase + self.frequency(speed_level) * dt)
    }

    /// Relative servo angles (rad) of `turn_level` at `phase` (cycles, any real; wraps every cycle),
    /// linearly interpolated between the rows at phases `i / M`. Writes `out[..link_count]`.
    ///
    /// Hot path: no allocation, no panic. A turn level beyond the table is clamped to the last one, a
    /// short `out` receives only the angles it can hold, and a non-finite phase writes `NaN`s.
    /// [`GaitTable::try_joint_angles_at`] reports these as errors.
    pub fn joint_angles_at(&self, turn_level: usize, phase: f64, out: &mut [f64]) {
        let (current, next, fraction) = self.bracketing_rows(turn_level, phase);
        for (slot, (&a, &b)) in out.iter_mut().zip(current.iter().zip(next)) {
            *slot = a + (b - a) * fraction;
        }
    }

    /// [`GaitTable::joint_angles_at`] with its input checked.
    ///
    /// # Errors
    /// [`FishbodyError::LevelOutOfRange`] for a turn level beyond the table,
    /// [`FishbodyError::NonFinite`] for a non-finite phase, [`FishbodyError::OutputTooShort`] if `out`
    /// holds fewer than `link_count` values.
    pub fn try_joint_angles_at(
        &self,
        turn_level: usize,
        phase: f64,
        out: &mut [f64],
    ) -> Result<(), FishbodyError> {
        self.check_turn_level(turn_level)?;
        finite("phase", phase)?;
        if out.len() < self.link_count() {
            return Err(FishbodyError::OutputTooShort {
                needed: self.link_count(),
                got: out.len(),
            });
        }
        self.joint_angles_at(turn_level, phase, out);
        Ok(())
    }

    /// Joint positions (m) of `turn_level` at `phase` (cycles) in the tail frame of
    /// [`crate::joint_positions`]: `link_count + 1` points written to `out`, `out[0] = [0, 0]`.
    /// Same clamping and no-allocation rules as [`GaitTable::joint_angles_at`].
    pub fn joint_positions_at(&self, turn_level: usize, phase: f64, out: &mut [[f64; 2]]) {
        let (current, next, fraction) = self.bracketing_rows(turn_level, phase);
        let Some(first) = out.first_mut() else {
            return;
        };
        *first = [0.0, 0.0];
        let mut point = [0.0, 0.0];
        let mut angle = 0.0;
        for (((&a, &b), &length), slot) in current
            .iter()
            .zip(next)
            .zip(&self.spec.link_lengths)
            .zip(out.iter_mut().skip(1))
        {
            angle += a + (b - a) * fraction;
            let (sin, cos) = angle.sin_cos();
            point = [point[0] + length * cos, point[1] + length * sin];
            *slot = point;
        }
    }

    /// Lighthill mean thrust (N) of `speed_level` at `forward_speed` (m/s) in water of `water_density`
    /// (kg/m^3): [`BodyWave::mean_thrust`] of [`GaitTable::wave_at`] at the tail tip
    /// (`x = oscillating_length`) with the robot's fin span. Zero at speed level 0 and rest, negative
    /// (drag-like) when moving with a still tail.
    pub fn mean_thrust(&self, speed_level: usize, forward_speed: f64, water_density: f64) -> f64 {
        self.wave_at(speed_level).mean_thrust(
            self.spec.oscillating_length,
            self.spec.fin_span,
            water_density,
            forward_speed,
        )
    }

    /// Tail-tip kinematics of `speed_level` over one period: `samples` [`TailSample`]s of
    /// [`GaitTable::wave_at`] at `x = oscillating_length` (lateral displacement, velocity, slope).
    pub fn tail_period(&self, speed_level: usize, samples: usize) -> Vec<TailSample> {
        self.wave_at(speed_level)
            .tail_period(self.spec.oscillating_length, samples)
    }

    fn check_turn_level(&self, turn_level: usize) -> Result<(), FishbodyError> {
        if turn_level < self.config.turn_levels {
            Ok(())
        } else {
            Err(FishbodyError::LevelOutOfRange {
                what: "turn level",
                level: turn_level,
                levels: self.config.turn_levels,
            })
        }
    }

    /// The rows before and after `phase` in `turn_level` and how far `phase` is between them, in [0, 1).
    fn bracketing_rows(&self, turn_level: usize, phase: f64) -> (&[f64], &[f64], f64) {
        let rows = self.config.rows;
        let position = wrap_phase(phase) * rows as f64;
        // `as` saturates: a NaN position gives row 0 and a NaN fraction, hence NaN angles.
        let mut row = position as usize;
        let mut fraction = position - row as f64;
        if row >= rows {
            // Rounding put a phase just below 1 onto row M; that is row 0 of the next cycle.
            row = 0;
            fraction = 0.0;
        }
        let next = if row + 1 == rows { 0 } else { row + 1 };
        (
            self.row_angles(turn_level, row),
            self.row_angles(turn_level, next),
            fraction,
        )
    }
}

/// `phase` (cycles) wrapped to [0, 1); non-finite input gives `NaN`.
pub fn wrap_phase(phase: f64) -> f64 {
    // A phase advanced by less than a cycle: the floor below is then 0 or 1 (exactly what this
    // returns), without the libm `floor` call that baseline x86-64 makes of it.
    if phase > 0.0 && phase < 2.0 {
        return if phase < 1.0 { phase } else { phase - 1.0 };
    }
    // `x - floor(x)` is exact for |x| >= 1 and several times cheaper than `rem_euclid` (an fmod call).
    let wrapped = phase - phase.floor();
    // A tiny negative phase rounds up to exactly 1.0.
    if wrapped >= 1.0 { 0.0 } else { wrapped }
}

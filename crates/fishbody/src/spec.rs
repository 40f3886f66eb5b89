//! The robot's physical description (paper, Table I).

use serde::{Deserialize, Serialize};

use crate::error::{FishbodyError, positive};

/// Physical parameters of the fish-like microrobot.
///
/// The default is the robot of Table I of the paper: a 0.400 m body whose rear 0.178 m is an
/// oscillating tail of three servo-driven links. Every length is in metres, the mass in kilograms,
/// the frequency in hertz and the speed in metres per second.
///
/// Build a variant with struct-update syntax and check it with [`RobotSpec::validated`]:
///
/// ```
/// use fishbody::RobotSpec;
/// let heavy = RobotSpec { mass: 0.6, ..RobotSpec::default() }.validated().unwrap();
/// assert_eq!(heavy.link_lengths.len(), 3);
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RobotSpec {
    /// Body length L from snout to tail tip (m). Table I: ~0.400 m.
    pub body_length: f64,
    /// Body width W (m). Table I: ~0.040 m.
    pub body_width: f64,
    /// Body height H (m). Table I: ~0.078 m.
    pub body_height: f64,
    /// Mass (kg). Table I: ~0.5 kg.
    pub mass: f64,
    /// Length of the oscillating rear part, measured from the first joint along the body axis (m).
    /// Table I: 0.178 m.
    pub oscillating_length: f64,
    /// Link lengths from the first joint to the tail tip (m). Default 0.0749 / 0.0562 / 0.0468 m: three
    /// links (Table I) summing to 0.1779 m, just inside the oscillating part, shrinking toward the tail
    /// in the ratio used by this research group's robots (the same proportions as the 0.088 / 0.066 /
    /// 0.055 m links of the URWPGSim2D fish).
    pub link_lengths: Vec<f64>,
    /// Highest tail-beat frequency f_max (Hz). Table I: 2 Hz in calm water.
    pub max_frequency: f64,
    /// Highest forward speed (m/s). Table I: ~0.42 m/s. A calibration target, not used by the kinematics.
    pub max_speed: f64,
    /// Smallest turning radius (m). Table I: ~0.200 m. A calibration target, not used by the kinematics.
    pub min_turning_radius: f64,
    /// Span of the caudal fin (m), the `s` of Lighthill's added mass per length
    /// `m_v = (pi / 4) rho s^2`. Not in Table I; 0.08 m is about the body height (0.078 m), the size a
    /// lunate fin on this body has, and with it the thrust estimate balances a plausible drag at the
    /// Table I top speed (Lighthill's elongated-body thrust, see `docs/fishbody.md`).
    pub fin_span: f64,
}

impl Default for RobotSpec {
    fn default() -> Self {
        Self {
            body_length: 0.400,
            body_width: 0.040,
            body_height: 0.078,
            mass: 0.5,
            oscillating_length: 0.178,
            link_lengths: vec![0.0749, 0.0562, 0.0468],
            max_frequency: 2.0,
            max_speed: 0.42,
            min_turning_radius: 0.200,
            fin_span: 0.08,
        }
    }
}

impl RobotSpec {
    /// Validates `self` and returns it: the validated constructor of this type.
    ///
    /// # Errors
    /// See [`RobotSpec::validate`].
    pub fn validated(self) -> Result<Self, FishbodyError> {
        self.validate()?;
        Ok(self)
    }

    /// The Table I robot with another tail: `oscillating_length` (m) and `link_lengths` (m).
    ///
    /// # Errors
    /// See [`RobotSpec::validate`].
    pub fn with_tail(
        oscillating_length: f64,
        link_lengths: Vec<f64>,
    ) -> Result<Self, FishbodyError> {
        Self {
            oscillating_length,
            link_lengths,
            ..Self::default()
        }
        .validated()
    }

    /// Checks every field.
    ///
    /// # Errors
    /// - [`FishbodyError::NonFinite`] for a `NaN` or infinite field,
    /// - [`FishbodyError::NonPositive`] for a zero or negative length, mass, frequency, speed or span,
    /// - [`FishbodyError::NoLinks`] for an empty `link_lengths`,
    /// - [`FishbodyError::OscillatingPartTooLong`] if the tail is longer than the body,
    /// - [`FishbodyError::LinksTooLong`] if the links together exceed the oscillating part.
    pub fn validate(&self) -> Result<(), FishbodyError> {
        positive("body_length", self.body_length)?;
        positive("body_width", self.body_width)?;
        positive("body_height", self.body_height)?;
        positive("mass", self.mass)?;
        positive("oscillating_length", self.oscillating_length)?;
        if self.link_lengths.is_empty() {
            return Err(FishbodyError::NoLinks);
        }
        for &length in &self.link_lengths {
            positive("link length", length)?;
        }
        positive("max_frequency", self.max_frequency)?;
        positive("max_speed", self.max_speed)?;
        positive("min_turning_radius", self.min_turning_radius)?;
        positive("fin_span", self.fin_span)?;
        if self.oscillating_length > self.body_length {
            return Err(FishbodyError::OscillatingPartTooLong {
                oscillating_length: self.oscillating_length,
                body_length: self.body_length,
            });
        }
        let total = self.total_link_length();
        if total > self.oscillating_length {
            return Err(FishbodyError::LinksTooLong {
                total,
                oscillating_length: self.oscillating_length,
            });
        }
        Ok(())
    }

    /// Length of the rigid front part, head and fore-body: `body_length - oscillating_length` (m).
    pub fn head_length(&self) -> f64 {
        self.body_length - self.oscillating_length
    }

    /// Number of links in the tail.
    pub fn link_count(&self) -> usize {
        self.link_lengths.len()
    }

    /// Sum of the link lengths (m).
    pub fn total_link_length(&self) -> f64 {
        self.link_lengths.iter().sum()
    }
}

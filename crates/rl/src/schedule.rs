//! Parameter schedules: learning rate, discount, exploration temperature or epsilon over time.
//!
//! The paper (section IV-B) lets alpha start large and shrink, and gamma start small and grow. Each
//! schedule is a pure function of the learner's clock: `value(episode, step, visits)`.

use serde::{Deserialize, Serialize};

use crate::error::Result;

/// Which counter drives a time-based schedule.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum Clock {
    /// Completed episodes (calls to `Learner::end_episode`). The default: trials are the paper's unit.
    #[default]
    Episode,
    /// Learning steps over all episodes (calls to `Learner::learn`).
    Step,
}

/// Direction in which a schedule moves over time.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Monotonicity {
    /// Never changes.
    Constant,
    /// Never increases (alpha, temperature, epsilon).
    NonIncreasing,
    /// Never decreases (gamma).
    NonDecreasing,
}

/// A parameter value as a function of time or visits. All variants are serde-configurable.
///
/// `t` below is the episode or step count chosen by `clock`, `n` the visit count of the entry concerned
/// (the `(state, action)` pair for alpha, the state for exploration, 0 for gamma).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Schedule {
    /// `value`, always.
    Constant {
        /// The value.
        value: f64,
    },
    /// `max(floor, initial * decay^t)`: exponential decay toward a floor (alpha, temperature, epsilon).
    ExponentialDecay {
        /// Value at `t = 0`.
        initial: f64,
        /// Factor per unit of `t`, in `(0, 1]`.
        decay: f64,
        /// Lowest value, `<= initial`.
        floor: f64,
        /// What `t` counts (episodes when omitted from a config file).
        #[serde(default)]
        clock: Clock,
    },
    /// `max(floor, initial - slope * t)`: linear decay down to a floor.
    LinearDecay {
        /// Value at `t = 0`.
        initial: f64,
        /// Decrease per unit of `t`, `>= 0`.
        slope: f64,
        /// Lowest value, `<= initial`.
        floor: f64,
        /// What `t` counts (episodes when omitted from a config file).
        #[serde(default)]
        clock: Clock,
    },
    /// `max(floor, initial / (1 + n)^exponent)`: decay by visit count. With `exponent` in `(0.5, 1]` and
    /// `floor = 0` it meets the Robbins-Monro conditions for convergence of tabular Q-learning.
    VisitPower {
        /// Value at `n = 0` (first update of an entry).
        initial: f64,
        /// Power `w >= 0`.
        exponent: f64,
        /// Lowest value, `<= initial`.
        floor: f64,
    },
    /// `initial + (target - initial) * min(t / duration, 1)`: linear ramp, up or down, then constant
    /// (e.g. gamma growing from small to large).
    LinearRamp {
        /// Value at `t = 0`.
        initial: f64,
        /// Value from `t = duration` on.
        target: f64,
        /// Length of the ramp in units of `t`, `> 0`.
        duration: f64,
        /// What `t` counts (episodes when omitted from a config file).
        #[serde(default)]
        clock: Clock,
    },
    /// `target - (target - initial) * exp(-rate * t)`: exponential approach to `target`
    /// (e.g. gamma approaching `gamma_max`).
    ExponentialApproach {
        /// Value at `t = 0`.
        initial: f64,
        /// Limit as `t -> infinity`.
        target: f64,
        /// Rate per unit of `t`, `>= 0`.
        rate: f64,
        /// What `t` counts (episodes when omitted from a config file).
        #[serde(default)]
        clock: Clock,
    },
}

impl Schedule {
    /// A constant schedule.
    pub fn constant(value: f64) -> Self {
        Self::Constant { value }
    }

    /// The value at `episode` completed episodes, `step` learning steps, and `visits` visits of the entry
    /// concerned. Each variant reads only the counter it documents.
    pub fn value(&self, episode: u64, step: u64, visits: u64) -> f64 {
        let time = |clock: &Clock| match clock {
            Clock::Episode => episode as f64,
            Clock::Step => step as f64,
        };
        match self {
            Self::Constant { value } => *value,
            Self::ExponentialDecay {
                initial,
                decay,
                floor,
                clock,
            } => (initial * decay.powf(time(clock))).max(*floor),
            Self::LinearDecay {
                initial,
                slope,
                floor,
                clock,
            } => (initial - slope * time(clock)).max(*floor),
            Self::VisitPower {
                initial,
                exponent,
                floor,
            } => (initial * (1.0 + visits as f64).powf(-exponent)).max(*floor),
            Self::LinearRamp {
                initial,
                target,
                duration,
                clock,
            } => {
                let fraction = (time(clock) / duration).min(1.0);
                clamp_between(initial + (target - initial) * fraction, *initial, *target)
            }
            Self::ExponentialApproach {
                initial,
                target,
                rate,
                clock,
            } => {
                let remaining = (-rate * time(clock)).exp();
                clamp_between(target - (target - initial) * remaining, *initial, *target)
            }
        }
    }

    /// The smallest and largest values the schedule can take.
    pub fn bounds(&self) -> (f64, f64) {
        match *self {
            Self::Constant { value } => (value, value),
            Self::ExponentialDecay { initial, floor, .. }
            | Self::LinearDecay { initial, floor, .. }
            | Self::VisitPower { initial, floor, .. } => (floor, initial),
            Self::LinearRamp {
                initial, target, ..
            }
            | Self::ExponentialApproach {
                initial, target, ..
            } => (initial.min(target), initial.max(target)),
        }
    }

    /// The direction the schedule moves in as its counter grows.
    pub fn monotonicity(&self) -> Monotonicity {
        match *self {
            Self::Constant { .. } => Monotonicity::Constant,
            Self::ExponentialDecay { .. } | Self::LinearDecay { .. } | Self::VisitPower { .. } => {
                Monotonicity::NonIncreasing
            }
            Self::LinearRamp {
                initial, target, ..
            }
            | Self::ExponentialApproach {
                initial, target, ..
            } => {
                if target < initial {
                    Monotonicity::NonIncreasing
                } else if target > initial {
                    Monotonicity::NonDecreasing
                } else {
                    Monotonicity::Constant
                }
            }
        }
    }

    /// Checks the parameters: all finite, `decay` in `(0, 1]`, `slope`, `exponent`, `rate` `>= 0`,
    /// `duration > 0`, `floor <= initial`, `target - initial` finite.
    ///
    /// # Errors
    /// [`RlError::InvalidParameter`](crate::RlError::InvalidParameter) naming the first bad parameter.
    pub fn validate(&self) -> Result<()> {
        use crate::error::check_range;
        let any = |name, v| check_range(name, v, f64::MIN, f64::MAX, "must be finite");
        let non_negative = |name, v| check_range(name, v, 0.0, f64::MAX, "must be >= 0");
        let floor_below = |floor: f64, initial: f64| {
            check_range("floor", floor, f64::MIN, initial, "must be <= initial")
        };
        match *self {
            Self::Constant { value } => any("value", value),
            Self::ExponentialDecay {
                initial,
                decay,
                floor,
                ..
            } => {
                any("initial", initial)?;
                check_range("decay", decay, f64::MIN_POSITIVE, 1.0, "must be in (0, 1]")?;
                floor_below(floor, initial)
            }
            Self::LinearDecay {
                initial,
                slope,
                floor,
                ..
            } => {
                any("initial", initial)?;
                non_negative("slope", slope)?;
                floor_below(floor, initial)
            }
            Self::VisitPower {
                initial,
                exponent,
                floor,
            } => {
                any("initial", initial)?;
                non_negative("exponent", exponent)?;
                floor_below(floor, initial)
            }
            Self::LinearRamp {
                initial,
                target,
                duration,
                ..
            } => {
                any("initial", initial)?;
                any("target", target)?;
                span(initial, target)?;
                check_range(
                    "duration",
                    duration,
                    f64::MIN_POSITIVE,
                    f64::MAX,
                    "must be > 0",
                )
            }
            Self::ExponentialApproach {
                initial,
                target,
                rate,
                ..
            } => {
                any("initial", initial)?;
                any("target", target)?;
                span(initial, target)?;
                non_negative("rate", rate)
            }
        }
    }

    /// [`Schedule::validate`], then checks that every value lies in `[min, max]`.
    ///
    /// # Errors
    /// [`RlError::InvalidParameter`](crate::RlError::InvalidParameter) with `name` and `reason` if the bounds leave the range.
    pub fn validate_within(
        &self,
        name: &'static str,
        min: f64,
        max: f64,
        reason: &'static str,
    ) -> Result<()> {
        self.validate()?;
        let (low, high) = self.bounds();
        crate::error::check_range(name, low, min, max, reason)?;
        crate::error::check_range(name, high, min, max, reason)
    }
}

/// `target - initial` enters the ramp and the approach: ends of opposite signs near f64::MAX would
/// make it infinite, and the value `inf * 0 = NaN` at the ends of the schedule.
fn span(initial: f64, target: f64) -> Result<()> {
    if (target - initial).is_finite() {
        Ok(())
    } else {
        Err(crate::RlError::InvalidParameter {
            name: "target",
            value: target,
            reason: "target - initial must be finite",
        })
    }
}

fn clamp_between(value: f64, a: f64, b: f64) -> f64 {
    value.clamp(a.min(b), a.max(b))
}

impl From<f64> for Schedule {
    fn from(value: f64) -> Self {
        Self::constant(value)
    }
}

//! The learner's schedules over a training run: the defaults of [`LearnerSettings::for_trials`] and
//! the `START:END` ranges that replace them, each checked when it is given.

use std::str::FromStr;

use rl::{Clock, Exploration, Schedule};

use crate::error::LabError;
use crate::training::LearnerSettings;

/// Largest magnitude of the FORWARD prior (reward units): a trial's total reward is of order 10, so
/// anything near this is already absolute; larger values would overflow the Q updates mid-run.
pub const MAX_FORWARD_PRIOR: f64 = 1e6;

/// Boltzmann temperature range of [`LearnerSettings::for_trials`], hence of the `faithful` and
/// `blocking-point` presets: near-uniform choice at first, near-greedy at the end.
pub const DEFAULT_TEMPERATURE: ScheduleRange = ScheduleRange {
    start: 0.5,
    end: 0.005,
};
/// Boltzmann temperature range of [`Preset::Default`](crate::training::Preset::Default): a hotter
/// start than [`DEFAULT_TEMPERATURE`], so the early trials explore the five actions more evenly.
/// Chosen on the tuning seeds (docs/blocker.md, "The learning curves"): the same adopted policies as
/// with 0.5, and Fig. 15 falling beyond 2 standard errors in 5 of 5 replicas instead of 4 of 5.
pub const DEFAULT_PRESET_TEMPERATURE: ScheduleRange = ScheduleRange {
    start: 4.0,
    end: 0.005,
};
/// Default discount range.
pub const DEFAULT_GAMMA: ScheduleRange = ScheduleRange {
    start: 0.3,
    end: 0.6,
};
/// Fraction of the run over which the temperature decays.
const TEMPERATURE_SPAN: f64 = 0.8;
/// Fraction of the run over which gamma ramps.
const GAMMA_SPAN: f64 = 0.5;

/// A schedule's value at the start and at the end of its span, as given on the command line
/// (`START:END`). Both are finite and positive.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScheduleRange {
    /// Value at the first trial.
    pub start: f64,
    /// Value at the end of the schedule's span.
    pub end: f64,
}

impl FromStr for ScheduleRange {
    type Err = LabError;

    /// Parses `START:END`, each a finite positive number.
    fn from_str(text: &str) -> Result<Self, Self::Err> {
        let (a, b) = text
            .split_once(':')
            .ok_or_else(|| LabError::UnknownChoice {
                what: "schedule range",
                given: text.to_owned(),
                expected: "START:END",
            })?;
        let parse = |s: &str, name: &'static str| {
            let v: f64 = s.trim().parse().map_err(|source| LabError::NotANumber {
                name,
                text: s.to_owned(),
                source,
            })?;
            if v.is_finite() && v > 0.0 {
                Ok(v)
            } else {
                Err(LabError::parameter(name, v, "finite and > 0"))
            }
        };
        Ok(Self {
            start: parse(a, "START")?,
            end: parse(b, "END")?,
        })
    }
}

impl ScheduleRange {
    /// Checks that START and END are finite and positive (what parsing guarantees; a range built in
    /// code may hold anything). `name` names the schedule in the error (`alpha`, `gamma`,
    /// `temperature`).
    pub fn validate(&self, name: &'static str) -> Result<(), LabError> {
        for v in [self.start, self.end] {
            if !(v.is_finite() && v > 0.0) {
                return Err(LabError::parameter(name, v, "finite and > 0"));
            }
        }
        Ok(())
    }
}

/// Exponential decay from `range.start` to `range.end` over `span` episodes (constant if equal).
fn decay(range: ScheduleRange, span: f64) -> Schedule {
    if range.end >= range.start {
        return Schedule::Constant { value: range.start };
    }
    Schedule::ExponentialDecay {
        initial: range.start,
        decay: (range.end / range.start).powf(1.0 / span.max(1.0)),
        floor: range.end,
        clock: Clock::Episode,
    }
}

/// Refuses a decaying schedule whose END lies above its START (it would silently stay at START).
fn check_decays(name: &'static str, range: ScheduleRange) -> Result<(), LabError> {
    if range.end > range.start {
        return Err(LabError::RisingDecay {
            name,
            start: range.start,
            end: range.end,
        });
    }
    Ok(())
}

/// Learning rate decaying exponentially from START to END over a run of `trials`; both in (0, 1].
///
/// # Errors
/// A bound that is not finite and positive ([`ScheduleRange::validate`]), above 1, or an END above
/// START.
pub fn alpha_decay(range: ScheduleRange, trials: usize) -> Result<Schedule, LabError> {
    range.validate("alpha")?;
    for v in [range.start, range.end] {
        if v > 1.0 {
            return Err(LabError::parameter("alpha", v, "at most 1"));
        }
    }
    check_decays("alpha", range)?;
    Ok(decay(range, trials.max(1) as f64))
}

/// Discount ramping linearly from START to END over the first half of a run of `trials`; both in
/// (0, 1] (a falling ramp is allowed).
///
/// # Errors
/// A bound that is not finite and positive ([`ScheduleRange::validate`]) or above 1.
pub fn gamma_ramp(range: ScheduleRange, trials: usize) -> Result<Schedule, LabError> {
    range.validate("gamma")?;
    for v in [range.start, range.end] {
        if v > 1.0 {
            return Err(LabError::parameter("gamma", v, "at most 1"));
        }
    }
    Ok(Schedule::LinearRamp {
        initial: range.start,
        target: range.end,
        duration: (GAMMA_SPAN * trials.max(1) as f64).max(1.0),
        clock: Clock::Episode,
    })
}

/// Boltzmann temperature decaying exponentially from START to END over the first 80% of a run of
/// `trials`.
///
/// # Errors
/// A bound that is not finite and positive ([`ScheduleRange::validate`]), or an END above START.
pub fn temperature_decay(range: ScheduleRange, trials: usize) -> Result<Schedule, LabError> {
    range.validate("temperature")?;
    check_decays("temperature", range)?;
    Ok(decay(range, TEMPERATURE_SPAN * trials.max(1) as f64))
}

/// The options that replace the default schedules of a run.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LearnerOverrides {
    /// Learning rate range (default: by visit count).
    pub alpha: Option<ScheduleRange>,
    /// Discount range (default [`DEFAULT_GAMMA`]).
    pub gamma: Option<ScheduleRange>,
    /// Temperature range (default [`DEFAULT_TEMPERATURE`]).
    pub temperature: Option<ScheduleRange>,
    /// Extra initial Q of FORWARD (0 = off), at most [`MAX_FORWARD_PRIOR`] in magnitude.
    pub forward_prior: f64,
}

impl LearnerSettings {
    /// [`LearnerSettings::for_trials`] with `overrides` applied, each checked.
    pub fn with_overrides(trials: usize, overrides: &LearnerOverrides) -> Result<Self, LabError> {
        let mut settings = Self::for_trials(trials);
        settings.apply_overrides(trials, overrides)?;
        Ok(settings)
    }

    /// Replaces the schedules `overrides` names (for a run of `trials`) and sets the FORWARD prior,
    /// each checked; the other settings stay.
    pub fn apply_overrides(
        &mut self,
        trials: usize,
        overrides: &LearnerOverrides,
    ) -> Result<(), LabError> {
        let settings = self;
        if let Some(range) = overrides.alpha {
            settings.alpha = alpha_decay(range, trials)?;
        }
        if let Some(range) = overrides.gamma {
            settings.gamma = gamma_ramp(range, trials)?;
        }
        if let Some(range) = overrides.temperature {
            settings.exploration = Exploration::Boltzmann {
                temperature: temperature_decay(range, trials)?,
            };
        }
        settings.forward_prior = overrides.forward_prior;
        settings.validate()
    }

    /// Checks the values the learner does not check itself: the FORWARD prior and initial Q, the
    /// n-step count and the rule thresholds.
    pub fn validate(&self) -> Result<(), LabError> {
        if self.n_step == 0 {
            return Err(LabError::ZeroCount { name: "n_step" });
        }
        self.rules.validate()?;
        for (name, value) in [
            ("forward_prior", self.forward_prior),
            ("initial_q", self.initial_q),
        ] {
            if !value.is_finite() || value.abs() > MAX_FORWARD_PRIOR {
                return Err(LabError::TooLarge {
                    name,
                    value,
                    max: MAX_FORWARD_PRIOR,
                });
            }
        }
        Ok(())
    }
}

/// The default schedules of a run of `trials` (see [`LearnerSettings::for_trials`]).
pub(crate) fn default_temperature(trials: usize) -> Schedule {
    temperature_schedule(DEFAULT_TEMPERATURE, trials)
}

/// The temperature schedule of a run of `trials` for a range that needs no checks (a constant of
/// this module).
pub(crate) fn temperature_schedule(range: ScheduleRange, trials: usize) -> Schedule {
    decay(range, TEMPERATURE_SPAN * trials.max(1) as f64)
}

/// The default discount ramp of a run of `trials`.
pub(crate) fn default_gamma(trials: usize) -> Schedule {
    Schedule::LinearRamp {
        initial: DEFAULT_GAMMA.start,
        target: DEFAULT_GAMMA.end,
        duration: (GAMMA_SPAN * trials.max(1) as f64).max(1.0),
        clock: Clock::Episode,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn range(text: &str) -> Result<ScheduleRange, LabError> {
        text.parse()
    }

    #[test]
    fn ranges_parse_and_refuse_bad_text() {
        assert_eq!(
            range("0.5:0.05").unwrap(),
            ScheduleRange {
                start: 0.5,
                end: 0.05
            }
        );
        for bad in ["0.5", "0.5:-1", "nan:1", "1:inf", "a:1", "0:1"] {
            assert!(range(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn rising_decays_and_values_above_one_are_refused() {
        let up = range("0.5:2").unwrap();
        assert!(matches!(
            alpha_decay(up, 100),
            Err(LabError::InvalidParameter { name: "alpha", .. })
        ));
        let hot = range("0.005:50").unwrap();
        assert!(matches!(
            temperature_decay(hot, 100),
            Err(LabError::RisingDecay {
                name: "temperature",
                ..
            })
        ));
        assert!(gamma_ramp(range("0.3:1.5").unwrap(), 100).is_err());
        assert!(alpha_decay(range("0.5:0.5").unwrap(), 100).is_ok());
        assert!(gamma_ramp(range("0.9:0.3").unwrap(), 100).is_ok());
    }

    #[test]
    fn ranges_built_in_code_are_checked_like_parsed_ones() {
        // NaN, zero, negative and infinite bounds used to give schedules that only the learner
        // refused later (or, for `with_overrides`, an Ok with a NaN schedule).
        for (start, end) in [
            (f64::NAN, 0.1),
            (0.5, f64::NAN),
            (-1.0, -2.0),
            (0.0, 0.0),
            (f64::INFINITY, 0.5),
        ] {
            let r = ScheduleRange { start, end };
            for result in [
                alpha_decay(r, 100),
                gamma_ramp(r, 100),
                temperature_decay(r, 100),
            ] {
                assert!(
                    matches!(result, Err(LabError::InvalidParameter { .. })),
                    "{start}:{end} {result:?}"
                );
            }
            let overrides = LearnerOverrides {
                temperature: Some(r),
                ..LearnerOverrides::default()
            };
            assert!(matches!(
                LearnerSettings::with_overrides(100, &overrides),
                Err(LabError::InvalidParameter {
                    name: "temperature",
                    ..
                })
            ));
        }
    }

    #[test]
    fn overrides_reach_the_settings_and_huge_priors_are_refused() {
        let overrides = LearnerOverrides {
            temperature: Some(range("0.5:0.005").unwrap()),
            gamma: Some(DEFAULT_GAMMA),
            ..LearnerOverrides::default()
        };
        // The defaults spelled out give the default schedules, bit for bit.
        assert_eq!(
            LearnerSettings::with_overrides(2000, &overrides).unwrap(),
            LearnerSettings::for_trials(2000)
        );
        let huge = LearnerOverrides {
            forward_prior: 1.7e308,
            ..LearnerOverrides::default()
        };
        assert!(matches!(
            LearnerSettings::with_overrides(10, &huge),
            Err(LabError::TooLarge {
                name: "forward_prior",
                ..
            })
        ));
    }
}

//! The settings of the TD learner over the options, fixed before any run.

use rl::{Clock, Exploration, LinearSarsaConfig, Schedule, TraceRule};
use serde::{Deserialize, Serialize};
use strategies::blocker::options::{INTERCEPTOR_OPTION, OptionsConfig};

use crate::error::LabError;
use crate::option_td::feature_map::TdFeatures;

/// Largest `z` of the final choice (a larger one could never adopt anything on a finite sample).
pub const MAX_FINAL_Z: f64 = 10.0;

/// Everything that defines a [`SarsaOptionsLearner`](super::SarsaOptionsLearner) run besides its seed.
///
/// The defaults were fixed before the learner was run (none comes from a probe, tuning or reporting
/// result); each field says why.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SarsaOptionsConfig {
    /// The options, the decision period (control steps of 0.1 s) and the blocker's partition. Default:
    /// `OptionSet::default()` (10 options, 0 the interceptor), a decision every 10 steps (1 s).
    pub options: OptionsConfig,
    /// The linear features of the values. Default: 8 tilings of 8 intervals per option feature.
    pub features: TdFeatures,
    /// Normalised step size (fraction of the TD error one update moves the value by), per decision.
    /// Default 0.02: a value averages about the last 50 returns that reach its tiles, since one
    /// trial's binary outcome is very noisy.
    pub alpha: Schedule,
    /// Discount per control step (0.1 s), in `(0, 1]`. Default 0.999: a goal 1800 steps away is still
    /// worth `0.999^1800 = 0.165` of one scored now.
    pub gamma: f64,
    /// Trace decay per decision, in `[0, 1]`. Default 0.8: credit for the one reward at the goal
    /// reaches about ten decisions (10 s) back per update, beyond that through bootstrapping.
    pub lambda: f64,
    /// How options are explored while training (its clock counts trials). Default epsilon-greedy,
    /// `epsilon = max(0.01, 0.1 * 0.9995^trials)`: 0.1 at the start, 0.061 at 10^3 trials, the floor
    /// from about 4600 trials on.
    pub exploration: Exploration,
    /// The initial value of the interceptor option (every other option starts at 0, on the reward's
    /// scale of one goal), `> 0`: the margin that makes the untrained greedy policy the interceptor.
    /// Default 0.02.
    pub interceptor_margin: f64,
    /// Standard errors by which the learned policy's paired gain over the interceptor on fresh
    /// training seeds must exceed 0 to be kept by [`finalize`](super::SarsaOptionsLearner::finalize),
    /// in `[0, MAX_FINAL_Z]`. Default 1.645 (one-sided 5%): a tie keeps the interceptor.
    pub final_z: f64,
}

impl Default for SarsaOptionsConfig {
    fn default() -> Self {
        Self {
            options: OptionsConfig::default(),
            features: TdFeatures::default(),
            alpha: Schedule::constant(0.02),
            gamma: 0.999,
            lambda: 0.8,
            exploration: Exploration::EpsilonGreedy {
                epsilon: Schedule::ExponentialDecay {
                    initial: 0.1,
                    decay: 0.9995,
                    floor: 0.01,
                    clock: Clock::Episode,
                },
            },
            interceptor_margin: 0.02,
            final_z: 1.645,
        }
    }
}

impl SarsaOptionsConfig {
    /// The configuration with the paper's framework as features: the blocker's own uniform fuzzy
    /// partition (default 2 terms on six features, 64 rules), the rest as [`Default`].
    pub fn fuzzy() -> Self {
        let options = OptionsConfig::default();
        Self {
            features: TdFeatures::Fuzzy(options.partition),
            options,
            ..Self::default()
        }
    }

    /// The linear Sarsa settings for `features` features per option.
    pub fn sarsa_config(&self, features: usize) -> LinearSarsaConfig {
        let mut initial_values = vec![0.0; self.options.options.len()];
        if let Some(v) = initial_values.get_mut(INTERCEPTOR_OPTION) {
            *v = self.interceptor_margin;
        }
        LinearSarsaConfig {
            features,
            actions: self.options.options.len(),
            alpha: self.alpha,
            gamma: self.gamma,
            lambda: self.lambda,
            traces: TraceRule::Replacing,
            exploration: self.exploration,
            initial_values,
        }
    }

    /// Checks the fields the linear learner does not check itself.
    ///
    /// # Errors
    /// [`LabError::InvalidParameter`] for a zero gamma, a margin not finite and `> 0`, or `final_z`
    /// outside `[0, MAX_FINAL_Z]`; the option settings' own errors.
    pub fn validate(&self) -> Result<(), LabError> {
        self.options.validate()?;
        let checks = [
            (
                "gamma",
                self.gamma,
                self.gamma > 0.0 && self.gamma <= 1.0,
                "in (0, 1]",
            ),
            (
                "interceptor_margin",
                self.interceptor_margin,
                self.interceptor_margin.is_finite() && self.interceptor_margin > 0.0,
                "finite and > 0",
            ),
            (
                "final_z",
                self.final_z,
                (0.0..=MAX_FINAL_Z).contains(&self.final_z),
                "in [0, 10]",
            ),
        ];
        for (name, value, ok, expected) in checks {
            if !ok {
                return Err(LabError::InvalidParameter {
                    name,
                    value,
                    expected,
                });
            }
        }
        Ok(())
    }
}

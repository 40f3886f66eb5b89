//! SMDP Sarsa(lambda) over the blocker's options, driven decision by decision: the learning state the
//! [`SarsaChooser`](super::SarsaChooser) plays with and the [`SarsaOptionsLearner`](super::SarsaOptionsLearner)
//! keeps between trials.

use rand::rngs::Xoshiro256PlusPlus;
use rl::{Activation, HoldReturn, LinearSarsa, OptionEnd};
use strategies::blocker::options::OptionFeatures;
use strategies::{StrategyError, TrialEnd};

use crate::option_td::feature_map::FeatureMap;

/// A decision whose option is running or has just ended: where it started, what it chose, the
/// discounted reward so far.
#[derive(Clone, Debug, PartialEq)]
struct OpenDecision {
    phi: Activation,
    option: usize,
    hold: HoldReturn,
}

/// The option values `Q(phi, a)` of a [`LinearSarsa`] over a [`FeatureMap`], and the decision being
/// played.
///
/// One trial is: [`decide`](Self::decide) at each decision, [`reward`](Self::reward) after every
/// control step, [`end_decision`](Self::end_decision) when a decision has run its course. A decision
/// that ends with the trial going on is learned from at the next `decide`, once Sarsa's next option is
/// known; a goal is terminal (target: the hold's reward, no bootstrap); the step cap is a truncation
/// (target: the hold's reward plus `gamma^tau` times the greedy option's value where the trial was cut
/// off).
#[derive(Clone, Debug, PartialEq)]
pub struct OptionSarsa {
    sarsa: LinearSarsa,
    features: FeatureMap,
    learning: bool,
    open: Option<OpenDecision>,
    ended: Option<OpenDecision>,
}

impl OptionSarsa {
    /// Values `sarsa` over `features`; `learning` false plays greedily and never updates.
    ///
    /// # Errors
    /// [`StrategyError::InvalidParameter`] when `sarsa` does not hold one weight per
    /// feature of `features`.
    pub fn new(
        sarsa: LinearSarsa,
        features: FeatureMap,
        learning: bool,
    ) -> Result<Self, StrategyError> {
        if sarsa.config().features != features.len() {
            return Err(StrategyError::InvalidParameter {
                name: "linear Sarsa features",
                value: sarsa.config().features as f64,
                expected: "one weight per feature of the feature map",
            });
        }
        Ok(Self {
            sarsa,
            features,
            learning,
            open: None,
            ended: None,
        })
    }

    /// The linear learner.
    pub fn sarsa(&self) -> &LinearSarsa {
        &self.sarsa
    }

    /// The feature map.
    pub fn features(&self) -> &FeatureMap {
        &self.features
    }

    /// Whether it explores and learns (false: greedy and frozen).
    pub fn is_learning(&self) -> bool {
        self.learning
    }

    /// A greedy, frozen copy of the values, with no decision open.
    pub fn frozen(&self) -> Self {
        Self {
            sarsa: self.sarsa.clone(),
            features: self.features.clone(),
            learning: false,
            open: None,
            ended: None,
        }
    }

    /// Every option's value at `features`.
    ///
    /// # Errors
    /// Non-finite features.
    pub fn values(&self, features: &OptionFeatures) -> Result<Vec<f64>, StrategyError> {
        Ok(self.sarsa.values(&self.features.activation(features)?)?)
    }

    /// Takes the decision at `features`: the greedy option when frozen, else an option by the
    /// exploration schedule, after learning from the decision that just ended (Sarsa bootstraps on the
    /// option chosen here).
    ///
    /// # Errors
    /// Non-finite features, a decision still running, or an update error of the learner.
    pub fn decide(
        &mut self,
        features: &OptionFeatures,
        rng: &mut Xoshiro256PlusPlus,
    ) -> Result<usize, StrategyError> {
        if self.open.is_some() {
            return Err(StrategyError::Internal(
                "TD learner asked for a decision while one is running",
            ));
        }
        let phi = self.features.activation(features)?;
        if !self.learning {
            return Ok(self.sarsa.greedy(&phi)?);
        }
        let option = self.sarsa.act(&phi, rng)?;
        if let Some(done) = self.ended.take() {
            let next = OptionEnd::Continue {
                next: &phi,
                next_action: option,
            };
            self.sarsa.learn(&done.phi, done.option, &done.hold, next)?;
        }
        self.open = Some(OpenDecision {
            phi,
            option,
            hold: HoldReturn::new(),
        });
        Ok(option)
    }

    /// Adds one control step's reward to the running decision (a no-op when frozen).
    ///
    /// # Errors
    /// No decision running, a non-finite reward.
    pub fn reward(&mut self, reward: f64) -> Result<(), StrategyError> {
        if !self.learning {
            return Ok(());
        }
        let gamma = self.sarsa.config().gamma;
        let open = self.open.as_mut().ok_or(StrategyError::Internal(
            "TD learner rewarded with no decision running",
        ))?;
        Ok(open.hold.push(reward, gamma)?)
    }

    /// Ends the running decision after `steps` control steps at `next`: kept for the next
    /// [`decide`](Self::decide) when `end` is `None`, learned from at once when the trial ended.
    ///
    /// # Errors
    /// No decision running, `steps` not the rewards received, non-finite features, an update error.
    pub fn end_decision(
        &mut self,
        steps: u32,
        next: &OptionFeatures,
        end: Option<TrialEnd>,
    ) -> Result<(), StrategyError> {
        if !self.learning {
            return Ok(());
        }
        let done = self.open.take().ok_or(StrategyError::Internal(
            "TD learner: a decision ended that was never taken",
        ))?;
        if done.hold.steps() != steps {
            return Err(StrategyError::Internal(
                "TD learner: a decision's steps differ from the rewards it received",
            ));
        }
        match end {
            None => self.ended = Some(done),
            Some(TrialEnd::Goal) => {
                self.sarsa
                    .learn(&done.phi, done.option, &done.hold, OptionEnd::Terminal)?;
            }
            Some(TrialEnd::TimeLimit) => {
                let last = self.features.activation(next)?;
                let action = self.sarsa.greedy(&last)?;
                let cut = OptionEnd::Truncated {
                    last: &last,
                    action,
                };
                self.sarsa.learn(&done.phi, done.option, &done.hold, cut)?;
            }
        }
        Ok(())
    }

    /// Closes the trial: a decision left open by an error is dropped and the traces cleared.
    pub fn end_trial(&mut self) {
        // `|`, not `||`: both slots must be emptied whichever held the decision.
        if self.open.take().is_some() | self.ended.take().is_some() {
            self.sarsa.end_episode();
        }
    }

    /// Whether no decision is open (between trials).
    pub fn is_idle(&self) -> bool {
        self.open.is_none() && self.ended.is_none()
    }

    /// The learner, leaving this value set (between trials: the open decisions are dropped).
    pub fn into_sarsa(self) -> LinearSarsa {
        self.sarsa
    }
}

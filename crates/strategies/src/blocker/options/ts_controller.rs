//! A zero-order Takagi-Sugeno controller of the options over the uniform rule partition.
//!
//! Each rule (cell of the [`RulePartition`](super::RulePartition)) has constant consequents. In
//! [`TsMode::Preferences`] they are one preference score per option; the controller weighs each
//! option's scores by the active rules' firing strengths and plays the best option (ties to the lowest
//! index, the interceptor). In [`TsMode::BlockPoint`] they are the interceptor's standoff and lateral
//! shift themselves; their firing-weighted average is a smooth controller of the blocking point. Both
//! keep their parameters in one flat vector, so a policy search (CEM) can search a fixed box
//! ([`TsOptionController::parameter_box`]) from the point that plays the interceptor exactly
//! ([`TsOptionController::interceptor`]).

use fuzzy::SparseActivation;
use rand::rngs::Xoshiro256PlusPlus;
use serde::{Deserialize, Serialize};

use crate::blocker::blocking_point::STEERING_BLOCK_AHEAD;
use crate::blocker::options::chooser::OptionChooser;
use crate::blocker::options::decision::Choice;
use crate::blocker::options::features::OptionFeatures;
use crate::blocker::options::option::{BlockerOption, MAX_LATERAL, MAX_STANDOFF};
use crate::blocker::options::option_set::{INTERCEPTOR_OPTION, OptionSet};
use crate::blocker::options::parameter_box::ParameterBox;
use crate::error::StrategyError;

/// Range of each preference score in [`TsMode::Preferences`]: only their order matters, so any fixed
/// symmetric range would do.
pub const PREFERENCE_RANGE: (f64, f64) = (-1.0, 1.0);

/// Range of a rule's standoff (m) in [`TsMode::BlockPoint`]: a BLOCK option's.
pub const STANDOFF_RANGE: (f64, f64) = (0.0, MAX_STANDOFF);

/// Range of a rule's lateral shift (m) in [`TsMode::BlockPoint`]: a BLOCK option's.
pub const LATERAL_RANGE: (f64, f64) = (-MAX_LATERAL, MAX_LATERAL);

/// What a rule's consequents are.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum TsMode {
    /// One preference score per option; parameters rule-major (`rule * options + option`).
    Preferences,
    /// The standoff (m) and lateral shift (m) of the interceptor's BLOCK; parameters rule-major
    /// (`2 * rule` standoff, `2 * rule + 1` shift).
    BlockPoint,
}

impl TsMode {
    /// Consequents per rule.
    fn per_rule(self, options: usize) -> usize {
        match self {
            Self::Preferences => options,
            Self::BlockPoint => 2,
        }
    }
}

/// The rule table: its shape and its flat parameter vector.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TsOptionController {
    mode: TsMode,
    rules: usize,
    options: usize,
    params: Vec<f64>,
}

impl TsOptionController {
    /// A controller of `rules` rules over `options` options with the flat `params`.
    ///
    /// # Errors
    /// [`StrategyError::ZeroCount`] for no rule or option, [`StrategyError::WrongLength`] for a
    /// parameter vector of the wrong length, [`StrategyError::InvalidParameter`] for a parameter outside
    /// [`TsOptionController::parameter_box`].
    pub fn from_params(
        mode: TsMode,
        rules: usize,
        options: usize,
        params: Vec<f64>,
    ) -> Result<Self, StrategyError> {
        let controller = Self {
            mode,
            rules,
            options,
            params,
        };
        controller.validate()?;
        Ok(controller)
    }

    /// The starting point that plays the interceptor exactly: preference 1 for the interceptor option
    /// and 0 for the others, or standoff 0.45 m and no shift in every rule.
    ///
    /// # Errors
    /// [`StrategyError::ZeroCount`] for no rule or option.
    pub fn interceptor(mode: TsMode, rules: usize, options: usize) -> Result<Self, StrategyError> {
        check_shape(rules, options)?;
        let pattern: Vec<f64> = match mode {
            TsMode::Preferences => (0..options)
                .map(|o| if o == INTERCEPTOR_OPTION { 1.0 } else { 0.0 })
                .collect(),
            TsMode::BlockPoint => vec![STEERING_BLOCK_AHEAD, 0.0],
        };
        let params = pattern
            .iter()
            .copied()
            .cycle()
            .take(pattern.len() * rules)
            .collect();
        Self::from_params(mode, rules, options, params)
    }

    /// The box of every parameter, fixed in advance: [`PREFERENCE_RANGE`], or [`STANDOFF_RANGE`] and
    /// [`LATERAL_RANGE`] per rule.
    ///
    /// # Errors
    /// [`StrategyError::ZeroCount`] for no rule or option.
    pub fn parameter_box(
        mode: TsMode,
        rules: usize,
        options: usize,
    ) -> Result<ParameterBox, StrategyError> {
        check_shape(rules, options)?;
        match mode {
            TsMode::Preferences => ParameterBox::repeated(&[PREFERENCE_RANGE], rules * options),
            TsMode::BlockPoint => ParameterBox::repeated(&[STANDOFF_RANGE, LATERAL_RANGE], rules),
        }
    }

    /// Checks the shape and that every parameter is inside the box.
    ///
    /// # Errors
    /// As [`TsOptionController::from_params`].
    pub fn validate(&self) -> Result<(), StrategyError> {
        let bounds = Self::parameter_box(self.mode, self.rules, self.options)?;
        if self.params.len() != bounds.len() {
            return Err(StrategyError::WrongLength {
                what: "a Takagi-Sugeno controller's parameters",
                got: self.params.len(),
                expected: bounds.len(),
            });
        }
        match self
            .params
            .iter()
            .zip(bounds.lo.iter().zip(&bounds.hi))
            .find(|(p, (lo, hi))| !(p.is_finite() && *lo <= *p && *p <= *hi))
        {
            Some((&p, _)) => Err(StrategyError::parameter(
                "Takagi-Sugeno parameter",
                p,
                "finite and inside the controller's parameter box",
            )),
            None => Ok(()),
        }
    }

    /// What the consequents are.
    pub fn mode(&self) -> TsMode {
        self.mode
    }

    /// Number of rules.
    pub fn rules(&self) -> usize {
        self.rules
    }

    /// Number of options of the set it chooses in.
    pub fn options(&self) -> usize {
        self.options
    }

    /// The flat parameter vector.
    pub fn params(&self) -> &[f64] {
        &self.params
    }

    /// The consequents of `rule`.
    fn consequents(&self, rule: usize) -> Result<&[f64], StrategyError> {
        if rule >= self.rules {
            return Err(StrategyError::ActionOutOfRange {
                what: "Takagi-Sugeno rule",
                action: rule,
                count: self.rules,
            });
        }
        let n = self.mode.per_rule(self.options);
        Ok(&self.params[rule * n..(rule + 1) * n])
    }

    /// Each option's firing-weighted preference at `activation` ([`TsMode::Preferences`]; in
    /// [`TsMode::BlockPoint`] only the interceptor has a preference, 1).
    ///
    /// # Errors
    /// [`StrategyError::Empty`] for no active rule, [`StrategyError::ActionOutOfRange`] for a rule
    /// outside the table.
    pub fn preferences(&self, activation: &SparseActivation) -> Result<Vec<f64>, StrategyError> {
        check_active(activation)?;
        let mut scores = vec![0.0; self.options];
        if self.mode == TsMode::BlockPoint {
            scores[INTERCEPTOR_OPTION] = 1.0;
            return Ok(scores);
        }
        for (rule, weight) in activation.iter() {
            for (score, p) in scores.iter_mut().zip(self.consequents(rule)?) {
                *score += weight * p;
            }
        }
        Ok(scores)
    }

    /// The firing-weighted average of the rules' standoffs and shifts (m) at `activation`
    /// ([`TsMode::BlockPoint`]; in [`TsMode::Preferences`] the interceptor's, 0.45 m and 0 m).
    ///
    /// The average is taken as the first active rule's value plus the weighted mean of the others'
    /// differences from it: the same number, except that rules that agree give their common value
    /// exactly, so the interceptor's start plays the interceptor bit for bit.
    ///
    /// # Errors
    /// As [`TsOptionController::preferences`].
    pub fn block_point(&self, activation: &SparseActivation) -> Result<(f64, f64), StrategyError> {
        check_active(activation)?;
        if self.mode == TsMode::Preferences {
            return Ok((STEERING_BLOCK_AHEAD, 0.0));
        }
        let (first, _) = activation.as_slice()[0];
        let base = self.consequents(first)?;
        let (mut total, mut standoff, mut lateral) = (0.0, 0.0, 0.0);
        for (rule, weight) in activation.iter() {
            let c = self.consequents(rule)?;
            total += weight;
            standoff += weight * (c[0] - base[0]);
            lateral += weight * (c[1] - base[1]);
        }
        // The average of values in the box is in the box; clamping only undoes rounding.
        Ok((
            (base[0] + standoff / total).clamp(STANDOFF_RANGE.0, STANDOFF_RANGE.1),
            (base[1] + lateral / total).clamp(LATERAL_RANGE.0, LATERAL_RANGE.1),
        ))
    }

    /// The choice at `activation` among `options`.
    ///
    /// # Errors
    /// As [`TsOptionController::preferences`], and [`StrategyError::WrongLength`] for a set of another
    /// size.
    pub fn decide(
        &self,
        activation: &SparseActivation,
        options: &OptionSet,
    ) -> Result<Choice, StrategyError> {
        self.check_fit(self.rules, options.len())?;
        match self.mode {
            TsMode::Preferences => {
                let scores = self.preferences(activation)?;
                let mut best = INTERCEPTOR_OPTION;
                for (o, &s) in scores.iter().enumerate() {
                    if s > scores[best] {
                        best = o;
                    }
                }
                Ok(Choice {
                    option: best,
                    play: options.get(best)?,
                })
            }
            TsMode::BlockPoint => {
                let (standoff, lateral) = self.block_point(activation)?;
                Ok(Choice {
                    option: INTERCEPTOR_OPTION,
                    play: BlockerOption::Block { standoff, lateral },
                })
            }
        }
    }
}

/// At least one rule and one option.
fn check_shape(rules: usize, options: usize) -> Result<(), StrategyError> {
    if rules == 0 {
        return Err(StrategyError::ZeroCount {
            name: "Takagi-Sugeno rules",
        });
    }
    if options == 0 {
        return Err(StrategyError::ZeroCount {
            name: "Takagi-Sugeno options",
        });
    }
    Ok(())
}

/// At least one active rule, with a positive total strength.
fn check_active(activation: &SparseActivation) -> Result<(), StrategyError> {
    let total = activation.total();
    if activation.is_empty() || total.is_nan() || total <= 0.0 {
        return Err(StrategyError::Empty {
            what: "the active Takagi-Sugeno rules",
        });
    }
    Ok(())
}

impl OptionChooser for TsOptionController {
    fn check_fit(&self, rules: usize, options: usize) -> Result<(), StrategyError> {
        if rules != self.rules {
            return Err(StrategyError::WrongLength {
                what: "the partition's rules for this controller",
                got: rules,
                expected: self.rules,
            });
        }
        if options != self.options {
            return Err(StrategyError::WrongLength {
                what: "the option set for this controller",
                got: options,
                expected: self.options,
            });
        }
        Ok(())
    }

    fn choose(
        &mut self,
        _features: &OptionFeatures,
        activation: &SparseActivation,
        options: &OptionSet,
        _rng: &mut Xoshiro256PlusPlus,
    ) -> Result<Choice, StrategyError> {
        self.decide(activation, options)
    }

    fn boxed_clone(&self) -> Option<Box<dyn OptionChooser + Send>> {
        Some(Box::new(self.clone()))
    }
}

//! The learned blocker's controller after learning (end of paper section IV-B).
//!
//! Once the greedy action of every state is known, the paper turns the table into a fuzzy controller:
//! one rule per state, "if (blocker, defender) is state s then heading change is greedy(s)", Mamdani's
//! minimum implication and centroid-of-area defuzzification. Continuous inputs then give a continuous
//! heading change, instead of one of five values.
//!
//! Antecedent degrees are combined by min (Mamdani's conjunction) over the six disk-frame inputs, the
//! fired consequents are clipped (min implication), aggregated by max and defuzzified by the exact
//! centroid of the `fuzzy` crate. States that were never visited while learning have no rule; when no
//! rule fires, the controller keeps its heading (FORWARD, 0 rad).

use fuzzy::{InferenceSettings, MembershipFunction, OutputVariable, ProductRuleBase, Term};

use crate::blocker::heading::{
    ACTION_TERM_HALF_WIDTH, BLOCKER_ACTIONS, HEADING_CHANGE_RANGE, HeadingAction,
};
use crate::blocker::state::{JOINT_STATES, STATE_INPUTS, StateEncoder};
use crate::error::StrategyError;

/// The output variable "heading change" (rad) with the five terms of Fig. 9, in action order.
pub fn heading_change_variable() -> Result<OutputVariable, StrategyError> {
    let terms = HeadingAction::ALL
        .iter()
        .map(|a| {
            let c = a.heading_change();
            let mf = MembershipFunction::triangle(
                c - ACTION_TERM_HALF_WIDTH,
                c,
                c + ACTION_TERM_HALF_WIDTH,
            )?;
            Ok(Term::new(a.name(), mf))
        })
        .collect::<Result<Vec<_>, StrategyError>>()?;
    let (min, max) = HEADING_CHANGE_RANGE;
    Ok(OutputVariable::new("heading_change", min, max, terms)?.with_default(Some(0.0))?)
}

/// The Mamdani controller: one rule per state with a learned greedy action.
#[derive(Clone, Debug)]
pub struct BlockerController {
    rules: ProductRuleBase,
}

impl BlockerController {
    /// Builds the controller from the encoder's partition and one optional greedy action per joint
    /// state (`None`: no rule for that state).
    pub fn new(encoder: &StateEncoder, greedy: &[Option<u8>]) -> Result<Self, StrategyError> {
        if greedy.len() != JOINT_STATES {
            return Err(StrategyError::WrongLength {
                what: "the controller's greedy table",
                got: greedy.len(),
                expected: JOINT_STATES,
            });
        }
        if let Some(bad) = greedy
            .iter()
            .flatten()
            .find(|&&a| usize::from(a) >= BLOCKER_ACTIONS)
        {
            return Err(StrategyError::ActionOutOfRange {
                what: "greedy action",
                action: usize::from(*bad),
                count: BLOCKER_ACTIONS,
            });
        }
        let consequents = greedy.iter().map(|a| a.map(usize::from)).collect();
        let rules = ProductRuleBase::new(
            encoder.partition().clone(),
            consequents,
            heading_change_variable()?,
            // Min AND, min implication, max aggregation: Mamdani as in the paper.
            InferenceSettings::default(),
        )?;
        Ok(Self { rules })
    }

    /// The heading change (rad, left positive) for the six disk-frame inputs.
    pub fn heading_change(&self, inputs: &[f64; STATE_INPUTS]) -> Result<f64, StrategyError> {
        Ok(self.rules.evaluate(inputs)?.unwrap_or(0.0))
    }
}

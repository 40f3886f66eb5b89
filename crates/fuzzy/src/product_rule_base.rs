//! Rule bases over product partitions: one consequent per cell, sparse evaluation.

use serde::{Deserialize, Serialize};

use crate::activation::SparseActivation;
use crate::error::FuzzyError;
use crate::output::{FiredTerm, OutputVariable};
use crate::product::ProductPartition;
use crate::rule::check_weight;
use crate::settings::InferenceSettings;
use crate::{LinguisticVariable, MamdaniSystem, Partition, Rule, Term};
use std::f64::consts::PI;

/// Output terms handled without heap allocation on the evaluation path.
const STACK_TERMS: usize = 16;

/// A complete rule base over a [`ProductPartition`]: cell `c` holds the rule "if the inputs are in cell `c`
/// then the output is term `consequents[c]`" (or no rule), with an optional weight.
///
/// Evaluation activates the at most `2^d` cells around the inputs and visits only those rules; with max
/// aggregation the rules firing the same output term merge into one strength (max of clips is the clip at the
/// max), so the aggregate is built once from at most one entry per output term.
///
/// ```
/// use fuzzy::{
///     CircularPartition, InferenceSettings, OutputVariable, Partition, ProductPartition, ProductRuleBase,
///     RuspiniPartition, TNorm, Term,
/// };
/// # fn main() -> Result<(), fuzzy::FuzzyError> {
/// // Position x (m) in 3 terms times heading (rad) in 8 terms: 24 cells, one rule each.
/// let cells = ProductPartition::new(vec![
///     Partition::from(RuspiniPartition::uniform(-1.0, 1.0, 3)?),
///     Partition::from(CircularPartition::new(8)?),
/// ])?;
/// let actions = RuspiniPartition::uniform(-0.4, 0.4, 5)?;
/// let terms = ["SL", "L", "F", "R", "SR"]
///     .iter()
///     .zip(actions.membership_functions())
///     .map(|(n, mf)| Term::new(*n, mf))
///     .collect();
/// let turn = OutputVariable::new("turn", -0.4, 0.4, terms)?;
/// // Turn against the heading: headings 1..=3 (left) -> term SR, 5..=7 (right) -> term SL.
/// let table: Vec<Option<usize>> = (0..cells.len())
///     .map(|c| Some(match cells.unflatten(c)[1] { 0 | 4 => 2, 1..=3 => 4, _ => 0 }))
///     .collect();
/// let base = ProductRuleBase::new(cells, table, turn, InferenceSettings::default())?;
/// let y = base.evaluate(&[0.2, 0.5])?.expect("a rule fired");
/// assert!(y > 0.0);
/// // The caller can also activate the partition itself (e.g. to share it with a learner).
/// let active = base.partition().activate(&[0.2, 0.5], TNorm::Min);
/// assert!(active.len() <= 4);
/// assert_eq!(base.evaluate_activation(&active), Some(y));
/// # Ok(())
/// # }
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RawProductRuleBase")]
pub struct ProductRuleBase {
    partition: ProductPartition,
    consequents: Vec<Option<usize>>,
    weights: Option<Vec<f64>>,
    output: OutputVariable,
    settings: InferenceSettings,
}

#[derive(Deserialize)]
struct RawProductRuleBase {
    partition: ProductPartition,
    consequents: Vec<Option<usize>>,
    weights: Option<Vec<f64>>,
    output: OutputVariable,
    settings: InferenceSettings,
}

impl TryFrom<RawProductRuleBase> for ProductRuleBase {
    type Error = FuzzyError;
    fn try_from(r: RawProductRuleBase) -> Result<Self, FuzzyError> {
        let base = Self::new(r.partition, r.consequents, r.output, r.settings)?;
        match r.weights {
            Some(w) => base.with_weights(w),
            None => Ok(base),
        }
    }
}

impl ProductRuleBase {
    /// One consequent (output term index, or `None` for no rule) per cell of `partition`.
    pub fn new(
        partition: ProductPartition,
        consequents: Vec<Option<usize>>,
        output: OutputVariable,
        settings: InferenceSettings,
    ) -> Result<Self, FuzzyError> {
        if consequents.len() != partition.len() {
            return Err(FuzzyError::length(
                "consequents (one per cell)",
                partition.len(),
                consequents.len(),
            ));
        }
        let n = output.terms().len();
        if let Some(t) = consequents.iter().flatten().find(|&&t| t >= n) {
            return Err(FuzzyError::out_of_range("consequent output term", *t, n));
        }
        Ok(Self {
            partition,
            consequents,
            weights: None,
            output,
            settings,
        })
    }

    /// Per-cell rule weights in [0, 1] (one per cell).
    pub fn with_weights(mut self, weights: Vec<f64>) -> Result<Self, FuzzyError> {
        if weights.len() != self.partition.len() {
            return Err(FuzzyError::length(
                "weights (one per cell)",
                self.partition.len(),
                weights.len(),
            ));
        }
        for &w in &weights {
            check_weight(w)?;
        }
        self.weights = Some(weights);
        Ok(self)
    }

    /// Replaces the consequent of `cell` (e.g. after learning).
    pub fn set_consequent(&mut self, cell: usize, term: Option<usize>) -> Result<(), FuzzyError> {
        let cells = self.consequents.len();
        let slot = self
            .consequents
            .get_mut(cell)
            .ok_or_else(|| FuzzyError::out_of_range("cell", cell, cells))?;
        if let Some(t) = term
            && t >= self.output.terms().len()
        {
            return Err(FuzzyError::out_of_range(
                "consequent output term",
                t,
                self.output.terms().len(),
            ));
        }
        *slot = term;
        Ok(())
    }

    /// The partition.
    pub fn partition(&self) -> &ProductPartition {
        &self.partition
    }

    /// The consequent of every cell.
    pub fn consequents(&self) -> &[Option<usize>] {
        &self.consequents
    }

    /// The per-cell weights, if set.
    pub fn weights(&self) -> Option<&[f64]> {
        self.weights.as_deref()
    }

    /// The output variable.
    pub fn output(&self) -> &OutputVariable {
        &self.output
    }

    /// The operators (`and` combines the per-variable degrees of a cell).
    pub fn settings(&self) -> InferenceSettings {
        self.settings
    }

    /// The crisp output at `inputs` (one per partition variable); `None` when no rule fired and the output has
    /// no default. Errors for a wrong number of inputs or a NaN.
    pub fn evaluate(&self, inputs: &[f64]) -> Result<Option<f64>, FuzzyError> {
        self.partition.check_inputs(inputs)?;
        let n = self.output.terms().len();
        if self.settings.merges_per_term() && n <= STACK_TERMS {
            // Hot path: merge the active rules per output term straight from the partition, no allocation.
            let mut strengths = [0.0; STACK_TERMS];
            self.partition
                .for_each_active(inputs, self.settings.and, |cell, degree| {
                    if let Some((term, s)) = self.rule_fired(cell, degree) {
                        strengths[term] = self.settings.merge(strengths[term], s);
                    }
                });
            return Ok(self.defuzzify_strengths(&strengths[..n]));
        }
        let activation = self.partition.activate(inputs, self.settings.and);
        Ok(self.evaluate_activation(&activation))
    }

    /// The crisp output for an activation the caller already computed (cells beyond the partition are
    /// ignored).
    pub fn evaluate_activation(&self, activation: &SparseActivation) -> Option<f64> {
        let n = self.output.terms().len();
        if self.settings.merges_per_term() && n <= STACK_TERMS {
            let mut strengths = [0.0; STACK_TERMS];
            for (term, s) in self.rules_fired(activation) {
                strengths[term] = self.settings.merge(strengths[term], s);
            }
            self.defuzzify_strengths(&strengths[..n])
        } else {
            let (imp, agg) = (self.settings.implication, self.settings.aggregation);
            self.output
                .defuzzify(&self.fired_terms(activation), imp, agg)
        }
    }

    /// The fired output terms for an activation, merged per term when that leaves the aggregate unchanged.
    pub fn fired_terms(&self, activation: &SparseActivation) -> Vec<FiredTerm> {
        let mut fired: Vec<FiredTerm> = Vec::new();
        let merge = self.settings.merges_per_term();
        for (term, strength) in self.rules_fired(activation) {
            match fired.iter_mut().find(|f| merge && f.term == term) {
                Some(f) => f.strength = self.settings.merge(f.strength, strength),
                None => fired.push(FiredTerm { term, strength }),
            }
        }
        fired
    }

    /// Defuzzifies one merged strength per output term (at most `STACK_TERMS` terms).
    fn defuzzify_strengths(&self, strengths: &[f64]) -> Option<f64> {
        let (imp, agg) = (self.settings.implication, self.settings.aggregation);
        self.output.defuzzify_merged(strengths, imp, agg)
    }

    /// `(output term, strength)` of the rule of `cell` activated with `degree`, if it exists and fires.
    #[inline]
    fn rule_fired(&self, cell: usize, degree: f64) -> Option<(usize, f64)> {
        let term = (*self.consequents.get(cell)?)?;
        let w = self.weights.as_ref().map_or(1.0, |w| w[cell]);
        let s = degree * w;
        (s > 0.0).then_some((term, s))
    }

    /// `(output term, strength)` of every active rule.
    fn rules_fired<'a>(
        &'a self,
        activation: &'a SparseActivation,
    ) -> impl Iterator<Item = (usize, f64)> + 'a {
        activation
            .iter()
            .filter_map(move |(cell, degree)| self.rule_fired(cell, degree))
    }

    /// The same controller as a general [`MamdaniSystem`]: one input per partition variable (named
    /// `input_names`, terms `T0`, `T1`, ...; circular variables as polylines over `[-pi, pi]`, so angles must be
    /// wrapped), one rule per cell that has a consequent. Useful to export a learned table with
    /// [`fll::export`](crate::fll::export).
    pub fn to_mamdani(&self, input_names: &[&str]) -> Result<MamdaniSystem, FuzzyError> {
        let parts = self.partition.parts();
        if input_names.len() != parts.len() {
            return Err(FuzzyError::length(
                "input names",
                parts.len(),
                input_names.len(),
            ));
        }
        let inputs = parts
            .iter()
            .zip(input_names)
            .map(|(p, name)| {
                let (mfs, min, max) = match p {
                    Partition::Ruspini(r) => {
                        let (lo, hi) = r.range();
                        (r.membership_functions(), lo, hi)
                    }
                    Partition::Circular(c) => (c.membership_functions(), -PI, PI),
                };
                let terms = mfs
                    .into_iter()
                    .enumerate()
                    .map(|(i, mf)| Term::new(format!("T{i}"), mf))
                    .collect();
                LinguisticVariable::new(*name, min, max, terms)
            })
            .collect::<Result<Vec<_>, _>>()?;
        let mut rules = Vec::new();
        for (cell, term) in self.consequents.iter().enumerate() {
            let Some(term) = *term else { continue };
            let antecedent: Vec<(usize, usize)> = self
                .partition
                .unflatten(cell)
                .into_iter()
                .enumerate()
                .collect();
            let weight = self.weights.as_ref().map_or(1.0, |w| w[cell]);
            rules.push(Rule::new(&antecedent, term).with_weight(weight)?);
        }
        MamdaniSystem::new(inputs, vec![self.output.clone()], rules, self.settings)
    }
}

//! General Mamdani systems: input variables, output variables, a list of rules.

use serde::{Deserialize, Serialize};

use crate::error::FuzzyError;
use crate::output::{FiredTerm, OutputVariable};
use crate::rule::{Connective, Rule, check_weight};
use crate::settings::InferenceSettings;
use crate::variable::LinguisticVariable;

/// Input term degrees kept on the stack by the allocation-free evaluation path.
const STACK_DEGREES: usize = 64;
/// Outputs handled by the allocation-free path.
const STACK_OUTPUTS: usize = 4;
/// Terms per output handled by the allocation-free path.
const STACK_TERMS: usize = 16;

/// A Mamdani fuzzy system: fuzzify the inputs, fire every rule, aggregate per output, defuzzify.
///
/// For large rule bases over a grid of terms use [`ProductRuleBase`](crate::ProductRuleBase), which only
/// visits the active rules.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RawMamdani")]
pub struct MamdaniSystem {
    inputs: Vec<LinguisticVariable>,
    outputs: Vec<OutputVariable>,
    rules: Vec<Rule>,
    settings: InferenceSettings,
    #[serde(skip)]
    offsets: Vec<usize>,
    /// Per rule, its atoms as (index into the flat degree buffer, negated): derived, not stored.
    #[serde(skip)]
    atoms: Vec<Vec<(usize, bool)>>,
}

#[derive(Deserialize)]
struct RawMamdani {
    inputs: Vec<LinguisticVariable>,
    outputs: Vec<OutputVariable>,
    rules: Vec<Rule>,
    settings: InferenceSettings,
}

impl TryFrom<RawMamdani> for MamdaniSystem {
    type Error = FuzzyError;
    fn try_from(r: RawMamdani) -> Result<Self, FuzzyError> {
        Self::new(r.inputs, r.outputs, r.rules, r.settings)
    }
}

impl MamdaniSystem {
    /// Validates that every rule names existing variables and terms, has at least one atom and one
    /// consequent, and a weight in [0, 1].
    pub fn new(
        inputs: Vec<LinguisticVariable>,
        outputs: Vec<OutputVariable>,
        rules: Vec<Rule>,
        settings: InferenceSettings,
    ) -> Result<Self, FuzzyError> {
        if outputs.is_empty() {
            return Err(FuzzyError::too_few("mamdani outputs", 1, 0));
        }
        for (r, rule) in rules.iter().enumerate() {
            let what = format!("rule {r}");
            if rule.antecedent.is_empty() {
                return Err(FuzzyError::too_few(&format!("{what} antecedent"), 1, 0));
            }
            if rule.consequents.is_empty() {
                return Err(FuzzyError::too_few(&format!("{what} consequents"), 1, 0));
            }
            check_weight(rule.weight)?;
            for a in &rule.antecedent {
                let var = inputs.get(a.variable).ok_or_else(|| {
                    FuzzyError::out_of_range(
                        &format!("{what} input variable"),
                        a.variable,
                        inputs.len(),
                    )
                })?;
                if a.term >= var.terms().len() {
                    return Err(FuzzyError::out_of_range(
                        &format!("{what} term of `{}`", var.name()),
                        a.term,
                        var.terms().len(),
                    ));
                }
            }
            for c in &rule.consequents {
                let out = outputs.get(c.output).ok_or_else(|| {
                    FuzzyError::out_of_range(
                        &format!("{what} output variable"),
                        c.output,
                        outputs.len(),
                    )
                })?;
                if c.term >= out.terms().len() {
                    return Err(FuzzyError::out_of_range(
                        &format!("{what} term of `{}`", out.name()),
                        c.term,
                        out.terms().len(),
                    ));
                }
            }
        }
        let mut offsets = Vec::with_capacity(inputs.len() + 1);
        let mut acc = 0;
        for v in &inputs {
            offsets.push(acc);
            acc += v.terms().len();
        }
        offsets.push(acc);
        let atoms = rules
            .iter()
            .map(|r| {
                r.antecedent
                    .iter()
                    .map(|a| (offsets[a.variable] + a.term, a.negated))
                    .collect()
            })
            .collect();
        Ok(Self {
            inputs,
            outputs,
            rules,
            settings,
            offsets,
            atoms,
        })
    }

    /// The input variables.
    pub fn inputs(&self) -> &[LinguisticVariable] {
        &self.inputs
    }

    /// The output variables.
    pub fn outputs(&self) -> &[OutputVariable] {
        &self.outputs
    }

    /// The rules.
    pub fn rules(&self) -> &[Rule] {
        &self.rules
    }

    /// The operators.
    pub fn settings(&self) -> InferenceSettings {
        self.settings
    }

    /// One crisp value per output (`None` where no rule fired and the output has no default).
    pub fn evaluate(&self, inputs: &[f64]) -> Result<Vec<Option<f64>>, FuzzyError> {
        let mut out = vec![None; self.outputs.len()];
        self.evaluate_into(inputs, &mut out)?;
        Ok(out)
    }

    /// Like [`evaluate`](Self::evaluate), writing into `out` (one slot per output).
    pub fn evaluate_into(&self, inputs: &[f64], out: &mut [Option<f64>]) -> Result<(), FuzzyError> {
        if out.len() != self.outputs.len() {
            return Err(FuzzyError::length(
                "mamdani outputs",
                self.outputs.len(),
                out.len(),
            ));
        }
        if self.fits_stack() {
            return self.evaluate_on_stack(inputs, out);
        }
        for (o, fired) in out.iter_mut().zip(self.fire(inputs)?) {
            *o = self.outputs[fired.0].defuzzify(
                &fired.1,
                self.settings.implication,
                self.settings.aggregation,
            );
        }
        Ok(())
    }

    /// True when the inputs' degrees and the per-term strengths fit the fixed stack buffers.
    fn fits_stack(&self) -> bool {
        self.settings.merges_per_term()
            && self.offsets[self.inputs.len()] <= STACK_DEGREES
            && self.outputs.len() <= STACK_OUTPUTS
            && self.outputs.iter().all(|o| o.terms().len() <= STACK_TERMS)
    }

    /// [`evaluate_into`](Self::evaluate_into) without heap allocation, for systems that [fit](Self::fits_stack).
    fn evaluate_on_stack(&self, inputs: &[f64], out: &mut [Option<f64>]) -> Result<(), FuzzyError> {
        self.check_inputs(inputs)?;
        let mut degrees = [0.0; STACK_DEGREES];
        for (k, v) in self.inputs.iter().enumerate() {
            v.fuzzify_into(
                inputs[k],
                &mut degrees[self.offsets[k]..self.offsets[k + 1]],
            );
        }
        let mut strengths = [[0.0; STACK_TERMS]; STACK_OUTPUTS];
        for (r, rule) in self.rules.iter().enumerate() {
            let strength = self.firing_strength(r, &degrees) * rule.weight;
            if strength <= 0.0 {
                continue;
            }
            for c in &rule.consequents {
                let slot = &mut strengths[c.output][c.term];
                *slot = self.settings.merge(*slot, strength);
            }
        }
        for ((o, var), per_term) in out.iter_mut().zip(&self.outputs).zip(&strengths) {
            let mut fired = [FiredTerm {
                term: 0,
                strength: 0.0,
            }; STACK_TERMS];
            let mut n = 0;
            for (term, &strength) in per_term[..var.terms().len()].iter().enumerate() {
                if strength > 0.0 {
                    fired[n] = FiredTerm { term, strength };
                    n += 1;
                }
            }
            *o = var.defuzzify(
                &fired[..n],
                self.settings.implication,
                self.settings.aggregation,
            );
        }
        Ok(())
    }

    fn check_inputs(&self, inputs: &[f64]) -> Result<(), FuzzyError> {
        if inputs.len() != self.inputs.len() {
            return Err(FuzzyError::length(
                "mamdani inputs",
                self.inputs.len(),
                inputs.len(),
            ));
        }
        if let Some(index) = inputs.iter().position(|x| x.is_nan()) {
            return Err(FuzzyError::NanInput { index });
        }
        Ok(())
    }

    /// The fired terms of every output, `(output index, fired terms)`; merged per term when that leaves the
    /// aggregate unchanged (see [`InferenceSettings`]).
    pub fn fire(&self, inputs: &[f64]) -> Result<Vec<(usize, Vec<FiredTerm>)>, FuzzyError> {
        self.check_inputs(inputs)?;
        let mut degrees = vec![0.0; self.offsets[self.inputs.len()]];
        for (k, v) in self.inputs.iter().enumerate() {
            v.fuzzify_into(
                inputs[k],
                &mut degrees[self.offsets[k]..self.offsets[k + 1]],
            );
        }
        let merge = self.settings.merges_per_term();
        let mut fired: Vec<(usize, Vec<FiredTerm>)> = self
            .outputs
            .iter()
            .enumerate()
            .map(|(i, o)| {
                let init = if merge {
                    (0..o.terms().len())
                        .map(|term| FiredTerm {
                            term,
                            strength: 0.0,
                        })
                        .collect()
                } else {
                    Vec::new()
                };
                (i, init)
            })
            .collect();
        for (r, rule) in self.rules.iter().enumerate() {
            let strength = self.firing_strength(r, &degrees) * rule.weight;
            if strength <= 0.0 {
                continue;
            }
            for c in &rule.consequents {
                let list = &mut fired[c.output].1;
                if merge {
                    list[c.term].strength = self.settings.merge(list[c.term].strength, strength);
                } else {
                    list.push(FiredTerm {
                        term: c.term,
                        strength,
                    });
                }
            }
        }
        Ok(fired)
    }

    #[inline]
    fn firing_strength(&self, r: usize, degrees: &[f64]) -> f64 {
        let rule = &self.rules[r];
        let atom = |&(i, negated): &(usize, bool)| {
            let mu = degrees[i];
            if negated { 1.0 - mu } else { mu }
        };
        let atoms = self.atoms[r].iter();
        match (rule.connective, self.settings.and) {
            (Connective::And, crate::TNorm::Min) => atoms
                .map(atom)
                .fold(1.0, |acc, mu| if mu < acc { mu } else { acc }),
            (Connective::And, crate::TNorm::Product) => atoms.map(atom).product(),
            (Connective::And, t) => {
                atoms.fold(crate::TNorm::IDENTITY, |acc, a| t.apply(acc, atom(a)))
            }
            (Connective::Or, _) => atoms.fold(crate::SNorm::IDENTITY, |acc, a| {
                self.settings.or.apply(acc, atom(a))
            }),
        }
    }
}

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
    /// Every rule's atoms as (index into the flat degree buffer, negated), rule after rule: derived, not
    /// stored. Rule `r`'s atoms are `atoms[atom_starts[r]..atom_starts[r + 1]]`.
    #[serde(skip)]
    atoms: Vec<(usize, bool)>,
    #[serde(skip)]
    atom_starts: Vec<usize>,
    /// Rules grouped by the degree slot of their first atom, where skipping them when that degree is 0 is
    /// exact (see [`FirstAtomIndex`]); `None` when the operators do not allow it.
    #[serde(skip)]
    first_atom: Option<FirstAtomIndex>,
}

/// The rules of a max-aggregated system grouped by the degree slot of their first atom.
///
/// A conjunction by `Min` or `Product` of degrees in [0, 1] is 0 when one of them is 0, and a rule of
/// strength 0 does not fire; so a rule `a and ...` with `a` not negated can only fire when `a`'s degree is
/// positive. Under max aggregation the merged strength of a term is the maximum over its rules, which does
/// not depend on the order the rules are visited in, so only the rules of positive first-atom slots (and
/// the rules that cannot be indexed) need a visit.
#[derive(Debug, Clone, PartialEq)]
struct FirstAtomIndex {
    /// `rules[starts[slot]..starts[slot + 1]]` are the indexed rules whose first atom reads `slot`.
    starts: Vec<usize>,
    rules: Vec<usize>,
    /// Rules visited whatever the degrees (disjunctions, a negated first atom).
    always: Vec<usize>,
}

impl FirstAtomIndex {
    /// The index, when `settings` allow skipping (max aggregation, `Min` or `Product` conjunction).
    fn new(
        rules: &[Rule],
        atoms: &[(usize, bool)],
        atom_starts: &[usize],
        slots: usize,
        settings: InferenceSettings,
    ) -> Option<Self> {
        let conjunction_absorbs = matches!(settings.and, crate::TNorm::Min | crate::TNorm::Product);
        if settings.aggregation != crate::Aggregation::Max || !conjunction_absorbs {
            return None;
        }
        let mut per_slot: Vec<Vec<usize>> = vec![Vec::new(); slots];
        let mut always = Vec::new();
        for (r, rule) in rules.iter().enumerate() {
            match atoms[atom_starts[r]] {
                (slot, false) if rule.connective == Connective::And => per_slot[slot].push(r),
                _ => always.push(r),
            }
        }
        let mut starts = vec![0];
        let mut flat = Vec::with_capacity(rules.len());
        for list in per_slot {
            flat.extend(list);
            starts.push(flat.len());
        }
        Some(Self {
            starts,
            rules: flat,
            always,
        })
    }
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
            check_rule(r, rule, &inputs, &outputs)?;
        }
        let mut offsets = Vec::with_capacity(inputs.len() + 1);
        let mut acc = 0;
        for v in &inputs {
            offsets.push(acc);
            acc += v.terms().len();
        }
        offsets.push(acc);
        let mut atoms = Vec::new();
        let mut atom_starts = vec![0];
        for r in &rules {
            atoms.extend(
                r.antecedent
                    .iter()
                    .map(|a| (offsets[a.variable] + a.term, a.negated)),
            );
            atom_starts.push(atoms.len());
        }
        let first_atom = FirstAtomIndex::new(&rules, &atoms, &atom_starts, acc, settings);
        Ok(Self {
            inputs,
            outputs,
            rules,
            settings,
            offsets,
            atoms,
            atom_starts,
            first_atom,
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
        let mut fire = |rule: &Rule, strength: f64| {
            for c in &rule.consequents {
                let slot = &mut strengths[c.output][c.term];
                *slot = self.settings.merge(*slot, strength);
            }
        };
        match &self.first_atom {
            Some(index) => {
                for (slot, &mu) in degrees[..self.offsets[self.inputs.len()]]
                    .iter()
                    .enumerate()
                {
                    if mu > 0.0 {
                        for &r in &index.rules[index.starts[slot]..index.starts[slot + 1]] {
                            self.fire_rule(r, &degrees, &mut fire);
                        }
                    }
                }
                for &r in &index.always {
                    self.fire_rule(r, &degrees, &mut fire);
                }
            }
            None => self.for_each_fired(&degrees, fire),
        }
        for ((o, var), per_term) in out.iter_mut().zip(&self.outputs).zip(&strengths) {
            *o = var.defuzzify_merged(
                &per_term[..var.terms().len()],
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
        self.for_each_fired(&degrees, |rule, strength| {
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
        });
        Ok(fired)
    }

    /// Calls `f(rule, strength)` for every rule that fires (strength, weight included, > 0), in rule order.
    #[inline]
    fn for_each_fired(&self, degrees: &[f64], mut f: impl FnMut(&Rule, f64)) {
        for r in 0..self.rules.len() {
            self.fire_rule(r, degrees, &mut f);
        }
    }

    /// Calls `f(rule, strength)` if rule `r` fires (strength, weight included, > 0).
    ///
    /// A conjunction by `Min` or `Product` stops at the first atom of degree 0: the strength is then 0
    /// whatever follows (degrees lie in [0, 1]), so the rule would not fire anyway.
    #[inline]
    fn fire_rule(&self, r: usize, degrees: &[f64], f: &mut impl FnMut(&Rule, f64)) {
        let rule = &self.rules[r];
        let atom = |&(i, negated): &(usize, bool)| {
            let mu = degrees[i];
            if negated { 1.0 - mu } else { mu }
        };
        let atoms = &self.atoms[self.atom_starts[r]..self.atom_starts[r + 1]];
        let degree = match (rule.connective, self.settings.and) {
            (Connective::And, crate::TNorm::Min) => {
                let mut acc = 1.0;
                for a in atoms {
                    let mu = atom(a);
                    if mu < acc {
                        acc = mu;
                    }
                    if acc <= 0.0 {
                        break;
                    }
                }
                acc
            }
            (Connective::And, crate::TNorm::Product) => {
                let mut acc = 1.0;
                for a in atoms {
                    acc *= atom(a);
                    if acc <= 0.0 {
                        break;
                    }
                }
                acc
            }
            (Connective::And, t) => atoms
                .iter()
                .fold(crate::TNorm::IDENTITY, |acc, a| t.apply(acc, atom(a))),
            (Connective::Or, _) => atoms.iter().fold(crate::SNorm::IDENTITY, |acc, a| {
                self.settings.or.apply(acc, atom(a))
            }),
        };
        let strength = degree * rule.weight;
        if strength > 0.0 {
            f(rule, strength);
        }
    }
}

/// Rule `r` has atoms and consequents naming existing variables and terms, and a weight in [0, 1].
fn check_rule(
    r: usize,
    rule: &Rule,
    inputs: &[LinguisticVariable],
    outputs: &[OutputVariable],
) -> Result<(), FuzzyError> {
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
            FuzzyError::out_of_range(&format!("{what} input variable"), a.variable, inputs.len())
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
            FuzzyError::out_of_range(&format!("{what} output variable"), c.output, outputs.len())
        })?;
        if c.term >= out.terms().len() {
            return Err(FuzzyError::out_of_range(
                &format!("{what} term of `{}`", out.name()),
                c.term,
                out.terms().len(),
            ));
        }
    }
    Ok(())
}

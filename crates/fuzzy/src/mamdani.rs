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
    /// Output `o`'s terms are `out_offsets[o]..out_offsets[o + 1]` in the flat per-term strength buffer.
    #[serde(skip)]
    out_offsets: Vec<usize>,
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
    /// `rules[starts[slot]..starts[slot + 1]]` are the indexed rules whose first atom reads `slot` (up to
    /// the last slot that has some).
    starts: Vec<usize>,
    rules: Vec<FlatRule>,
    /// Rules visited whatever the degrees (disjunctions, a negated first atom).
    always: Vec<FlatRule>,
    /// Every consequent as its slot in the flat per-term strength buffer (outputs one after another).
    slots: Vec<usize>,
}

/// What firing one rule reads, in one record: its atoms (a range of the system's atoms), connective,
/// weight, and its consequents (a range of [`FirstAtomIndex::slots`]).
#[derive(Debug, Clone, Copy, PartialEq)]
struct FlatRule {
    atoms: (u32, u32),
    consequents: (u32, u32),
    connective: Connective,
    weight: f64,
}

impl FirstAtomIndex {
    /// The index, when `settings` allow skipping (max aggregation, `Min` or `Product` conjunction).
    fn new(
        rules: &[Rule],
        atoms: &[(usize, bool)],
        atom_starts: &[usize],
        degree_slots: usize,
        out_offsets: &[usize],
        settings: InferenceSettings,
    ) -> Option<Self> {
        let conjunction_absorbs = matches!(settings.and, crate::TNorm::Min | crate::TNorm::Product);
        if settings.aggregation != crate::Aggregation::Max || !conjunction_absorbs {
            return None;
        }
        let mut per_slot: Vec<Vec<FlatRule>> = vec![Vec::new(); degree_slots];
        let mut always = Vec::new();
        let mut slots = Vec::new();
        for (r, rule) in rules.iter().enumerate() {
            let first = slots.len() as u32;
            slots.extend(
                rule.consequents
                    .iter()
                    .map(|c| out_offsets[c.output] + c.term),
            );
            let flat = FlatRule {
                atoms: (atom_starts[r] as u32, atom_starts[r + 1] as u32),
                consequents: (first, slots.len() as u32),
                connective: rule.connective,
                weight: rule.weight,
            };
            match atoms[atom_starts[r]] {
                (slot, false) if rule.connective == Connective::And => per_slot[slot].push(flat),
                _ => always.push(flat),
            }
        }
        let mut starts = vec![0];
        let mut flat = Vec::with_capacity(rules.len());
        for list in per_slot {
            flat.extend(list);
            starts.push(flat.len());
        }
        // Slots after the last one with rules need no visit.
        while starts.len() > 1 && starts[starts.len() - 2] == flat.len() {
            starts.pop();
        }
        Some(Self {
            starts,
            rules: flat,
            always,
            slots,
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
        let mut out_offsets = vec![0];
        for o in &outputs {
            out_offsets.push(out_offsets[out_offsets.len() - 1] + o.terms().len());
        }
        let first_atom =
            FirstAtomIndex::new(&rules, &atoms, &atom_starts, acc, &out_offsets, settings);
        Ok(Self {
            inputs,
            outputs,
            rules,
            settings,
            offsets,
            atoms,
            atom_starts,
            out_offsets,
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

    /// [`evaluate_into`](Self::evaluate_into) without heap allocation, for systems that [fit](Self::fits_stack):
    /// buffers of 16 degrees and 16 strengths when that is enough, of the stack limits otherwise.
    fn evaluate_on_stack(&self, inputs: &[f64], out: &mut [Option<f64>]) -> Result<(), FuzzyError> {
        const SMALL: usize = 16;
        let degrees = self.offsets[self.inputs.len()];
        let terms = self.out_offsets[self.outputs.len()];
        if degrees <= SMALL && terms <= SMALL {
            self.evaluate_in::<SMALL, SMALL>(inputs, out)
        } else {
            self.evaluate_in::<STACK_DEGREES, { STACK_OUTPUTS * STACK_TERMS }>(inputs, out)
        }
    }

    /// [`evaluate_on_stack`](Self::evaluate_on_stack) with `D` degrees and `S` per-term strengths (all
    /// outputs' terms one after another) on the stack.
    #[inline]
    fn evaluate_in<const D: usize, const S: usize>(
        &self,
        inputs: &[f64],
        out: &mut [Option<f64>],
    ) -> Result<(), FuzzyError> {
        self.check_inputs(inputs)?;
        let mut degrees = [0.0; D];
        for (k, v) in self.inputs.iter().enumerate() {
            v.fuzzify_into(
                inputs[k],
                &mut degrees[self.offsets[k]..self.offsets[k + 1]],
            );
        }
        let degrees = &degrees[..self.offsets[self.inputs.len()]];
        let mut strengths = [0.0; S];
        match &self.first_atom {
            Some(index) => index.fire_max(&self.atoms, self.settings, degrees, &mut strengths),
            None => self.for_each_fired(degrees, |rule, strength| {
                for c in &rule.consequents {
                    let slot = &mut strengths[self.out_offsets[c.output] + c.term];
                    *slot = self.settings.merge(*slot, strength);
                }
            }),
        }
        for (o, (var, w)) in out
            .iter_mut()
            .zip(self.outputs.iter().zip(self.out_offsets.windows(2)))
        {
            *o = var.defuzzify_merged(
                &strengths[w[0]..w[1]],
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

    /// Calls `f(rule, strength)` if rule `r` fires (strength, weight included, > 0); see [`rule_degree`].
    #[inline]
    fn fire_rule(&self, r: usize, degrees: &[f64], f: &mut impl FnMut(&Rule, f64)) {
        let rule = &self.rules[r];
        let atoms = &self.atoms[self.atom_starts[r]..self.atom_starts[r + 1]];
        let strength = rule_degree(rule.connective, self.settings, atoms, degrees) * rule.weight;
        if strength > 0.0 {
            f(rule, strength);
        }
    }
}

impl FirstAtomIndex {
    /// Fires the rules that can fire into `strengths` (max-merged, one slot per output term), visiting only
    /// the indexed rules of positive first-atom degrees, then the others.
    #[inline]
    fn fire_max(
        &self,
        atoms: &[(usize, bool)],
        settings: InferenceSettings,
        degrees: &[f64],
        strengths: &mut [f64],
    ) {
        // Indexed rules are conjunctions, and `new` only builds an index for `Min` or `Product`.
        // The first atom's degree `mu` is known (positive, not negated): it is folded into the seed, the
        // rest of the atoms follow, as in `and_min` and `and_product`.
        if settings.and == crate::TNorm::Min {
            self.fire_indexed(atoms, degrees, strengths, |mu, rest| {
                and_min_from(if mu < 1.0 { mu } else { 1.0 }, rest, degrees)
            });
        } else {
            self.fire_indexed(atoms, degrees, strengths, |mu, rest| {
                and_product_from(1.0 * mu, rest, degrees)
            });
        }
        for rule in &self.always {
            let atoms = &atoms[rule.atoms.0 as usize..rule.atoms.1 as usize];
            let degree = rule_degree(rule.connective, settings, atoms, degrees);
            self.merge_fired(rule, degree, strengths);
        }
    }

    /// The indexed rules of positive first-atom degrees, their antecedents combined by `and(first atom's
    /// degree, the other atoms)`.
    #[inline(always)]
    fn fire_indexed(
        &self,
        atoms: &[(usize, bool)],
        degrees: &[f64],
        strengths: &mut [f64],
        and: impl Fn(f64, &[(usize, bool)]) -> f64,
    ) {
        for (&mu, w) in degrees.iter().zip(self.starts.windows(2)) {
            if mu > 0.0 {
                for rule in &self.rules[w[0]..w[1]] {
                    let degree = and(mu, &atoms[rule.atoms.0 as usize + 1..rule.atoms.1 as usize]);
                    self.merge_fired(rule, degree, strengths);
                }
            }
        }
    }

    /// Max-merges the strength of `rule` (antecedent `degree` times weight) into its consequents' slots
    /// when it fires (> 0).
    #[inline(always)]
    fn merge_fired(&self, rule: &FlatRule, degree: f64, strengths: &mut [f64]) {
        let strength = degree * rule.weight;
        if strength > 0.0 {
            for &slot in &self.slots[rule.consequents.0 as usize..rule.consequents.1 as usize] {
                let acc = &mut strengths[slot];
                if strength > *acc {
                    *acc = strength;
                }
            }
        }
    }
}

/// The degree of a rule's antecedent (`atoms` as (degree slot, negated)), before its weight.
///
/// A conjunction by `Min` or `Product` stops at the first atom of degree 0: the strength is then 0
/// whatever follows (degrees lie in [0, 1]), so the rule would not fire anyway.
#[inline]
fn rule_degree(
    connective: Connective,
    settings: InferenceSettings,
    atoms: &[(usize, bool)],
    degrees: &[f64],
) -> f64 {
    let atom = |&a: &(usize, bool)| atom_degree(degrees, a);
    match (connective, settings.and) {
        (Connective::And, crate::TNorm::Min) => and_min(atoms, degrees),
        (Connective::And, crate::TNorm::Product) => and_product(atoms, degrees),
        (Connective::And, t) => atoms
            .iter()
            .fold(crate::TNorm::IDENTITY, |acc, a| t.apply(acc, atom(a))),
        (Connective::Or, _) => atoms.iter().fold(crate::SNorm::IDENTITY, |acc, a| {
            settings.or.apply(acc, atom(a))
        }),
    }
}

/// The degree of atom `(slot, negated)`.
#[inline(always)]
fn atom_degree(degrees: &[f64], (i, negated): (usize, bool)) -> f64 {
    let mu = degrees[i];
    if negated { 1.0 - mu } else { mu }
}

/// A `Min` conjunction of `atoms`, stopping at a degree of 0.
#[inline(always)]
fn and_min(atoms: &[(usize, bool)], degrees: &[f64]) -> f64 {
    and_min_from(1.0, atoms, degrees)
}

/// [`and_min`] continued from the partial result `acc` (positive).
#[inline(always)]
fn and_min_from(mut acc: f64, atoms: &[(usize, bool)], degrees: &[f64]) -> f64 {
    for &a in atoms {
        let mu = atom_degree(degrees, a);
        if mu < acc {
            acc = mu;
        }
        if acc <= 0.0 {
            break;
        }
    }
    acc
}

/// A `Product` conjunction of `atoms`, stopping at a degree of 0.
#[inline(always)]
fn and_product(atoms: &[(usize, bool)], degrees: &[f64]) -> f64 {
    and_product_from(1.0, atoms, degrees)
}

/// [`and_product`] continued from the partial result `acc` (positive).
#[inline(always)]
fn and_product_from(mut acc: f64, atoms: &[(usize, bool)], degrees: &[f64]) -> f64 {
    for &a in atoms {
        acc *= atom_degree(degrees, a);
        if acc <= 0.0 {
            break;
        }
    }
    acc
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

//! A fuzzylite-compatible inference engine: every term, norm, hedge, activation method and defuzzifier of
//! fuzzylite 6, Mamdani, Takagi-Sugeno and Tsukamoto outputs, several rule blocks, chained rules.
//!
//! [`Engine::process`] follows fuzzylite's `Engine::process`: inputs are set (clamped with lock-range),
//! every enabled rule block activates its rules in order (a rule whose antecedent names an output variable
//! reads what the rules fired so far gave that output's term), then every enabled output is defuzzified,
//! falling back to its default (or, with lock-previous, its last value) when no rule fired.
//! [`fll::import_with`](crate::fll::import_with) builds one from an FLL file.
//!
//! Results are `Option<f64>`: `None` where fuzzylite gives NaN (no rule fired and no default, or an
//! aggregate of zero area). [`IntegralMode::Sampled`] reproduces fuzzylite's sampled centroid, bisector
//! and maxima; [`IntegralMode::Exact`] (the default) integrates centroids analytically or by adaptive
//! quadrature instead. See `docs/fuzzy.md` for the feature table.
//!
//! Rule blocks with the `General` activation are evaluated sparsely when no rule reads an output variable:
//! only the rules whose conjunctions have every term active are visited (`docs/fuzzy.md` explains why this
//! is exact).

mod activation;
mod defuzzify;
mod function;
mod quadrature;
mod rule;
mod shape;
mod sparse;
pub(crate) mod variable;

pub use activation::{Activation, Comparison};
pub use defuzzify::IntegralMode;
pub use function::{Formula, FormulaError, Source};
pub use quadrature::{MAX_INTERVALS, REL_TOL};
pub use rule::{
    Antecedent, Conclusion, EngineRule, Hedge, MAX_ANTECEDENT_DEPTH, Proposition, VariableRef,
};
pub use shape::{Context, EngineTerm, Shape};
pub use variable::{EngineDefuzzifier, EngineInput, EngineOutput, WeightedType};

use crate::error::FuzzyError;
use crate::norms::{SNorm, TNorm};
use crate::output::OutputVariable;
use crate::tolerance::bound;
use crate::variable::Term;

use activation::fires;
use defuzzify::{Activated, FuzzyOutput};
use rule::apply_hedges;
use sparse::SparseIndex;

/// Checks a variable range as [`Engine::new`] does (finite, `min < max`, within
/// [`MAX_RANGE_MAGNITUDE`](crate::error::MAX_RANGE_MAGNITUDE)).
pub fn check_range_of(name: &str, range: (f64, f64)) -> Result<(), FuzzyError> {
    variable::check_engine_range(&format!("variable `{name}`"), range)
}

/// A rule block: operators, an activation method and rules.
#[derive(Debug, Clone, PartialEq)]
pub struct RuleBlock {
    /// Name (may be empty).
    pub name: String,
    /// Disabled blocks do not run.
    pub enabled: bool,
    /// `and` (required when a rule uses it).
    pub conjunction: Option<TNorm>,
    /// `or` (required when a rule uses it).
    pub disjunction: Option<SNorm>,
    /// Shapes fired terms for integral defuzzifiers (required when a rule reaches such an output).
    pub implication: Option<TNorm>,
    /// Which rules fire.
    pub activation: Activation,
    /// The rules, in order.
    pub rules: Vec<EngineRule>,
}

/// Values carried from one [`Engine::process`] call to the next (output values for lock-previous and for
/// terms that read outputs) and scratch buffers, so processing does not allocate.
#[derive(Debug, Clone, Default)]
pub struct EngineState {
    outputs: Vec<f64>,
    previous: Vec<f64>,
    inputs: Vec<f64>,
    degrees: Vec<f64>,
    fired: Vec<Vec<Activated>>,
    rule_degrees: Vec<f64>,
    selected: Vec<(usize, f64)>,
    candidates: Vec<u32>,
}

/// A fuzzylite-compatible engine; see the [module docs](self).
#[derive(Debug, Clone, PartialEq)]
pub struct Engine {
    name: String,
    inputs: Vec<EngineInput>,
    outputs: Vec<EngineOutput>,
    blocks: Vec<RuleBlock>,
    mode: IntegralMode,
    offsets: Vec<usize>,
    linear: Vec<Option<OutputVariable>>,
    sparse: Vec<Option<SparseIndex>>,
    /// Per output: fired entries of one term merge into the largest degree as they fire (max aggregation,
    /// an integral defuzzifier and terms whose degrees lie in [0, 1]: the maximum of `T(mu, s_i)` is
    /// `T(mu, max s_i)` for every T-norm, all monotone on [0, 1], and the degree chained rules read is that
    /// maximum too). Only degrees in [0, 1] merge: beyond it a T-norm need not be monotone (the drastic
    /// product of a plateau of 1 and 2 is 0, and of 1 and 0.5 is 0.5).
    merges: Vec<bool>,
    /// Per block: the order in which its rules fire cannot change any result (every conclusion merges).
    order_free: Vec<bool>,
}

impl Engine {
    /// Validates and builds an engine (exact integration; see [`with_mode`](Self::with_mode)).
    pub fn new(
        name: impl Into<String>,
        inputs: Vec<EngineInput>,
        outputs: Vec<EngineOutput>,
        blocks: Vec<RuleBlock>,
    ) -> Result<Self, FuzzyError> {
        validate::engine(&inputs, &outputs, &blocks)?;
        let mut offsets = Vec::with_capacity(inputs.len() + 1);
        let mut acc = 0;
        for v in &inputs {
            offsets.push(acc);
            acc += v.terms.len();
        }
        offsets.push(acc);
        let linear = outputs.iter().map(linear_output).collect();
        let chained = blocks.iter().any(reads_outputs);
        let sparse = blocks
            .iter()
            .map(|b| {
                let eligible =
                    !chained && b.activation == Activation::General && b.conjunction.is_some();
                eligible
                    .then(|| SparseIndex::new(&b.rules, &inputs, &offsets))
                    .filter(SparseIndex::is_useful)
            })
            .collect();
        let merges: Vec<bool> = outputs
            .iter()
            .map(|o| {
                o.defuzzifier.resolution().is_some()
                    && o.aggregation == Some(SNorm::Max)
                    && o.terms.iter().all(sparse::is_proper)
            })
            .collect();
        let order_free = blocks
            .iter()
            .map(|b| {
                b.rules
                    .iter()
                    .flat_map(|r| &r.conclusions)
                    .all(|c| merges[c.output])
            })
            .collect();
        Ok(Self {
            name: name.into(),
            inputs,
            outputs,
            blocks,
            mode: IntegralMode::default(),
            offsets,
            linear,
            sparse,
            merges,
            order_free,
        })
    }

    /// The same engine computing centroids and bisectors by `mode`.
    pub fn with_mode(mut self, mode: IntegralMode) -> Self {
        self.mode = mode;
        self
    }

    /// Per rule block, whether it is evaluated sparsely (see the [module docs](self)).
    pub fn sparse_blocks(&self) -> Vec<bool> {
        self.sparse.iter().map(Option::is_some).collect()
    }

    /// The integration mode.
    pub fn mode(&self) -> IntegralMode {
        self.mode
    }

    /// The engine's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The input variables.
    pub fn inputs(&self) -> &[EngineInput] {
        &self.inputs
    }

    /// The output variables.
    pub fn outputs(&self) -> &[EngineOutput] {
        &self.outputs
    }

    /// The rule blocks.
    pub fn blocks(&self) -> &[RuleBlock] {
        &self.blocks
    }

    /// A fresh state: every output value NaN (unset), as a new fuzzylite engine.
    pub fn new_state(&self) -> EngineState {
        EngineState {
            outputs: vec![f64::NAN; self.outputs.len()],
            previous: vec![f64::NAN; self.outputs.len()],
            inputs: vec![0.0; self.inputs.len()],
            degrees: vec![0.0; self.offsets[self.inputs.len()]],
            fired: vec![Vec::new(); self.outputs.len()],
            ..EngineState::default()
        }
    }

    /// One pass with a fresh state (lock-previous has nothing to keep).
    pub fn evaluate(&self, inputs: &[f64]) -> Result<Vec<Option<f64>>, FuzzyError> {
        let mut state = self.new_state();
        let mut out = vec![None; self.outputs.len()];
        self.process(inputs, &mut state, &mut out)?;
        Ok(out)
    }

    /// fuzzylite's `Engine::process` on `inputs`, carrying output values in `state`; writes one value per
    /// output (`None` for fuzzylite's NaN).
    pub fn process(
        &self,
        inputs: &[f64],
        state: &mut EngineState,
        out: &mut [Option<f64>],
    ) -> Result<(), FuzzyError> {
        self.check(inputs, state, out)?;
        self.set_inputs(inputs, state);
        for f in &mut state.fired {
            f.clear();
        }
        for (b, block) in self.blocks.iter().enumerate() {
            if block.enabled {
                self.activate(b, state);
            }
        }
        for (o, slot) in out.iter_mut().enumerate() {
            self.defuzzify_output(o, state);
            let v = state.outputs[o];
            *slot = (!v.is_nan()).then_some(v);
        }
        Ok(())
    }

    fn check(
        &self,
        inputs: &[f64],
        state: &EngineState,
        out: &[Option<f64>],
    ) -> Result<(), FuzzyError> {
        if inputs.len() != self.inputs.len() {
            return Err(FuzzyError::length(
                "engine inputs",
                self.inputs.len(),
                inputs.len(),
            ));
        }
        if out.len() != self.outputs.len() {
            return Err(FuzzyError::length(
                "engine outputs",
                self.outputs.len(),
                out.len(),
            ));
        }
        if state.outputs.len() != self.outputs.len()
            || state.degrees.len() != self.offsets[self.inputs.len()]
        {
            return Err(FuzzyError::invalid(
                "engine state",
                "made by another engine",
            ));
        }
        match inputs.iter().position(|x| x.is_nan()) {
            Some(index) => Err(FuzzyError::NanInput { index }),
            None => Ok(()),
        }
    }

    /// Input values (clamped with lock-range) and every input term's degree.
    fn set_inputs(&self, inputs: &[f64], state: &mut EngineState) {
        for ((slot, &x), v) in state.inputs.iter_mut().zip(inputs).zip(&self.inputs) {
            *slot = if v.lock_range {
                bound(x, v.range.0, v.range.1)
            } else {
                x
            };
        }
        let ctx = Context {
            inputs: &state.inputs,
            outputs: &state.outputs,
        };
        for (k, v) in self.inputs.iter().enumerate() {
            let degrees = &mut state.degrees[self.offsets[k]..self.offsets[k + 1]];
            for (d, t) in degrees.iter_mut().zip(&v.terms) {
                *d = if v.enabled {
                    t.membership(ctx.inputs[k], ctx)
                } else {
                    0.0
                };
            }
        }
    }

    fn activate(&self, b: usize, state: &mut EngineState) {
        let block = &self.blocks[b];
        if block.activation.is_batch() {
            return self.activate_batch(block, state);
        }
        if let Some(index) = &self.sparse[b] {
            return self.activate_sparse(block, index, self.order_free[b], state);
        }
        let n = block.rules.len();
        let mut fired = 0;
        for i in 0..n {
            let r = if block.activation.is_reversed() {
                n - 1 - i
            } else {
                i
            };
            let degree = self.rule_degree(block, r, state);
            if block.activation.passes(degree, fired) {
                self.trigger(block, r, degree, state);
                fired += 1;
            }
        }
    }

    /// General activation over the candidates of the sparse index only (the others have degree 0).
    fn activate_sparse(
        &self,
        block: &RuleBlock,
        index: &SparseIndex,
        order_free: bool,
        state: &mut EngineState,
    ) {
        let mut candidates = std::mem::take(&mut state.candidates);
        index.candidates(
            &state.degrees,
            &self.offsets,
            &self.inputs,
            !order_free,
            &mut candidates,
        );
        let and = block.conjunction.unwrap_or_default();
        for &r in &candidates {
            let r = r as usize;
            let atoms = index.atoms(r);
            let degree = if atoms.is_empty() {
                self.rule_degree(block, r, state)
            } else {
                index.weight(r) * conjoin(and, atoms, &state.degrees)
            };
            if !fires(degree) {
                continue;
            }
            match index.simple(r) {
                Some((o, term)) if self.outputs[o].enabled => {
                    self.add_fired(o, term, degree, block.implication, state);
                }
                _ => self.trigger(block, r, degree, state),
            }
        }
        state.candidates = candidates;
    }

    fn activate_batch(&self, block: &RuleBlock, state: &mut EngineState) {
        let mut degrees = std::mem::take(&mut state.rule_degrees);
        degrees.clear();
        for r in 0..block.rules.len() {
            degrees.push(self.rule_degree(block, r, state));
        }
        let mut selected = std::mem::take(&mut state.selected);
        block.activation.select(&degrees, &mut selected);
        for &(r, degree) in &selected {
            self.trigger(block, r, degree, state);
        }
        state.rule_degrees = degrees;
        state.selected = selected;
    }

    fn rule_degree(&self, block: &RuleBlock, r: usize, state: &EngineState) -> f64 {
        let rule = &block.rules[r];
        rule.weight * self.antecedent_degree(block, &rule.antecedent, state)
    }

    fn antecedent_degree(&self, block: &RuleBlock, a: &Antecedent, state: &EngineState) -> f64 {
        match a {
            Antecedent::Proposition(p) => self.proposition_degree(p, state),
            Antecedent::And(l, r) => block.conjunction.unwrap_or_default().apply(
                self.antecedent_degree(block, l, state),
                self.antecedent_degree(block, r, state),
            ),
            Antecedent::Or(l, r) => block.disjunction.unwrap_or_default().apply(
                self.antecedent_degree(block, l, state),
                self.antecedent_degree(block, r, state),
            ),
        }
    }

    fn proposition_degree(&self, p: &Proposition, state: &EngineState) -> f64 {
        let enabled = match p.variable {
            VariableRef::Input(v) => self.inputs[v].enabled,
            VariableRef::Output(o) => self.outputs[o].enabled,
        };
        if !enabled {
            return 0.0;
        }
        if p.hedges.last() == Some(&Hedge::Any) {
            return apply_hedges(&p.hedges[..p.hedges.len() - 1], 1.0);
        }
        let term = p.term.unwrap_or(0);
        let mu = match p.variable {
            VariableRef::Input(v) => state.degrees[self.offsets[v] + term],
            VariableRef::Output(o) => self.fired_degree(o, term, state),
        };
        apply_hedges(&p.hedges, mu)
    }

    /// What the rules fired so far gave term `term` of output `o` (fuzzylite's
    /// `Aggregated::activationDegree`): aggregated, or summed without an aggregation.
    fn fired_degree(&self, o: usize, term: usize, state: &EngineState) -> f64 {
        let aggregation = self.outputs[o].aggregation;
        state.fired[o]
            .iter()
            .filter(|a| a.term == term)
            .fold(0.0, |acc, a| match aggregation {
                Some(s) => s.apply(acc, a.degree),
                None => acc + a.degree,
            })
    }

    /// Adds the rule's conclusions to their outputs; a conclusion's hedges change the degree for it and
    /// every later conclusion of the rule, as in fuzzylite.
    fn trigger(&self, block: &RuleBlock, r: usize, mut degree: f64, state: &mut EngineState) {
        for c in &block.rules[r].conclusions {
            if !self.outputs[c.output].enabled {
                continue;
            }
            degree = apply_hedges(&c.hedges, degree);
            self.add_fired(c.output, c.term, degree, block.implication, state);
        }
    }

    /// Records that `term` of output `o` fired with `degree`, merged into an earlier entry of the same term
    /// where the output merges (see `merges`).
    #[inline]
    fn add_fired(
        &self,
        o: usize,
        term: usize,
        degree: f64,
        implication: Option<TNorm>,
        state: &mut EngineState,
    ) {
        let fired = &mut state.fired[o];
        let unit = |d: f64| (0.0..=1.0).contains(&d);
        let same = |a: &&mut Activated| {
            a.term == term && a.implication == implication && unit(a.degree) && unit(degree)
        };
        match fired.iter_mut().find(same).filter(|_| self.merges[o]) {
            Some(a) => a.degree = a.degree.max(degree),
            None => fired.push(Activated {
                term,
                degree,
                implication,
            }),
        }
    }

    fn defuzzify_output(&self, o: usize, state: &mut EngineState) {
        let var = &self.outputs[o];
        if !var.enabled {
            return;
        }
        if state.outputs[o].is_finite() {
            state.previous[o] = state.outputs[o];
        }
        let result = if state.fired[o].is_empty() {
            if var.lock_previous && !state.previous[o].is_nan() {
                state.previous[o]
            } else {
                var.default.unwrap_or(f64::NAN)
            }
        } else {
            self.defuzzify_fired(o, state)
        };
        state.outputs[o] = if var.lock_range {
            bound(result, var.range.0, var.range.1)
        } else {
            result
        };
    }

    fn defuzzify_fired(&self, o: usize, state: &EngineState) -> f64 {
        let var = &self.outputs[o];
        let fuzzy = FuzzyOutput {
            var,
            fired: &state.fired[o],
            ctx: Context {
                inputs: &state.inputs,
                outputs: &state.outputs,
            },
            linear: self.linear[o].as_ref(),
        };
        fuzzy.defuzzify(self.mode)
    }
}

/// `T(d[a0], d[a1], ...)` folded left to right, with the two common T-norms specialised: the degrees of
/// indexed rules are in [0, 1] and never NaN, so plain comparisons give fuzzylite's values.
#[inline]
fn conjoin(and: TNorm, atoms: &[u32], degrees: &[f64]) -> f64 {
    let first = degrees[atoms[0] as usize];
    let rest = atoms[1..].iter().map(|&i| degrees[i as usize]);
    match and {
        TNorm::Min => rest.fold(first, |acc, d| if d < acc { d } else { acc }),
        TNorm::Product => rest.fold(first, |acc, d| acc * d),
        t => rest.fold(first, |acc, d| t.apply(acc, d)),
    }
}

fn reads_outputs(block: &RuleBlock) -> bool {
    let mut found = false;
    for rule in &block.rules {
        rule.antecedent.for_each_proposition(&mut |p| {
            found |= matches!(p.variable, VariableRef::Output(_));
        });
    }
    found
}

/// The output as a piecewise-linear [`OutputVariable`] when every term is one over its range.
fn linear_output(o: &EngineOutput) -> Option<OutputVariable> {
    let terms = o
        .terms
        .iter()
        .map(|t| {
            t.piecewise_linear(o.range)
                .map(|mf| Term::new(t.name.clone(), mf))
        })
        .collect::<Option<Vec<_>>>()?;
    let mut names = std::collections::HashSet::new();
    if !terms.iter().all(|t| names.insert(t.name.clone())) {
        return None;
    }
    OutputVariable::new(o.name.clone(), o.range.0, o.range.1, terms).ok()
}

mod validate;

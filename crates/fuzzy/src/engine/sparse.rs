//! Sparse rule evaluation: rules indexed by the terms of their antecedents, so that only rules whose every
//! proposition has a positive degree are visited.
//!
//! Exact: a rule of a pure conjunction `v1 is A1 and v2 is A2 and ...` over plain input terms (no hedge,
//! degrees in [0, 1]) has degree 0 under every T-norm as soon as one proposition has degree 0, and a rule
//! of degree 0 does not fire. Rules over the same set of variables share a dense table indexed by their
//! term combination; at evaluation the active terms of those variables (at most a few each) are combined
//! and looked up. Rules of any other form are always visited.

use super::rule::{EngineRule, Proposition, VariableRef};
use super::shape::{EngineTerm, Shape};
use super::variable::EngineInput;

/// Largest dense table of one group of rules; larger groups are visited rule by rule.
const MAX_TABLE: usize = 1 << 22;

/// Rules over one set of input variables.
#[derive(Debug, Clone, PartialEq)]
struct Group {
    /// Variables, ascending.
    vars: Vec<usize>,
    /// Mixed-radix strides of the variables' term indices.
    strides: Vec<usize>,
    /// `rules[starts[cell]..starts[cell + 1]]` are the rules of a cell, ascending.
    starts: Vec<u32>,
    rules: Vec<u32>,
}

/// A grouped rule: its index and its `(variable, term)` propositions.
type Member = (u32, Vec<(usize, usize)>);

/// The index of one rule block.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct SparseIndex {
    groups: Vec<Group>,
    /// Rules not in any group, ascending.
    always: Vec<u32>,
    /// Per rule, contiguous (the rules themselves are scattered on the heap and would miss the cache):
    /// the flat degree indices of its conjunction (empty when not indexable) as `atoms[starts[r]..starts[r + 1]]`,
    atom_starts: Vec<u32>,
    atoms: Vec<u32>,
    /// its weight,
    weights: Vec<f64>,
    /// and its only conclusion `(output, term)` when it has one without hedges.
    simple: Vec<Option<(u32, u32)>>,
}

/// True when a term's degree is in [0, 1] and depends on x only, so a zero degree annihilates a conjunction.
pub(crate) fn is_proper(term: &EngineTerm) -> bool {
    let unit_valued = match &term.shape {
        Shape::Constant { .. } | Shape::Linear { .. } | Shape::Function(_) => false,
        Shape::Discrete { points } => points.iter().all(|p| (0.0..=1.0).contains(&p.1)),
        _ => true,
    };
    unit_valued && (0.0..=1.0).contains(&term.height)
}

/// `(variable, term)` of every proposition when the rule is a left-deep conjunction of plain, proper input
/// propositions on distinct variables.
fn plain_conjunction(rule: &EngineRule, inputs: &[EngineInput]) -> Option<Vec<(usize, usize)>> {
    let props: Vec<&Proposition> = rule.antecedent.left_deep_conjuncts()?;
    let mut out = Vec::with_capacity(props.len());
    for p in props {
        let (VariableRef::Input(v), Some(t), true) = (p.variable, p.term, p.hedges.is_empty())
        else {
            return None;
        };
        if !is_proper(&inputs[v].terms[t]) || out.iter().any(|&(w, _)| w == v) {
            return None;
        }
        out.push((v, t));
    }
    Some(out)
}

impl SparseIndex {
    /// Indexes `rules`; `offsets[v]` is the flat degree index of input `v`'s first term.
    pub fn new(rules: &[EngineRule], inputs: &[EngineInput], offsets: &[usize]) -> Self {
        let mut groups: Vec<(Vec<usize>, Vec<Member>)> = Vec::new();
        let mut always = Vec::new();
        let mut atom_starts = vec![0u32];
        let mut atoms = Vec::new();
        for (r, rule) in rules.iter().enumerate() {
            let Some(props) = plain_conjunction(rule, inputs) else {
                always.push(r as u32);
                atom_starts.push(atoms.len() as u32);
                continue;
            };
            atoms.extend(props.iter().map(|&(v, t)| (offsets[v] + t) as u32));
            atom_starts.push(atoms.len() as u32);
            let mut vars: Vec<usize> = props.iter().map(|p| p.0).collect();
            vars.sort_unstable();
            match groups.iter_mut().find(|g| g.0 == vars) {
                Some(g) => g.1.push((r as u32, props)),
                None => groups.push((vars, vec![(r as u32, props)])),
            }
        }
        let mut built = Vec::new();
        for (vars, members) in groups {
            match Group::new(vars, &members, inputs) {
                Some(g) => built.push(g),
                None => always.extend(members.iter().map(|m| m.0)),
            }
        }
        always.sort_unstable();
        Self {
            groups: built,
            always,
            atom_starts,
            atoms,
            weights: rules.iter().map(|r| r.weight).collect(),
            simple: rules.iter().map(simple_conclusion).collect(),
        }
    }

    /// The flat degree indices of rule `r`'s conjunction, empty when it is not indexable.
    #[inline]
    pub fn atoms(&self, r: usize) -> &[u32] {
        &self.atoms[self.atom_starts[r] as usize..self.atom_starts[r + 1] as usize]
    }

    /// Rule `r`'s weight.
    #[inline]
    pub fn weight(&self, r: usize) -> f64 {
        self.weights[r]
    }

    /// Rule `r`'s only conclusion `(output, term)` when it has one without hedges.
    #[inline]
    pub fn simple(&self, r: usize) -> Option<(usize, usize)> {
        self.simple[r].map(|(o, t)| (o as usize, t as usize))
    }

    /// True when indexing saves work (some rules are grouped).
    pub fn is_useful(&self) -> bool {
        !self.groups.is_empty()
    }

    /// Rules that may fire given the flat input term `degrees`; in the block's order when `ordered`.
    pub fn candidates(
        &self,
        degrees: &[f64],
        offsets: &[usize],
        inputs: &[EngineInput],
        ordered: bool,
        out: &mut Vec<u32>,
    ) {
        out.clear();
        for g in &self.groups {
            g.collect(degrees, offsets, inputs, out);
        }
        out.extend_from_slice(&self.always);
        if ordered {
            out.sort_unstable();
        }
    }
}

fn simple_conclusion(rule: &EngineRule) -> Option<(u32, u32)> {
    match rule.conclusions.as_slice() {
        [c] if c.hedges.is_empty() => Some((c.output as u32, c.term as u32)),
        _ => None,
    }
}

impl Group {
    fn new(vars: Vec<usize>, members: &[Member], inputs: &[EngineInput]) -> Option<Self> {
        let mut strides = vec![0; vars.len()];
        let mut cells = 1usize;
        for (k, &v) in vars.iter().enumerate().rev() {
            strides[k] = cells;
            cells = cells.checked_mul(inputs[v].terms.len())?;
        }
        if cells > MAX_TABLE {
            return None;
        }
        let cell_of = |props: &[(usize, usize)]| -> usize {
            props
                .iter()
                .map(|&(v, t)| t * strides[vars.binary_search(&v).unwrap_or(0)])
                .sum()
        };
        let mut counts = vec![0u32; cells + 1];
        for (_, props) in members {
            counts[cell_of(props) + 1] += 1;
        }
        for i in 1..counts.len() {
            counts[i] += counts[i - 1];
        }
        let mut fill = counts.clone();
        let mut rules = vec![0u32; members.len()];
        for (r, props) in members {
            let c = cell_of(props);
            rules[fill[c] as usize] = *r;
            fill[c] += 1;
        }
        Some(Self {
            vars,
            strides,
            starts: counts,
            rules,
        })
    }

    /// Appends the rules of every cell whose terms are all active.
    fn collect(
        &self,
        degrees: &[f64],
        offsets: &[usize],
        inputs: &[EngineInput],
        out: &mut Vec<u32>,
    ) {
        // Active terms per variable, as cell offsets, flattened with per-variable bounds.
        let mut active = [0usize; 64];
        let mut heap = Vec::new();
        let mut bounds = [0usize; 17];
        let mut n = 0;
        for (k, &v) in self.vars.iter().enumerate() {
            let slice = &degrees[offsets[v]..offsets[v] + inputs[v].terms.len()];
            for (t, &d) in slice.iter().enumerate() {
                if d > 0.0 {
                    push(&mut active, &mut heap, n, t * self.strides[k]);
                    n += 1;
                }
            }
            if k + 1 < bounds.len() {
                bounds[k + 1] = n;
            } else {
                // More than 16 variables: visit the group's rules one by one.
                out.extend_from_slice(&self.rules);
                return;
            }
            if bounds[k + 1] == bounds[k] {
                return;
            }
        }
        let active: &[usize] = if n <= 64 { &active[..n] } else { &heap };
        self.odometer(active, &bounds[..=self.vars.len()], out);
    }

    /// Visits every combination of one active term per variable. The cell index is kept as a running sum
    /// (integers: the same cells in the same order as summing the offsets afresh).
    fn odometer(&self, active: &[usize], bounds: &[usize], out: &mut Vec<u32>) {
        let d = self.vars.len();
        let mut pos = [0usize; 16];
        pos[..d].copy_from_slice(&bounds[..d]);
        let mut cell: usize = pos[..d].iter().map(|&p| active[p]).sum();
        loop {
            let (a, b) = (self.starts[cell] as usize, self.starts[cell + 1] as usize);
            match &self.rules[a..b] {
                [] => {}
                [r] => out.push(*r),
                rules => out.extend_from_slice(rules),
            }
            let mut k = d;
            loop {
                if k == 0 {
                    return;
                }
                k -= 1;
                cell -= active[pos[k]];
                pos[k] += 1;
                if pos[k] < bounds[k + 1] {
                    cell += active[pos[k]];
                    break;
                }
                pos[k] = bounds[k];
                cell += active[pos[k]];
            }
        }
    }
}

fn push(inline: &mut [usize; 64], heap: &mut Vec<usize>, n: usize, value: usize) {
    if n < inline.len() {
        inline[n] = value;
    } else {
        if n == inline.len() {
            heap.extend_from_slice(inline);
        }
        heap.push(value);
    }
}

//! Rules of an [`Engine`](super::Engine): antecedent trees over input and output variables, hedges,
//! conclusions.

use crate::tolerance::is_le;

/// A hedge: modifies a degree before it enters a rule (antecedent) or an output (consequent).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Hedge {
    /// Always 1: the proposition holds whatever the term.
    Any,
    /// `2 x^2` up to 0.5, `1 - 2 (1 - x)^2` above.
    Extremely,
    /// `1 - x`.
    Not,
    /// `sqrt(x / 2)` up to 0.5, `1 - sqrt((1 - x) / 2)` above.
    Seldom,
    /// `sqrt(x)`.
    Somewhat,
    /// `x^2`.
    Very,
}

impl Hedge {
    /// The hedged degree (fuzzylite's formulas).
    #[inline]
    pub fn apply(self, x: f64) -> f64 {
        match self {
            Self::Any => 1.0,
            Self::Extremely => {
                if is_le(x, 0.5) {
                    2.0 * x * x
                } else {
                    1.0 - 2.0 * (1.0 - x) * (1.0 - x)
                }
            }
            Self::Not => 1.0 - x,
            Self::Seldom => {
                if is_le(x, 0.5) {
                    (0.5 * x).sqrt()
                } else {
                    1.0 - (0.5 * (1.0 - x)).sqrt()
                }
            }
            Self::Somewhat => x.sqrt(),
            Self::Very => x * x,
        }
    }

    /// The hedge named `name` in FLL.
    pub fn from_fll_name(name: &str) -> Option<Self> {
        Some(match name {
            "any" => Self::Any,
            "extremely" => Self::Extremely,
            "not" => Self::Not,
            "seldom" => Self::Seldom,
            "somewhat" => Self::Somewhat,
            "very" => Self::Very,
            _ => return None,
        })
    }

    /// The FLL name.
    pub fn fll_name(self) -> &'static str {
        match self {
            Self::Any => "any",
            Self::Extremely => "extremely",
            Self::Not => "not",
            Self::Seldom => "seldom",
            Self::Somewhat => "somewhat",
            Self::Very => "very",
        }
    }
}

/// Applies hedges as fuzzylite does: the one nearest the term first (`very not A` is `very(not(A))`).
#[inline]
pub(crate) fn apply_hedges(hedges: &[Hedge], degree: f64) -> f64 {
    hedges.iter().rev().fold(degree, |d, h| h.apply(d))
}

/// A variable of the engine, by index.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum VariableRef {
    /// An input variable.
    Input(usize),
    /// An output variable: its degree is what the rules fired so far gave its term (chained rules).
    Output(usize),
}

/// `variable is [hedges] term`; the term is absent when the last hedge is `any`.
#[derive(Debug, Clone, PartialEq)]
pub struct Proposition {
    /// The variable.
    pub variable: VariableRef,
    /// Hedges in the order written.
    pub hedges: Vec<Hedge>,
    /// The term's index in the variable, `None` after `any`.
    pub term: Option<usize>,
}

/// The deepest antecedent [`Engine::new`](super::Engine::new) and the rule parsers accept: one proposition
/// is depth 1, `A and B` one more than its deeper side, and parentheses nest up to this many levels.
/// Evaluating, comparing and dropping an antecedent recurse once per level, so a deeper tree (a rule
/// with thousands of propositions in a row or of nested parentheses) would overflow the stack.
pub const MAX_ANTECEDENT_DEPTH: usize = 256;

/// An antecedent: propositions combined by `and` (the block's conjunction) and `or` (its disjunction).
#[derive(Debug, Clone, PartialEq)]
pub enum Antecedent {
    /// One proposition.
    Proposition(Proposition),
    /// Both sides, by the conjunction.
    And(Box<Antecedent>, Box<Antecedent>),
    /// Either side, by the disjunction.
    Or(Box<Antecedent>, Box<Antecedent>),
}

impl Antecedent {
    /// Calls `f` on every proposition, left to right.
    pub fn for_each_proposition(&self, f: &mut impl FnMut(&Proposition)) {
        match self {
            Self::Proposition(p) => f(p),
            Self::And(a, b) | Self::Or(a, b) => {
                a.for_each_proposition(f);
                b.for_each_proposition(f);
            }
        }
    }

    /// The depth of the tree (1 for a proposition), without recursion: it checks trees too deep to recurse
    /// over.
    pub fn depth(&self) -> usize {
        let mut deepest = 0;
        let mut stack = vec![(self, 1)];
        while let Some((a, d)) = stack.pop() {
            deepest = deepest.max(d);
            if let Self::And(l, r) | Self::Or(l, r) = a {
                stack.push((l, d + 1));
                stack.push((r, d + 1));
            }
        }
        deepest
    }

    /// True when some node is an `and` (`or`), which then needs the block's conjunction (disjunction).
    pub fn uses(&self, and: bool) -> bool {
        match self {
            Self::Proposition(_) => false,
            Self::And(a, b) => and || a.uses(and) || b.uses(and),
            Self::Or(a, b) => !and || a.uses(and) || b.uses(and),
        }
    }

    /// The propositions of `((p1 and p2) and p3) and ...` (the tree of `p1 and p2 and p3 ...` as written
    /// without parentheses, which folds left to right), `None` for any other shape.
    pub(crate) fn left_deep_conjuncts(&self) -> Option<Vec<&Proposition>> {
        match self {
            Self::Proposition(p) => Some(vec![p]),
            Self::And(a, b) => match b.as_ref() {
                Self::Proposition(p) => {
                    let mut l = a.left_deep_conjuncts()?;
                    l.push(p);
                    Some(l)
                }
                _ => None,
            },
            Self::Or(..) => None,
        }
    }
}

/// `output is [hedges] term` in a consequent.
#[derive(Debug, Clone, PartialEq)]
pub struct Conclusion {
    /// Output variable index.
    pub output: usize,
    /// Hedges in the order written (they modify the degree given to this and, as in fuzzylite, every later
    /// conclusion of the rule).
    pub hedges: Vec<Hedge>,
    /// Term index.
    pub term: usize,
}

/// `if antecedent then conclusions with weight`.
#[derive(Debug, Clone, PartialEq)]
pub struct EngineRule {
    /// The condition.
    pub antecedent: Antecedent,
    /// The conclusions (at least one).
    pub conclusions: Vec<Conclusion>,
    /// Multiplies the antecedent's degree.
    pub weight: f64,
}

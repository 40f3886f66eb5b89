//! Activation methods: which rules of a block fire, and with which degree (fuzzylite 6's `Activation`).

use crate::tolerance::{is_eq, is_ge, is_gt, is_le, is_lt};

/// How a threshold compares a rule's activation degree.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Comparison {
    /// `<`
    LessThan,
    /// `<=`
    LessOrEqual,
    /// `==`
    Equal,
    /// `!=`
    NotEqual,
    /// `>=`
    GreaterOrEqual,
    /// `>`
    GreaterThan,
}

impl Comparison {
    /// The comparison written `s` in FLL.
    pub fn from_fll(s: &str) -> Option<Self> {
        Some(match s {
            "<" => Self::LessThan,
            "<=" => Self::LessOrEqual,
            "==" => Self::Equal,
            "!=" => Self::NotEqual,
            ">=" => Self::GreaterOrEqual,
            ">" => Self::GreaterThan,
            _ => return None,
        })
    }

    /// True when `degree` passes against `threshold` (tolerant comparisons, as fuzzylite).
    pub fn holds(self, degree: f64, threshold: f64) -> bool {
        match self {
            Self::LessThan => is_lt(degree, threshold),
            Self::LessOrEqual => is_le(degree, threshold),
            Self::Equal => is_eq(degree, threshold),
            Self::NotEqual => !is_eq(degree, threshold),
            Self::GreaterOrEqual => is_ge(degree, threshold),
            Self::GreaterThan => is_gt(degree, threshold),
        }
    }
}

/// A rule block's activation method.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Activation {
    /// Every rule with a positive degree fires, in order.
    #[default]
    General,
    /// The first `rules` rules (in order) whose degree is positive and at least `threshold`.
    First {
        /// How many rules may fire.
        rules: usize,
        /// Smallest degree that fires.
        threshold: f64,
    },
    /// The last `rules` rules (in reverse order) whose degree is positive and at least `threshold`.
    Last {
        /// How many rules may fire.
        rules: usize,
        /// Smallest degree that fires.
        threshold: f64,
    },
    /// The `rules` rules of highest positive degree, highest first.
    Highest {
        /// How many rules may fire.
        rules: usize,
    },
    /// The `rules` rules of lowest positive degree, lowest first.
    Lowest {
        /// How many rules may fire.
        rules: usize,
    },
    /// Every rule, with its degree divided by the sum of the block's degrees.
    Proportional,
    /// Every rule whose degree passes the comparison with `threshold`.
    Threshold {
        /// The comparison.
        comparison: Comparison,
        /// The threshold.
        threshold: f64,
    },
}

/// fuzzylite's firing test: a rule fires only with a degree greater than 0 by more than the tolerance.
#[inline]
pub(crate) fn fires(degree: f64) -> bool {
    is_gt(degree, 0.0)
}

impl Activation {
    /// True for the methods that need every degree of the block before any rule fires (Highest, Lowest,
    /// Proportional); the others evaluate and fire rule by rule, so a chained rule sees what earlier rules
    /// of its block gave.
    pub(crate) fn is_batch(&self) -> bool {
        matches!(
            self,
            Self::Highest { .. } | Self::Lowest { .. } | Self::Proportional
        )
    }

    /// True when rules are visited last to first.
    pub(crate) fn is_reversed(&self) -> bool {
        matches!(self, Self::Last { .. })
    }

    /// For the rule-by-rule methods: does a rule of `degree` fire when `fired` rules already did?
    #[inline]
    pub(crate) fn passes(&self, degree: f64, fired: usize) -> bool {
        match *self {
            Self::First { rules, threshold } | Self::Last { rules, threshold } => {
                fired < rules && fires(degree) && is_ge(degree, threshold)
            }
            Self::Threshold {
                comparison,
                threshold,
            } => comparison.holds(degree, threshold) && fires(degree),
            _ => fires(degree),
        }
    }

    /// For the batch methods: the rules that fire, in firing order, with their degrees, from every rule's
    /// degree (`degrees[r]`).
    pub(crate) fn select(&self, degrees: &[f64], out: &mut Vec<(usize, f64)>) {
        out.clear();
        match *self {
            Self::Highest { rules } => ranked(degrees, rules, true, out),
            Self::Lowest { rules } => ranked(degrees, rules, false, out),
            _ => {
                // Proportional: every degree over their sum (no rule fires when the sum is 0).
                let sum: f64 = degrees.iter().sum();
                out.extend(
                    degrees
                        .iter()
                        .map(|d| d / sum)
                        .enumerate()
                        .filter(|d| fires(d.1)),
                );
            }
        }
    }
}

/// The `rules` rules of highest (or lowest) positive degree; ties keep the rule order.
fn ranked(degrees: &[f64], rules: usize, highest: bool, out: &mut Vec<(usize, f64)>) {
    out.extend(
        degrees
            .iter()
            .copied()
            .enumerate()
            .filter(|&(_, d)| fires(d)),
    );
    if highest {
        out.sort_by(|a, b| b.1.total_cmp(&a.1));
    } else {
        out.sort_by(|a, b| a.1.total_cmp(&b.1));
    }
    out.truncate(rules);
}

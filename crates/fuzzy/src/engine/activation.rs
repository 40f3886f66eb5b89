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
    /// The `rules` rules of highest positive degree, highest first; among equal degrees, in the order
    /// fuzzylite's heap gives them (not the block order).
    Highest {
        /// How many rules may fire.
        rules: usize,
    },
    /// The `rules` rules of lowest positive degree, lowest first; among equal degrees, in the order
    /// fuzzylite's heap gives them (not the block order).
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

/// The `rules` rules of highest (or lowest) positive degree, in the order fuzzylite 6 fires them.
///
/// fuzzylite pushes the firing rules, in block order, into a binary max-heap (a C++ `priority_queue`,
/// ordered by degree: `<` for Highest, `>` for Lowest) and pops `rules` of them. Which of several rules of
/// equal degree come out first is decided by the heap's sift-up and sift-down steps, so the same heap is
/// kept here: [`DegreeHeap`] follows the GNU C++ library's `push_heap` / `pop_heap`, the library the
/// Debian `fuzzylite` package is built with.
fn ranked(degrees: &[f64], rules: usize, highest: bool, out: &mut Vec<(usize, f64)>) {
    let mut heap = DegreeHeap {
        items: std::mem::take(out),
        highest,
    };
    for (r, &d) in degrees.iter().enumerate() {
        if fires(d) {
            heap.push((r, d));
        }
    }
    let mut selected = Vec::with_capacity(rules.min(heap.items.len()));
    while selected.len() < rules {
        match heap.pop() {
            Some(item) => selected.push(item),
            None => break,
        }
    }
    *out = selected;
}

/// A binary heap of `(rule, degree)` with the GNU C++ library's tie behaviour (see [`ranked`]).
struct DegreeHeap {
    items: Vec<(usize, f64)>,
    /// `a` ranks below `b` when `a.1 < b.1` (Highest), or `a.1 > b.1` (Lowest).
    highest: bool,
}

impl DegreeHeap {
    /// True when `a` ranks strictly below `b` (the heap's `comp(a, b)`).
    fn below(&self, a: (usize, f64), b: (usize, f64)) -> bool {
        if self.highest { a.1 < b.1 } else { a.1 > b.1 }
    }

    /// Moves `value` up from `hole` towards `top` while its parent ranks below it, then stores it.
    fn sift_up(&mut self, mut hole: usize, top: usize, value: (usize, f64)) {
        while hole > top {
            let parent = (hole - 1) / 2;
            if !self.below(self.items[parent], value) {
                break;
            }
            self.items[hole] = self.items[parent];
            hole = parent;
        }
        self.items[hole] = value;
    }

    fn push(&mut self, value: (usize, f64)) {
        self.items.push(value);
        let hole = self.items.len() - 1;
        self.sift_up(hole, 0, value);
    }

    /// Removes the top: the last item fills the root's hole, which first walks down to a leaf along the
    /// higher-ranked child (the right one on a tie), then the item sifts up from there.
    fn pop(&mut self) -> Option<(usize, f64)> {
        let last = self.items.pop()?;
        if self.items.is_empty() {
            return Some(last);
        }
        let top = self.items[0];
        let len = self.items.len();
        let mut hole = 0;
        let mut child = 0;
        while child < (len - 1) / 2 {
            child = 2 * (child + 1);
            if self.below(self.items[child], self.items[child - 1]) {
                child -= 1;
            }
            self.items[hole] = self.items[child];
            hole = child;
        }
        if len.is_multiple_of(2) && child == (len - 2) / 2 {
            child = 2 * (child + 1);
            self.items[hole] = self.items[child - 1];
            hole = child - 1;
        }
        self.sift_up(hole, 0, last);
        Some(top)
    }
}

//! Product partitions: the cells of several partitioned variables.

use serde::{Deserialize, Serialize};

use crate::activation::SparseActivation;
use crate::circular::CircularPartition;
use crate::error::FuzzyError;
use crate::norms::TNorm;
use crate::ruspini::RuspiniPartition;

/// Active cells expanded on the stack (6 variables, the blocker's shape); more use a heap buffer.
const STACK_CELLS: usize = 64;

/// The largest number of variables in a product partition (`2^16` active cells at most).
pub const MAX_PRODUCT_DIMENSIONS: usize = 16;

/// One variable's partition inside a [`ProductPartition`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Partition {
    /// A Ruspini partition of an interval.
    Ruspini(RuspiniPartition),
    /// A circular partition of angles (rad).
    Circular(CircularPartition),
}

impl Partition {
    /// Number of terms.
    pub fn len(&self) -> usize {
        match self {
            Self::Ruspini(p) => p.len(),
            Self::Circular(p) => p.len(),
        }
    }

    /// Always false.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The at most two active terms at `x`.
    pub fn activate(&self, x: f64) -> SparseActivation {
        match self {
            Self::Ruspini(p) => p.activate(x),
            Self::Circular(p) => p.activate(x),
        }
    }

    #[inline]
    fn activate_pair(&self, x: f64) -> Option<crate::activation::TermPair> {
        match self {
            Self::Ruspini(p) => p.activate_pair(x),
            Self::Circular(p) => p.activate_pair(x),
        }
    }
}

impl From<RuspiniPartition> for Partition {
    fn from(p: RuspiniPartition) -> Self {
        Self::Ruspini(p)
    }
}

impl From<CircularPartition> for Partition {
    fn from(p: CircularPartition) -> Self {
        Self::Circular(p)
    }
}

/// The Cartesian product of partitions of `d` variables: `n_0 * n_1 * ... * n_{d-1}` cells.
///
/// Cells are numbered row-major: the first variable varies slowest, the last fastest, so
/// `flat = ((i_0 n_1 + i_1) n_2 + i_2) ...`. Activation touches only the at most `2^d` cells whose
/// per-variable terms are all active; a cell's degree is the T-norm of its terms' degrees (with
/// [`TNorm::Product`] the degrees sum to 1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RawProduct")]
pub struct ProductPartition {
    parts: Vec<Partition>,
    #[serde(skip)]
    strides: Vec<usize>,
    #[serde(skip)]
    cells: usize,
}

#[derive(Deserialize)]
struct RawProduct {
    parts: Vec<Partition>,
}

impl TryFrom<RawProduct> for ProductPartition {
    type Error = FuzzyError;
    fn try_from(raw: RawProduct) -> Result<Self, FuzzyError> {
        Self::new(raw.parts)
    }
}

impl ProductPartition {
    /// Builds the product of 1 to [`MAX_PRODUCT_DIMENSIONS`] partitions; fails if the cell count overflows.
    pub fn new(parts: Vec<Partition>) -> Result<Self, FuzzyError> {
        let what = "product partition";
        if parts.is_empty() {
            return Err(FuzzyError::too_few(what, 1, 0));
        }
        if parts.len() > MAX_PRODUCT_DIMENSIONS {
            return Err(FuzzyError::invalid(
                what,
                format!(
                    "at most {MAX_PRODUCT_DIMENSIONS} variables, got {}",
                    parts.len()
                ),
            ));
        }
        let mut strides = vec![1usize; parts.len()];
        let mut cells = 1usize;
        for (k, p) in parts.iter().enumerate().rev() {
            strides[k] = cells;
            cells = cells
                .checked_mul(p.len())
                .ok_or_else(|| FuzzyError::invalid(what, "number of cells overflows usize"))?;
        }
        Ok(Self {
            parts,
            strides,
            cells,
        })
    }

    /// Number of cells.
    pub fn len(&self) -> usize {
        self.cells
    }

    /// Always false.
    pub fn is_empty(&self) -> bool {
        self.cells == 0
    }

    /// Number of variables `d`.
    pub fn dimensions(&self) -> usize {
        self.parts.len()
    }

    /// The per-variable partitions.
    pub fn parts(&self) -> &[Partition] {
        &self.parts
    }

    /// Number of terms of every variable.
    pub fn shape(&self) -> Vec<usize> {
        self.parts.iter().map(Partition::len).collect()
    }

    /// The active cells at `inputs` (one value per variable, in the variables' units), degrees combined by
    /// `tnorm`. A wrong number of inputs or a NaN activates nothing; [`try_activate`](Self::try_activate)
    /// reports those as errors.
    pub fn activate(&self, inputs: &[f64], tnorm: TNorm) -> SparseActivation {
        let mut out = SparseActivation::new();
        self.activate_into(inputs, tnorm, &mut out);
        out
    }

    /// Like [`activate`](Self::activate) with typed errors for bad inputs.
    pub fn try_activate(
        &self,
        inputs: &[f64],
        tnorm: TNorm,
    ) -> Result<SparseActivation, FuzzyError> {
        self.check_inputs(inputs)?;
        Ok(self.activate(inputs, tnorm))
    }

    pub(crate) fn check_inputs(&self, inputs: &[f64]) -> Result<(), FuzzyError> {
        if inputs.len() != self.parts.len() {
            return Err(FuzzyError::length(
                "product partition inputs",
                self.parts.len(),
                inputs.len(),
            ));
        }
        if let Some(index) = inputs.iter().position(|x| x.is_nan()) {
            return Err(FuzzyError::NanInput { index });
        }
        Ok(())
    }

    /// Clears `out` and fills it with the activation of `inputs` (reuses `out`'s heap buffer).
    pub fn activate_into(&self, inputs: &[f64], tnorm: TNorm, out: &mut SparseActivation) {
        out.clear();
        self.for_each_active(inputs, tnorm, |cell, degree| out.push(cell, degree));
    }

    /// Calls `f(cell, degree)` for every active cell, without allocating for up to 6 variables.
    /// A wrong number of inputs or a NaN calls nothing. Cells come in the lexicographic order of the
    /// variables' active terms (first variable slowest).
    #[inline]
    pub fn for_each_active(&self, inputs: &[f64], tnorm: TNorm, mut f: impl FnMut(usize, f64)) {
        let d = self.parts.len();
        if inputs.len() != d {
            return;
        }
        let mut terms = [[(0usize, 0.0f64); 2]; MAX_PRODUCT_DIMENSIONS];
        let mut counts = [0usize; MAX_PRODUCT_DIMENSIONS];
        let mut total = 1;
        for k in 0..d {
            let Some((first, second)) = self.parts[k].activate_pair(inputs[k]) else {
                return;
            };
            terms[k][0] = (first.0 * self.strides[k], first.1);
            counts[k] = 1;
            if let Some(s) = second {
                terms[k][1] = (s.0 * self.strides[k], s.1);
                counts[k] = 2;
            }
            total *= counts[k];
        }
        let mut stack = [(0usize, 0.0f64); STACK_CELLS];
        let mut heap = Vec::new();
        let cells: &mut [(usize, f64)] = if total <= STACK_CELLS {
            &mut stack[..total]
        } else {
            heap.resize(total, (0, 0.0));
            &mut heap[..]
        };
        // The T-norm is matched once, outside the expansion loops (the same operation per cell).
        let len = match tnorm {
            TNorm::Min => expand_cells(cells, &terms[..d], &counts[..d], crate::tolerance::fl_min),
            TNorm::Product => expand_cells(cells, &terms[..d], &counts[..d], |a, b| a * b),
            t => expand_cells(cells, &terms[..d], &counts[..d], |a, b| t.apply(a, b)),
        };
        for &(flat, deg) in &cells[..len] {
            if deg > 0.0 {
                f(flat, deg);
            }
        }
    }

    /// Flat cell index of per-variable term indices.
    ///
    /// # Panics
    /// On a wrong number of indices or an index out of range, like slice indexing; see
    /// [`checked_flat_index`](Self::checked_flat_index) for a fallible version.
    pub fn flat_index(&self, indices: &[usize]) -> usize {
        match self.checked_flat_index(indices) {
            Ok(flat) => flat,
            Err(e) => panic!("{e}"),
        }
    }

    /// Flat cell index of per-variable term indices, or an error for bad indices.
    pub fn checked_flat_index(&self, indices: &[usize]) -> Result<usize, FuzzyError> {
        if indices.len() != self.parts.len() {
            return Err(FuzzyError::length(
                "cell indices",
                self.parts.len(),
                indices.len(),
            ));
        }
        let mut flat = 0;
        for (k, (&i, p)) in indices.iter().zip(&self.parts).enumerate() {
            if i >= p.len() {
                return Err(FuzzyError::out_of_range(
                    &format!("term of variable {k}"),
                    i,
                    p.len(),
                ));
            }
            flat += i * self.strides[k];
        }
        Ok(flat)
    }

    /// Per-variable term indices of a flat cell index.
    ///
    /// # Panics
    /// When `flat >= len()`; see [`checked_unflatten`](Self::checked_unflatten).
    pub fn unflatten(&self, flat: usize) -> Vec<usize> {
        match self.checked_unflatten(flat) {
            Ok(v) => v,
            Err(e) => panic!("{e}"),
        }
    }

    /// Per-variable term indices of a flat cell index, or an error when it is out of range.
    pub fn checked_unflatten(&self, flat: usize) -> Result<Vec<usize>, FuzzyError> {
        if flat >= self.cells {
            return Err(FuzzyError::out_of_range("cell", flat, self.cells));
        }
        Ok(self
            .strides
            .iter()
            .zip(&self.parts)
            .map(|(&s, p)| (flat / s) % p.len())
            .collect())
    }
}

/// Breadth-first expansion in place: each variable splits every partial cell into its active terms
/// (`counts[k]` of them, `(flat offset, degree)` in `terms[k]`), combining degrees with `tnorm`; walking
/// backwards never overwrites an entry before it is split. Returns the number of cells.
#[inline]
fn expand_cells(
    cells: &mut [(usize, f64)],
    terms: &[[(usize, f64); 2]],
    counts: &[usize],
    tnorm: impl Fn(f64, f64) -> f64,
) -> usize {
    cells[0] = (0, TNorm::IDENTITY);
    let mut len = 1;
    for (&[(o0, d0), (o1, d1)], &count) in terms.iter().zip(counts) {
        if count == 2 {
            for i in (0..len).rev() {
                let (flat, deg) = cells[i];
                cells[2 * i + 1] = (flat + o1, tnorm(deg, d1));
                cells[2 * i] = (flat + o0, tnorm(deg, d0));
            }
            len *= 2;
        } else {
            for c in &mut cells[..len] {
                *c = (c.0 + o0, tnorm(c.1, d0));
            }
        }
    }
    len
}

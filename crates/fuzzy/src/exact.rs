//! Exact integration of piecewise-linear aggregated outputs.
//!
//! The aggregate of clipped (or scaled) piecewise-linear terms under max or (bounded) sum is itself piecewise
//! linear. Its breakpoints are the terms' vertices, the points where a term crosses its clip level, the
//! points where two clipped terms cross, and (bounded sum) where the sum crosses 1. This module walks those
//! pieces in increasing x; `docs/fuzzy.md` explains the method.

use crate::membership::Vertices;
use crate::norms::{Aggregation, Implication};

/// One fired piecewise-linear term: its vertices, firing strength and the x interval outside which it is 0.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PlTerm<'a> {
    pub v: Vertices<'a>,
    pub strength: f64,
    pub lo: f64,
    pub hi: f64,
}

impl<'a> PlTerm<'a> {
    /// A placeholder for stack buffers; never integrated.
    pub const EMPTY: PlTerm<'static> = PlTerm {
        v: Vertices::EMPTY,
        strength: 0.0,
        lo: 0.0,
        hi: 0.0,
    };

    pub fn new(v: Vertices<'a>, strength: f64) -> Self {
        let n = v.len();
        let (x0, y0) = v.get(0);
        let (xn, yn) = v.get(n - 1);
        Self {
            v,
            strength,
            lo: if y0 == 0.0 { x0 } else { f64::NEG_INFINITY },
            hi: if yn == 0.0 { xn } else { f64::INFINITY },
        }
    }
}

/// A linear piece of the aggregate: `mu` goes linearly from `m0` at `x0` to `m1` at `x1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Piece {
    /// Left end (unit of the output variable).
    pub x0: f64,
    /// Right end.
    pub x1: f64,
    /// Degree at the left end.
    pub m0: f64,
    /// Degree at the right end.
    pub m1: f64,
}

impl Piece {
    /// `integral of mu dx` over the piece (trapezoid, exact for linear mu).
    #[inline]
    pub fn area(&self) -> f64 {
        0.5 * (self.x1 - self.x0) * (self.m0 + self.m1)
    }

    /// `integral of x mu dx` over the piece, exact for linear mu.
    #[inline]
    pub fn moment(&self) -> f64 {
        (self.x1 - self.x0)
            * (self.m0 * (2.0 * self.x0 + self.x1) + self.m1 * (self.x0 + 2.0 * self.x1))
            / 6.0
    }
}

/// Largest number of terms handled with stack buffers; more terms still work through heap buffers.
const STACK_TERMS: usize = 8;
/// Largest number of breakpoints sorted on the stack.
const STACK_BREAKS: usize = 40;

/// Scratch space for one interval: the terms' lines, the clip cuts, the implied values on a sub-interval.
struct Scratch<'s> {
    lines: &'s mut [(f64, f64, f64)],
    cuts: &'s mut [f64],
    sub: &'s mut [(f64, f64)],
}

/// Runs `f` with scratch space for `k` terms: stack buffers up to [`STACK_TERMS`] terms (no allocation on
/// the inference path), heap buffers beyond.
#[inline]
fn with_scratch<R>(k: usize, f: impl FnOnce(&mut Scratch<'_>) -> R) -> R {
    if k <= STACK_TERMS {
        let mut lines = [(0.0, 0.0, 0.0); STACK_TERMS];
        let mut cuts = [0.0; STACK_TERMS + 2];
        let mut sub = [(0.0, 0.0); STACK_TERMS];
        f(&mut Scratch {
            lines: &mut lines,
            cuts: &mut cuts,
            sub: &mut sub,
        })
    } else {
        let mut lines = vec![(0.0, 0.0, 0.0); k];
        let mut cuts = vec![0.0; k + 2];
        let mut sub = vec![(0.0, 0.0); k];
        f(&mut Scratch {
            lines: &mut lines,
            cuts: &mut cuts,
            sub: &mut sub,
        })
    }
}

/// Calls `emit` for every linear piece of the aggregate over `[min, max]`, in increasing x.
/// Pieces where the aggregate is 0 may be skipped.
pub(crate) fn for_each_piece(
    terms: &[PlTerm<'_>],
    (min, max): (f64, f64),
    implication: Implication,
    aggregation: Aggregation,
    mut emit: impl FnMut(Piece),
) {
    let total = 2 + terms.iter().map(|t| t.v.len()).sum::<usize>();
    let mut breaks_stack = [0.0; STACK_BREAKS];
    let mut breaks_heap = Vec::new();
    let breaks: &mut [f64] = if total <= STACK_BREAKS {
        &mut breaks_stack[..total]
    } else {
        breaks_heap.resize(total, 0.0);
        &mut breaks_heap[..]
    };
    let mut n = 0;
    for x in [min, max]
        .into_iter()
        .chain(terms.iter().flat_map(|t| t.v.iter().map(|p| p.0)))
    {
        if x >= min && x <= max {
            breaks[n] = x;
            n += 1;
        }
    }
    let breaks = sort_dedup(&mut breaks[..n]);

    with_scratch(terms.len(), |scratch| {
        for w in breaks.windows(2) {
            let (xa, xb) = (w[0], w[1]);
            // Linear form of each term on [xa, xb]: no vertex lies strictly inside.
            let mut count = 0;
            for t in terms {
                if xb <= t.lo || xa >= t.hi {
                    continue;
                }
                let va = t.v.value_right_of(xa);
                let vb = t.v.value_left_of(xb);
                if va <= 0.0 && vb <= 0.0 {
                    continue;
                }
                scratch.lines[count] = (va, vb, t.strength);
                count += 1;
            }
            if count > 0 {
                interval_pieces(scratch, count, xa, xb, implication, aggregation, &mut emit);
            }
        }
    });
}

/// The linear forms of all terms of an output variable on every breakpoint interval, precomputed once.
///
/// With it, aggregation needs no sorting and no vertex search: for each interval it only combines the terms
/// that are non-zero there (for a Ruspini output, at most two) with their firing strengths.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct PlTable {
    /// Sorted unique breakpoints in `[min, max]`, both ends included.
    breaks: Vec<f64>,
    /// `entries[starts[i]..starts[i + 1]]` are the non-zero terms of interval `i`.
    starts: Vec<usize>,
    /// `(term, degree just right of the interval start, degree just left of its end)`.
    entries: Vec<(usize, f64, f64)>,
    /// The largest number of entries of one interval (2 for a Ruspini output).
    widest: usize,
    /// When `widest <= 2`: every interval as `(xa, xb, entry count, its entries)`, in one record.
    pairs: Vec<PairInterval>,
}

/// One breakpoint interval `[xa, xb]` of a table with at most two entries per interval.
#[derive(Debug, Clone, Copy, PartialEq)]
struct PairInterval {
    xa: f64,
    xb: f64,
    count: usize,
    entries: [(usize, f64, f64); 2],
}

impl PlTable {
    /// The table of `terms` (all piecewise linear) over `[min, max]`.
    pub fn new(terms: &[Vertices<'_>], (min, max): (f64, f64)) -> Self {
        let mut breaks: Vec<f64> = [min, max]
            .into_iter()
            .chain(terms.iter().flat_map(|v| v.iter().map(|p| p.0)))
            .filter(|&x| x >= min && x <= max)
            .collect();
        breaks.sort_unstable_by(f64::total_cmp);
        breaks.dedup();
        let pl: Vec<PlTerm<'_>> = terms.iter().map(|&v| PlTerm::new(v, 1.0)).collect();
        let mut starts = vec![0];
        let mut entries = Vec::new();
        for w in breaks.windows(2) {
            let (xa, xb) = (w[0], w[1]);
            for (k, t) in pl.iter().enumerate() {
                if xb <= t.lo || xa >= t.hi {
                    continue;
                }
                let (va, vb) = (t.v.value_right_of(xa), t.v.value_left_of(xb));
                if va > 0.0 || vb > 0.0 {
                    entries.push((k, va, vb));
                }
            }
            starts.push(entries.len());
        }
        let widest = starts.windows(2).map(|w| w[1] - w[0]).max().unwrap_or(0);
        let mut pairs = Vec::new();
        if widest <= 2 {
            for (i, w) in breaks.windows(2).enumerate() {
                let own = &entries[starts[i]..starts[i + 1]];
                let mut iv = PairInterval {
                    xa: w[0],
                    xb: w[1],
                    count: own.len(),
                    entries: [(0, 0.0, 0.0); 2],
                };
                iv.entries[..own.len()].copy_from_slice(own);
                pairs.push(iv);
            }
        }
        Self {
            breaks,
            starts,
            entries,
            widest,
            pairs,
        }
    }

    /// Like [`for_each_piece`] for terms fired with `strengths[term]` (0 = not fired).
    #[inline]
    pub fn for_each_piece(
        &self,
        strengths: &[f64],
        implication: Implication,
        aggregation: Aggregation,
        mut emit: impl FnMut(Piece),
    ) {
        if aggregation == Aggregation::Max && self.widest <= 2 {
            return self.max_pieces_of_pairs(strengths, implication, &mut emit);
        }
        with_scratch(strengths.len(), |scratch| {
            for (i, w) in self.breaks.windows(2).enumerate() {
                let mut count = 0;
                for &(term, va, vb) in &self.entries[self.starts[i]..self.starts[i + 1]] {
                    let s = strengths[term];
                    if s > 0.0 {
                        scratch.lines[count] = (va, vb, s);
                        count += 1;
                    }
                }
                if count > 0 {
                    interval_pieces(
                        scratch,
                        count,
                        w[0],
                        w[1],
                        implication,
                        aggregation,
                        &mut emit,
                    );
                }
            }
        });
    }
}

impl PlTable {
    /// [`PlTable::for_each_piece`] under max aggregation when no interval holds more than two terms: the
    /// same pieces as [`interval_pieces`] (the same operations in the same order), with the lines and clip
    /// cuts in locals instead of scratch buffers.
    fn max_pieces_of_pairs(
        &self,
        strengths: &[f64],
        implication: Implication,
        emit: &mut impl FnMut(Piece),
    ) {
        for iv in &self.pairs {
            let mut lines = [(0.0, 0.0, 0.0); 2];
            let mut count = 0;
            for &(term, va, vb) in &iv.entries[..iv.count] {
                let s = strengths[term];
                if s > 0.0 {
                    lines[count] = (va, vb, s);
                    count += 1;
                }
            }
            if count > 0 {
                pair_pieces(&lines[..count], iv.xa, iv.xb, implication, emit);
            }
        }
    }
}

/// The max of one or two implied lines on one breakpoint interval `[xa, xb]`, split at the clip cuts; see
/// [`interval_pieces`], whose max-aggregation branch this reproduces for `lines.len() <= 2`.
#[inline]
fn pair_pieces(
    lines: &[(f64, f64, f64)],
    xa: f64,
    xb: f64,
    implication: Implication,
    emit: &mut impl FnMut(Piece),
) {
    // Clip crossings in (0, 1), sorted; 0 and 1 bound them.
    let mut cuts = [0.0, 1.0, 1.0, 1.0];
    let mut ncuts = 1;
    if implication == Implication::Min {
        for &(va, vb, s) in lines {
            if (va - s) * (vb - s) < 0.0 {
                cuts[ncuts] = (s - va) / (vb - va);
                ncuts += 1;
            }
        }
        if ncuts == 3 && cuts[2] < cuts[1] {
            cuts.swap(1, 2);
        }
    }
    cuts[ncuts] = 1.0;
    let width = xb - xa;
    for c in cuts[..=ncuts].windows(2) {
        let (t0, t1) = (c[0], c[1]);
        if t1 <= t0 {
            continue;
        }
        let (sa, sb) = (xa + width * t0, xa + width * t1);
        max_sub_pieces(lines, (t0, t1), (sa, sb), implication, &mut [], emit);
    }
}

/// Sorts and removes duplicates in place (insertion sort: the lists are short), returning the unique prefix.
fn sort_dedup(v: &mut [f64]) -> &[f64] {
    if v.len() > STACK_BREAKS {
        v.sort_unstable_by(f64::total_cmp);
    } else {
        for i in 1..v.len() {
            let x = v[i];
            let mut j = i;
            while j > 0 && v[j - 1] > x {
                v[j] = v[j - 1];
                j -= 1;
            }
            v[j] = x;
        }
    }
    let mut n = 0;
    for i in 0..v.len() {
        if n == 0 || v[i] != v[n - 1] {
            v[n] = v[i];
            n += 1;
        }
    }
    &v[..n]
}

/// Pieces of the aggregate on one breakpoint interval, where every term is linear:
/// `scratch.lines[k] = (va, vb, s)` for the first `count` entries.
#[inline]
fn interval_pieces(
    scratch: &mut Scratch<'_>,
    count: usize,
    xa: f64,
    xb: f64,
    implication: Implication,
    aggregation: Aggregation,
    emit: &mut impl FnMut(Piece),
) {
    let lines = &scratch.lines[..count];
    let cuts = clip_cuts(lines, implication, scratch.cuts);
    let width = xb - xa;
    for c in cuts.windows(2) {
        let (t0, t1) = (c[0], c[1]);
        if t1 <= t0 {
            continue;
        }
        let (sa, sb) = (xa + width * t0, xa + width * t1);
        match aggregation {
            Aggregation::Max => {
                max_sub_pieces(lines, (t0, t1), (sa, sb), implication, scratch.sub, emit)
            }
            Aggregation::Sum | Aggregation::BoundedSum => {
                let (mut ua, mut ub) = (0.0, 0.0);
                for &l in lines {
                    ua += implied(implication, l, t0);
                    ub += implied(implication, l, t1);
                }
                if aggregation == Aggregation::BoundedSum {
                    bounded_piece(ua, ub, sa, sb, emit);
                } else {
                    emit(Piece {
                        x0: sa,
                        x1: sb,
                        m0: ua,
                        m1: ub,
                    });
                }
            }
        }
    }
}

/// `0`, the clip crossings (min implication: where a term's line `(va, vb)` meets its strength `s`, as a
/// fraction of the interval) and `1`, sorted, written into `cuts` (room for `lines.len() + 2`).
#[inline]
fn clip_cuts<'c>(
    lines: &[(f64, f64, f64)],
    implication: Implication,
    cuts: &'c mut [f64],
) -> &'c [f64] {
    let mut ncuts = 0;
    cuts[ncuts] = 0.0;
    ncuts += 1;
    if implication == Implication::Min {
        for &(va, vb, s) in lines {
            if (va - s) * (vb - s) < 0.0 {
                cuts[ncuts] = (s - va) / (vb - va);
                ncuts += 1;
            }
        }
    }
    cuts[ncuts] = 1.0;
    ncuts += 1;
    let cuts = &mut cuts[..ncuts];
    if ncuts > 2 {
        // Few entries: insertion sort.
        for i in 1..ncuts {
            let x = cuts[i];
            let mut j = i;
            while j > 0 && cuts[j - 1] > x {
                cuts[j] = cuts[j - 1];
                j -= 1;
            }
            cuts[j] = x;
        }
    }
    cuts
}

/// The implied degree of the line `(va, vb)` fired with strength `s`, at fraction `t` of its interval.
#[inline]
fn implied(implication: Implication, (va, vb, s): (f64, f64, f64), t: f64) -> f64 {
    let lin = va + (vb - va) * t;
    implication.apply(s, lin)
}

/// The max of the implied `lines` between two clip cuts `t0 < t1` (at `sa`, `sb`), where each of them is
/// linear; `sub` is scratch for their end values.
#[inline]
fn max_sub_pieces(
    lines: &[(f64, f64, f64)],
    (t0, t1): (f64, f64),
    (sa, sb): (f64, f64),
    implication: Implication,
    sub: &mut [(f64, f64)],
    emit: &mut impl FnMut(Piece),
) {
    let ends = |l| (implied(implication, l, t0), implied(implication, l, t1));
    match *lines {
        [l] => {
            let (m0, m1) = ends(l);
            emit(Piece {
                x0: sa,
                x1: sb,
                m0,
                m1,
            });
        }
        [p, q] => max_of_two(ends(p), ends(q), sa, sb, emit),
        _ => {
            let sub = &mut sub[..lines.len()];
            for (slot, &l) in sub.iter_mut().zip(lines) {
                *slot = ends(l);
            }
            upper_envelope(sub, sa, sb, emit);
        }
    }
}

/// Emits the max of two lines given by their values at `sa` and `sb` (the common case of overlapping
/// neighbours), split where they cross.
#[inline]
fn max_of_two(p: (f64, f64), q: (f64, f64), sa: f64, sb: f64, emit: &mut impl FnMut(Piece)) {
    let (da, db) = (p.0 - q.0, p.1 - q.1);
    if da * db < 0.0 {
        let t = da / (da - db);
        let x = sa + (sb - sa) * t;
        let m = p.0 + (p.1 - p.0) * t;
        emit(Piece {
            x0: sa,
            x1: x,
            m0: p.0.max(q.0),
            m1: m,
        });
        emit(Piece {
            x0: x,
            x1: sb,
            m0: m,
            m1: p.1.max(q.1),
        });
    } else if da + db >= 0.0 {
        emit(Piece {
            x0: sa,
            x1: sb,
            m0: p.0,
            m1: p.1,
        });
    } else {
        emit(Piece {
            x0: sa,
            x1: sb,
            m0: q.0,
            m1: q.1,
        });
    }
}

/// Emits `min(1, line)` for the line from `(sa, ua)` to `(sb, ub)`, split where it crosses 1.
fn bounded_piece(ua: f64, ub: f64, sa: f64, sb: f64, emit: &mut impl FnMut(Piece)) {
    if (ua - 1.0) * (ub - 1.0) < 0.0 {
        let xc = sa + (sb - sa) * (1.0 - ua) / (ub - ua);
        emit(Piece {
            x0: sa,
            x1: xc,
            m0: ua.min(1.0),
            m1: 1.0,
        });
        emit(Piece {
            x0: xc,
            x1: sb,
            m0: 1.0,
            m1: ub.min(1.0),
        });
    } else {
        emit(Piece {
            x0: sa,
            x1: sb,
            m0: ua.min(1.0),
            m1: ub.min(1.0),
        });
    }
}

/// Emits the upper envelope of lines given by their values `(ua, ub)` at `sa` and `sb`.
///
/// Walks from the left: the current line is the highest at the walk position; the next one is the line of
/// larger slope that overtakes it first. Slopes strictly increase at each switch, so the walk ends after at
/// most `lines.len()` switches.
fn upper_envelope(lines: &[(f64, f64)], sa: f64, sb: f64, emit: &mut impl FnMut(Piece)) {
    let slope = |k: usize| lines[k].1 - lines[k].0;
    let value = |k: usize, t: f64| lines[k].0 + slope(k) * t;
    let mut cur = 0;
    for k in 1..lines.len() {
        let (a, ca) = (lines[k].0, lines[cur].0);
        if a > ca || (a == ca && slope(k) > slope(cur)) {
            cur = k;
        }
    }
    let width = sb - sa;
    let mut t = 0.0;
    loop {
        let mut next: Option<(f64, usize)> = None;
        for k in 0..lines.len() {
            let sk = slope(k);
            let sc = slope(cur);
            if sk <= sc || lines[k].1 <= lines[cur].1 {
                continue;
            }
            let tc = ((lines[cur].0 - lines[k].0) / (sk - sc)).clamp(t, 1.0);
            let better = match next {
                None => true,
                Some((tn, kn)) => tc < tn || (tc == tn && sk > slope(kn)),
            };
            if better {
                next = Some((tc, k));
            }
        }
        match next {
            None => {
                emit(Piece {
                    x0: sa + width * t,
                    x1: sb,
                    m0: value(cur, t),
                    m1: lines[cur].1,
                });
                return;
            }
            Some((tc, k)) => {
                if tc > t {
                    emit(Piece {
                        x0: sa + width * t,
                        x1: sa + width * tc,
                        m0: value(cur, t),
                        m1: value(cur, tc),
                    });
                }
                t = tc;
                cur = k;
            }
        }
    }
}

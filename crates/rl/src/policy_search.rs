//! Choosing among a few candidate policies by paired evaluation on shared scenarios.
//!
//! Value-based learning assigns credit decision by decision. Some choices (how a whole controller
//! behaves, for example the distance at which a player changes role) change the outcome of an episode
//! by a few percent, spread over hundreds of decisions: a per-decision temporal-difference signal cannot
//! resolve that in a few thousand episodes. Direct policy search can, if every candidate is played on the
//! *same* scenarios (the same random seeds), so that the noise common to all candidates cancels in their
//! paired differences. This is Ng and Jordan's PEGASUS idea ("PEGASUS: a policy search method for large
//! MDPs and POMDPs", UAI 2000): fix the scenarios, and policy evaluation becomes deterministic.
//!
//! [`select_paired`] takes the per-scenario scores of a reference policy and of each candidate, and
//! returns the candidate with the highest mean paired gain among those whose gain exceeds `z` standard
//! errors; otherwise none, and the caller keeps the reference. Requiring evidence before departing from
//! the reference is the same rule as conservative rule building: noise cannot pull a learned controller
//! away from a known-good default. [`select_paired_nested`] applies the rule once more to candidates
//! that refine one another: a refinement must also beat the simpler candidate it adds to.
//! [`confirmation_chain`] names the few candidates worth re-playing on fresh scenarios before the
//! choice is trusted.

use serde::{Deserialize, Serialize};

use crate::error::{Result, RlError};

/// The paired gain of one candidate over the reference: mean and standard error of the per-scenario
/// differences `candidate[k] - reference[k]`, in the scores' units.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PairedGain {
    /// Mean of the per-scenario differences.
    pub mean: f64,
    /// Standard error of that mean (sample standard deviation over sqrt(n); 0 for one scenario).
    pub standard_error: f64,
}

impl PairedGain {
    /// The paired gain of `candidate` over `reference`, scenario by scenario.
    ///
    /// # Errors
    /// [`RlError::InvalidParameter`] for no scenarios, scores of different lengths, a non-finite
    /// score, or scores so large that their differences or the standard error overflow.
    pub fn new(reference: &[f64], candidate: &[f64]) -> Result<Self> {
        check_scores(reference, candidate.len())?;
        check_scores(candidate, reference.len())?;
        let n = reference.len() as f64;
        let differences = || reference.iter().zip(candidate).map(|(r, c)| c - r);
        let mean = differences().sum::<f64>() / n;
        let squares: f64 = differences().map(|d| (d - mean) * (d - mean)).sum();
        let standard_error = if reference.len() > 1 {
            (squares / (n - 1.0) / n).sqrt()
        } else {
            0.0
        };
        // Finite scores near f64::MAX can still give an infinite (or NaN) mean or spread, which would
        // silently decide `exceeds`.
        for value in [mean, standard_error] {
            if !value.is_finite() {
                return Err(RlError::InvalidParameter {
                    name: "paired gain",
                    value,
                    reason: "scores too large: their paired differences overflow",
                });
            }
        }
        Ok(Self {
            mean,
            standard_error,
        })
    }

    /// True when the mean gain is above `z` standard errors (and above 0).
    pub fn exceeds(&self, z: f64) -> bool {
        self.mean > 0.0 && self.mean > z * self.standard_error
    }
}

/// What [`select_paired`] chose.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PairedSelection {
    /// Index of the chosen candidate; `None` keeps the reference.
    pub chosen: Option<usize>,
    /// The paired gain of every candidate over the reference, in candidate order.
    pub gains: Vec<PairedGain>,
}

/// Picks the candidate with the highest mean paired gain over `reference` among those whose gain
/// exceeds `z` standard errors ([`PairedGain::exceeds`]); ties go to the lowest index. `None` when no
/// candidate qualifies (or there are none).
///
/// Every score slice holds one score per scenario, scenario `k` being the same for all of them.
///
/// # Errors
/// [`RlError::InvalidParameter`] for a negative or non-finite `z`, no scenarios, slices of different
/// lengths, a non-finite score, or overflowing paired differences ([`PairedGain::new`]).
pub fn select_paired(reference: &[f64], candidates: &[&[f64]], z: f64) -> Result<PairedSelection> {
    select_paired_nested(reference, candidates, &vec![None; candidates.len()], z)
}

/// [`select_paired`] for candidates that refine one another: `parents[i] = Some(j)` says candidate
/// `i` is candidate `j` with something added (learned rules on top of a hand-written controller, one
/// more parameter, ...). Such a candidate qualifies only if its paired gain exceeds `z` standard
/// errors over the reference *and* over candidate `j`, on the same scenarios; `None` compares it with
/// the reference only. So an addition is adopted only where it shows its own evidence: a refinement
/// that merely rides on its parent's gain, plus noise, loses to the parent. The parent itself need
/// not qualify.
///
/// `reference`'s and the candidates' gains in [`PairedSelection::gains`] are over the reference, as
/// with [`select_paired`], and ties still go to the lowest index.
///
/// # Errors
/// Those of [`select_paired`], and [`RlError::InvalidParameter`] when `parents` does not hold one
/// entry per candidate or names a candidate that does not exist or the candidate itself.
pub fn select_paired_nested(
    reference: &[f64],
    candidates: &[&[f64]],
    parents: &[Option<usize>],
    z: f64,
) -> Result<PairedSelection> {
    if parents.len() != candidates.len() {
        return Err(RlError::InvalidParameter {
            name: "parents",
            value: parents.len() as f64,
            reason: "one entry (a parent or none) per candidate is needed",
        });
    }
    for (i, parent) in parents.iter().enumerate() {
        if let &Some(j) = parent
            && (j >= candidates.len() || j == i)
        {
            return Err(RlError::InvalidParameter {
                name: "parent",
                value: j as f64,
                reason: "must be the index of another candidate",
            });
        }
    }
    if !(z.is_finite() && z >= 0.0) {
        return Err(RlError::InvalidParameter {
            name: "z",
            value: z,
            reason: "must be finite and >= 0",
        });
    }
    check_scores(reference, reference.len())?;
    let gains = candidates
        .iter()
        .map(|c| PairedGain::new(reference, c))
        .collect::<Result<Vec<_>>>()?;
    let mut chosen: Option<usize> = None;
    for (i, gain) in gains.iter().enumerate() {
        let better = chosen.is_none_or(|best| gain.mean > gains[best].mean);
        if better && gain.exceeds(z) && beats_parent(candidates, i, parents[i], z)? {
            chosen = Some(i);
        }
    }
    Ok(PairedSelection { chosen, gains })
}

/// The candidates a second, fresh set of scenarios should play before a [`select_paired_nested`]
/// choice is trusted: the finalist, then the candidate it refines, that one's parent, and so on.
///
/// Choosing the best of several noisy estimates favours the luckiest: the chosen candidate's gain is
/// biased upward (the winner's curse), and a candidate just short of `z` standard errors is lost for
/// want of scenarios. Re-playing only the finalist and its ancestors on fresh scenarios, then choosing
/// again on all scenarios with the same rule, buys the evidence where it decides the choice, at a
/// fraction of re-playing every candidate: a racing step (Maron and Moore, "Hoeffding races", NIPS
/// 1993) with one survivor.
///
/// The finalist is `selection.chosen`, or when none qualified, the candidate with the highest positive
/// mean gain (ties to the lowest index). Empty when no candidate has a positive mean gain: nothing is
/// worth confirming and the reference stays.
///
/// # Errors
/// [`RlError::InvalidParameter`] when `parents` does not hold one entry per gain, names a candidate
/// that does not exist or the candidate itself, or its links form a cycle.
pub fn confirmation_chain(
    selection: &PairedSelection,
    parents: &[Option<usize>],
) -> Result<Vec<usize>> {
    let n = selection.gains.len();
    if parents.len() != n {
        return Err(RlError::InvalidParameter {
            name: "parents",
            value: parents.len() as f64,
            reason: "one entry (a parent or none) per candidate is needed",
        });
    }
    let finalist = selection.chosen.or_else(|| {
        let mut best: Option<usize> = None;
        for (i, gain) in selection.gains.iter().enumerate() {
            if gain.mean > 0.0 && best.is_none_or(|b| gain.mean > selection.gains[b].mean) {
                best = Some(i);
            }
        }
        best
    });
    let mut chain = Vec::new();
    let mut next = finalist;
    while let Some(i) = next {
        if i >= n || chain.contains(&i) {
            return Err(RlError::InvalidParameter {
                name: "parent",
                value: i as f64,
                reason: "must be the index of another candidate, without cycles",
            });
        }
        chain.push(i);
        next = parents[i];
    }
    Ok(chain)
}

/// The parents of a [`confirmation_chain`] of `len` candidates, as indices into the chain: each
/// entry refines the next, and the last refines none. This is the `parents` argument of
/// [`select_paired_nested`] for the chain's scores, in chain order.
pub fn chain_parents(len: usize) -> Vec<Option<usize>> {
    (0..len).map(|k| (k + 1 < len).then_some(k + 1)).collect()
}

/// Whether candidate `i` beats its parent (if it has one) by `z` standard errors.
fn beats_parent(candidates: &[&[f64]], i: usize, parent: Option<usize>, z: f64) -> Result<bool> {
    match parent {
        None => Ok(true),
        Some(j) => Ok(PairedGain::new(candidates[j], candidates[i])?.exceeds(z)),
    }
}

fn check_scores(scores: &[f64], expected: usize) -> Result<()> {
    if scores.is_empty() {
        return Err(RlError::InvalidParameter {
            name: "scenarios",
            value: 0.0,
            reason: "at least one scenario is needed",
        });
    }
    if scores.len() != expected {
        return Err(RlError::InvalidParameter {
            name: "scenarios",
            value: scores.len() as f64,
            reason: "every policy must be scored on the same scenarios",
        });
    }
    if let Some(&bad) = scores.iter().find(|s| !s.is_finite()) {
        return Err(RlError::InvalidParameter {
            name: "score",
            value: bad,
            reason: "must be finite",
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paired_gain_of_a_constant_shift_has_no_error() {
        let reference = [0.0, 1.0, 0.5, 2.0];
        let candidate: Vec<f64> = reference.iter().map(|r| r + 0.25).collect();
        let gain = PairedGain::new(&reference, &candidate).unwrap();
        assert!((gain.mean - 0.25).abs() < 1e-15);
        assert!(gain.standard_error.abs() < 1e-15);
    }

    #[test]
    fn paired_gain_matches_a_hand_computation() {
        // Differences 1, 0, -1, 1, 1: mean 0.4, sample variance (0.36*3 + 0.16 + 1.96) / 4 = 0.8.
        let reference = [0.0, 1.0, 1.0, 0.0, 0.0];
        let candidate = [1.0, 1.0, 0.0, 1.0, 1.0];
        let gain = PairedGain::new(&reference, &candidate).unwrap();
        assert!((gain.mean - 0.4).abs() < 1e-15);
        assert!((gain.standard_error - (0.8f64 / 5.0).sqrt()).abs() < 1e-15);
    }
}

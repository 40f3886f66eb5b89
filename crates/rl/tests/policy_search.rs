//! Paired selection among candidate policies (`rl::select_paired`).

use proptest::prelude::*;
use rl::{
    PairedGain, PairedSelection, RlError, chain_parents, confirmation_chain, select_paired,
    select_paired_nested,
};

/// Win (1) / loss (0) scores of a policy that wins the scenarios `k` where `wins(k)` holds.
fn outcomes(n: usize, wins: impl Fn(usize) -> bool) -> Vec<f64> {
    (0..n).map(|k| if wins(k) { 1.0 } else { 0.0 }).collect()
}

#[test]
fn a_clearly_better_candidate_is_chosen_over_a_slightly_better_one() {
    let reference = outcomes(400, |k| k % 2 == 0);
    // Loses 10 of the reference's wins and wins 20 others: 10 more, 1.8 standard errors ...
    let slight = outcomes(400, |k| {
        (k % 2 == 0 && k % 40 != 0) || k % 40 == 1 || k % 40 == 3
    });
    // ... and 80 more (a gain of 0.2, about 9 standard errors).
    let clear = outcomes(400, |k| k % 2 == 0 || k % 10 < 4);
    let picked = select_paired(&reference, &[&slight, &clear], 2.0).unwrap();
    assert_eq!(picked.chosen, Some(1));
    assert!((picked.gains[0].mean - 0.025).abs() < 1e-12);
    assert!((picked.gains[1].mean - 0.2).abs() < 1e-12);
    assert!(!picked.gains[0].exceeds(2.0));
}

#[test]
fn noise_does_not_move_the_selection_off_the_reference() {
    let reference = outcomes(300, |k| k % 3 != 0);
    // Trades 30 wins for 31 others: a gain of 1/300 within a standard error of about 0.026.
    let churn = outcomes(300, |k| (k % 3 != 0 && k >= 45) || (k % 3 == 0 && k < 93));
    let picked = select_paired(&reference, &[&churn], 1.0).unwrap();
    assert!(picked.gains[0].mean > 0.0);
    assert_eq!(picked.chosen, None);
    // Without a margin the same positive gain is taken.
    assert_eq!(
        select_paired(&reference, &[&churn], 0.0).unwrap().chosen,
        Some(0)
    );
}

#[test]
fn equal_candidates_go_to_the_lowest_index() {
    let reference = vec![0.0; 50];
    let better = vec![1.0; 50];
    let picked = select_paired(&reference, &[&reference, &better, &better], 3.0).unwrap();
    assert_eq!(picked.chosen, Some(1));
}

/// A refinement that gains over the reference only through its parent's gain (plus a little noise)
/// is refused in favour of the parent; one that clearly adds to its parent is taken.
#[test]
fn a_refinement_must_beat_the_candidate_it_refines() {
    let reference = outcomes(400, |k| k % 2 == 0);
    // The parent wins 80 more scenarios than the reference (about 9 standard errors).
    let parent = outcomes(400, |k| k % 2 == 0 || k % 10 < 4);
    // The parent with 4 scenarios more and 2 fewer: the highest gain over the reference, but 2 of
    // 400 over the parent, within one standard error.
    let rides = outcomes(400, |k| {
        (parent[k] > 0.5 && k != 0 && k != 2) || matches!(k, 5 | 7 | 15 | 17)
    });
    let flat = select_paired(&reference, &[&parent, &rides], 1.0).unwrap();
    assert_eq!(flat.chosen, Some(1), "without parents the rider wins");
    let nested =
        select_paired_nested(&reference, &[&parent, &rides], &[None, Some(0)], 1.0).unwrap();
    assert_eq!(nested.chosen, Some(0));
    assert_eq!(nested.gains, flat.gains, "gains stay over the reference");
    // A refinement 40 scenarios above its parent qualifies.
    let adds = outcomes(400, |k| parent[k] > 0.5 || k % 10 == 5);
    let nested =
        select_paired_nested(&reference, &[&parent, &adds], &[None, Some(0)], 1.0).unwrap();
    assert_eq!(nested.chosen, Some(1));
    // The parent need not qualify itself: a worse parent, a refinement beating both.
    let nested =
        select_paired_nested(&reference, &[&reference, &parent], &[None, Some(0)], 1.0).unwrap();
    assert_eq!(nested.chosen, Some(1));
}

#[test]
fn parents_must_name_other_candidates() {
    let reference = [0.0, 1.0, 0.0];
    let candidate = [1.0, 1.0, 0.0];
    for parents in [&[][..], &[None, None][..], &[Some(0)][..], &[Some(1)][..]] {
        let err = select_paired_nested(&reference, &[&candidate], parents, 1.0).unwrap_err();
        assert!(
            matches!(err, RlError::InvalidParameter { .. }),
            "{parents:?}: {err}"
        );
    }
}

proptest! {
    /// Without parents the nested selection is the flat one, bit for bit.
    #[test]
    fn no_parents_is_the_flat_selection(
        scores in proptest::collection::vec(proptest::collection::vec(0u8..2, 30), 4)
            .prop_map(|v| v.into_iter().map(|s| s.into_iter().map(f64::from).collect::<Vec<f64>>()).collect::<Vec<_>>()),
        z in (0.0..3.0f64).prop_map(|z| z),
    ) {
        let candidates: Vec<&[f64]> = scores[1..].iter().map(Vec::as_slice).collect();
        let flat = select_paired(&scores[0], &candidates, z).unwrap();
        let nested = select_paired_nested(&scores[0], &candidates, &[None; 3], z).unwrap();
        prop_assert_eq!(flat, nested);
    }
}

#[test]
fn no_candidates_keep_the_reference() {
    let picked = select_paired(&[1.0, 0.0], &[], 1.0).unwrap();
    assert_eq!(picked.chosen, None);
    assert!(picked.gains.is_empty());
}

#[test]
fn bad_inputs_are_typed_errors() {
    let three = [0.0, 1.0, 0.0];
    let two = [0.0, 1.0];
    let nan = [0.0, f64::NAN, 1.0];
    let cases: [(&[f64], &[f64], f64, &str); 5] = [
        (&three, &two, 1.0, "scenarios"),
        (&[], &[], 1.0, "scenarios"),
        (&three, &nan, 1.0, "score"),
        (&three, &three, -1.0, "z"),
        (&three, &three, f64::INFINITY, "z"),
    ];
    for (reference, candidate, z, name) in cases {
        let err = select_paired(reference, &[candidate], z).unwrap_err();
        assert!(
            matches!(err, RlError::InvalidParameter { name: n, .. } if n == name),
            "{name}: {err:?}"
        );
    }
}

fn scores(n: usize) -> impl Strategy<Value = Vec<f64>> {
    proptest::collection::vec(-10.0..10.0f64, n)
}

proptest! {
    /// A candidate identical to the reference never qualifies, whatever the margin.
    #[test]
    fn the_reference_itself_is_never_chosen(reference in scores(20), z in 0.0..5.0f64) {
        let picked = select_paired(&reference, &[&reference], z).unwrap();
        prop_assert_eq!(picked.chosen, None);
        prop_assert_eq!(picked.gains[0].mean, 0.0);
    }

    /// Adding the same scenario effect to every policy changes no paired difference, so no choice.
    #[test]
    fn shared_scenario_effects_cancel(
        (reference, candidate, effect) in (scores(30), scores(30), scores(30)),
        z in 0.0..3.0f64,
    ) {
        let shift = |v: &[f64]| v.iter().zip(&effect).map(|(a, e)| a + e).collect::<Vec<f64>>();
        let plain = select_paired(&reference, &[&candidate], z).unwrap();
        let shifted = select_paired(&shift(&reference), &[&shift(&candidate)], z).unwrap();
        prop_assert!((plain.gains[0].mean - shifted.gains[0].mean).abs() < 1e-9);
        prop_assert!((plain.gains[0].standard_error - shifted.gains[0].standard_error).abs() < 1e-9);
    }
}

fn selection(chosen: Option<usize>, means: &[f64]) -> PairedSelection {
    PairedSelection {
        chosen,
        gains: means
            .iter()
            .map(|&mean| PairedGain {
                mean,
                standard_error: 0.03,
            })
            .collect(),
    }
}

/// The chosen candidate is confirmed with its ancestors, nearest first.
#[test]
fn the_chain_of_a_choice_runs_up_its_parents() {
    let picked = selection(Some(3), &[0.01, 0.02, 0.03, 0.05]);
    let parents = [None, Some(0), Some(1), Some(2)];
    assert_eq!(
        confirmation_chain(&picked, &parents).unwrap(),
        vec![3, 2, 1, 0]
    );
    assert_eq!(confirmation_chain(&picked, &[None; 4]).unwrap(), vec![3]);
    assert_eq!(chain_parents(4), vec![Some(1), Some(2), Some(3), None]);
    assert_eq!(chain_parents(1), vec![None]);
    assert!(chain_parents(0).is_empty());
}

/// Without a qualifying candidate, the best positive one is the finalist; with none positive,
/// there is nothing to confirm.
#[test]
fn without_a_choice_the_best_positive_candidate_is_the_finalist() {
    let parents = [None, None, Some(1)];
    let near_miss = selection(None, &[0.01, 0.03, 0.02]);
    assert_eq!(confirmation_chain(&near_miss, &parents).unwrap(), vec![1]);
    let refinement_best = selection(None, &[0.01, 0.02, 0.03]);
    assert_eq!(
        confirmation_chain(&refinement_best, &parents).unwrap(),
        vec![2, 1]
    );
    let ties = selection(None, &[0.02, 0.02, -0.01]);
    assert_eq!(confirmation_chain(&ties, &parents).unwrap(), vec![0]);
    for means in [[0.0, -0.01, -0.02], [-0.1, 0.0, 0.0]] {
        assert!(
            confirmation_chain(&selection(None, &means), &parents)
                .unwrap()
                .is_empty()
        );
    }
    assert!(
        confirmation_chain(&selection(None, &[]), &[])
            .unwrap()
            .is_empty()
    );
}

#[test]
fn bad_chains_are_typed_errors() {
    let picked = selection(Some(0), &[0.05, 0.01]);
    for parents in [
        vec![None],
        vec![None, None, None],
        vec![Some(0), None],
        vec![Some(1), Some(0)],
        vec![Some(5), None],
    ] {
        assert!(
            matches!(
                confirmation_chain(&picked, &parents),
                Err(RlError::InvalidParameter { .. })
            ),
            "{parents:?}"
        );
    }
}

/// Re-playing the finalists on fresh scenarios and choosing again on all of them refuses a
/// lucky candidate the fresh scenarios do not back, and takes a near miss they confirm.
#[test]
fn a_second_look_on_fresh_scenarios_settles_the_choice() {
    let n = 400;
    let reference = outcomes(n, |k| k % 2 == 0);
    // Lucky on the first scenarios: 24 wins more and none fewer (0.06, about 5 standard errors) ...
    let lucky_first = outcomes(n, |k| k % 2 == 0 || k % 50 < 6 && k % 2 == 1);
    let first = select_paired(&reference, &[&lucky_first], 1.0).unwrap();
    assert_eq!(first.chosen, Some(0));
    let chain = confirmation_chain(&first, &[None]).unwrap();
    assert_eq!(chain, vec![0]);
    // ... and 24 wins fewer on the fresh ones: no gain over all 800.
    let lucky_fresh = outcomes(n, |k| k % 2 == 0 && k % 50 >= 6);
    let all = |a: &[f64], b: &[f64]| [a, b].concat();
    let pooled_ref = all(&reference, &reference);
    let pooled = all(&lucky_first, &lucky_fresh);
    assert_eq!(
        select_paired(&pooled_ref, &[&pooled], 1.0).unwrap().chosen,
        None
    );
    // A near miss (30 wins more, 24 fewer: 0.015, 0.8 standard errors on 400) that the fresh
    // scenarios repeat is taken on all 800 (1.15 standard errors).
    let near = outcomes(n, |k| k % 2 == 0 && k >= 48 || k % 2 == 1 && k < 60);
    let near_first = select_paired(&reference, &[&near], 1.0).unwrap();
    assert_eq!(near_first.chosen, None);
    assert_eq!(confirmation_chain(&near_first, &[None]).unwrap(), vec![0]);
    let pooled_near = all(&near, &near);
    assert_eq!(
        select_paired(&pooled_ref, &[&pooled_near], 1.0)
            .unwrap()
            .chosen,
        Some(0)
    );
}

/// Scores of a reference and six candidates on 40 scenarios, with acyclic parents (a candidate
/// refines only an earlier one).
fn scored_family() -> impl Strategy<Value = (Vec<f64>, Vec<Vec<f64>>, Vec<Option<usize>>)> {
    let parents = proptest::collection::vec(0..10usize, 6).prop_map(|picks| {
        picks
            .iter()
            .enumerate()
            .map(|(i, &p)| (p < i).then_some(p))
            .collect::<Vec<_>>()
    });
    (
        scores(40),
        proptest::collection::vec(scores(40), 6),
        parents,
    )
}

proptest! {
    /// The chain starts at the choice (or the best positive candidate), each entry after the first is
    /// the parent of the one before, and it is empty exactly when nothing was chosen and no gain is
    /// positive.
    #[test]
    fn a_chain_follows_the_choice_and_its_parents(
        (reference, candidates, parents) in scored_family(),
        z in 0.0..3.0f64,
    ) {
        let slices: Vec<&[f64]> = candidates.iter().map(Vec::as_slice).collect();
        let picked = select_paired_nested(&reference, &slices, &parents, z).unwrap();
        let chain = confirmation_chain(&picked, &parents).unwrap();
        let any_positive = picked.gains.iter().any(|g| g.mean > 0.0);
        prop_assert_eq!(chain.is_empty(), picked.chosen.is_none() && !any_positive);
        if let Some(c) = picked.chosen {
            prop_assert_eq!(chain[0], c);
        } else if let Some(&first) = chain.first() {
            let best = picked.gains.iter().map(|g| g.mean).fold(f64::MIN, f64::max);
            prop_assert_eq!(picked.gains[first].mean, best);
        }
        for pair in chain.windows(2) {
            prop_assert_eq!(parents[pair[0]], Some(pair[1]));
        }
        if let Some(&last) = chain.last() {
            prop_assert_eq!(parents[last], None);
        }
    }
}

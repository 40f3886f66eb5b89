//! Paired selection among candidate policies (`rl::select_paired`).

use proptest::prelude::*;
use rl::{RlError, select_paired, select_paired_nested};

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

//! Racing on synthetic bandits: the true best survives, and paired Bernstein races end sooner with
//! common random numbers.

use rand::rngs::Xoshiro256PlusPlus;
use rand::{RngExt, SeedableRng};
use rl::{Race, RaceBound, RlError};

/// Success probabilities of the arms: arm 3 is the best by 0.05.
const ARMS: [f64; 8] = [0.50, 0.55, 0.60, 0.70, 0.65, 0.40, 0.30, 0.62];
const BEST: usize = 3;

/// One batch of `n` scenarios for the running `arms`. With `common`, scenario `k` draws one uniform
/// `u_k` shared by every arm (arm `i` wins when `u_k < p_i`): common random numbers. Otherwise every
/// arm draws its own.
fn batch(arms: &[usize], n: usize, common: bool, rng: &mut Xoshiro256PlusPlus) -> Vec<Vec<f64>> {
    let mut scores = vec![Vec::with_capacity(n); arms.len()];
    for _ in 0..n {
        let shared = rng.random::<f64>();
        for (j, &arm) in arms.iter().enumerate() {
            let u = if common { shared } else { rng.random::<f64>() };
            scores[j].push(f64::from(u < ARMS[arm]));
        }
    }
    scores
}

/// Runs a race of `batches` batches of 100 scenarios; returns the survivors.
fn race(bound: RaceBound, common: bool, seed: u64, batches: usize) -> Vec<usize> {
    let mut race = Race::new(ARMS.len(), 0.0, 1.0, 0.05, bound).unwrap();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    for _ in 0..batches {
        let alive = race.alive();
        if alive.len() == 1 {
            break;
        }
        let scores = batch(&alive, 100, common, &mut rng);
        let slices: Vec<&[f64]> = scores.iter().map(Vec::as_slice).collect();
        let dropped = race.add_batch(&slices).unwrap();
        assert!(dropped.iter().all(|i| alive.contains(i)));
    }
    race.alive()
}

#[test]
fn the_true_best_survives_with_high_probability() {
    for bound in [RaceBound::Hoeffding, RaceBound::Bernstein] {
        for common in [false, true] {
            let mut kept = 0;
            let mut survivors = 0;
            for seed in 0..100 {
                let alive = race(bound, common, seed, 40);
                kept += usize::from(alive.contains(&BEST));
                survivors += alive.len();
            }
            eprintln!(
                "{bound:?} common {common}: best kept in {kept}/100, mean survivors {}",
                survivors as f64 / 100.0
            );
            // The guarantee is 95%; the union bound makes it conservative.
            assert!(
                kept >= 95,
                "{bound:?} common {common}: best kept in {kept} of 100"
            );
            // And the race does drop candidates: far fewer than 8 remain on average.
            assert!(
                survivors < 100 * 4,
                "{bound:?} common {common}: {survivors} survivors"
            );
        }
    }
}

#[test]
fn common_random_numbers_let_the_bernstein_race_finish_sooner() {
    // After 5 batches of 100 scenarios, count the arms left over 20 seeds.
    let left = |bound, common| {
        (0..20)
            .map(|seed| race(bound, common, seed, 5).len())
            .sum::<usize>()
    };
    let bernstein_common = left(RaceBound::Bernstein, true);
    let bernstein_independent = left(RaceBound::Bernstein, false);
    let hoeffding_common = left(RaceBound::Hoeffding, true);
    eprintln!(
        "arms left after 500 scenarios, 20 seeds: Bernstein+CRN {bernstein_common}, \
         Bernstein independent {bernstein_independent}, Hoeffding+CRN {hoeffding_common}"
    );
    assert!(bernstein_common < bernstein_independent);
    assert!(bernstein_common < hoeffding_common);
}

#[test]
fn successive_halving_keeps_the_better_half_by_mean() {
    let mut race = Race::new(5, 0.0, 1.0, 0.05, RaceBound::Hoeffding).unwrap();
    let scores: [&[f64]; 5] = [&[0.1], &[0.9], &[0.5], &[0.7], &[0.3]];
    assert!(race.add_batch(&scores).unwrap().is_empty());
    let mut dropped = race.halve();
    dropped.sort_unstable();
    assert_eq!(dropped, vec![0, 4]);
    assert_eq!(race.alive(), vec![1, 2, 3]);
    assert_eq!(race.leader(), 1);
    assert_eq!(race.scenarios(), 1);
}

#[test]
fn bad_inputs_are_typed_errors_and_change_nothing() {
    assert!(matches!(
        Race::new(0, 0.0, 1.0, 0.05, RaceBound::Hoeffding),
        Err(RlError::Empty(_))
    ));
    assert!(matches!(
        Race::new(3, 1.0, 1.0, 0.05, RaceBound::Hoeffding),
        Err(RlError::InvalidBounds { .. })
    ));
    assert!(matches!(
        Race::new(3, 0.0, 1.0, 0.0, RaceBound::Hoeffding),
        Err(RlError::InvalidParameter { .. })
    ));
    assert!(matches!(
        Race::new(3, 0.0, 1.0, 1.0, RaceBound::Bernstein),
        Err(RlError::InvalidParameter { .. })
    ));
    let mut race = Race::new(3, 0.0, 1.0, 0.05, RaceBound::Bernstein).unwrap();
    let before = race.clone();
    assert!(matches!(
        race.add_batch(&[&[0.5], &[0.5]]),
        Err(RlError::LengthMismatch { .. })
    ));
    assert!(matches!(
        race.add_batch(&[&[0.5], &[0.5, 0.5], &[0.5]]),
        Err(RlError::LengthMismatch { .. })
    ));
    assert!(matches!(
        race.add_batch(&[&[], &[], &[]]),
        Err(RlError::Empty(_))
    ));
    assert!(matches!(
        race.add_batch(&[&[0.5], &[f64::NAN], &[0.5]]),
        Err(RlError::InvalidParameter { .. })
    ));
    assert!(matches!(
        race.add_batch(&[&[0.5], &[1.5], &[0.5]]),
        Err(RlError::InvalidParameter { .. })
    ));
    assert_eq!(race, before);
}

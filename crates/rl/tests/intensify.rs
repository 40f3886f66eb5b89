//! The intensifier: its schedule of looks and records, its verdicts, its errors, and that it finds the
//! optimum of a noisy problem with binary outcomes whose answer is known.

use proptest::prelude::*;
use rand::RngExt;
use rand::SeedableRng;
use rand::rngs::Xoshiro256PlusPlus;
use rl::{Intensifier, IntensifyConfig, ParameterBox, Player, Proposal, RlError, Verdict};

fn unit_box(d: usize) -> ParameterBox {
    ParameterBox::new(vec![0.0; d], vec![1.0; d]).unwrap()
}

fn config(seed: u64) -> IntensifyConfig {
    IntensifyConfig {
        first_look: 4,
        incumbent_growth: 2,
        max_scenarios: 16,
        z: 1.0,
        proposal: Proposal::Local {
            group_size: 1,
            step_fraction: 0.2,
        },
        seed,
    }
}

/// Success probability of `x`: 0.9 at the optimum (0.7, ..., 0.7), falling quadratically.
fn success(x: &[f64]) -> f64 {
    0.9 - x.iter().map(|v| (v - 0.7) * (v - 0.7)).sum::<f64>()
}

/// A uniform number from the bits of `seed`.
fn uniform(seed: u64) -> f64 {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    rng.random::<f64>()
}

/// Plays a request of the Bernoulli problem. On half the scenarios (by a coin of the scenario) the
/// outcome is decided by a number common to every point, on the others by one of the point and the
/// scenario: shared scenarios cancel part of the noise, as in a game where two policies' trials part
/// ways on some scenarios.
fn play(point: &[f64], first: usize, end: usize) -> Vec<f64> {
    let p = success(point);
    let point_bits = point
        .iter()
        .fold(0u64, |h, v| h.rotate_left(17) ^ v.to_bits());
    (first..end)
        .map(|k| {
            let k = k as u64;
            let shared = uniform(k ^ 0xC0FF) < 0.5;
            let u = if shared {
                uniform(k ^ 0xA5A5)
            } else {
                uniform(k.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ point_bits)
            };
            f64::from(u8::from(u < p))
        })
        .collect()
}

#[test]
fn the_record_starts_at_the_first_look_and_grows_once_per_challenger() {
    let mut search = Intensifier::new(unit_box(2), vec![0.5, 0.5], config(3)).unwrap();
    let first = search.ask();
    assert_eq!(first.player, Player::Incumbent);
    assert_eq!((first.first, first.end), (0, 4));
    assert_eq!(
        search.tell(&[1.0, 0.0, 1.0, 0.0]).unwrap(),
        Verdict::IncumbentGrew
    );
    // The first challenger plays the first look on the record's scenarios.
    let challenger = search.ask();
    assert_eq!(challenger.player, Player::Challenger);
    assert_eq!((challenger.first, challenger.end), (0, 4));
    assert_ne!(challenger.point, vec![0.5, 0.5]);
    assert_eq!(search.challengers(), 1);
    // Level with the incumbent at a look: out.
    assert_eq!(
        search.tell(&[1.0, 0.0, 1.0, 0.0]).unwrap(),
        Verdict::Rejected
    );
    // The record grows by 2 before the next challenger, and only once.
    let grow = search.ask();
    assert_eq!(grow.player, Player::Incumbent);
    assert_eq!((grow.first, grow.end), (4, 6));
    search.tell(&[0.0, 0.0]).unwrap();
    let next = search.ask();
    assert_eq!(next.player, Player::Challenger);
    assert_eq!((next.first, next.end), (0, 4));
    assert_eq!(search.challengers(), 2);
}

#[test]
fn a_challenger_ahead_doubles_its_look_and_is_accepted_only_beyond_z_standard_errors() {
    let mut search = Intensifier::new(unit_box(1), vec![0.5], config(5)).unwrap();
    search.ask();
    search.tell(&[0.0, 0.0, 1.0, 0.0]).unwrap();
    search.ask();
    search.tell(&[1.0, 1.0, 1.0, 0.0]).unwrap(); // the first look is the whole record: +0.5
    // Record of 4 scenarios: gain 0.5, standard error 0.289; accepted at z = 1.
    let incumbent = search.incumbent().to_vec();
    assert_ne!(incumbent, vec![0.5]);
    assert_eq!(search.accepted(), 1);
    assert_eq!(search.incumbent_scores(), &[1.0, 1.0, 1.0, 0.0]);
    // The record grows to 6; the next challenger looks at 4, then at the remaining 2 (double, capped).
    let grow = search.ask();
    assert_eq!(
        (grow.player, grow.first, grow.end),
        (Player::Incumbent, 4, 6)
    );
    search.tell(&[0.0, 0.0]).unwrap();
    search.ask();
    assert_eq!(
        search.tell(&[1.0, 1.0, 1.0, 1.0]).unwrap(),
        Verdict::Continues
    );
    let second_look = search.ask();
    assert_eq!((second_look.first, second_look.end), (4, 6));
    // Gains 0,0,0,1,0,0 over the record: mean 1/6, SE 1/6: not above one standard error.
    assert_eq!(search.tell(&[0.0, 0.0]).unwrap(), Verdict::Rejected);
    assert_eq!(search.incumbent(), incumbent.as_slice());
}

#[test]
fn accepted_verdict_carries_the_gain_over_the_whole_record() {
    let mut search = Intensifier::new(unit_box(1), vec![0.5], config(9)).unwrap();
    search.ask();
    search.tell(&[0.0; 4]).unwrap();
    search.ask();
    match search.tell(&[1.0, 1.0, 1.0, 0.0]).unwrap() {
        Verdict::Accepted(gain) => {
            assert!((gain.mean - 0.75).abs() < 1e-12);
            assert!((gain.standard_error - 0.25).abs() < 1e-12);
        }
        other => panic!("expected acceptance, got {other:?}"),
    }
}

#[test]
fn the_record_stops_at_its_maximum() {
    let mut search = Intensifier::new(unit_box(1), vec![0.5], config(1)).unwrap();
    for _ in 0..200 {
        let request = search.ask();
        let scores = vec![0.0; request.end - request.first];
        search.tell(&scores).unwrap();
        assert!(search.incumbent_scores().len() <= 16);
        assert!(request.end <= 16);
    }
    assert_eq!(search.incumbent_scores().len(), 16);
    // A challenger level with the record is never accepted: nothing moved.
    assert_eq!(search.incumbent(), &[0.5]);
    assert_eq!(search.accepted(), 0);
}

#[test]
fn it_finds_the_optimum_of_a_noisy_binary_problem() {
    for seed in 1..=3 {
        // The default settings: looks from 16 to 512 scenarios, steps of a quarter of the box.
        let config = IntensifyConfig {
            seed,
            ..IntensifyConfig::default()
        };
        let start = vec![0.1, 0.1];
        let mut search = Intensifier::new(unit_box(2), start.clone(), config).unwrap();
        let mut trials = 0;
        while trials < 40_000 {
            let request = search.ask();
            let scores = play(&request.point, request.first, request.end);
            trials += scores.len();
            search.tell(&scores).unwrap();
        }
        let found = success(search.incumbent());
        assert!(
            found > 0.85,
            "seed {seed}: success {found} at {:?} (start {}), {} accepted of {}",
            search.incumbent(),
            success(&start),
            search.accepted(),
            search.challengers()
        );
    }
}

#[test]
fn uniform_proposals_search_the_whole_box_and_local_ones_move_one_group() {
    let uniform = IntensifyConfig {
        proposal: Proposal::Uniform,
        ..config(2)
    };
    let mut search = Intensifier::new(unit_box(4), vec![0.5; 4], uniform).unwrap();
    search.ask();
    search.tell(&[0.0; 4]).unwrap();
    let request = search.ask();
    assert!(request.point.iter().all(|&x| x != 0.5));

    let local = IntensifyConfig {
        proposal: Proposal::Local {
            group_size: 2,
            step_fraction: 0.3,
        },
        ..config(2)
    };
    let mut search = Intensifier::new(unit_box(4), vec![0.5; 4], local).unwrap();
    search.ask();
    search.tell(&[0.0; 4]).unwrap();
    for _ in 0..50 {
        let request = search.ask();
        if request.player == Player::Challenger && request.first == 0 {
            let moved: Vec<bool> = request.point.iter().map(|&x| x != 0.5).collect();
            assert!(moved == [true, true, false, false] || moved == [false, false, true, true]);
        }
        let n = request.end - request.first;
        search.tell(&vec![0.0; n]).unwrap();
    }
}

#[test]
fn same_seed_same_search() {
    let run = |seed| {
        let mut search = Intensifier::new(unit_box(3), vec![0.2; 3], config(seed)).unwrap();
        let mut requests = Vec::new();
        for _ in 0..300 {
            let request = search.ask();
            let scores = play(&request.point, request.first, request.end);
            search.tell(&scores).unwrap();
            requests.push(request);
        }
        (requests, search.incumbent().to_vec())
    };
    assert_eq!(run(4), run(4));
    assert_ne!(run(4).0, run(5).0);
}

#[test]
fn asking_twice_repeats_the_request() {
    let mut search = Intensifier::new(unit_box(2), vec![0.5; 2], config(1)).unwrap();
    search.ask();
    search.tell(&[1.0; 4]).unwrap();
    let a = search.ask();
    let b = search.ask();
    assert_eq!(a, b);
    assert_eq!(search.challengers(), 1);
}

#[test]
fn bad_settings_and_tells_are_typed_errors_and_change_nothing() {
    let b = unit_box(2);
    let bad = |c: IntensifyConfig| Intensifier::new(b.clone(), vec![0.5; 2], c).unwrap_err();
    assert!(matches!(
        bad(IntensifyConfig {
            first_look: 1,
            ..config(1)
        }),
        RlError::InvalidParameter {
            name: "first_look",
            ..
        }
    ));
    assert!(matches!(
        bad(IntensifyConfig {
            max_scenarios: 3,
            ..config(1)
        }),
        RlError::InvalidParameter {
            name: "max_scenarios",
            ..
        }
    ));
    assert!(matches!(
        bad(IntensifyConfig {
            z: f64::NAN,
            ..config(1)
        }),
        RlError::InvalidParameter { name: "z", .. }
    ));
    let step = |step_fraction| IntensifyConfig {
        proposal: Proposal::Local {
            group_size: 1,
            step_fraction,
        },
        ..config(1)
    };
    for s in [0.0, 1.5, f64::INFINITY] {
        assert!(matches!(
            bad(step(s)),
            RlError::InvalidParameter {
                name: "step_fraction",
                ..
            }
        ));
    }
    let groups = IntensifyConfig {
        proposal: Proposal::Local {
            group_size: 3,
            step_fraction: 0.1,
        },
        ..config(1)
    };
    assert!(matches!(
        bad(groups),
        RlError::InvalidParameter {
            name: "group_size",
            ..
        }
    ));
    assert!(Intensifier::new(b.clone(), vec![1.5, 0.5], config(1)).is_err());
    assert!(Intensifier::new(b.clone(), vec![f64::NAN, 0.5], config(1)).is_err());

    let mut search = Intensifier::new(b, vec![0.5; 2], config(1)).unwrap();
    assert!(matches!(search.tell(&[1.0]), Err(RlError::NothingAsked)));
    let request = search.ask();
    assert!(matches!(
        search.tell(&[1.0]),
        Err(RlError::LengthMismatch {
            expected: 4,
            found: 1,
            ..
        })
    ));
    assert!(matches!(
        search.tell(&[1.0, f64::NAN, 0.0, 0.0]),
        Err(RlError::InvalidParameter { name: "score", .. })
    ));
    assert_eq!(search.ask(), request);
    assert!(search.incumbent_scores().is_empty());
}

proptest! {
    #[test]
    fn every_request_stays_in_the_box_and_on_the_record(
        seed in 0u64..1000,
        start in proptest::collection::vec(-10.0f64..10.0, 3),
        outcomes in proptest::collection::vec(0.0f64..1.0, 64),
    ) {
        let b = ParameterBox::new(vec![-10.0; 3], vec![10.0; 3]).unwrap();
        let mut search = Intensifier::new(b.clone(), start, config(seed)).unwrap();
        for round in 0..64 {
            let request = search.ask();
            prop_assert!(b.contains(&request.point));
            prop_assert!(request.first < request.end);
            if request.player == Player::Challenger {
                prop_assert!(request.end <= search.incumbent_scores().len());
            } else {
                prop_assert_eq!(request.first, search.incumbent_scores().len());
            }
            let n = request.end - request.first;
            let scores: Vec<f64> = (0..n).map(|k| (outcomes[(round + k) % 64] > 0.5) as u8 as f64).collect();
            search.tell(&scores).unwrap();
            prop_assert!(b.contains(search.incumbent()));
        }
    }
}

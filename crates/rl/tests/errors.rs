//! Bad input gives typed errors and leaves everything unchanged.

use rand::SeedableRng;
use rand::rngs::Xoshiro256PlusPlus;
use rl::{
    Action, Activation, Algorithm, Clock, Exploration, HoldReturn, Learner, LearnerConfig,
    NStepBuffer, PairedGain, QTable, RlError, Schedule, Transition, VTable,
    boltzmann_probabilities, expected_sarsa_td_error, potential_shaping, q_learning_update,
    select_boltzmann, select_epsilon_greedy, select_paired, td0_update,
};

fn small(algorithm: Algorithm) -> LearnerConfig {
    LearnerConfig {
        states: 4,
        actions: 3,
        algorithm,
        ..LearnerConfig::default()
    }
}

#[test]
fn activations_are_validated() {
    assert!(Activation::fuzzy(vec![(0, 0.5), (1, 0.5)]).is_ok());
    for bad in [
        vec![],
        vec![(0, 0.5), (1, 0.4)],
        vec![(0, 1.5), (1, -0.5)],
        vec![(0, f64::NAN)],
        vec![(0, f64::INFINITY)],
        vec![(2, 0.5), (2, 0.5)],
    ] {
        assert!(
            matches!(
                Activation::fuzzy(bad.clone()),
                Err(RlError::InvalidActivation(_))
            ),
            "{bad:?} accepted"
        );
    }
    assert!(matches!(
        Activation::fuzzy_normalised(vec![(0, 0.0), (1, 0.0)]),
        Err(RlError::InvalidActivation(_))
    ));
    let x = Activation::fuzzy_normalised(vec![(3, 2.0), (1, 6.0), (0, 2.0)]).unwrap();
    assert_eq!(
        x.iter().map(|(_, w)| w).collect::<Vec<_>>(),
        vec![0.2, 0.6, 0.2]
    );
    assert_eq!(x.most_activated(), 1);
    // Ties go to the lowest state index, whatever the order given.
    let tie = Activation::fuzzy(vec![(5, 0.4), (2, 0.4), (7, 0.2)]).unwrap();
    assert_eq!(tie.most_activated(), 2);
    assert!(matches!(
        x.check_states(3),
        Err(RlError::StateOutOfRange {
            index: 3,
            states: 3
        })
    ));
}

#[test]
fn tables_reject_bad_shapes_indices_and_values() {
    assert!(matches!(
        QTable::new(0, 5),
        Err(RlError::InvalidShape { .. })
    ));
    assert!(matches!(
        QTable::new(5, 0),
        Err(RlError::InvalidShape { .. })
    ));
    assert!(matches!(
        QTable::new(usize::MAX, 2),
        Err(RlError::InvalidShape { .. })
    ));
    assert!(matches!(
        QTable::filled(2, 2, f64::NAN),
        Err(RlError::InvalidParameter { .. })
    ));
    let mut q = QTable::new(3, 2).unwrap();
    assert!(matches!(
        q.get(3, 0),
        Err(RlError::StateOutOfRange {
            index: 3,
            states: 3
        })
    ));
    assert!(matches!(
        q.get(0, 2),
        Err(RlError::ActionOutOfRange {
            index: 2,
            actions: 2
        })
    ));
    assert!(matches!(q.row(9), Err(RlError::StateOutOfRange { .. })));
    assert!(matches!(
        q.set(0, 0, f64::INFINITY),
        Err(RlError::InvalidParameter { .. })
    ));
    q.set(1, 1, 2.0).unwrap();
    assert_eq!(q.greedy(1).unwrap(), 1);
    assert_eq!(q.greedy(0).unwrap(), 0, "ties go to the lowest action");
    assert!(matches!(VTable::new(0), Err(RlError::InvalidShape { .. })));
}

#[test]
fn update_rules_reject_bad_parameters_and_leave_the_table_unchanged() {
    let mut q = QTable::filled(3, 2, 0.25).unwrap();
    let before = q.clone();
    let bad_calls = [
        q_learning_update(&mut q, 0, 0, f64::NAN, Some(1), 0.5, 0.9),
        q_learning_update(&mut q, 0, 0, 1.0, Some(1), 1.5, 0.9),
        q_learning_update(&mut q, 0, 0, 1.0, Some(1), -0.1, 0.9),
        q_learning_update(&mut q, 0, 0, 1.0, Some(1), 0.5, 1.1),
        q_learning_update(&mut q, 0, 0, 1.0, Some(3), 0.5, 0.9),
        q_learning_update(&mut q, 0, 2, 1.0, Some(1), 0.5, 0.9),
    ];
    assert!(bad_calls.iter().all(Result::is_err));
    assert_eq!(q, before);
    // A value so large that the update overflows is refused, not stored as infinity.
    q.set(0, 0, -f64::MAX).unwrap();
    q.set(1, 0, f64::MAX).unwrap();
    let before = q.clone();
    let overflow = q_learning_update(&mut q, 0, 0, 1.0, Some(1), 1.0, 1.0);
    assert!(
        matches!(overflow, Err(RlError::NonFiniteUpdate { .. })),
        "{overflow:?}"
    );
    assert_eq!(q, before);
    let mut v = VTable::new(2).unwrap();
    let x = Activation::crisp(5);
    assert!(matches!(
        td0_update(&mut v, &x, 0.0, None, 0.5, 0.9),
        Err(RlError::StateOutOfRange { .. })
    ));
}

#[test]
fn selection_rejects_empty_rows_nan_values_and_bad_parameters() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(1);
    assert!(select_boltzmann(&[], 1.0, &mut rng).is_err());
    assert!(select_boltzmann(&[1.0, f64::NAN], 1.0, &mut rng).is_err());
    assert!(select_boltzmann(&[1.0, 2.0], f64::NAN, &mut rng).is_err());
    assert!(select_epsilon_greedy(&[1.0, 2.0], 1.5, &mut rng).is_err());
    assert!(select_epsilon_greedy(&[1.0, 2.0], -0.5, &mut rng).is_err());
    let mut out = [0.0; 3];
    assert!(matches!(
        boltzmann_probabilities(&[1.0, 2.0], 1.0, &mut out),
        Err(RlError::ActionMismatch(_))
    ));
    // A zero or negative temperature is floored: greedy, not NaN.
    let mut out = [0.0; 2];
    boltzmann_probabilities(&[1.0, 2.0], 0.0, &mut out).unwrap();
    assert_eq!(out, [0.0, 1.0]);
    boltzmann_probabilities(&[1.0, 2.0], -3.0, &mut out).unwrap();
    assert_eq!(out, [0.0, 1.0]);
}

#[test]
fn schedules_and_configs_are_validated() {
    let bad = [
        Schedule::constant(f64::NAN),
        Schedule::ExponentialDecay {
            initial: 0.5,
            decay: 0.0,
            floor: 0.1,
            clock: Clock::Episode,
        },
        Schedule::ExponentialDecay {
            initial: 0.5,
            decay: 1.5,
            floor: 0.1,
            clock: Clock::Episode,
        },
        Schedule::ExponentialDecay {
            initial: 0.5,
            decay: 0.9,
            floor: 0.6,
            clock: Clock::Episode,
        },
        Schedule::LinearDecay {
            initial: 0.5,
            slope: -1.0,
            floor: 0.1,
            clock: Clock::Step,
        },
        Schedule::VisitPower {
            initial: 0.5,
            exponent: -1.0,
            floor: 0.0,
        },
        Schedule::LinearRamp {
            initial: 0.1,
            target: 0.9,
            duration: 0.0,
            clock: Clock::Episode,
        },
        Schedule::ExponentialApproach {
            initial: 0.1,
            target: 0.9,
            rate: -1.0,
            clock: Clock::Episode,
        },
    ];
    for schedule in bad {
        assert!(schedule.validate().is_err(), "{schedule:?} accepted");
    }
    assert!(LearnerConfig::default().validate().is_ok());
    let out_of_range = [
        LearnerConfig {
            alpha: Schedule::constant(1.5),
            ..LearnerConfig::default()
        },
        LearnerConfig {
            gamma: Schedule::constant(-0.1),
            ..LearnerConfig::default()
        },
        LearnerConfig {
            gamma: Schedule::LinearRamp {
                initial: 0.5,
                target: 1.2,
                duration: 10.0,
                clock: Clock::Episode,
            },
            ..LearnerConfig::default()
        },
        LearnerConfig {
            exploration: Exploration::Boltzmann {
                temperature: Schedule::constant(0.0),
            },
            ..LearnerConfig::default()
        },
        LearnerConfig {
            exploration: Exploration::EpsilonGreedy {
                epsilon: Schedule::constant(2.0),
            },
            ..LearnerConfig::default()
        },
        LearnerConfig {
            initial_q: f64::INFINITY,
            ..LearnerConfig::default()
        },
        LearnerConfig {
            states: 0,
            ..LearnerConfig::default()
        },
    ];
    for config in out_of_range {
        assert!(Learner::new(config).is_err(), "{config:?} accepted");
    }
}

#[test]
fn learner_rejects_bad_transitions_without_changing_anything() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(2);
    for algorithm in [
        Algorithm::QLearning,
        Algorithm::Sarsa,
        Algorithm::FuzzyQ,
        Algorithm::DoubleQ,
    ] {
        let mut learner = Learner::new(small(algorithm)).unwrap();
        assert!(matches!(
            learner.act(&Activation::crisp(4), &mut rng),
            Err(RlError::StateOutOfRange { .. })
        ));
        let before = learner.clone();
        let x = Activation::crisp(0);
        let bad = [
            Transition::new(x.clone(), Action::Crisp(3), 0.0, x.clone(), false),
            Transition::new(x.clone(), Action::Crisp(0), f64::NAN, x.clone(), false),
            Transition::new(
                x.clone(),
                Action::Crisp(0),
                0.0,
                Activation::crisp(9),
                false,
            ),
            Transition::new(x.clone(), Action::Local(vec![0, 1]), 0.0, x.clone(), false),
        ];
        for t in &bad {
            assert!(learner.learn(t).is_err(), "{algorithm:?} accepted {t:?}");
        }
        assert_eq!(learner, before, "{algorithm:?} changed on error");
    }
    let mut sarsa = Learner::new(small(Algorithm::Sarsa)).unwrap();
    let x = Activation::crisp(1);
    let t = Transition::new(x.clone(), Action::Crisp(0), 1.0, x.clone(), false);
    assert!(matches!(sarsa.learn(&t), Err(RlError::MissingNextAction)));
    assert!(
        sarsa
            .learn(&t.clone().with_next_action(Action::Crisp(2)))
            .is_ok()
    );
    // A terminal SARSA step needs no next action.
    assert!(
        sarsa
            .learn(&Transition {
                terminal: true,
                ..t
            })
            .is_ok()
    );
}

#[test]
fn learner_with_zero_alpha_learns_nothing_but_counts() {
    let config = LearnerConfig {
        alpha: Schedule::constant(0.0),
        ..small(Algorithm::FuzzyQ)
    };
    let mut learner = Learner::new(config).unwrap();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(3);
    let x = Activation::fuzzy(vec![(0, 0.25), (2, 0.75)]).unwrap();
    for _ in 0..100 {
        let action = learner.act(&x, &mut rng).unwrap();
        learner
            .learn(&Transition::new(x.clone(), action, 1.0, x.clone(), false))
            .unwrap();
    }
    assert!(learner.q_table().values().iter().all(|&v| v == 0.0));
    assert_eq!(learner.q_table().total_visits(), 200);
    assert_eq!(learner.stats().steps, 100);
}

#[test]
fn statistics_follow_episodes() {
    let mut learner = Learner::new(small(Algorithm::QLearning)).unwrap();
    let x = Activation::crisp(0);
    for reward in [1.0, -3.0] {
        learner
            .learn(&Transition::new(
                x.clone(),
                Action::Crisp(1),
                reward,
                x.clone(),
                false,
            ))
            .unwrap();
    }
    let stats = *learner.stats();
    assert_eq!(
        (stats.steps, stats.episode_steps, stats.episode_return),
        (2, 2, -2.0)
    );
    assert_eq!(stats.td_error.count(), 2);
    assert_eq!(
        stats.td_error.last(),
        learner.stats().episode_td_error.last()
    );
    learner.end_episode();
    let stats = *learner.stats();
    assert_eq!(
        (
            stats.episodes,
            stats.episode_steps,
            stats.last_episode_steps
        ),
        (1, 0, 2)
    );
    assert_eq!(stats.last_episode_return, -2.0);
    assert_eq!(stats.episode_td_error.count(), 0);
    assert_eq!(stats.last_episode_td_error.count(), 2);
    assert!(
        stats.td_error.mean_abs() > 0.0 && stats.td_error.max_abs() >= stats.td_error.mean_abs()
    );
    // The episode clock moved the default schedules: gamma grew, alpha shrank.
    assert!(learner.gamma_now() > LearnerConfig::default().gamma.value(0, 0, 0));
    assert!(learner.alpha_now(0, 1).unwrap() < 0.5);
}

#[test]
fn fuzzy_actions_vote_by_weight() {
    let x = Activation::fuzzy(vec![(0, 0.3), (1, 0.3), (2, 0.4)]).unwrap();
    let a = Action::Local(vec![4, 1, 4]);
    assert_eq!(
        a.action_weights(&x, 5).unwrap(),
        vec![0.0, 0.3, 0.0, 0.0, 0.7]
    );
    assert_eq!(a.dominant(&x, 5).unwrap(), 4);
    let tie = Action::Local(vec![3, 3, 0]);
    let even = Activation::fuzzy(vec![(0, 0.25), (1, 0.25), (2, 0.5)]).unwrap();
    assert_eq!(
        tie.dominant(&even, 5).unwrap(),
        0,
        "ties to the lowest action"
    );
    assert!(matches!(
        Action::Local(vec![1]).dominant(&x, 5),
        Err(RlError::ActionMismatch(_))
    ));
    assert!(matches!(
        Action::Crisp(7).dominant(&x, 5),
        Err(RlError::ActionOutOfRange { .. })
    ));
}

#[test]
fn exploration_parameter_follows_state_visits_over_both_double_q_tables() {
    for algorithm in [Algorithm::QLearning, Algorithm::DoubleQ] {
        let config = LearnerConfig {
            exploration: Exploration::Boltzmann {
                temperature: Schedule::VisitPower {
                    initial: 1.0,
                    exponent: 1.0,
                    floor: 0.01,
                },
            },
            ..small(algorithm)
        };
        let mut learner = Learner::new(config).unwrap();
        assert_eq!(learner.exploration_now(0).unwrap(), Some(1.0));
        let x = Activation::crisp(0);
        for a in [0, 1, 2] {
            learner
                .learn(&Transition::new(
                    x.clone(),
                    Action::Crisp(a),
                    0.5,
                    x.clone(),
                    false,
                ))
                .unwrap();
        }
        assert_eq!(
            learner.exploration_now(0).unwrap(),
            Some(0.25),
            "{algorithm:?}"
        );
        assert_eq!(learner.exploration_now(1).unwrap(), Some(1.0));
        assert!(learner.exploration_now(4).is_err());
    }
}

#[test]
fn boltzmann_stays_finite_when_the_value_gap_overflows() {
    // Values of opposite signs near f64::MAX: their gap is -inf, and -inf / inf was NaN.
    let values = [f64::MAX, -f64::MAX];
    let mut out = [0.0; 2];
    boltzmann_probabilities(&values, f64::INFINITY, &mut out).unwrap();
    assert_eq!(out, [0.5, 0.5]);
    // A finite temperature: exp(-2) against exp(0), not the 0 of an overflowed gap.
    let values = [1e308, 0.0, -1e308];
    let mut out = [0.0; 3];
    boltzmann_probabilities(&values, 1e308, &mut out).unwrap();
    let expected = [1.0, (-1.0f64).exp(), (-2.0f64).exp()];
    let sum: f64 = expected.iter().sum();
    for (p, e) in out.iter().zip(expected) {
        assert!((p - e / sum).abs() < 1e-12, "{out:?}");
    }
    // Infinite temperature is uniform: every action gets drawn.
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(3);
    let mut seen = [false; 3];
    for _ in 0..200 {
        seen[select_boltzmann(&[-1e308, 1e308, -1e308], f64::INFINITY, &mut rng).unwrap()] = true;
    }
    assert_eq!(seen, [true; 3]);
}

#[test]
fn schedules_whose_span_overflows_are_rejected() {
    for schedule in [
        Schedule::LinearRamp {
            initial: -1e308,
            target: 1e308,
            duration: 1.0,
            clock: Clock::Episode,
        },
        Schedule::ExponentialApproach {
            initial: 1e308,
            target: -1e308,
            rate: 1.0,
            clock: Clock::Episode,
        },
    ] {
        assert!(
            matches!(
                schedule.validate(),
                Err(RlError::InvalidParameter { name: "target", .. })
            ),
            "{schedule:?}"
        );
    }
}

#[test]
fn huge_action_counts_and_n_step_lengths_are_errors_not_aborts() {
    let x = Activation::crisp(0);
    for actions in [0, usize::MAX, 1 << 50] {
        assert!(matches!(
            Action::Local(vec![0]).action_weights(&x, actions),
            Err(RlError::InvalidShape { .. })
        ));
        assert!(matches!(
            Action::Local(vec![0]).dominant(&x, actions),
            Err(RlError::InvalidShape { .. })
        ));
    }
    // A whole-episode buffer is legitimate; it only must not reserve n slots up front.
    for n in [usize::MAX, 1 << 40] {
        let mut buffer = NStepBuffer::new(n).unwrap();
        assert_eq!(buffer.n(), n);
        let emitted = buffer.push(x.clone(), Action::Crisp(0), 1.0, 1, &x, 0.5);
        assert_eq!(emitted.unwrap(), None);
        assert_eq!(buffer.flush(&x, true, 0.5).unwrap().len(), 1);
    }
}

#[test]
fn overflowing_returns_and_gains_are_errors() {
    let x = Activation::crisp(0);
    let mut buffer = NStepBuffer::new(2).unwrap();
    buffer
        .push(x.clone(), Action::Crisp(0), 1e308, 1, &x, 1.0)
        .unwrap();
    assert!(matches!(
        buffer.push(x.clone(), Action::Crisp(0), 1e308, 1, &x, 1.0),
        Err(RlError::NonFiniteUpdate { .. })
    ));
    assert_eq!(buffer.len(), 1, "a refused decision is not kept");
    // Only the shorter return of the second decision overflows; flush refuses all and keeps all.
    let mut buffer = NStepBuffer::new(4).unwrap();
    for reward in [-1e308, 1e308, 1e308] {
        buffer
            .push(x.clone(), Action::Crisp(0), reward, 1, &x, 1.0)
            .unwrap();
    }
    assert!(matches!(
        buffer.flush(&x, true, 1.0),
        Err(RlError::NonFiniteUpdate { .. })
    ));
    assert_eq!(buffer.len(), 3);

    assert!(matches!(
        potential_shaping(1.0, -1e308, 1e308, false),
        Err(RlError::InvalidParameter {
            name: "potential",
            ..
        })
    ));
    for (reference, candidate) in [
        (vec![-1e308], vec![1e308]),
        (vec![0.0, 0.0], vec![1e308, -1e308]),
        (vec![0.0; 3], vec![1e308; 3]),
    ] {
        assert!(matches!(
            PairedGain::new(&reference, &candidate),
            Err(RlError::InvalidParameter {
                name: "paired gain",
                ..
            })
        ));
        assert!(select_paired(&reference, &[&candidate], 1.0).is_err());
    }
}

#[test]
fn expected_sarsa_needs_a_distribution() {
    let q = QTable::new(2, 2).unwrap();
    for policy in [[1.0, 1.0], [0.3, 0.3], [0.0, 0.0]] {
        assert!(matches!(
            expected_sarsa_td_error(&q, 0, 0, 1.0, Some((1, &policy)), 0.5),
            Err(RlError::InvalidParameter { name: "policy", .. })
        ));
    }
    assert!(expected_sarsa_td_error(&q, 0, 0, 1.0, Some((1, &[0.25, 0.75])), 0.5).is_ok());
}

#[test]
fn deserialised_buffers_are_validated() {
    let decode = |bytes: &[u8]| -> Result<NStepBuffer, String> {
        bincode::serde::decode_from_slice(bytes, bincode::config::standard())
            .map(|(b, _)| b)
            .map_err(|e| e.to_string())
    };
    let x = Activation::crisp(0);
    let mut buffer = NStepBuffer::new(3).unwrap();
    buffer
        .push(x.clone(), Action::Crisp(0), 0.5, 1, &x, 0.9)
        .unwrap();
    let bytes = bincode::serde::encode_to_vec(&buffer, bincode::config::standard()).unwrap();
    assert_eq!(decode(&bytes).unwrap(), buffer);
    // n is the first varint: 0 (no return at all) and 1 (fewer waiting decisions than n) are corrupt.
    for n in [0u8, 1] {
        let mut bad = bytes.clone();
        bad[0] = n;
        assert!(decode(&bad).unwrap_err().contains("corrupt"), "n = {n}");
    }

    let hold = |sum: f64, discount: f64| {
        let bytes =
            bincode::serde::encode_to_vec((sum, discount, 1u32), bincode::config::standard())
                .unwrap();
        bincode::serde::decode_from_slice::<HoldReturn, _>(&bytes, bincode::config::standard())
            .map(|(h, _)| h)
    };
    assert!(hold(0.5, 0.9).is_ok());
    for (sum, discount) in [
        (f64::NAN, 0.9),
        (f64::INFINITY, 0.9),
        (0.5, 1.5),
        (0.5, f64::NAN),
    ] {
        assert!(hold(sum, discount).is_err(), "{sum} {discount}");
    }
}

#[test]
fn a_learner_whose_statistics_overflowed_is_not_saved_unreadable() {
    let mut learner = Learner::new(small(Algorithm::QLearning)).unwrap();
    let x = Activation::crisp(0);
    for _ in 0..3 {
        let t = Transition::new(x.clone(), Action::Crisp(0), 1e200, x.clone(), true);
        learner.learn(&t).unwrap();
    }
    assert!(learner.stats().td_error.variance().is_infinite());
    assert!(matches!(
        rl::persist::to_bytes(&learner),
        Err(RlError::Encode(_))
    ));
}

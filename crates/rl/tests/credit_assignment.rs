//! Semi-Markov transitions, n-step returns, Watkins's Q(lambda) and potential-based shaping.

use proptest::prelude::*;
use rand::SeedableRng;
use rand::rngs::Xoshiro256PlusPlus;
use rl::{
    Action, Activation, Algorithm, Exploration, HoldReturn, Learner, LearnerConfig, NStepBuffer,
    QTable, RlError, Schedule, Traces, Transition, discount_over, discounted_sum,
    potential_shaping, q_learning_update,
};

fn config(states: usize, actions: usize, traces: Traces) -> LearnerConfig {
    LearnerConfig {
        states,
        actions,
        algorithm: Algorithm::QLearning,
        exploration: Exploration::Greedy,
        alpha: Schedule::constant(1.0),
        gamma: Schedule::constant(0.5),
        initial_q: 0.0,
        traces,
        seed: 3,
    }
}

fn crisp(state: usize, action: usize, reward: f64, next: usize, terminal: bool) -> Transition {
    Transition::new(
        Activation::crisp(state),
        Action::Crisp(action),
        reward,
        Activation::crisp(next),
        terminal,
    )
}

#[test]
fn a_hold_discounts_each_step_and_reports_gamma_to_the_k() {
    let mut hold = HoldReturn::new();
    for r in [1.0, 2.0, 3.0] {
        hold.push(r, 0.5).unwrap();
    }
    assert_eq!(hold.reward(), 1.0 + 0.5 * 2.0 + 0.25 * 3.0);
    assert_eq!(hold.steps(), 3);
    assert_eq!(hold.bootstrap_discount(), 0.125);
    assert_eq!(
        discounted_sum(&[1.0, 2.0, 3.0], 0.5).unwrap(),
        hold.reward()
    );
    assert!(matches!(
        hold.push(f64::NAN, 0.5),
        Err(RlError::InvalidParameter { .. })
    ));
    assert!(hold.push(1.0, 1.5).is_err());
    assert_eq!(hold.steps(), 3, "a rejected push changes nothing");
}

#[test]
fn a_semi_markov_transition_bootstraps_with_gamma_to_the_duration() {
    let mut learner = Learner::new(config(3, 2, Traces::None)).unwrap();
    learner.q_table_mut().set(2, 1, 4.0).unwrap();
    let t = crisp(0, 0, 1.0, 2, false).with_duration(3);
    learner.learn(&t).unwrap();
    // alpha 1: Q(0, 0) = r + 0.5^3 * max Q(2, .) = 1 + 0.125 * 4.
    assert_eq!(learner.q_table().get(0, 0).unwrap(), 1.5);
    assert!(learner.learn(&t.clone().with_duration(0)).is_err());
    assert_eq!(discount_over(0.5, 3).unwrap(), 0.125);
}

#[test]
fn a_one_step_transition_is_plain_q_learning_bit_for_bit() {
    let mut learner = Learner::new(config(3, 2, Traces::None)).unwrap();
    let mut table = QTable::new(3, 2).unwrap();
    learner.q_table_mut().set(1, 0, 0.3).unwrap();
    table.set(1, 0, 0.3).unwrap();
    learner.learn(&crisp(0, 1, 0.7, 1, false)).unwrap();
    q_learning_update(&mut table, 0, 1, 0.7, Some(1), 1.0, 0.5).unwrap();
    assert_eq!(
        learner.q_table().get(0, 1).unwrap().to_bits(),
        table.get(0, 1).unwrap().to_bits()
    );
}

#[test]
fn n_step_returns_chain_the_hold_rewards_and_durations() {
    let mut buffer = NStepBuffer::new(2).unwrap();
    let (s0, s1, s2) = (
        Activation::crisp(0),
        Activation::crisp(1),
        Activation::crisp(2),
    );
    let first = buffer
        .push(s0.clone(), Action::Crisp(0), 1.0, 1, &s1, 0.5)
        .unwrap();
    assert!(first.is_none());
    let t = buffer
        .push(s1.clone(), Action::Crisp(1), 2.0, 2, &s2, 0.5)
        .unwrap()
        .expect("two decisions make a 2-step return");
    assert_eq!(t.state, s0);
    assert_eq!(t.reward, 1.0 + 0.5 * 2.0);
    assert_eq!(t.duration, 3);
    assert_eq!(t.next_state, s2);
    assert!(!t.terminal);
    let rest = buffer.flush(&s2, true, 0.5).unwrap();
    assert_eq!(rest.len(), 1);
    assert_eq!(
        (rest[0].reward, rest[0].duration, rest[0].terminal),
        (2.0, 2, true)
    );
    assert!(buffer.is_empty());
    assert!(NStepBuffer::new(0).is_err());
    assert!(buffer.push(s0, Action::Crisp(0), 1.0, 0, &s1, 0.5).is_err());
}

#[test]
fn one_step_buffer_passes_transitions_through() {
    let mut buffer = NStepBuffer::new(1).unwrap();
    let t = buffer
        .push(
            Activation::crisp(4),
            Action::Crisp(1),
            0.25,
            5,
            &Activation::crisp(7),
            0.9,
        )
        .unwrap()
        .unwrap();
    assert_eq!(t, crisp(4, 1, 0.25, 7, false).with_duration(5));
}

/// A corridor 0 -> 1 -> 2 -> 3 (terminal, reward 1 on arrival); action 0 moves right.
fn corridor_episode(learner: &mut Learner) {
    for s in 0..3 {
        let goal = s == 2;
        let reward = if goal { 1.0 } else { 0.0 };
        learner.learn(&crisp(s, 0, reward, s + 1, goal)).unwrap();
    }
    learner.end_episode();
}

#[test]
fn watkins_traces_carry_a_late_reward_back_in_one_episode() {
    let mut one_step = Learner::new(config(4, 2, Traces::None)).unwrap();
    corridor_episode(&mut one_step);
    assert_eq!(one_step.q_table().get(0, 0).unwrap(), 0.0);
    let mut traced = Learner::new(config(4, 2, Traces::Watkins { lambda: 1.0 })).unwrap();
    corridor_episode(&mut traced);
    // delta at the goal is 1; the traces of states 1 and 0 are gamma = 0.5 and gamma^2 = 0.25.
    assert_eq!(traced.q_table().get(2, 0).unwrap(), 1.0);
    assert_eq!(traced.q_table().get(1, 0).unwrap(), 0.5);
    assert_eq!(traced.q_table().get(0, 0).unwrap(), 0.25);
    // Only the visited entries count visits; traces end with the episode.
    assert_eq!(traced.q_table().total_visits(), 3);
    assert_eq!(traced.traces().count(), 0);
}

#[test]
fn lambda_zero_is_one_step_q_learning() {
    let mut one_step = Learner::new(config(4, 2, Traces::None)).unwrap();
    let mut traced = Learner::new(config(4, 2, Traces::Watkins { lambda: 0.0 })).unwrap();
    for _ in 0..5 {
        corridor_episode(&mut one_step);
        corridor_episode(&mut traced);
    }
    assert_eq!(one_step.q_table(), traced.q_table());
}

#[test]
fn an_exploratory_action_cuts_the_traces() {
    let mut cfg = config(4, 2, Traces::Watkins { lambda: 0.9 });
    cfg.exploration = Exploration::EpsilonGreedy {
        epsilon: Schedule::constant(1.0),
    };
    let mut learner = Learner::new(cfg).unwrap();
    learner.q_table_mut().set(1, 0, 1.0).unwrap(); // greedy in state 1 is action 0
    learner.learn(&crisp(0, 0, 0.0, 1, false)).unwrap();
    assert_eq!(learner.traces().count(), 1);
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(5);
    loop {
        let action = learner.act(&Activation::crisp(1), &mut rng).unwrap();
        if action == Action::Crisp(1) {
            break;
        }
        assert_eq!(learner.traces().count(), 1, "a greedy action keeps them");
    }
    assert_eq!(learner.traces().count(), 0);
}

#[test]
fn traces_are_validated() {
    let bad_lambda = config(4, 2, Traces::Watkins { lambda: 1.5 });
    assert!(matches!(
        Learner::new(bad_lambda),
        Err(RlError::InvalidParameter { name: "lambda", .. })
    ));
    let mut fuzzy = config(4, 2, Traces::Watkins { lambda: 0.5 });
    fuzzy.algorithm = Algorithm::FuzzyQ;
    assert!(matches!(
        Learner::new(fuzzy),
        Err(RlError::InvalidParameter { name: "traces", .. })
    ));
}

#[test]
fn shaping_is_zero_at_a_constant_potential_only_without_discount() {
    assert_eq!(potential_shaping(1.0, 2.0, 2.0, false).unwrap(), 0.0);
    // With gamma < 1 standing still in a positive potential costs (1 - gamma) Phi per step.
    assert_eq!(potential_shaping(0.5, 2.0, 2.0, false).unwrap(), -1.0);
    assert_eq!(potential_shaping(0.5, 2.0, 8.0, true).unwrap(), -2.0);
    assert!(potential_shaping(0.5, f64::NAN, 0.0, false).is_err());
    assert!(potential_shaping(1.1, 0.0, 0.0, false).is_err());
}

proptest! {
    /// The discounted sum of gamma Phi(s') - Phi(s) telescopes to gamma^T Phi(s_T) - Phi(s_0), whatever
    /// the potentials: no trajectory can farm it.
    #[test]
    fn shaping_telescopes(
        (potentials, gamma) in (prop::collection::vec(-10.0f64..10.0, 2..40), 0.0f64..1.0)
    ) {
        let shaped: Vec<f64> = potentials
            .windows(2)
            .map(|w| potential_shaping(gamma, w[0], w[1], false).unwrap())
            .collect();
        let total = discounted_sum(&shaped, gamma).unwrap();
        let t = (potentials.len() - 1) as i32;
        let expected = gamma.powi(t) * potentials[potentials.len() - 1] - potentials[0];
        prop_assert!((total - expected).abs() < 1e-9, "{} vs {}", total, expected);
    }

    /// A chain of n-step transitions covers exactly the discounted return of the whole episode.
    #[test]
    fn n_step_returns_sum_the_episode(
        (rewards, n, gamma) in (prop::collection::vec(-10.0f64..10.0, 1..20), 1usize..5, 0.0f64..1.0)
    ) {
        let mut buffer = NStepBuffer::new(n).unwrap();
        let mut out = Vec::new();
        for (i, &r) in rewards.iter().enumerate() {
            let next = Activation::crisp(i + 1);
            if let Some(t) = buffer.push(Activation::crisp(i), Action::Crisp(0), r, 1, &next, gamma).unwrap() {
                out.push(t);
            }
        }
        out.extend(buffer.flush(&Activation::crisp(rewards.len()), true, gamma).unwrap());
        prop_assert_eq!(out.len(), rewards.len());
        let first = &out[0];
        let expected = discounted_sum(&rewards[..n.min(rewards.len())], gamma).unwrap();
        prop_assert!((first.reward - expected).abs() < 1e-9);
        prop_assert_eq!(first.duration as usize, n.min(rewards.len()));
    }
}

//! Known answers: learning on a small deterministic MDP reaches the value-iteration values.

mod common;

use common::{GAMMA, LEN, chain_q_star, chain_step, chain_v_star};
use rand::rngs::Xoshiro256PlusPlus;
use rand::{RngExt, SeedableRng};
use rl::{
    Action, Activation, Algorithm, Exploration, Learner, LearnerConfig, Schedule, Transition,
    VTable, td0_update,
};

const TOLERANCE: f64 = 1e-3;

fn chain_config(algorithm: Algorithm) -> LearnerConfig {
    LearnerConfig {
        states: LEN,
        actions: 2,
        algorithm,
        // Uniformly random behaviour: every (s, a) is tried often; the off-policy rules still learn Q*.
        exploration: Exploration::EpsilonGreedy {
            epsilon: Schedule::constant(1.0),
        },
        alpha: Schedule::constant(0.5),
        gamma: Schedule::constant(GAMMA),
        initial_q: 0.0,
        traces: rl::Traces::None,
        seed: 11,
    }
}

/// Runs `episodes` episodes of at most 30 steps from random start states.
fn train_on_chain(learner: &mut Learner, episodes: usize, seed: u64) {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    for _ in 0..episodes {
        let mut state = rng.random_range(0..LEN);
        for _ in 0..30 {
            let x = Activation::crisp(state);
            let action = learner.act(&x, &mut rng).unwrap();
            let a = action.dominant(&x, 2).unwrap();
            let (next, reward) = chain_step(state, a);
            let terminal = next.is_none();
            let next_state = next.unwrap_or(state);
            let t = Transition::new(x, action, reward, Activation::crisp(next_state), terminal);
            learner.learn(&t).unwrap();
            if terminal {
                break;
            }
            state = next_state;
        }
        learner.end_episode();
    }
}

#[test]
fn value_iteration_reference_is_the_analytic_corridor_value() {
    // Going right from state s takes LEN - s steps: LEN - s - 1 costs then the goal reward.
    let v = chain_v_star();
    for (s, &value) in v.iter().enumerate() {
        let steps = LEN - s;
        let expected: f64 = (0..steps - 1)
            .map(|k| common::STEP_COST * GAMMA.powi(k as i32))
            .sum::<f64>()
            + GAMMA.powi(steps as i32 - 1);
        assert!(
            (value - expected).abs() < 1e-12,
            "state {s}: {value} vs {expected}"
        );
    }
}

#[test]
fn q_learning_reaches_value_iteration_q_star() {
    let mut learner = Learner::new(chain_config(Algorithm::QLearning)).unwrap();
    train_on_chain(&mut learner, 3000, 1);
    let q_star = chain_q_star();
    for (s, row) in q_star.iter().enumerate() {
        for (a, &expected) in row.iter().enumerate() {
            let learned = learner.q_table().get(s, a).unwrap();
            assert!(
                (learned - expected).abs() < TOLERANCE,
                "Q({s},{a}) = {learned}, value iteration {expected}"
            );
        }
        assert_eq!(
            learner.greedy_action(&Activation::crisp(s)).unwrap(),
            1,
            "right is optimal everywhere"
        );
    }
}

#[test]
fn q_learning_with_visit_power_alpha_reaches_q_star() {
    let mut config = chain_config(Algorithm::QLearning);
    // 1 / (1 + n)^0.6 by visit count: the Robbins-Monro schedule.
    config.alpha = Schedule::VisitPower {
        initial: 1.0,
        exponent: 0.6,
        floor: 0.0,
    };
    let mut learner = Learner::new(config).unwrap();
    train_on_chain(&mut learner, 6000, 2);
    for (s, row) in chain_q_star().iter().enumerate() {
        for (a, &expected) in row.iter().enumerate() {
            let learned = learner.q_table().get(s, a).unwrap();
            assert!(
                (learned - expected).abs() < TOLERANCE,
                "Q({s},{a}) = {learned} vs {expected}"
            );
        }
    }
}

#[test]
fn double_q_learning_reaches_q_star_in_both_tables() {
    let mut learner = Learner::new(chain_config(Algorithm::DoubleQ)).unwrap();
    train_on_chain(&mut learner, 6000, 3);
    let b = learner.q_table_b().expect("double Q keeps a second table");
    for (s, row) in chain_q_star().iter().enumerate() {
        for (a, &expected) in row.iter().enumerate() {
            for (name, table) in [("A", learner.q_table()), ("B", b)] {
                let learned = table.get(s, a).unwrap();
                assert!(
                    (learned - expected).abs() < TOLERANCE,
                    "{name}({s},{a}) = {learned} vs {expected}"
                );
            }
        }
    }
}

#[test]
fn td0_reaches_value_iteration_v_star_under_the_optimal_policy() {
    let mut v = VTable::new(LEN).unwrap();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(4);
    for _ in 0..2000 {
        let mut state = rng.random_range(0..LEN);
        loop {
            let (next, reward) = chain_step(state, 1);
            let next_activation = next.map(Activation::crisp);
            td0_update(
                &mut v,
                &Activation::crisp(state),
                reward,
                next_activation.as_ref(),
                0.3,
                GAMMA,
            )
            .unwrap();
            match next {
                Some(n) => state = n,
                None => break,
            }
        }
    }
    for (s, &expected) in chain_v_star().iter().enumerate() {
        let learned = v.get(s).unwrap();
        assert!(
            (learned - expected).abs() < TOLERANCE,
            "V({s}) = {learned} vs {expected}"
        );
    }
}

/// Runs a crisp Q-learner and a fuzzy-Q learner on one-hot activations side by side.
#[test]
fn fuzzy_q_with_one_hot_activations_equals_q_learning_step_for_step() {
    let config = |algorithm| LearnerConfig {
        exploration: Exploration::Boltzmann {
            temperature: Schedule::ExponentialDecay {
                initial: 1.0,
                decay: 0.99,
                floor: 0.05,
                clock: rl::Clock::Episode,
            },
        },
        alpha: Schedule::VisitPower {
            initial: 0.8,
            exponent: 0.7,
            floor: 0.02,
        },
        gamma: Schedule::LinearRamp {
            initial: 0.5,
            target: 0.9,
            duration: 100.0,
            clock: rl::Clock::Episode,
        },
        ..chain_config(algorithm)
    };
    let mut crisp = Learner::new(config(Algorithm::QLearning)).unwrap();
    let mut fuzzy = Learner::new(config(Algorithm::FuzzyQ)).unwrap();
    let mut rng_crisp = Xoshiro256PlusPlus::seed_from_u64(5);
    let mut rng_fuzzy = rng_crisp.clone();
    let one_hot = |s: usize| Activation::fuzzy(vec![(s, 1.0)]).unwrap();
    let mut state = 0;
    for step in 0..20_000 {
        let crisp_action = crisp
            .act(&Activation::crisp(state), &mut rng_crisp)
            .unwrap();
        let fuzzy_action = fuzzy.act(&one_hot(state), &mut rng_fuzzy).unwrap();
        let Action::Crisp(a) = crisp_action else {
            panic!("crisp learner returned {crisp_action:?}")
        };
        assert_eq!(fuzzy_action, Action::Local(vec![a]), "step {step}");
        let (next, reward) = chain_step(state, a);
        let terminal = next.is_none();
        let next_state = next.unwrap_or(0);
        let crisp_t = Transition::new(
            Activation::crisp(state),
            crisp_action,
            reward,
            Activation::crisp(next_state),
            terminal,
        );
        let fuzzy_t = Transition::new(
            one_hot(state),
            fuzzy_action,
            reward,
            one_hot(next_state),
            terminal,
        );
        let d_crisp = crisp.learn(&crisp_t).unwrap();
        let d_fuzzy = fuzzy.learn(&fuzzy_t).unwrap();
        assert_eq!(
            d_crisp.to_bits(),
            d_fuzzy.to_bits(),
            "TD error at step {step}"
        );
        let bits = |l: &Learner| {
            l.q_table()
                .values()
                .iter()
                .map(|v| v.to_bits())
                .collect::<Vec<_>>()
        };
        assert_eq!(bits(&crisp), bits(&fuzzy), "tables at step {step}");
        assert_eq!(
            crisp.q_table().visit_counts(),
            fuzzy.q_table().visit_counts()
        );
        if terminal || step % 40 == 39 {
            crisp.end_episode();
            fuzzy.end_episode();
            state = 0;
        } else {
            state = next_state;
        }
    }
    assert!(crisp.stats().episodes > 100, "schedules were exercised");
}

/// The paper's crisp variant: a Q-learner fed fuzzy activations learns on the most-activated state,
/// exactly as a crisp learner fed that state.
#[test]
fn q_learning_on_fuzzy_activations_uses_the_most_activated_state() {
    let config = chain_config(Algorithm::QLearning);
    let mut crisp = Learner::new(config).unwrap();
    let mut paper = Learner::new(config).unwrap();
    let mut rng_crisp = Xoshiro256PlusPlus::seed_from_u64(6);
    let mut rng_paper = rng_crisp.clone();
    let mut noise = Xoshiro256PlusPlus::seed_from_u64(7);
    // The true state dominates; a neighbour gets the rest.
    let mut blur = |s: usize| {
        let w = noise.random_range(0.55..1.0);
        let neighbour = (s + 1) % LEN;
        Activation::fuzzy(vec![(neighbour, 1.0 - w), (s, w)]).unwrap()
    };
    let mut state = 0;
    for step in 0..5000 {
        let crisp_action = crisp
            .act(&Activation::crisp(state), &mut rng_crisp)
            .unwrap();
        let x = blur(state);
        let paper_action = paper.act(&x, &mut rng_paper).unwrap();
        assert_eq!(crisp_action, paper_action, "step {step}");
        let a = crisp_action.dominant(&x, 2).unwrap();
        let (next, reward) = chain_step(state, a);
        let next_state = next.unwrap_or(0);
        let terminal = next.is_none();
        crisp
            .learn(&Transition::new(
                Activation::crisp(state),
                crisp_action,
                reward,
                Activation::crisp(next_state),
                terminal,
            ))
            .unwrap();
        paper
            .learn(&Transition::new(
                x,
                paper_action,
                reward,
                blur(next_state),
                terminal,
            ))
            .unwrap();
        state = if terminal { 0 } else { next_state };
    }
    assert_eq!(crisp.q_table(), paper.q_table());
    assert!(crisp.q_table().total_visits() == 5000);
}

/// A 3 x 3 gridworld: actions up, right, down, left; walls bounce back; reaching the corner cell 8
/// ends the episode with reward 1; every other step costs 0.02; cell 4 (the centre) is a puddle that
/// costs 0.5 to step into.
mod grid {
    pub const CELLS: usize = 9;
    pub const GOAL: usize = 8;

    pub fn step(cell: usize, action: usize) -> (Option<usize>, f64) {
        let (row, col) = (cell / 3, cell % 3);
        let (row, col) = match action {
            0 => (row.saturating_sub(1), col),
            1 => (row, (col + 1).min(2)),
            2 => ((row + 1).min(2), col),
            _ => (row, col.saturating_sub(1)),
        };
        let next = row * 3 + col;
        match next {
            GOAL => (None, 1.0),
            4 => (Some(next), -0.5),
            _ => (Some(next), -0.02),
        }
    }

    pub fn q_star(gamma: f64) -> Vec<[f64; 4]> {
        let mut q = vec![[0.0_f64; 4]; CELLS];
        for _ in 0..10_000 {
            let previous = q.clone();
            for (cell, row) in q.iter_mut().enumerate().filter(|(c, _)| *c != GOAL) {
                for (a, entry) in row.iter_mut().enumerate() {
                    let (next, reward) = step(cell, a);
                    let future = next.map_or(0.0, |n| {
                        previous[n].iter().copied().fold(f64::MIN, f64::max)
                    });
                    *entry = reward + gamma * future;
                }
            }
            if q == previous {
                break;
            }
        }
        q
    }
}

#[test]
fn q_learning_and_td0_reach_value_iteration_on_a_gridworld() {
    let config = LearnerConfig {
        states: grid::CELLS,
        actions: 4,
        ..chain_config(Algorithm::QLearning)
    };
    let mut learner = Learner::new(config).unwrap();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(9);
    for _ in 0..4000 {
        let mut cell = rng.random_range(0..grid::GOAL);
        for _ in 0..40 {
            let x = Activation::crisp(cell);
            let action = learner.act(&x, &mut rng).unwrap();
            let (next, reward) = grid::step(cell, action.dominant(&x, 4).unwrap());
            let next_cell = next.unwrap_or(grid::GOAL);
            let t = Transition::new(
                x,
                action,
                reward,
                Activation::crisp(next_cell),
                next.is_none(),
            );
            learner.learn(&t).unwrap();
            match next {
                Some(n) => cell = n,
                None => break,
            }
        }
        learner.end_episode();
    }
    let q_star = grid::q_star(GAMMA);
    for (cell, row) in q_star.iter().enumerate().filter(|(c, _)| *c != grid::GOAL) {
        for (a, &expected) in row.iter().enumerate() {
            let learned = learner.q_table().get(cell, a).unwrap();
            assert!(
                (learned - expected).abs() < TOLERANCE,
                "Q({cell},{a}) = {learned} vs {expected}"
            );
        }
    }
    // The optimal route avoids the puddle: from cell 0 go right or down, never into the centre.
    let greedy: Vec<usize> = (0..grid::GOAL)
        .map(|c| learner.q_table().greedy(c).unwrap())
        .collect();
    let mut cell = 0;
    for steps in 1.. {
        assert!(steps <= 4, "greedy path from cell 0 is longer than 4 steps");
        match grid::step(cell, greedy[cell]) {
            (Some(next), _) => {
                assert_ne!(next, 4, "greedy path crosses the puddle");
                cell = next;
            }
            (None, _) => break,
        }
    }

    // TD(0) along the greedy policy of Q* reaches V* = max_a Q*.
    let policy: Vec<usize> = q_star.iter().map(|row| rl::greedy_index(row)).collect();
    let mut v = VTable::new(grid::CELLS).unwrap();
    for start in (0..3000).map(|k| k % grid::GOAL) {
        let mut cell = start;
        loop {
            let (next, reward) = grid::step(cell, policy[cell]);
            let next_activation = next.map(Activation::crisp);
            td0_update(
                &mut v,
                &Activation::crisp(cell),
                reward,
                next_activation.as_ref(),
                0.3,
                GAMMA,
            )
            .unwrap();
            match next {
                Some(n) => cell = n,
                None => break,
            }
        }
    }
    for (cell, row) in q_star.iter().enumerate().filter(|(c, _)| *c != grid::GOAL) {
        let expected = row.iter().copied().fold(f64::MIN, f64::max);
        let learned = v.get(cell).unwrap();
        assert!(
            (learned - expected).abs() < TOLERANCE,
            "V({cell}) = {learned} vs {expected}"
        );
    }
}

//! Known result: cliff walking (Sutton & Barto, *Reinforcement Learning: An Introduction*, 2nd ed.,
//! Example 6.6 and Figure 6.4).
//!
//! With epsilon-greedy exploration at a constant epsilon 0.1, alpha 0.5 and gamma 1, off-policy
//! Q-learning learns the values of the greedy policy, whose best path runs along the cliff edge; the
//! exploration it keeps doing there sends it over the edge now and then. On-policy SARSA learns the
//! values of the exploring policy itself, so it prices those falls in and prefers a route away from the
//! edge, which earns it more while it explores.
//!
//! The greedy path is read from the mean of the tables over the second half of training (Polyak-Ruppert
//! averaging), not from the last table. A constant alpha of 0.5 never lets SARSA's table settle: each
//! update moves an entry halfway to a target that depends on the next random action, and on the safe
//! route neighbouring actions differ by about one step's cost. The last table alone points into a wall
//! or back and forth somewhere on that route for about a quarter of the seeds (seen over 100 seeds); the
//! mean of the iterates estimates what they fluctuate around, and its greedy path reaches the goal for
//! 99 of those 100 seeds. Q-learning's path is the same either way.

use rand::SeedableRng;
use rand::rngs::Xoshiro256PlusPlus;
use rl::{
    Activation, Algorithm, CliffWalking as Cliff, Exploration, GridStep, Learner, LearnerConfig,
    QTable, Schedule, Traces, Transition,
};

const STATES: usize = Cliff::STATES;
const ACTIONS: usize = Cliff::ACTIONS;
const START: usize = Cliff::START;
const GOAL: usize = Cliff::GOAL;
const OPTIMAL_STEPS: usize = Cliff::OPTIMAL_STEPS;

const EPISODES: usize = 1000;
/// The online returns compared are the mean over this many final episodes.
const LAST: usize = 100;
const SEEDS: [u64; 8] = [1, 2, 3, 4, 5, 6, 7, 8];

fn learner(algorithm: Algorithm, seed: u64) -> Learner {
    Learner::new(LearnerConfig {
        states: STATES,
        actions: ACTIONS,
        algorithm,
        exploration: Exploration::EpsilonGreedy {
            epsilon: Schedule::constant(0.1),
        },
        alpha: Schedule::constant(0.5),
        gamma: Schedule::constant(1.0),
        initial_q: 0.0,
        traces: Traces::None,
        seed,
    })
    .unwrap()
}

/// What a training run leaves: each episode's online (exploring) return, and the mean table over the
/// second half of the episodes.
struct Run {
    returns: Vec<f64>,
    mean_table: QTable,
}

fn train(algorithm: Algorithm, seed: u64) -> Run {
    let mut learner = learner(algorithm, seed);
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let mut returns = Vec::with_capacity(EPISODES);
    let mut sum = vec![0.0; STATES * ACTIONS];
    for episode in 0..EPISODES {
        let mut state = START;
        let mut action = learner.act(&Activation::crisp(state), &mut rng).unwrap();
        loop {
            let x = Activation::crisp(state);
            let GridStep {
                next,
                reward,
                terminal,
            } = Cliff::step(state, action.dominant(&x, ACTIONS).unwrap()).unwrap();
            let x_next = Activation::crisp(next);
            let mut t = Transition::new(x, action, reward, x_next.clone(), terminal);
            // SARSA bootstraps on the action it will really take next, so that action is chosen first
            // (Q-learning ignores it and bootstraps on the best one).
            let next_action = if terminal {
                None
            } else {
                Some(learner.act(&x_next, &mut rng).unwrap())
            };
            if algorithm == Algorithm::Sarsa
                && let Some(a) = &next_action
            {
                t = t.with_next_action(a.clone());
            }
            learner.learn(&t).unwrap();
            match next_action {
                Some(a) => (state, action) = (next, a),
                None => break,
            }
        }
        learner.end_episode();
        returns.push(learner.stats().last_episode_return);
        if episode >= EPISODES / 2 {
            for (s, v) in sum.iter_mut().zip(learner.q_table().values()) {
                *s += v;
            }
        }
    }
    let count = (EPISODES - EPISODES / 2) as f64;
    let mut mean_table = QTable::new(STATES, ACTIONS).unwrap();
    for (i, total) in sum.iter().enumerate() {
        mean_table
            .set(i / ACTIONS, i % ACTIONS, total / count)
            .unwrap();
    }
    Run {
        returns,
        mean_table,
    }
}

/// Steps of the greedy path from the start to the goal; `None` if it falls off the cliff or loops.
fn greedy_steps(table: &QTable) -> Option<usize> {
    let mut state = START;
    for steps in 1..=STATES {
        let GridStep {
            next,
            reward,
            terminal,
        } = Cliff::step(state, table.greedy(state).unwrap()).unwrap();
        if reward < -1.0 {
            return None;
        }
        if terminal {
            assert_eq!(next, GOAL);
            return Some(steps);
        }
        state = next;
    }
    None
}

fn mean_of_last(returns: &[f64]) -> f64 {
    returns[returns.len() - LAST..].iter().sum::<f64>() / LAST as f64
}

#[test]
fn q_learning_walks_the_edge_and_sarsa_takes_the_safe_road() {
    let (mut q_total, mut sarsa_total) = (0.0, 0.0);
    for seed in SEEDS {
        let q = train(Algorithm::QLearning, seed);
        let sarsa = train(Algorithm::Sarsa, seed);
        let (q_steps, sarsa_steps) = (greedy_steps(&q.mean_table), greedy_steps(&sarsa.mean_table));
        let (q_mean, sarsa_mean) = (mean_of_last(&q.returns), mean_of_last(&sarsa.returns));
        println!(
            "seed {seed}: Q-learning {q_steps:?} steps, {q_mean:.1} per episode; \
             SARSA {sarsa_steps:?} steps, {sarsa_mean:.1} per episode"
        );
        assert_eq!(
            q_steps,
            Some(OPTIMAL_STEPS),
            "seed {seed}: Q-learning's greedy path"
        );
        let sarsa_steps = sarsa_steps.unwrap_or_else(|| panic!("seed {seed}: SARSA never arrives"));
        assert!(
            sarsa_steps > OPTIMAL_STEPS,
            "seed {seed}: SARSA's path has {sarsa_steps} steps"
        );
        q_total += q_mean;
        sarsa_total += sarsa_mean;
    }
    // Compared over all seeds: one seed's last 100 episodes can hold a long unlucky wander (it happens to
    // SARSA for about 3 seeds in 100), while the gap between the means is about 25 per episode.
    let (q_mean, sarsa_mean) = (
        q_total / SEEDS.len() as f64,
        sarsa_total / SEEDS.len() as f64,
    );
    println!(
        "over {} seeds: Q-learning {q_mean:.1}, SARSA {sarsa_mean:.1} per episode",
        SEEDS.len()
    );
    assert!(
        sarsa_mean > q_mean + 10.0,
        "SARSA {sarsa_mean} per episode, Q-learning {q_mean}"
    );
}

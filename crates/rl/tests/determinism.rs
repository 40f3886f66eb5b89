//! Determinism: the same seeds give bit-identical learners after 100 000 steps.

use rand::rngs::Xoshiro256PlusPlus;
use rand::{RngExt, SeedableRng};
use rl::{
    Action, Activation, Algorithm, Clock, Exploration, Learner, LearnerConfig, Schedule, Transition,
};

const STATES: usize = 40;
const ACTIONS: usize = 5;
const STEPS: usize = 100_000;

fn config(algorithm: Algorithm, exploration: Exploration) -> LearnerConfig {
    LearnerConfig {
        states: STATES,
        actions: ACTIONS,
        algorithm,
        exploration,
        alpha: Schedule::VisitPower {
            initial: 0.9,
            exponent: 0.7,
            floor: 0.01,
        },
        gamma: Schedule::ExponentialApproach {
            initial: 0.5,
            target: 0.95,
            rate: 0.01,
            clock: Clock::Episode,
        },
        initial_q: 0.1,
        traces: rl::Traces::None,
        seed: 99,
    }
}

/// A random fuzzy activation of 1 to 4 neighbouring states, or a crisp one for crisp learners.
fn observe(rng: &mut Xoshiro256PlusPlus, fuzzy: bool) -> Activation {
    let centre = rng.random_range(0..STATES);
    if !fuzzy {
        return Activation::crisp(centre);
    }
    let n = rng.random_range(1..=4usize);
    let pairs = (0..n)
        .map(|k| ((centre + k) % STATES, rng.random::<f64>() + 1e-3))
        .collect();
    Activation::fuzzy_normalised(pairs).unwrap()
}

/// Runs `STEPS` steps of a random environment whose reward depends on the state and action.
fn run(algorithm: Algorithm, exploration: Exploration, seed: u64) -> Learner {
    let mut learner = Learner::new(config(algorithm, exploration)).unwrap();
    let mut agent_rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let mut env_rng = Xoshiro256PlusPlus::seed_from_u64(seed ^ 0x5eed);
    let fuzzy = algorithm == Algorithm::FuzzyQ;
    let mut state = observe(&mut env_rng, fuzzy);
    let mut action = learner.act(&state, &mut agent_rng).unwrap();
    for step in 0..STEPS {
        let executed = action.dominant(&state, ACTIONS).unwrap();
        let reward = ((state.most_activated() * 7 + executed * 3) % 11) as f64 / 10.0 - 0.5
            + 0.1 * env_rng.random::<f64>();
        let next = observe(&mut env_rng, fuzzy);
        let terminal = env_rng.random::<f64>() < 0.01;
        let next_action = learner.act(&next, &mut agent_rng).unwrap();
        let transition = Transition::new(state, action, reward, next.clone(), terminal)
            .with_next_action(next_action.clone());
        learner.learn(&transition).unwrap();
        if terminal || step % 200 == 199 {
            learner.end_episode();
        }
        state = next;
        action = next_action;
    }
    learner
}

fn fingerprint(learner: &Learner) -> (Vec<u64>, Vec<u64>, Option<Vec<u64>>) {
    let bits = |values: &[f64]| values.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
    (
        bits(learner.q_table().values()),
        learner.q_table().visit_counts().to_vec(),
        learner.q_table_b().map(|b| bits(b.values())),
    )
}

#[test]
fn same_seed_gives_bit_identical_tables_for_every_algorithm() {
    let boltzmann = Exploration::Boltzmann {
        temperature: Schedule::ExponentialDecay {
            initial: 1.0,
            decay: 0.99,
            floor: 0.05,
            clock: Clock::Episode,
        },
    };
    let epsilon = Exploration::EpsilonGreedy {
        epsilon: Schedule::LinearDecay {
            initial: 0.5,
            slope: 1e-5,
            floor: 0.05,
            clock: Clock::Step,
        },
    };
    for algorithm in [
        Algorithm::QLearning,
        Algorithm::Sarsa,
        Algorithm::ExpectedSarsa,
        Algorithm::DoubleQ,
        Algorithm::FuzzyQ,
    ] {
        for exploration in [boltzmann, epsilon] {
            let a = run(algorithm, exploration, 1);
            let b = run(algorithm, exploration, 1);
            assert_eq!(
                fingerprint(&a),
                fingerprint(&b),
                "{algorithm:?} {exploration:?}"
            );
            assert_eq!(a.stats(), b.stats());
            assert_eq!(a.stats().steps, STEPS as u64);
            // A different seed explores differently: the comparison above can fail.
            let c = run(algorithm, exploration, 2);
            assert_ne!(fingerprint(&a).0, fingerprint(&c).0, "{algorithm:?}");
        }
    }
}

#[test]
fn fuzzy_actions_are_local_and_crisp_actions_single() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(3);
    let x = Activation::fuzzy(vec![(1, 0.5), (2, 0.25), (3, 0.25)]).unwrap();
    let mut fuzzy = Learner::new(config(Algorithm::FuzzyQ, Exploration::Greedy)).unwrap();
    assert!(matches!(fuzzy.act(&x, &mut rng).unwrap(), Action::Local(u) if u.len() == 3));
    let mut crisp = Learner::new(config(Algorithm::QLearning, Exploration::Greedy)).unwrap();
    assert_eq!(crisp.act(&x, &mut rng).unwrap(), Action::Crisp(0));
}

//! Hot paths: one Q-learning update, one Boltzmann choice over 5 actions, one fuzzy-Q update over 64
//! active states, and a learner's act + learn step on the paper's 5184 x 5 table.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use rand::rngs::Xoshiro256PlusPlus;
use rand::{RngExt, SeedableRng};
use rl::{
    Activation, Algorithm, Learner, LearnerConfig, QTable, Transition, fuzzy_q_update,
    q_learning_update, select_boltzmann,
};

const STATES: usize = 5184;
const ACTIONS: usize = 5;

fn random_table(rng: &mut Xoshiro256PlusPlus) -> QTable {
    let mut q = QTable::new(STATES, ACTIONS).unwrap();
    for s in 0..STATES {
        for a in 0..ACTIONS {
            q.set(s, a, rng.random::<f64>()).unwrap();
        }
    }
    q
}

/// A fuzzy activation over 64 states spread through the table.
fn activation_64(offset: usize) -> Activation {
    let pairs = (0..64)
        .map(|k| ((offset + k * 81) % STATES, 1.0 + (k % 7) as f64))
        .collect();
    Activation::fuzzy_normalised(pairs).unwrap()
}

fn q_update(c: &mut Criterion) {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(1);
    let mut q = random_table(&mut rng);
    let indices: Vec<(usize, usize, usize)> = (0..1024)
        .map(|_| {
            (
                rng.random_range(0..STATES),
                rng.random_range(0..ACTIONS),
                rng.random_range(0..STATES),
            )
        })
        .collect();
    let mut k = 0;
    c.bench_function("q_learning_update (5184 x 5)", |b| {
        b.iter(|| {
            let (s, a, s2) = indices[k & 1023];
            k += 1;
            black_box(q_learning_update(&mut q, s, a, black_box(0.5), Some(s2), 0.1, 0.9).unwrap())
        })
    });
}

fn boltzmann(c: &mut Criterion) {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(2);
    let values = [0.3, -1.2, 0.8, 0.75, 0.1];
    c.bench_function("select_boltzmann (5 actions)", |b| {
        b.iter(|| select_boltzmann(black_box(&values), black_box(0.5), &mut rng).unwrap())
    });
}

fn fuzzy_update(c: &mut Criterion) {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(3);
    let mut q = random_table(&mut rng);
    let x = activation_64(0);
    let x2 = activation_64(40);
    let local: Vec<usize> = (0..64).map(|k| k % ACTIONS).collect();
    c.bench_function("fuzzy_q_update (64 active states)", |b| {
        b.iter(|| {
            black_box(
                fuzzy_q_update(&mut q, &x, &local, black_box(0.5), Some(&x2), 0.01, 0.9).unwrap(),
            )
        })
    });
}

fn learner_step(c: &mut Criterion) {
    for algorithm in [Algorithm::QLearning, Algorithm::FuzzyQ] {
        let config = LearnerConfig {
            algorithm,
            ..LearnerConfig::default()
        };
        let mut learner = Learner::new(config).unwrap();
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(4);
        let states: Vec<Activation> = (0..64)
            .map(|k| {
                let pairs = (0..8)
                    .map(|j| ((k * 97 + j * 13) % STATES, 1.0 + j as f64))
                    .collect();
                Activation::fuzzy_normalised(pairs).unwrap()
            })
            .collect();
        let mut k = 0;
        c.bench_function(
            &format!("learner act + learn, {algorithm:?}, 8 active states"),
            |b| {
                b.iter(|| {
                    let (x, x2) = (&states[k & 63], &states[(k + 1) & 63]);
                    k += 1;
                    let action = learner.act(x, &mut rng).unwrap();
                    let t = Transition::new(x.clone(), action, 0.1, x2.clone(), false);
                    black_box(learner.learn(&t).unwrap())
                })
            },
        );
    }
}

/// Watkins's Q(lambda) with lambda 0.8 and gamma 0.9: a steady state keeps about 40 live traces
/// (0.72^k >= 1e-4), each update moves all of them.
fn q_lambda_step(c: &mut Criterion) {
    let config = LearnerConfig {
        states: STATES,
        actions: ACTIONS,
        exploration: rl::Exploration::Greedy,
        alpha: rl::Schedule::constant(0.1),
        gamma: rl::Schedule::constant(0.9),
        traces: rl::Traces::Watkins { lambda: 0.8 },
        ..LearnerConfig::default()
    };
    let mut learner = Learner::new(config).unwrap();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(4);
    let states: Vec<usize> = (0..1024).map(|_| rng.random_range(0..STATES)).collect();
    let mut k = 0;
    c.bench_function("q_lambda learn (5184 x 5, ~40 traces)", |b| {
        b.iter(|| {
            let t = Transition::new(
                Activation::crisp(states[k & 1023]),
                rl::Action::Crisp(k % ACTIONS),
                0.1,
                Activation::crisp(states[(k + 1) & 1023]),
                false,
            );
            k += 1;
            black_box(learner.learn(&t).unwrap())
        })
    });
}

/// A 3-step buffer over held decisions: push one decision, get the oldest's return.
fn n_step_push(c: &mut Criterion) {
    let mut buffer = rl::NStepBuffer::new(3).unwrap();
    let next = Activation::crisp(9);
    let mut k = 0usize;
    c.bench_function("n_step push (n = 3)", |b| {
        b.iter(|| {
            k += 1;
            black_box(
                buffer
                    .push(
                        Activation::crisp(k % STATES),
                        rl::Action::Crisp(2),
                        0.5,
                        15,
                        &next,
                        0.97,
                    )
                    .unwrap(),
            )
        })
    });
}

fn paired_selection(c: &mut Criterion) {
    // Five candidate policies scored on 400 shared scenarios, as the blocker's policy selection does.
    let scores: Vec<Vec<f64>> = (0..6)
        .map(|p| {
            (0..400)
                .map(|k| f64::from(((k * 7 + p * 13) % 10 < 7) as u8))
                .collect()
        })
        .collect();
    let candidates: Vec<&[f64]> = scores[1..].iter().map(Vec::as_slice).collect();
    c.bench_function("select_paired (5 candidates x 400 scenarios)", |b| {
        b.iter(|| rl::select_paired(black_box(&scores[0]), black_box(&candidates), 1.0).unwrap())
    });
    // The blocker's nested form: two of the five refine another candidate.
    let parents = [None, None, Some(1), None, Some(3)];
    c.bench_function("select_paired_nested (5 candidates x 400 scenarios)", |b| {
        b.iter(|| {
            rl::select_paired_nested(black_box(&scores[0]), black_box(&candidates), &parents, 1.0)
                .unwrap()
        })
    });
    // The candidates to confirm on fresh scenarios, and the choice again over all of them: the
    // chosen refinement, its parent and the reference on 800 scenarios. Win rates 0.70 (the
    // reference) to 0.80, so the last candidate, a refinement, is the finalist.
    let graded: Vec<Vec<f64>> = (0..6)
        .map(|p| {
            (0..400)
                .map(|k| f64::from(((k * 7 + p * 13) % 100 < 70 + 2 * p) as u8))
                .collect()
        })
        .collect();
    let graded_candidates: Vec<&[f64]> = graded[1..].iter().map(Vec::as_slice).collect();
    let first = rl::select_paired_nested(&graded[0], &graded_candidates, &parents, 0.0).unwrap();
    assert_eq!(rl::confirmation_chain(&first, &parents).unwrap().len(), 2);
    let pooled: Vec<Vec<f64>> = graded.iter().map(|s| [&s[..], &s[..]].concat()).collect();
    c.bench_function(
        "confirmation_chain + select_paired_nested (2 finalists x 800 scenarios)",
        |b| {
            b.iter(|| {
                let chain = rl::confirmation_chain(black_box(&first), &parents).unwrap();
                let finalists: Vec<&[f64]> = chain.iter().map(|&i| &pooled[i + 1][..]).collect();
                let within = rl::chain_parents(chain.len());
                rl::select_paired_nested(&pooled[0], &finalists, &within, 1.0).unwrap()
            })
        },
    );
}

criterion_group!(
    benches,
    q_update,
    boltzmann,
    fuzzy_update,
    learner_step,
    q_lambda_step,
    n_step_push,
    paired_selection
);
criterion_main!(benches);

//! Costs of the blocker's per-step work and of whole trials.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use polo_lab::training::{TrainConfig, Trainer, Variant};
use rand::SeedableRng;
use rand::rngs::Xoshiro256PlusPlus;
use rl::{Activation, Learner, Transition};
use strategies::blocker::{
    BLOCKER_ACTIONS, BlockerController, BlockerKind, JOINT_STATES, StateConfig, StateEncoder,
    make_brain,
};
use strategies::game::{GameConfig, run_trial};

const INPUTS: [f64; 6] = [0.23, -0.17, 0.4, 0.41, 0.12, -2.3];

fn bench_step(c: &mut Criterion) {
    let encoder = StateEncoder::new(StateConfig::default()).unwrap();
    c.bench_function("state encoding (64 active of 5184)", |b| {
        b.iter(|| encoder.activate(black_box(&INPUTS)).unwrap())
    });

    let greedy: Vec<Option<u8>> = (0..JOINT_STATES)
        .map(|s| Some((s % BLOCKER_ACTIONS) as u8))
        .collect();
    let controller = BlockerController::new(&encoder, &greedy).unwrap();
    c.bench_function("Mamdani controller (5184 rules, exact centroid)", |b| {
        b.iter(|| controller.heading_change(black_box(&INPUTS)).unwrap())
    });

    let cfg = TrainConfig::new(GameConfig::default(), 100, 0, Variant::FuzzyQ);
    let mut learner = Learner::new(cfg.learner_config()).unwrap();
    let act = encoder.activate(&INPUTS).unwrap();
    let state = Activation::fuzzy(act.iter().collect()).unwrap();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(1);
    c.bench_function("fuzzy-Q act + learn (64 active states)", |b| {
        b.iter(|| {
            let action = learner.act(&state, &mut rng).unwrap();
            learner
                .learn(&Transition::new(
                    state.clone(),
                    action,
                    -0.05,
                    state.clone(),
                    false,
                ))
                .unwrap()
        })
    });
}

fn bench_trials(c: &mut Criterion) {
    let mut group = c.benchmark_group("trials");
    group.sample_size(10);
    let game = GameConfig::default();
    let mut seed = 0;
    group.bench_function("trial with the random blocker (up to 3000 steps)", |b| {
        b.iter(|| {
            seed += 1;
            let mut brain = make_brain(BlockerKind::Random, None).unwrap();
            run_trial(&game, brain.as_mut(), seed, false).unwrap().steps
        })
    });
    let mut trainer = Trainer::new(TrainConfig::new(
        game.clone(),
        1_000_000,
        0,
        Variant::FuzzyQ,
    ))
    .unwrap();
    group.bench_function("training trial, fuzzy Q (up to 3000 steps)", |b| {
        b.iter(|| trainer.run_trial().unwrap().steps)
    });
    group.finish();
}

criterion_group!(benches, bench_step, bench_trials);
criterion_main!(benches);

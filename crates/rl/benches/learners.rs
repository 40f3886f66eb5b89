//! Hot paths of the generic learners: a tile-coded activation, one SMDP Sarsa(lambda) act + learn
//! step on mountain car's features, and one CEM generation (ask + tell) in 10 dimensions.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use rand::SeedableRng;
use rand::rngs::Xoshiro256PlusPlus;
use rl::{
    AskTell, Cem, CemConfig, Exploration, HoldReturn, LinearSarsa, LinearSarsaConfig, OptionEnd,
    ParameterBox, Schedule, TileCoder, TileDimension, TraceRule,
};

fn coder() -> TileCoder {
    let dimension = |lo, hi| TileDimension {
        lo,
        hi,
        intervals: 8,
    };
    TileCoder::new(vec![dimension(-1.2, 0.5), dimension(-0.07, 0.07)], 8).unwrap()
}

fn point(k: usize) -> [f64; 2] {
    let t = k as f64 * 0.618_033_988_75;
    [-1.2 + 1.7 * t.fract(), -0.07 + 0.14 * (t * 1.7).fract()]
}

fn tile_activation(c: &mut Criterion) {
    let coder = coder();
    let mut k = 0;
    c.bench_function("tile coder activation (2 features, 8 tilings)", |b| {
        b.iter(|| {
            k += 1;
            coder.activation(black_box(&point(k))).unwrap()
        })
    });
}

fn sarsa_step(c: &mut Criterion) {
    let coder = coder();
    let config = LinearSarsaConfig {
        features: coder.feature_count(),
        actions: 3,
        alpha: Schedule::constant(0.5),
        gamma: 1.0,
        lambda: 0.9,
        traces: TraceRule::Replacing,
        exploration: Exploration::EpsilonGreedy {
            epsilon: Schedule::constant(0.1),
        },
        initial_values: vec![0.0; 3],
    };
    let mut learner = LinearSarsa::new(config).unwrap();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(1);
    let mut hold = HoldReturn::new();
    hold.push(-1.0, 1.0).unwrap();
    let states: Vec<_> = (0..1024)
        .map(|k| coder.activation(&point(k)).unwrap())
        .collect();
    let mut k = 0;
    let mut a = 0;
    c.bench_function(
        "linear Sarsa(0.9) act + learn (648 x 3 weights, 8 tilings)",
        |b| {
            b.iter(|| {
                let (phi, next) = (&states[k % 1024], &states[(k + 1) % 1024]);
                let next_a = learner.act(next, &mut rng).unwrap();
                let end = OptionEnd::Continue {
                    next,
                    next_action: next_a,
                };
                black_box(learner.learn(phi, a, &hold, end).unwrap());
                (k, a) = (k + 1, next_a);
            })
        },
    );
}

fn cem_generation(c: &mut Criterion) {
    let bounds = ParameterBox::new(vec![-5.0; 10], vec![5.0; 10]).unwrap();
    let mut cem = Cem::new(
        CemConfig::default(),
        bounds,
        vec![0.0; 10],
        &[2.0; 10],
        f64::MAX,
    )
    .unwrap();
    c.bench_function("CEM ask + tell (10 dimensions, 20 + 1 candidates)", |b| {
        b.iter(|| {
            let candidates = cem.ask().unwrap();
            let scores: Vec<f64> = candidates
                .iter()
                .map(|x| -x.iter().map(|v| (v - 1.0) * (v - 1.0)).sum::<f64>())
                .collect();
            cem.tell(&scores, &vec![1.0; scores.len()]).unwrap();
        })
    });
}

criterion_group!(benches, tile_activation, sarsa_step, cem_generation);
criterion_main!(benches);

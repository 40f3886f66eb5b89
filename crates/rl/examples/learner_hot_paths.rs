//! Runs one hot path of the generic learners `N` times, for instruction counts under callgrind:
//! `valgrind --tool=callgrind target/release/examples/learner_hot_paths <path> <N>`, once with `N`
//! and once with 0; the difference over `N` is the cost of one call. Paths: `tiles` (a 2-feature,
//! 8-tiling activation), `sarsa` (act + learn on mountain car's 648 x 3 weights, lambda 0.9),
//! `cem` (ask + tell of one 10-dimensional generation of 20).

use std::hint::black_box;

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
    TileCoder::new(vec![dimension(-1.2, 0.5), dimension(-0.07, 0.07)], 8).expect("valid coder")
}

fn point(k: usize) -> [f64; 2] {
    let t = k as f64 * 0.618_033_988_75;
    [-1.2 + 1.7 * t.fract(), -0.07 + 0.14 * (t * 1.7).fract()]
}

fn tiles(n: usize) {
    let coder = coder();
    for k in 0..n {
        black_box(
            coder
                .activation(black_box(&point(k)))
                .expect("finite point"),
        );
    }
}

fn sarsa(n: usize) {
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
    let mut learner = LinearSarsa::new(config).expect("valid config");
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(1);
    let mut hold = HoldReturn::new();
    hold.push(-1.0, 1.0).expect("finite reward");
    let mut phi = coder.activation(&point(0)).expect("finite point");
    let mut a = learner.act(&phi, &mut rng).expect("valid activation");
    for k in 1..=n {
        let next = coder.activation(&point(k)).expect("finite point");
        let next_a = learner.act(&next, &mut rng).expect("valid activation");
        let end = OptionEnd::Continue {
            next: &next,
            next_action: next_a,
        };
        black_box(learner.learn(&phi, a, &hold, end).expect("finite update"));
        (phi, a) = (next, next_a);
    }
}

fn cem(n: usize) {
    let bounds = ParameterBox::new(vec![-5.0; 10], vec![5.0; 10]).expect("valid box");
    let mut cem = Cem::new(
        CemConfig::default(),
        bounds,
        vec![0.0; 10],
        &[2.0; 10],
        f64::MAX,
    )
    .expect("valid optimiser");
    for _ in 0..n {
        let candidates = cem.ask().expect("budget left");
        let scores: Vec<f64> = candidates
            .iter()
            .map(|x| -x.iter().map(|v| (v - 1.0) * (v - 1.0)).sum::<f64>())
            .collect();
        cem.tell(&scores, &vec![1.0; scores.len()])
            .expect("valid scores");
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let n = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(100_000);
    match args.get(1).map(String::as_str) {
        Some("tiles") => tiles(n),
        Some("sarsa") => sarsa(n),
        Some("cem") => cem(n),
        _ => eprintln!("usage: learner_hot_paths tiles|sarsa|cem [N]"),
    }
}

//! Cost of one control step of the game as the Python vector environment plays it: the hand-coded
//! attacker and defender, the blocker driven by a heading change (FORWARD, the interceptor's bearing),
//! the world's ten sub-steps, the blocker's reward and its observation.
//!
//! Sixteen matches are stepped round-robin (each reset when its trial ends), so a sample mixes open
//! play, contacts and resets as a long run does.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use strategies::env::{BLOCKER_ORDER, Control, OBSERVATION_LEN};
use strategies::{GameConfig, Match};

/// Matches stepped in turn.
const MATCHES: usize = 16;

fn bench_match_step(c: &mut Criterion) {
    let first = Match::new(GameConfig::default()).expect("default game is valid");
    let mut games: Vec<Match> = (0..MATCHES)
        .map(|i| {
            let mut m = first.clone();
            m.reset(1_000_000 + i as u64, false).expect("reset");
            m
        })
        .collect();
    let controls = [Control::Strategy, Control::Heading(0.0), Control::Strategy];
    let mut obs = [0.0; OBSERVATION_LEN];
    let mut next = 0;
    let mut seed = 2_000_000;
    c.bench_function(
        "match step, hand-coded attacker and defender, blocker FORWARD",
        |b| {
            b.iter(|| {
                let g = &mut games[next % MATCHES];
                next += 1;
                let s = g.step(controls).expect("step");
                if s.terminated || s.truncated {
                    seed += 1;
                    g.reset(seed, false).expect("reset");
                }
                g.observe(BLOCKER_ORDER, &mut obs).expect("observe");
                black_box((s.rewards.blocker, obs[0]))
            })
        },
    );
}

criterion_group!(benches, bench_match_step);
criterion_main!(benches);

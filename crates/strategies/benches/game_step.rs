//! Cost of one control step of the game as the Python vector environment plays it: the hand-coded
//! attacker and defender, the blocker driven by a heading change (FORWARD, the interceptor's bearing),
//! the world's ten sub-steps, the blocker's reward and its observation.
//!
//! Sixteen matches are stepped round-robin (each reset when its trial ends), so a sample mixes open
//! play, contacts and resets as a long run does.
//!
//! With `FISHPOLO_COUNT_STEPS=N` in the environment the binary plays exactly `N` of those steps
//! outside criterion and exits, so `valgrind --tool=callgrind` can count the instructions of a fixed
//! workload (the difference between two values of `N` is the cost of the extra steps alone).

use std::hint::black_box;

use criterion::{Criterion, criterion_group};
use strategies::env::{BLOCKER_ORDER, Control, OBSERVATION_LEN};
use strategies::{GameConfig, Match};

/// Matches stepped in turn.
const MATCHES: usize = 16;

/// The sixteen matches and their stepping, as one workload shared by criterion and the counting mode.
struct Workload {
    games: Vec<Match>,
    controls: [Control; 3],
    obs: [f64; OBSERVATION_LEN],
    next: usize,
    seed: u64,
}

impl Workload {
    fn new() -> Self {
        let first = Match::new(GameConfig::default()).expect("default game is valid");
        let games = (0..MATCHES)
            .map(|i| {
                let mut m = first.clone();
                m.reset(1_000_000 + i as u64, false).expect("reset");
                m
            })
            .collect();
        Self {
            games,
            controls: [Control::Strategy, Control::Heading(0.0), Control::Strategy],
            obs: [0.0; OBSERVATION_LEN],
            next: 0,
            seed: 2_000_000,
        }
    }

    /// One match step of the next match in turn (reset when its trial ends), and its observation.
    fn step(&mut self) -> (f64, f64) {
        let g = &mut self.games[self.next % MATCHES];
        self.next += 1;
        let s = g.step(self.controls).expect("step");
        if s.terminated || s.truncated {
            self.seed += 1;
            g.reset(self.seed, false).expect("reset");
        }
        g.observe(BLOCKER_ORDER, &mut self.obs).expect("observe");
        (s.rewards.blocker, self.obs[0])
    }
}

fn bench_match_step(c: &mut Criterion) {
    let mut work = Workload::new();
    c.bench_function(
        "match step, hand-coded attacker and defender, blocker FORWARD",
        |b| b.iter(|| black_box(work.step())),
    );
}

criterion_group!(benches, bench_match_step);

fn main() {
    if let Ok(steps) = std::env::var("FISHPOLO_COUNT_STEPS") {
        let steps: u64 = steps.parse().expect("FISHPOLO_COUNT_STEPS is a step count");
        let mut work = Workload::new();
        for _ in 0..steps {
            black_box(work.step());
        }
        return;
    }
    benches();
    Criterion::default().configure_from_args().final_summary();
}

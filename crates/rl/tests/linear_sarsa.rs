//! SMDP Sarsa(lambda) with linear features: known SMDP values, mountain car with tile coding,
//! truncation against termination, persistence and bad inputs.

use rand::rngs::Xoshiro256PlusPlus;
use rand::{RngExt, SeedableRng};
use rl::{
    Activation, Exploration, HoldReturn, LINEAR_SARSA_FILE, LinearSarsa, LinearSarsaConfig,
    OptionEnd, RlError, Schedule, TileCoder, TileDimension, TraceRule, checked,
};

const GAMMA: f64 = 0.9;

/// An option of the SMDP chain: its per-step rewards (its duration is their count) and how many
/// states it advances.
struct ChainOption {
    rewards: &'static [f64],
    advance: usize,
}

/// A chain of `CHAIN` states; the episode ends on passing the last. Three options of different
/// durations in every state.
const CHAIN: usize = 5;
const OPTIONS: [ChainOption; 3] = [
    ChainOption {
        rewards: &[1.0],
        advance: 1,
    },
    ChainOption {
        rewards: &[0.0, 0.0, 2.5],
        advance: 2,
    },
    ChainOption {
        rewards: &[-0.5, 1.0],
        advance: 0,
    },
];

fn hold(rewards: &[f64]) -> HoldReturn {
    let mut hold = HoldReturn::new();
    for &r in rewards {
        hold.push(r, GAMMA).unwrap();
    }
    hold
}

/// Q of the uniformly random policy over the options, by iterating its Bellman equation
/// `Q(s, a) = R_a + gamma^tau_a mean_b Q(s + advance_a, b)` (0 past the end) to its fixed point.
fn chain_q_random() -> Vec<[f64; 3]> {
    let mut q = vec![[0.0; 3]; CHAIN];
    for _ in 0..10_000 {
        let previous = q.clone();
        for (s, row) in q.iter_mut().enumerate() {
            for (entry, option) in row.iter_mut().zip(&OPTIONS) {
                let next = s + option.advance;
                let future = if next < CHAIN {
                    previous[next].iter().sum::<f64>() / 3.0
                } else {
                    0.0
                };
                let h = hold(option.rewards);
                *entry = h.reward() + h.bootstrap_discount() * future;
            }
        }
    }
    q
}

fn chain_config(lambda: f64, traces: TraceRule) -> LinearSarsaConfig {
    LinearSarsaConfig {
        features: CHAIN,
        actions: 3,
        alpha: Schedule::VisitPower {
            initial: 0.5,
            exponent: 0.6,
            floor: 0.0,
        },
        gamma: GAMMA,
        lambda,
        traces,
        exploration: Exploration::EpsilonGreedy {
            epsilon: Schedule::constant(1.0),
        },
        initial_values: vec![0.0; 3],
    }
}

fn run_chain(learner: &mut LinearSarsa, episodes: usize, rng: &mut Xoshiro256PlusPlus) {
    for _ in 0..episodes {
        let mut s = 0;
        let mut phi = Activation::crisp(s);
        let mut a = learner.act(&phi, rng).unwrap();
        loop {
            let option = &OPTIONS[a];
            let h = hold(option.rewards);
            let next = s + option.advance;
            if next >= CHAIN {
                learner.learn(&phi, a, &h, OptionEnd::Terminal).unwrap();
                break;
            }
            let next_phi = Activation::crisp(next);
            let next_a = learner.act(&next_phi, rng).unwrap();
            let end = OptionEnd::Continue {
                next: &next_phi,
                next_action: next_a,
            };
            learner.learn(&phi, a, &h, end).unwrap();
            (s, phi, a) = (next, next_phi, next_a);
        }
    }
}

#[test]
fn smdp_chain_values_converge_to_the_analytic_ones() {
    let truth = chain_q_random();
    // The options' own values differ because of their durations: a check that gamma^tau is used.
    assert!((truth[CHAIN - 1][1] - 0.81 * 2.5).abs() < 1e-12);
    for (lambda, traces) in [
        (0.0, TraceRule::Replacing),
        (0.6, TraceRule::Replacing),
        (0.6, TraceRule::Accumulating),
    ] {
        let mut learner = LinearSarsa::new(chain_config(lambda, traces)).unwrap();
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(3);
        run_chain(&mut learner, 200_000, &mut rng);
        let mut worst: f64 = 0.0;
        for (s, row) in truth.iter().enumerate() {
            for (a, &q) in row.iter().enumerate() {
                let learned = learner.value(&Activation::crisp(s), a).unwrap();
                worst = worst.max((learned - q).abs());
                assert!(
                    (learned - q).abs() < 0.02,
                    "lambda {lambda} {traces:?}: Q({s}, {a}) = {learned}, analytic {q}"
                );
            }
        }
        eprintln!("lambda {lambda} {traces:?}: largest error {worst:.4}");
    }
}

#[test]
fn one_update_at_alpha_one_reaches_a_terminal_options_return() {
    // Option k holds for k + 1 steps earning 1 per step, then the task ends: its value is
    // (1 - gamma^(k+1)) / (1 - gamma).
    let config = LinearSarsaConfig {
        features: 1,
        actions: 4,
        alpha: Schedule::constant(1.0),
        gamma: GAMMA,
        lambda: 0.0,
        traces: TraceRule::Replacing,
        exploration: Exploration::Greedy,
        initial_values: vec![0.0; 4],
    };
    let mut learner = LinearSarsa::new(config).unwrap();
    let phi = Activation::crisp(0);
    for k in 0..4 {
        let h = hold(&vec![1.0; k + 1]);
        learner.learn(&phi, k, &h, OptionEnd::Terminal).unwrap();
        let expected = (1.0 - GAMMA.powi(k as i32 + 1)) / (1.0 - GAMMA);
        assert!((learner.value(&phi, k).unwrap() - expected).abs() < 1e-12);
    }
    assert_eq!(learner.greedy(&phi).unwrap(), 3);
}

#[test]
fn truncation_bootstraps_and_termination_does_not() {
    let config = LinearSarsaConfig {
        features: 2,
        actions: 1,
        alpha: Schedule::constant(0.5),
        gamma: GAMMA,
        lambda: 0.8,
        traces: TraceRule::Replacing,
        exploration: Exploration::Greedy,
        initial_values: vec![10.0],
    };
    let start = Activation::crisp(0);
    let last = Activation::crisp(1);
    let h = hold(&[0.0, 0.0]);
    // Both states are worth 10. Cut off by the time limit, the target is 0 + 0.81 * 10: the value
    // moves half-way from 10 to 8.1.
    let mut cut = LinearSarsa::new(config.clone()).unwrap();
    let delta = cut
        .learn(
            &start,
            0,
            &h,
            OptionEnd::Truncated {
                last: &last,
                action: 0,
            },
        )
        .unwrap();
    assert!((delta - (8.1 - 10.0)).abs() < 1e-12);
    assert!((cut.value(&start, 0).unwrap() - 9.05).abs() < 1e-12);
    // Ended by the task, the target is 0: half-way from 10 to 0.
    let mut ended = LinearSarsa::new(config).unwrap();
    let delta = ended.learn(&start, 0, &h, OptionEnd::Terminal).unwrap();
    assert!((delta + 10.0).abs() < 1e-12);
    assert!((ended.value(&start, 0).unwrap() - 5.0).abs() < 1e-12);
    // Both end the episode: no trace carries into the next one.
    for learner in [&cut, &ended] {
        assert_eq!(learner.active_traces(), 0);
        assert_eq!(learner.episodes(), 1);
    }
}

#[test]
fn traces_carry_a_late_reward_back_by_gamma_tau_lambda() {
    let config = LinearSarsaConfig {
        features: 3,
        actions: 1,
        alpha: Schedule::constant(1.0),
        gamma: GAMMA,
        lambda: 0.5,
        traces: TraceRule::Replacing,
        exploration: Exploration::Greedy,
        initial_values: vec![0.0],
    };
    let mut learner = LinearSarsa::new(config).unwrap();
    let (s0, s1) = (Activation::crisp(0), Activation::crisp(1));
    // A 3-step option from s0 to s1 with no reward, then a 1-step option from s1 earning 1 at the end.
    learner
        .learn(
            &s0,
            0,
            &hold(&[0.0; 3]),
            OptionEnd::Continue {
                next: &s1,
                next_action: 0,
            },
        )
        .unwrap();
    learner
        .learn(&s1, 0, &hold(&[1.0]), OptionEnd::Terminal)
        .unwrap();
    assert!((learner.value(&s1, 0).unwrap() - 1.0).abs() < 1e-12);
    // s0's trace had decayed by gamma^3 lambda when the TD error of 1 arrived.
    assert!((learner.value(&s0, 0).unwrap() - GAMMA.powi(3) * 0.5).abs() < 1e-12);
    assert_eq!(learner.value(&Activation::crisp(2), 0).unwrap(), 0.0);
}

#[test]
fn initial_values_set_every_states_option_values() {
    let config = LinearSarsaConfig {
        features: 10,
        actions: 3,
        alpha: Schedule::constant(0.1),
        gamma: 1.0,
        lambda: 0.0,
        traces: TraceRule::Replacing,
        exploration: Exploration::Greedy,
        initial_values: vec![1.0, 0.0, -2.0],
    };
    let learner = LinearSarsa::new(config).unwrap();
    let fuzzy = Activation::fuzzy(vec![(2, 0.25), (7, 0.75)]).unwrap();
    let values = learner.values(&fuzzy).unwrap();
    assert_eq!(values, vec![1.0, 0.0, -2.0]);
    assert_eq!(learner.greedy(&fuzzy).unwrap(), 0);
}

/// Mountain car (Sutton and Barto 2018, Example 10.1).
struct MountainCar {
    position: f64,
    velocity: f64,
}

impl MountainCar {
    fn start(rng: &mut Xoshiro256PlusPlus) -> Self {
        Self {
            position: -0.6 + 0.2 * rng.random::<f64>(),
            velocity: 0.0,
        }
    }

    /// One step with throttle `action - 1` in {-1, 0, 1}; true when the goal is reached.
    fn step(&mut self, action: usize) -> bool {
        let throttle = action as f64 - 1.0;
        self.velocity = (self.velocity + 0.001 * throttle - 0.0025 * (3.0 * self.position).cos())
            .clamp(-0.07, 0.07);
        self.position += self.velocity;
        if self.position <= -1.2 {
            self.position = -1.2;
            self.velocity = 0.0;
        }
        self.position >= 0.5
    }

    fn features(&self) -> [f64; 2] {
        [self.position, self.velocity]
    }
}

const CAP: usize = 5000;

/// Plays one learning episode, cut off at `CAP` steps; returns its length.
fn mountain_car_episode(
    learner: &mut LinearSarsa,
    coder: &TileCoder,
    rng: &mut Xoshiro256PlusPlus,
) -> usize {
    let mut car = MountainCar::start(rng);
    let mut phi = coder.activation(&car.features()).unwrap();
    let mut a = learner.act(&phi, rng).unwrap();
    for t in 1..=CAP {
        let goal = car.step(a);
        // Undiscounted, as the learner (gamma 1).
        let mut h = HoldReturn::new();
        h.push(-1.0, 1.0).unwrap();
        if goal {
            learner.learn(&phi, a, &h, OptionEnd::Terminal).unwrap();
            return t;
        }
        let next = coder.activation(&car.features()).unwrap();
        let next_a = learner.act(&next, rng).unwrap();
        let end = if t == CAP {
            OptionEnd::Truncated {
                last: &next,
                action: next_a,
            }
        } else {
            OptionEnd::Continue {
                next: &next,
                next_action: next_a,
            }
        };
        learner.learn(&phi, a, &h, end).unwrap();
        (phi, a) = (next, next_a);
    }
    CAP
}

/// Steps the greedy policy needs from `car`, up to `CAP`.
fn greedy_steps(learner: &LinearSarsa, coder: &TileCoder, mut car: MountainCar) -> usize {
    for t in 1..=CAP {
        let phi = coder.activation(&car.features()).unwrap();
        if car.step(learner.greedy(&phi).unwrap()) {
            return t;
        }
    }
    CAP
}

#[test]
fn mountain_car_with_tile_coding_learns_to_reach_the_goal_quickly() {
    let coder = TileCoder::new(
        vec![
            TileDimension {
                lo: -1.2,
                hi: 0.5,
                intervals: 8,
            },
            TileDimension {
                lo: -0.07,
                hi: 0.07,
                intervals: 8,
            },
        ],
        8,
    )
    .unwrap();
    for seed in [1, 2, 3] {
        let config = LinearSarsaConfig {
            features: coder.feature_count(),
            actions: 3,
            alpha: Schedule::constant(0.5),
            gamma: 1.0,
            lambda: 0.9,
            traces: TraceRule::Replacing,
            // Optimistic zero weights explore on their own (rewards are -1 per step).
            exploration: Exploration::Greedy,
            initial_values: vec![0.0; 3],
        };
        let mut learner = LinearSarsa::new(config).unwrap();
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
        let lengths: Vec<usize> = (0..300)
            .map(|_| mountain_car_episode(&mut learner, &coder, &mut rng))
            .collect();
        let first: f64 = lengths[..10].iter().sum::<usize>() as f64 / 10.0;
        let last: f64 = lengths[280..].iter().sum::<usize>() as f64 / 20.0;
        // The greedy policy from 20 fresh starts.
        let mut eval = Xoshiro256PlusPlus::seed_from_u64(1000 + seed);
        let greedy: f64 = (0..20)
            .map(|_| greedy_steps(&learner, &coder, MountainCar::start(&mut eval)) as f64)
            .sum::<f64>()
            / 20.0;
        eprintln!("seed {seed}: first 10 episodes {first}, last 20 {last}, greedy {greedy}");
        assert!(
            first > 300.0,
            "seed {seed}: the first episodes are long ({first})"
        );
        assert!(
            last < 200.0,
            "seed {seed}: the last episodes average {last} steps"
        );
        assert!(
            greedy < 200.0,
            "seed {seed}: the greedy policy needs {greedy} steps"
        );
    }
}

#[test]
fn a_learner_round_trips_through_a_checked_file_mid_episode() {
    let mut learner = LinearSarsa::new(chain_config(0.6, TraceRule::Accumulating)).unwrap();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(5);
    run_chain(&mut learner, 20, &mut rng);
    let (s0, s1) = (Activation::crisp(0), Activation::crisp(1));
    learner
        .learn(
            &s0,
            1,
            &hold(&[0.5]),
            OptionEnd::Continue {
                next: &s1,
                next_action: 0,
            },
        )
        .unwrap();
    assert!(learner.active_traces() > 0);
    let dir = std::env::temp_dir().join(format!("rl-linear-sarsa-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("learner.bin");
    checked::write(&path, &LINEAR_SARSA_FILE, &learner).unwrap();
    let mut back: LinearSarsa = checked::read(&path, &LINEAR_SARSA_FILE).unwrap();
    assert_eq!(back, learner);
    // The same next update from both gives the same bits.
    let h = hold(&[1.0]);
    let d1 = learner.learn(&s1, 0, &h, OptionEnd::Terminal).unwrap();
    let d2 = back.learn(&s1, 0, &h, OptionEnd::Terminal).unwrap();
    assert_eq!(d1.to_bits(), d2.to_bits());
    assert_eq!(back, learner);
    // A flipped payload byte is caught.
    let mut bytes = std::fs::read(&path).unwrap();
    let last = bytes.len() - 1;
    bytes[last] ^= 0x40;
    assert!(checked::decode::<LinearSarsa>(&LINEAR_SARSA_FILE, &bytes).is_err());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_inputs_are_typed_errors_and_change_nothing() {
    let mut learner = LinearSarsa::new(chain_config(0.5, TraceRule::Replacing)).unwrap();
    let before = learner.clone();
    let s0 = Activation::crisp(0);
    let far = Activation::crisp(CHAIN);
    let h = hold(&[1.0]);
    assert!(matches!(
        learner.learn(&far, 0, &h, OptionEnd::Terminal),
        Err(RlError::StateOutOfRange { .. })
    ));
    assert!(matches!(
        learner.learn(&s0, 3, &h, OptionEnd::Terminal),
        Err(RlError::ActionOutOfRange { .. })
    ));
    assert!(matches!(
        learner.learn(
            &s0,
            0,
            &h,
            OptionEnd::Continue {
                next: &far,
                next_action: 0
            }
        ),
        Err(RlError::StateOutOfRange { .. })
    ));
    assert!(matches!(
        learner.learn(&s0, 0, &HoldReturn::new(), OptionEnd::Terminal),
        Err(RlError::InvalidParameter { .. })
    ));
    let mut other_gamma = HoldReturn::new();
    other_gamma.push(1.0, 0.5).unwrap();
    assert!(matches!(
        learner.learn(&s0, 0, &other_gamma, OptionEnd::Terminal),
        Err(RlError::InvalidParameter {
            name: "hold gamma",
            ..
        })
    ));
    // A NaN reward never reaches the learner: the hold refuses it.
    assert!(matches!(
        HoldReturn::new().push(f64::NAN, GAMMA),
        Err(RlError::InvalidParameter { .. })
    ));
    let mut huge = HoldReturn::new();
    huge.push(f64::MAX, GAMMA).unwrap();
    let mut big = LinearSarsa::new(LinearSarsaConfig {
        initial_values: vec![-f64::MAX; 3],
        ..chain_config(0.5, TraceRule::Replacing)
    })
    .unwrap();
    let big_before = big.clone();
    assert!(matches!(
        big.learn(&s0, 0, &huge, OptionEnd::Terminal),
        Err(RlError::NonFiniteUpdate { .. })
    ));
    assert_eq!(big, big_before);
    assert_eq!(learner, before);

    let bad = |edit: fn(&mut LinearSarsaConfig)| {
        let mut config = chain_config(0.5, TraceRule::Replacing);
        edit(&mut config);
        LinearSarsa::new(config).unwrap_err()
    };
    assert!(matches!(
        bad(|c| c.features = 0),
        RlError::InvalidShape { .. }
    ));
    assert!(matches!(
        bad(|c| c.gamma = f64::NAN),
        RlError::InvalidParameter { .. }
    ));
    assert!(matches!(
        bad(|c| c.lambda = 1.5),
        RlError::InvalidParameter { .. }
    ));
    assert!(matches!(
        bad(|c| c.alpha = Schedule::constant(1.5)),
        RlError::InvalidParameter { .. }
    ));
    assert!(matches!(
        bad(|c| c.initial_values = vec![0.0]),
        RlError::LengthMismatch { .. }
    ));
    assert!(matches!(
        bad(|c| c.initial_values[1] = f64::INFINITY),
        RlError::InvalidParameter { .. }
    ));
}

#[test]
fn same_seed_same_bits() {
    let run = || {
        let mut learner = LinearSarsa::new(chain_config(0.6, TraceRule::Replacing)).unwrap();
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(11);
        run_chain(&mut learner, 500, &mut rng);
        (0..CHAIN)
            .flat_map(|f| (0..3).map(move |a| (a, f)))
            .map(|(a, f)| learner.weight(a, f).unwrap().to_bits())
            .collect::<Vec<_>>()
    };
    assert_eq!(run(), run());
}

mod tabular_equivalence {
    use proptest::prelude::*;
    use rl::{
        Activation, Exploration, HoldReturn, LinearSarsa, LinearSarsaConfig, OptionEnd, QTable,
        Schedule, TraceRule, sarsa_update,
    };

    /// A transition of a 4-state, 2-action problem: state, action, reward, next (state, action) or
    /// terminal.
    fn transition() -> impl Strategy<Value = (usize, usize, f64, Option<(usize, usize)>)> {
        (
            0usize..4,
            0usize..2,
            -5.0..5.0f64,
            proptest::option::of((0usize..4, 0usize..2)),
        )
            .prop_map(|(s, a, r, next)| (s, a, r, next))
    }

    proptest! {
        #[test]
        fn one_hot_features_without_traces_are_tabular_sarsa_bit_for_bit(
            steps in proptest::collection::vec(transition(), 1..40),
            alpha in 0.01..1.0f64,
            gamma in 0.0..1.0f64,
        ) {
            let config = LinearSarsaConfig {
                features: 4,
                actions: 2,
                alpha: Schedule::constant(alpha),
                gamma,
                lambda: 0.0,
                traces: TraceRule::Replacing,
                exploration: Exploration::Greedy,
                initial_values: vec![0.0; 2],
            };
            let mut linear = LinearSarsa::new(config).unwrap();
            let mut table = QTable::new(4, 2).unwrap();
            for (s, a, r, next) in steps {
                let mut hold = HoldReturn::new();
                hold.push(r, gamma).unwrap();
                let next_phi = next.map(|(n, _)| Activation::crisp(n));
                let end = match (&next_phi, next) {
                    (Some(phi), Some((_, b))) => OptionEnd::Continue { next: phi, next_action: b },
                    _ => OptionEnd::Terminal,
                };
                let d1 = linear.learn(&Activation::crisp(s), a, &hold, end).unwrap();
                let d2 = sarsa_update(&mut table, s, a, r, next, alpha, gamma).unwrap();
                prop_assert_eq!(d1.to_bits(), d2.to_bits());
            }
            for s in 0..4 {
                for a in 0..2 {
                    prop_assert_eq!(
                        linear.weight(a, s).unwrap().to_bits(),
                        table.get(s, a).unwrap().to_bits()
                    );
                }
            }
        }
    }
}

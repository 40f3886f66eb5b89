//! The black-box optimisers (CEM, random search) on noisy problems with a known optimum, their
//! budgets, the final paired choice, and bad inputs.

use rand::SeedableRng;
use rand::rngs::Xoshiro256PlusPlus;
use rl::{
    AskTell, BoundaryRule, Budget, Cem, CemConfig, ParameterBox, RandomSearch, RlError,
    choose_final, standard_normal, trial_equivalents,
};

/// A noisy shifted quadratic to maximise: scenario `k` moves the optimum by `u_k ~ N(0, SHIFT^2)`
/// per coordinate, `f_k(x) = -sum_d a_d (x_d - x*_d - u_k,d)^2`. Its mean is
/// `-sum_d a_d ((x_d - x*_d)^2 + SHIFT^2)`, maximal at `x*`.
struct Quadratic {
    optimum: Vec<f64>,
    curvature: Vec<f64>,
}

const SHIFT: f64 = 0.5;

impl Quadratic {
    /// The noisy sphere (`a_d = 1`) with its optimum at 1, -1, 1, ...
    fn sphere(dimensions: usize) -> Self {
        Self {
            optimum: (0..dimensions)
                .map(|d| if d % 2 == 0 { 1.0 } else { -1.0 })
                .collect(),
            curvature: vec![1.0; dimensions],
        }
    }

    /// An ill-conditioned shifted quadratic: curvatures from 0.5 to 4, optimum off the axes.
    fn shifted(dimensions: usize) -> Self {
        Self {
            optimum: (0..dimensions).map(|d| 2.0 - 0.7 * d as f64).collect(),
            curvature: (0..dimensions)
                .map(|d| 0.5 * 8f64.powf(d as f64 / (dimensions - 1) as f64))
                .collect(),
        }
    }

    fn scenario(&self, seed: u64) -> Vec<f64> {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
        self.optimum
            .iter()
            .map(|_| SHIFT * standard_normal(&mut rng))
            .collect()
    }

    fn score(&self, x: &[f64], shift: &[f64]) -> f64 {
        (0..x.len())
            .map(|d| -self.curvature[d] * (x[d] - self.optimum[d] - shift[d]).powi(2))
            .sum()
    }

    /// The distance of `x` from the optimum, weighted by curvature: the expected loss.
    fn regret(&self, x: &[f64]) -> f64 {
        (0..x.len())
            .map(|d| self.curvature[d] * (x[d] - self.optimum[d]).powi(2))
            .sum()
    }

    fn bounds(&self) -> ParameterBox {
        let d = self.optimum.len();
        ParameterBox::new(vec![-5.0; d], vec![5.0; d]).unwrap()
    }
}

/// Scenarios per evaluation: each costs one trial-equivalent.
const SCENARIOS: u64 = 4;

/// Runs `optimiser` to its budget; every candidate of one `ask` plays the same `SCENARIOS`
/// scenarios (common random numbers) and scores their mean.
fn run(optimiser: &mut dyn AskTell, problem: &Quadratic, seed: u64) {
    let mut generation = 0;
    while !optimiser.is_done() {
        let candidates = optimiser.ask().unwrap();
        let shifts: Vec<Vec<f64>> = (0..SCENARIOS)
            .map(|k| problem.scenario(seed * 1_000_003 + generation * SCENARIOS + k))
            .collect();
        let scores: Vec<f64> = candidates
            .iter()
            .map(|x| shifts.iter().map(|u| problem.score(x, u)).sum::<f64>() / SCENARIOS as f64)
            .collect();
        optimiser
            .tell(&scores, &vec![SCENARIOS as f64; candidates.len()])
            .unwrap();
        generation += 1;
    }
}

fn cem(problem: &Quadratic, budget: f64, seed: u64) -> Cem {
    let d = problem.optimum.len();
    let config = CemConfig {
        seed,
        ..CemConfig::default()
    };
    Cem::new(
        config,
        problem.bounds(),
        vec![0.0; d],
        &vec![2.0; d],
        budget,
    )
    .unwrap()
}

fn random_search(problem: &Quadratic, budget: f64, seed: u64) -> RandomSearch {
    let d = problem.optimum.len();
    RandomSearch::new(problem.bounds(), vec![0.0; d], 21, budget, seed).unwrap()
}

#[test]
fn cem_finds_the_optimum_and_beats_random_search_at_equal_budget() {
    let cases = [
        ("sphere 4", Quadratic::sphere(4), 8000.0, 0.2),
        ("shifted 4", Quadratic::shifted(4), 8000.0, 0.2),
        ("sphere 10", Quadratic::sphere(10), 24000.0, 0.5),
        ("shifted 10", Quadratic::shifted(10), 24000.0, 0.5),
    ];
    for (name, problem, budget, tolerance) in cases {
        for seed in 1..=5 {
            let mut c = cem(&problem, budget, seed);
            run(&mut c, &problem, seed);
            let mut r = random_search(&problem, budget, seed);
            run(&mut r, &problem, seed);
            let (cem_regret, rs_regret) =
                (problem.regret(c.incumbent()), problem.regret(r.incumbent()));
            eprintln!(
                "{name} seed {seed}: CEM regret {cem_regret:.4}, random search {rs_regret:.4}"
            );
            assert!(
                cem_regret < tolerance,
                "{name} seed {seed}: CEM regret {cem_regret}"
            );
            assert!(
                cem_regret < rs_regret,
                "{name} seed {seed}: CEM {cem_regret} vs random {rs_regret}"
            );
            // Equal budgets, spent to within one generation.
            assert!((c.budget().used() - r.budget().used()).abs() <= 21.0 * SCENARIOS as f64);
            assert!(c.budget().used() >= budget && r.budget().used() >= budget);
        }
    }
}

#[test]
fn the_added_noise_keeps_the_search_from_collapsing_early() {
    // Without Szita and Lorincz's added noise, a small population with strong smoothing shrinks
    // its variance faster than it moves toward a distant optimum.
    let problem = Quadratic::shifted(10);
    let (mut with, mut without) = (0.0, 0.0);
    for seed in 1..=5 {
        for (extra_noise, total) in [(0.0, &mut without), (1.0, &mut with)] {
            let config = CemConfig {
                population: 10,
                elite_fraction: 0.2,
                smoothing: 1.0,
                extra_noise,
                noise_generations: 30.0,
                seed,
                ..CemConfig::default()
            };
            let mut c =
                Cem::new(config, problem.bounds(), vec![0.0; 10], &[0.5; 10], 4400.0).unwrap();
            run(&mut c, &problem, seed);
            *total += problem.regret(c.incumbent());
        }
    }
    eprintln!("total regret over 5 seeds: with added noise {with:.3}, without {without:.3}");
    assert!(with < without, "with {with} without {without}");
}

#[test]
fn the_incumbent_is_asked_first_and_its_scores_make_the_learning_curve() {
    let problem = Quadratic::sphere(4);
    let mut c = cem(&problem, 105.0, 9);
    let mut generation = 0;
    while !c.is_done() {
        let mean = c.incumbent().to_vec();
        let candidates = c.ask().unwrap();
        assert_eq!(candidates.len(), 21);
        assert_eq!(candidates[0], mean);
        assert!(candidates.iter().all(|x| problem.bounds().contains(x)));
        let scores: Vec<f64> = candidates
            .iter()
            .map(|x| problem.score(x, &[0.0; 4]))
            .collect();
        // A branched rollout of 300 steps in 3000-step trials costs 0.1; full trials cost 1.
        let mut costs = vec![1.0; candidates.len()];
        costs[0] = trial_equivalents(300, 3000).unwrap();
        c.tell(&scores, &costs).unwrap();
        let point = c.budget().log().last().unwrap();
        assert_eq!(point.incumbent, mean);
        assert_eq!(point.score, scores[0]);
        generation += 1;
    }
    assert_eq!(generation, 6);
    assert_eq!(c.budget().log().len(), 6);
    assert!((c.budget().used() - 6.0 * 20.1).abs() < 1e-9);
    assert!(matches!(c.ask(), Err(RlError::BudgetSpent { .. })));
}

#[test]
fn same_seed_same_bits() {
    let problem = Quadratic::shifted(6);
    let bits = |seed| {
        let mut c = cem(&problem, 500.0, seed);
        run(&mut c, &problem, 1);
        c.incumbent()
            .iter()
            .map(|x| x.to_bits())
            .collect::<Vec<_>>()
    };
    assert_eq!(bits(4), bits(4));
    assert_ne!(bits(4), bits(5));
}

#[test]
fn reflection_and_clamping_keep_candidates_in_the_box() {
    let bounds = ParameterBox::new(vec![0.0, -1.0], vec![1.0, -1.0]).unwrap();
    for boundary in [BoundaryRule::Clamp, BoundaryRule::Reflect] {
        let config = CemConfig {
            boundary,
            ..CemConfig::default()
        };
        let mut c = Cem::new(config, bounds.clone(), vec![0.9, -1.0], &[3.0, 3.0], 100.0).unwrap();
        let candidates = c.ask().unwrap();
        assert!(candidates.iter().all(|x| bounds.contains(x)));
        // The fixed dimension stays fixed.
        assert!(candidates.iter().all(|x| x[1] == -1.0));
        let inside = candidates
            .iter()
            .filter(|x| x[0] > 0.0 && x[0] < 1.0)
            .count();
        match boundary {
            // A wide Gaussian clamped piles most samples on the faces.
            BoundaryRule::Clamp => assert!(inside < 10, "{inside} of 21 strictly inside"),
            BoundaryRule::Reflect => assert_eq!(inside, 21),
        }
    }
}

#[test]
fn the_final_choice_keeps_a_real_gain_and_refuses_noise() {
    let start = [0.0, 0.0];
    let incumbent = [1.0, 1.0];
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(2);
    let scenario: Vec<f64> = (0..400).map(|_| standard_normal(&mut rng)).collect();
    let noise: Vec<f64> = (0..400).map(|_| 0.3 * standard_normal(&mut rng)).collect();
    let start_scores = scenario.clone();
    let better: Vec<f64> = scenario
        .iter()
        .zip(&noise)
        .map(|(s, n)| s + 0.2 + n)
        .collect();
    let same: Vec<f64> = scenario.iter().zip(&noise).map(|(s, n)| s + n).collect();
    let kept = choose_final(&start, &incumbent, &start_scores, &better, 2.0).unwrap();
    assert!(kept.adopted);
    assert_eq!(kept.point, incumbent);
    let refused = choose_final(&start, &incumbent, &start_scores, &same, 2.0).unwrap();
    assert!(!refused.adopted);
    assert_eq!(refused.point, start);
    assert!(matches!(
        choose_final(&start, &incumbent, &start_scores, &better[..10], 2.0),
        Err(RlError::InvalidParameter { .. })
    ));
    assert!(matches!(
        choose_final(&start, &incumbent, &start_scores, &better, f64::NAN),
        Err(RlError::InvalidParameter { .. })
    ));
}

#[test]
fn bad_inputs_are_typed_errors() {
    assert!(matches!(
        ParameterBox::new(vec![], vec![]),
        Err(RlError::Empty(_))
    ));
    assert!(matches!(
        ParameterBox::new(vec![1.0], vec![0.0]),
        Err(RlError::InvalidBounds { .. })
    ));
    assert!(matches!(
        ParameterBox::new(vec![f64::NAN], vec![0.0]),
        Err(RlError::InvalidBounds { .. })
    ));
    assert!(matches!(
        ParameterBox::new(vec![0.0], vec![1.0, 2.0]),
        Err(RlError::LengthMismatch { .. })
    ));
    let bounds = ParameterBox::new(vec![0.0; 3], vec![1.0; 3]).unwrap();
    let config = CemConfig::default();
    let new = |config: CemConfig, start: Vec<f64>, std: &[f64], budget: f64| {
        Cem::new(config, bounds.clone(), start, std, budget)
    };
    assert!(matches!(
        new(config, vec![0.5; 2], &[0.1; 3], 10.0),
        Err(RlError::LengthMismatch { .. })
    ));
    assert!(matches!(
        new(config, vec![2.0; 3], &[0.1; 3], 10.0),
        Err(RlError::InvalidParameter { .. })
    ));
    assert!(matches!(
        new(config, vec![0.5; 3], &[-0.1; 3], 10.0),
        Err(RlError::InvalidParameter { .. })
    ));
    assert!(matches!(
        new(config, vec![0.5; 3], &[0.1; 3], 0.0),
        Err(RlError::InvalidParameter { .. })
    ));
    let bad_population = CemConfig {
        population: 1,
        ..config
    };
    assert!(matches!(
        new(bad_population, vec![0.5; 3], &[0.1; 3], 10.0),
        Err(RlError::InvalidParameter { .. })
    ));
    let bad_elites = CemConfig {
        elite_fraction: 0.0,
        ..config
    };
    assert!(matches!(
        new(bad_elites, vec![0.5; 3], &[0.1; 3], 10.0),
        Err(RlError::InvalidParameter { .. })
    ));

    let mut c = new(config, vec![0.5; 3], &[0.1; 3], 100.0).unwrap();
    assert!(matches!(c.tell(&[0.0], &[1.0]), Err(RlError::NothingAsked)));
    let n = c.ask().unwrap().len();
    let before = c.budget().clone();
    assert!(matches!(
        c.tell(&vec![0.0; n - 1], &vec![1.0; n - 1]),
        Err(RlError::LengthMismatch { .. })
    ));
    let mut nan = vec![0.0; n];
    nan[3] = f64::NAN;
    assert!(matches!(
        c.tell(&nan, &vec![1.0; n]),
        Err(RlError::InvalidParameter { name: "score", .. })
    ));
    let mut negative = vec![1.0; n];
    negative[0] = -1.0;
    assert!(matches!(
        c.tell(&vec![0.0; n], &negative),
        Err(RlError::InvalidParameter { name: "cost", .. })
    ));
    // Nothing was charged; the candidates still wait.
    assert_eq!(c.budget(), &before);
    c.tell(&vec![0.0; n], &vec![1.0; n]).unwrap();

    let mut r = RandomSearch::new(bounds.clone(), vec![0.5; 3], 4, 10.0, 1).unwrap();
    assert!(matches!(
        r.tell(&[0.0; 4], &[1.0; 4]),
        Err(RlError::NothingAsked)
    ));
    r.ask().unwrap();
    assert!(matches!(
        r.tell(&[0.0; 3], &[1.0; 3]),
        Err(RlError::LengthMismatch { .. })
    ));
    assert!(matches!(
        RandomSearch::new(bounds.clone(), vec![0.5; 3], 0, 10.0, 1),
        Err(RlError::Empty(_))
    ));
    assert!(matches!(
        RandomSearch::new(bounds, vec![0.5; 3], 4, f64::NAN, 1),
        Err(RlError::InvalidParameter { .. })
    ));

    let mut budget = Budget::new(5.0).unwrap();
    assert!(matches!(
        budget.charge(&[1.0, f64::NAN]),
        Err(RlError::InvalidParameter { .. })
    ));
    assert_eq!(budget.used(), 0.0);
    assert!(matches!(
        trial_equivalents(10, 0),
        Err(RlError::InvalidParameter { .. })
    ));
}

mod boundary_properties {
    use proptest::prelude::*;
    use rl::{BoundaryRule, ParameterBox};

    fn box_and_point() -> impl Strategy<Value = (f64, f64, f64)> {
        (-10.0..10.0f64, 0.0..5.0f64, -100.0..100.0f64)
            .prop_map(|(lo, width, x)| (lo, lo + width, x))
    }

    proptest! {
        #[test]
        fn both_rules_bring_any_point_inside_and_leave_inside_points_alone((lo, hi, x) in box_and_point()) {
            let bounds = ParameterBox::new(vec![lo], vec![hi]).unwrap();
            for rule in [BoundaryRule::Clamp, BoundaryRule::Reflect] {
                let mut point = [x];
                bounds.bring_inside(rule, &mut point);
                prop_assert!(bounds.contains(&point), "{rule:?}: {x} -> {}", point[0]);
                if (lo..=hi).contains(&x) {
                    prop_assert_eq!(point[0], x);
                }
            }
        }

        #[test]
        fn reflection_is_a_mirror_just_outside((lo, hi, x) in box_and_point()) {
            let width = hi - lo;
            prop_assume!(width > 1e-3);
            // A point within one width below the box lands as far inside as it was outside.
            let depth = (x.abs() % 1.0) * width;
            let bounds = ParameterBox::new(vec![lo], vec![hi]).unwrap();
            let mut point = [lo - depth];
            bounds.bring_inside(BoundaryRule::Reflect, &mut point);
            prop_assert!((point[0] - (lo + depth)).abs() < 1e-9);
        }
    }
}

#[test]
fn kept_elites_are_asked_again_and_compete_with_the_new_samples() {
    let problem = Quadratic::sphere(4);
    let config = CemConfig {
        reevaluated_elites: 2,
        seed: 3,
        ..CemConfig::default()
    };
    let mut c = Cem::new(config, problem.bounds(), vec![0.0; 4], &[2.0; 4], 1000.0).unwrap();
    let first = c.ask().unwrap();
    assert_eq!(first.len(), 21);
    let scores: Vec<f64> = first.iter().map(|x| problem.score(x, &[0.0; 4])).collect();
    c.tell(&scores, &[1.0; 21]).unwrap();
    // The two best samples (not the incumbent) are kept, best first.
    let mut order: Vec<usize> = (1..21).collect();
    order.sort_by(|&a, &b| scores[b].total_cmp(&scores[a]));
    assert_eq!(
        c.kept_elites(),
        &[first[order[0]].clone(), first[order[1]].clone()]
    );
    let second = c.ask().unwrap();
    assert_eq!(second.len(), 23);
    assert_eq!(&second[1..3], c.kept_elites());
    let too_many = CemConfig {
        reevaluated_elites: 5,
        ..CemConfig::default()
    };
    assert!(matches!(
        Cem::new(too_many, problem.bounds(), vec![0.0; 4], &[2.0; 4], 10.0),
        Err(RlError::InvalidParameter {
            name: "reevaluated_elites",
            ..
        })
    ));
}

#[test]
fn re_evaluating_elites_still_converges_on_independent_noise() {
    // Without common random numbers (every candidate its own scenarios) a lucky sample's score
    // decides the refit; re-evaluated elites must repeat it. Measured here (it does not help on this
    // problem: the kept elites sit near the mean and shrink the refit variance); both must converge
    // from a start regret of 10 per seed.
    let problem = Quadratic::sphere(10);
    let independent = |optimiser: &mut Cem, seed: u64| {
        let mut k = seed * 1_000_003;
        while !optimiser.is_done() {
            let candidates = optimiser.ask().unwrap();
            let scores: Vec<f64> = candidates
                .iter()
                .map(|x| {
                    k += 1;
                    problem.score(x, &problem.scenario(k))
                })
                .collect();
            optimiser
                .tell(&scores, &vec![1.0; candidates.len()])
                .unwrap();
        }
    };
    let (mut plain, mut kept) = (0.0, 0.0);
    for seed in 1..=5 {
        for (reevaluated_elites, total) in [(0, &mut plain), (2, &mut kept)] {
            let config = CemConfig {
                reevaluated_elites,
                seed,
                ..CemConfig::default()
            };
            let mut c =
                Cem::new(config, problem.bounds(), vec![0.0; 10], &[2.0; 10], 6000.0).unwrap();
            independent(&mut c, seed);
            *total += problem.regret(c.incumbent());
        }
    }
    eprintln!(
        "total regret over 5 seeds, independent noise: plain {plain:.3}, 2 elites re-evaluated {kept:.3}"
    );
    assert!(
        plain < 10.0 && kept < 10.0,
        "total regret: kept {kept} plain {plain}"
    );
}

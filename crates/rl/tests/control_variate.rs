//! The control-variate estimator on a linear-Gaussian problem with known optimal coefficient and
//! variance reduction.

use rand::SeedableRng;
use rand::rngs::Xoshiro256PlusPlus;
use rl::{RlError, control_variate, standard_normal};

/// `X ~ N(0, 1)`, `Y = 2 + 3 X + e`, `e ~ N(0, 1)`: `E[Y] = 2`, `c* = Cov(X, Y) / Var(X) = 3`,
/// `rho^2 = 9 / 10`, so the optimal control variate removes 90% of `Var(Y) = 10`.
fn samples(n: usize, seed: u64) -> (Vec<f64>, Vec<f64>) {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let x: Vec<f64> = (0..n).map(|_| standard_normal(&mut rng)).collect();
    let y = x
        .iter()
        .map(|&x| 2.0 + 3.0 * x + standard_normal(&mut rng))
        .collect();
    (y, x)
}

#[test]
fn the_coefficient_and_the_reduction_match_the_analytic_ones() {
    let (y, x) = samples(20_000, 1);
    let e = control_variate(&y, &x, 0.0).unwrap();
    // Standard errors at n = 20 000: about 0.007 for c and 0.0014 for the reduction.
    assert!((e.coefficient - 3.0).abs() < 0.03, "c = {}", e.coefficient);
    assert!(
        (e.variance_reduction - 0.9).abs() < 0.006,
        "reduction {}",
        e.variance_reduction
    );
    assert!((e.standard_error / e.plain_standard_error - 0.1f64.sqrt()).abs() < 0.01);
    assert!((e.mean - 2.0).abs() < 4.0 * e.standard_error);
}

#[test]
fn the_adjusted_mean_is_unbiased_with_a_tenth_of_the_variance() {
    // 400 replicates of 50 samples: the spread of the estimates, not their own error bars.
    let (mut adjusted, mut plain) = (Vec::new(), Vec::new());
    for seed in 0..400 {
        let (y, x) = samples(50, 100 + seed);
        let e = control_variate(&y, &x, 0.0).unwrap();
        adjusted.push(e.mean);
        plain.push(e.plain_mean);
    }
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let variance = |v: &[f64]| {
        let m = mean(v);
        v.iter().map(|a| (a - m) * (a - m)).sum::<f64>() / (v.len() - 1) as f64
    };
    // Var of the plain mean is 10 / 50 = 0.2; of the adjusted one about 1 / 50 = 0.02.
    let ratio = variance(&adjusted) / variance(&plain);
    assert!(ratio > 0.07 && ratio < 0.14, "variance ratio {ratio}");
    let standard_error = (variance(&adjusted) / 400.0).sqrt();
    assert!((mean(&adjusted) - 2.0).abs() < 4.0 * standard_error);
}

#[test]
fn an_uncorrelated_control_changes_little_and_a_constant_one_nothing() {
    let (y, _) = samples(5000, 7);
    let (_, unrelated) = samples(5000, 8);
    let e = control_variate(&y, &unrelated, 0.0).unwrap();
    assert!(
        e.variance_reduction.abs() < 0.005,
        "reduction {}",
        e.variance_reduction
    );
    let constant = vec![1.0; y.len()];
    let e = control_variate(&y, &constant, 1.0).unwrap();
    assert_eq!(e.coefficient, 0.0);
    assert_eq!(e.mean, e.plain_mean);
}

#[test]
fn bad_inputs_are_typed_errors() {
    assert!(matches!(
        control_variate(&[1.0, 2.0], &[1.0], 0.0),
        Err(RlError::LengthMismatch { .. })
    ));
    assert!(matches!(
        control_variate(&[1.0], &[1.0], 0.0),
        Err(RlError::Empty(_))
    ));
    assert!(matches!(
        control_variate(&[1.0, f64::NAN], &[1.0, 2.0], 0.0),
        Err(RlError::InvalidParameter { .. })
    ));
    assert!(matches!(
        control_variate(&[1.0, 2.0], &[1.0, 2.0], f64::INFINITY),
        Err(RlError::InvalidParameter { .. })
    ));
    assert!(matches!(
        control_variate(&[f64::MAX, -f64::MAX], &[1.0, 2.0], 0.0),
        Err(RlError::InvalidParameter { .. })
    ));
}

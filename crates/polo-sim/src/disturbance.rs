//! Random water disturbance (Ornstein-Uhlenbeck currents) and vision noise.

use rand::RngExt;
use rand::rngs::Xoshiro256PlusPlus;

use crate::config::DisturbanceConfig;
use crate::math::{Vec2, wrap_angle};
use crate::state::{Observation, Pose};

/// A standard normal sample (Box-Muller; one of the pair is discarded to keep the stream simple).
pub(crate) fn standard_normal(rng: &mut Xoshiro256PlusPlus) -> f64 {
    // 1 - U lies in (0, 1], so the logarithm is finite.
    let u1 = 1.0 - rng.random::<f64>();
    let u2 = rng.random::<f64>();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// Bound on `|standard_normal|`: `1 - U >= 2^-53`, so `sqrt(-2 ln(1 - U)) <= sqrt(106 ln 2) = 8.5717`.
const MAX_NORMAL: f64 = 8.572;

/// Largest magnitude (with a margin for rounding) an OU component of stationary standard deviation
/// `std` and step coefficients `(decay, kick)` can reach from a stationary start: the fixed point of
/// `x -> decay x + kick MAX_NORMAL`, itself at least the largest stationary sample `std MAX_NORMAL`.
pub(crate) fn ou_reach(std: f64, (decay, kick): (f64, f64)) -> f64 {
    let fixed_point = if decay < 1.0 {
        MAX_NORMAL * kick / (1.0 - decay)
    } else {
        f64::INFINITY
    };
    fixed_point.max(MAX_NORMAL * std) * (1.0 + 1e-6)
}

/// Exact discretisation of an Ornstein-Uhlenbeck process over `period` (s): decay factor and the
/// standard deviation of the innovation, for stationary standard deviation `std`.
pub(crate) fn ou_coefficients(std: f64, correlation_time: f64, period: f64) -> (f64, f64) {
    let decay = (-period / correlation_time).exp();
    (decay, std * (1.0 - decay * decay).sqrt())
}

/// Advances one OU component `x` with coefficients from [`ou_coefficients`].
#[inline]
pub(crate) fn ou_step(x: f64, decay: f64, kick: f64, rng: &mut Xoshiro256PlusPlus) -> f64 {
    x * decay + kick * standard_normal(rng)
}

/// A stationary OU sample (the current at a reset).
pub(crate) fn ou_stationary(std: f64, rng: &mut Xoshiro256PlusPlus) -> f64 {
    std * standard_normal(rng)
}

/// Uniform noise in `[-half, half]`, or exactly 0 without drawing when `half == 0`.
fn uniform(half: f64, rng: &mut Xoshiro256PlusPlus) -> f64 {
    if half > 0.0 {
        rng.random_range(-half..=half)
    } else {
        0.0
    }
}

/// What the players see of the true poses and disk centre.
pub(crate) fn observe(
    config: &DisturbanceConfig,
    fish: [Pose; 3],
    disk: Vec2,
    rng: &mut Xoshiro256PlusPlus,
) -> Observation {
    let p = config.vision_position_noise;
    let h = config.vision_heading_noise;
    let mut noisy = |v: Vec2| Vec2::new(v.x + uniform(p, rng), v.y + uniform(p, rng));
    let fish = fish.map(|pose| {
        let position = noisy(pose.position);
        Pose {
            position,
            heading: pose.heading,
        }
    });
    let disk = noisy(disk);
    let fish = fish.map(|pose| Pose {
        position: pose.position,
        heading: wrap_angle(pose.heading + uniform(h, rng)),
    });
    Observation { fish, disk }
}

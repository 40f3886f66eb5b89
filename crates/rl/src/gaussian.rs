//! Standard normal draws for the optimisers, from a caller-supplied random stream.

use rand::{Rng, RngExt};

/// One draw of a standard normal variable by the Box-Muller transform (Box and Muller, "A note on
/// the generation of random normal deviates", Ann. Math. Statist. 1958).
///
/// Consumes exactly two `f64` from `rng` and discards the second normal of the pair, so the number of
/// draws taken from `rng` never depends on earlier calls: a stream shared by several users stays
/// aligned.
pub fn standard_normal<R: Rng + ?Sized>(rng: &mut R) -> f64 {
    // 1 - u is in (0, 1], so the logarithm is finite.
    let u1 = 1.0 - rng.random::<f64>();
    let u2 = rng.random::<f64>();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

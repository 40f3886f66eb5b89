//! What "reproduces fuzzylite" means for the import tests that compare with fuzzylite's own outputs.

use fuzzy::engine::{EngineDefuzzifier, EngineOutput, IntegralMode};

/// How far an output of `out` may lie from fuzzylite's beyond rounding: in exact mode a centroid or
/// bisector may differ from fuzzylite's sampled value by one step of its resolution (fuzzylite's
/// sampling error, not ours); everything else must agree to rounding.
pub fn sampling_step(mode: IntegralMode, out: &EngineOutput) -> f64 {
    match (mode, out.defuzzifier) {
        (
            IntegralMode::Exact,
            EngineDefuzzifier::Centroid { resolution } | EngineDefuzzifier::Bisector { resolution },
        ) => (out.range.1 - out.range.0) / resolution as f64,
        _ => 0.0,
    }
}

/// Whether `got` reproduces fuzzylite's `want` (NaN: no output) within `step` plus 1e-9 relative.
pub fn reproduces(got: Option<f64>, want: f64, step: f64) -> bool {
    match got {
        None => want.is_nan(),
        Some(g) => (g - want).abs() <= step + 1e-9 * (1.0 + want.abs()),
    }
}

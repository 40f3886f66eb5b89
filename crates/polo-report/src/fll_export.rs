//! The learned blocker's controller as FuzzyLite Language (FLL) text, for fuzzylite and other tools.

use fuzzy::{InferenceSettings, OutputVariable, ProductRuleBase, Term};

use strategies::StrategyError;
use strategies::blocker::{Policy, StateEncoder, heading_change_variable};

/// Engine name written in the FLL file.
pub const BLOCKER_FLL_ENGINE: &str = "fishpolo_blocker";

/// Input variable names of the exported controller, in the encoder's order: the blocker's position (m)
/// and heading (rad, wrapped to `[-pi, pi]`) in the policy's [`BlockerFrame`](strategies::blocker::BlockerFrame),
/// then the defender's in the disk frame.
pub const BLOCKER_FLL_INPUTS: [&str; 6] = [
    "blocker_x",
    "blocker_y",
    "blocker_heading",
    "defender_x",
    "defender_y",
    "defender_heading",
];

/// The Mamdani controller of `policy` (one rule per state with a greedy action, min implication, max
/// aggregation, centroid) as FLL text via `fuzzy::fll::export`.
///
/// The rule base is built exactly as [`BlockerController`](strategies::blocker::BlockerController) builds
/// it (the tests compare the two), then converted to a general Mamdani system. A policy's support mode
/// (pushing the disk while the defender is far) is a switch around the controller, and its blocking
/// point's lateral shift moves the point the heading change turns from: neither is a fuzzy rule, and
/// neither is part of the FLL text.
pub fn policy_fll(policy: &Policy) -> Result<String, StrategyError> {
    policy.validate()?;
    let encoder = StateEncoder::new(policy.state.clone())?;
    let consequents = policy.greedy.iter().map(|a| a.map(usize::from)).collect();
    let rules = ProductRuleBase::new(
        encoder.partition().clone(),
        consequents,
        fll_output(heading_change_variable()?)?,
        InferenceSettings::default(),
    )?;
    let system = rules.to_mamdani(&BLOCKER_FLL_INPUTS)?;
    Ok(fuzzy::fll::export(BLOCKER_FLL_ENGINE, &system)?)
}

/// The output with FLL-safe term names (`SHARP-LEFT` becomes `SHARP_LEFT`: FLL names cannot hold `-`);
/// everything else is kept.
fn fll_output(output: OutputVariable) -> Result<OutputVariable, StrategyError> {
    let terms = output
        .terms()
        .iter()
        .map(|t| Term::new(t.name.replace('-', "_"), t.mf.clone()))
        .collect();
    let (min, max) = output.range();
    Ok(OutputVariable::new(output.name(), min, max, terms)?
        .with_defuzzifier(output.defuzzifier())?
        .with_default(output.default_value())?
        .with_fallback_resolution(output.fallback_resolution())?
        .with_lock_range(output.lock_range()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use fuzzy::fll::{MamdaniImportOptions, import_mamdani};
    use rand::rngs::Xoshiro256PlusPlus;
    use rand::{RngExt, SeedableRng};
    use strategies::Vec2;
    use strategies::blocker::{BlockerController, HeadingActionConfig, JOINT_STATES, StateConfig};

    fn synthetic_policy() -> Policy {
        Policy {
            greedy: (0..JOINT_STATES)
                .map(|i| (i % 7 != 0).then_some(((i * 31 + i / 72) % 5) as u8))
                .collect(),
            state: StateConfig::default(),
            heading: HeadingActionConfig::default(),
            gate: Vec2::new(1.5, 0.0),
            support: None,
            block_lateral: 0.0,
        }
    }

    #[test]
    fn exported_controller_reimports_and_agrees() {
        let policy = synthetic_policy();
        let text = policy_fll(&policy).unwrap();
        assert!(text.starts_with(&format!("Engine: {BLOCKER_FLL_ENGINE}")));
        for name in BLOCKER_FLL_INPUTS {
            assert!(text.contains(&format!("InputVariable: {name}")), "{name}");
        }
        let rules = text
            .lines()
            .filter(|l| l.trim_start().starts_with("rule:"))
            .count();
        assert_eq!(rules, policy.rules());

        let engine = import_mamdani(&text, MamdaniImportOptions::default()).unwrap();
        let encoder = StateEncoder::new(policy.state.clone()).unwrap();
        let controller = BlockerController::new(&encoder, &policy.greedy).unwrap();
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(5);
        let pi = std::f64::consts::PI;
        for _ in 0..50 {
            let inputs = [
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(-pi..pi),
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(-pi..pi),
            ];
            let expected = controller.heading_change(&inputs).unwrap();
            let got = engine.system.evaluate(&inputs).unwrap()[0].unwrap_or(0.0);
            assert!(
                (expected - got).abs() < 1e-9,
                "inputs {inputs:?}: controller {expected}, FLL {got}"
            );
        }
    }

    #[test]
    fn invalid_policy_is_an_error() {
        let mut policy = synthetic_policy();
        policy.greedy.pop();
        assert!(policy_fll(&policy).is_err());
    }
}

//! The learners of the ladder (issue "The learner finds the blocker", item 4), by name, and the
//! ladder's table: every learner at the same budget in trial-equivalents, its paired gain over the
//! interceptor on the tuning seeds, over replicas.
//!
//! [`learner_by_name`] is the one registry: the curves, `cargo xtask learn` and `cargo xtask curves`
//! find learners through it, so a new learner is one more arm there.

use std::fmt::Write as _;

use strategies::game::GameConfig;

use crate::curves::CurveSummary;
use crate::error::LabError;
use crate::learner::BlockerLearner;
use crate::option_td::SarsaOptionsLearner;
use crate::paper_q_learner::PaperQLearner;
use crate::policy_search_learner::{PolicySearchLearner, PolicySearchSettings};
use crate::training::Preset;

/// The names [`learner_by_name`] knows, in ladder order.
pub const LEARNER_NAMES: [&str; 11] = [
    "paper-q",
    "paper-q-faithful",
    "paper-q-selected",
    "sarsa-options",
    "cem-ts",
    "random-ts",
    "cem-constant",
    "climb-ts",
    "climb-replay-ts",
    "raced-random-ts",
    "climb-constant",
];

/// The policy-search learner named `name` (`cem-ts`, `random-ts`, `cem-constant`, `climb-ts`,
/// `climb-replay-ts`, `raced-random-ts`, `climb-constant`), or `None` for
/// another name.
///
/// # Errors
/// As [`PolicySearchLearner::new`].
pub fn policy_search_by_name(
    name: &str,
    seed: u64,
    game: &GameConfig,
    threads: usize,
) -> Option<Result<PolicySearchLearner, LabError>> {
    let settings = match name {
        "cem-ts" => PolicySearchSettings::cem_ts(),
        "random-ts" => PolicySearchSettings::random_ts(),
        "cem-constant" => PolicySearchSettings::cem_constant(),
        "climb-ts" => PolicySearchSettings::climb_ts(),
        "climb-replay-ts" => PolicySearchSettings::climb_replay_ts(),
        "raced-random-ts" => PolicySearchSettings::raced_random_ts(),
        "climb-constant" => PolicySearchSettings::climb_constant(),
        _ => return None,
    };
    Some(PolicySearchLearner::new(settings, game, seed, threads))
}

/// The paper-Q learner named `name` (`paper-q`: the default preset's learned rules;
/// `paper-q-faithful`: the paper as written; `paper-q-selected`: the default preset with its
/// end-of-training selection, *selected*, not learned), or `None` for another name.
///
/// # Errors
/// As [`PaperQLearner::new`].
pub fn paper_q_by_name(
    name: &str,
    seed: u64,
    game: &GameConfig,
    threads: usize,
) -> Option<Result<PaperQLearner, LabError>> {
    let (preset, selection) = match name {
        "paper-q" => (Preset::Default, false),
        "paper-q-faithful" => (Preset::Faithful, false),
        "paper-q-selected" => (Preset::Default, true),
        _ => return None,
    };
    Some(PaperQLearner::new(
        name, preset, selection, game, seed, threads,
    ))
}

/// The learner named `name` (one of [`LEARNER_NAMES`]) for the replica `seed` in `game`, playing on
/// `threads` threads (its results do not depend on it).
///
/// # Errors
/// [`LabError::UnknownChoice`] for an unknown name, and the learner's construction errors.
pub fn learner_by_name(
    name: &str,
    seed: u64,
    game: &GameConfig,
    threads: usize,
) -> Result<Box<dyn BlockerLearner>, LabError> {
    if let Some(learner) = policy_search_by_name(name, seed, game, threads) {
        return Ok(Box::new(learner?));
    }
    if let Some(learner) = paper_q_by_name(name, seed, game, threads) {
        return Ok(Box::new(learner?));
    }
    if name == "sarsa-options" {
        return Ok(Box::new(SarsaOptionsLearner::new(seed, game, threads)?));
    }
    Err(LabError::UnknownChoice {
        what: "learner",
        given: name.to_owned(),
        expected: "paper-q, paper-q-faithful, paper-q-selected, sarsa-options, cem-ts, random-ts, cem-constant, climb-ts, climb-replay-ts, raced-random-ts or climb-constant",
    })
}

/// The ladder as a Markdown table: for each learner, its row at the largest budget it reached, with
/// today's shipped policy's gain as the last row when known (`shipped`: gain and its standard
/// error).
pub fn ladder_markdown(summaries: &[CurveSummary], shipped: Option<(f64, f64)>) -> String {
    let mut out = String::from(
        "| learner | budget (trial-eq.) | mean used | replicas | mean gain | min | max | SD over replicas |\n\
         |---|---:|---:|---:|---:|---:|---:|---:|\n",
    );
    let mut names: Vec<&str> = Vec::new();
    for s in summaries {
        if !names.contains(&s.learner.as_str()) {
            names.push(&s.learner);
        }
    }
    for name in names {
        let Some(last) = summaries
            .iter()
            .filter(|s| s.learner == name)
            .max_by(|a, b| a.budget.total_cmp(&b.budget))
        else {
            continue;
        };
        let _ = writeln!(
            out,
            "| {} | {:.0} | {:.0} | {} | {:+.4} | {:+.4} | {:+.4} | {:.4} |",
            last.learner,
            last.budget,
            last.mean_used,
            last.replicas,
            last.mean_gain,
            last.min_gain,
            last.max_gain,
            last.sd_gain
        );
    }
    if let Some((gain, se)) = shipped {
        let _ = writeln!(
            out,
            "| today's shipped policy (selected) | - | - | - | {gain:+.4} (SE {se:.4}) | | | |"
        );
    }
    out
}

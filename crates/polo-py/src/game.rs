//! Game settings from Python keywords, and the Rust game's own trial and evaluation for comparisons.

use std::collections::HashMap;

use numpy::{PyArray1, PyArrayMethods};
use polo_lab::evaluation::{EvalRow, PairedComparison, TrialResult};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use strategies::blocker::{
    ActionReference, BlockerKind, HeadingActionConfig, RewardConfig, make_brain,
};
use strategies::env::ScriptedBlocker;
use strategies::{GameConfig, run_trial as rust_run_trial};

use crate::error::{to_py, value_error};
use crate::policy::LearnedPolicy;

/// The game of the Python keywords: the default [`GameConfig`] with `max_steps`, calm water and exact
/// vision unless `noise`, the defender on or parked, reward magnitudes overridden by name, and the
/// physics sub-step `substep` (s; it must divide the 0.1 s control period, checked by the world). The
/// keywords' default sub-step, 0.01 s, is written as a literal so Python's signatures show it; it is
/// `polo_sim::PhysicsConfig`'s default (tested below).
pub fn game_config(
    max_steps: u32,
    noise: bool,
    defender: bool,
    reward: Option<&HashMap<String, f64>>,
    substep: f64,
) -> PyResult<GameConfig> {
    let mut cfg = GameConfig {
        max_steps,
        defender_enabled: defender,
        ..GameConfig::default()
    };
    cfg.world.physics.dt = substep;
    if !noise {
        cfg.world.disturbance = polo_sim::DisturbanceConfig::CALM;
    }
    if let Some(overrides) = reward {
        cfg.reward = reward_config(overrides)?;
    }
    cfg.validate().map_err(to_py)?;
    cfg.world
        .validate()
        .map_err(|e| value_error(e.to_string()))?;
    Ok(cfg)
}

/// [`RewardConfig::default`] with the named fields replaced; unknown names and invalid values raise.
fn reward_config(overrides: &HashMap<String, f64>) -> PyResult<RewardConfig> {
    let mut r = RewardConfig::default();
    let mut names: Vec<_> = overrides.keys().collect();
    names.sort();
    for name in names {
        let value = overrides[name];
        let slot = match name.as_str() {
            "cross_between" => &mut r.cross_between,
            "defender_turned_away" => &mut r.defender_turned_away,
            "turn_away_angle" => &mut r.turn_away_angle,
            "force_radius" => &mut r.force_radius,
            "defender_holds_disk" => &mut r.defender_holds_disk,
            "hold_distance" => &mut r.hold_distance,
            "goal" => &mut r.goal,
            "approach_defender" => &mut r.approach_defender,
            "block_ahead" => &mut r.block_ahead,
            "blocker_touches_disk" => &mut r.blocker_touches_disk,
            other => return Err(value_error(format!("unknown reward term `{other}`"))),
        };
        *slot = value;
    }
    r.validate().map_err(to_py)?;
    Ok(r)
}

/// The heading-action settings: the default (offsets from the defender's blocking point) or the
/// literal `"own_heading"` reading.
pub fn heading_config(reference: &str) -> PyResult<HeadingActionConfig> {
    let reference = match reference {
        "blocking_point" => ActionReference::BlockingPoint,
        "own_heading" => ActionReference::OwnHeading,
        other => {
            return Err(value_error(format!(
                "heading_reference `{other}` is not `blocking_point` or `own_heading`"
            )));
        }
    };
    Ok(HeadingActionConfig {
        reference,
        ..HeadingActionConfig::default()
    })
}

/// The blocker kind of a Python name.
pub fn blocker_kind(name: &str) -> PyResult<BlockerKind> {
    name.parse().map_err(to_py)
}

/// Checks that a policy is given exactly when the blocker `kind` plays one (`learned`, `forward`,
/// `shuffled`): a policy next to a baseline would be ignored without a word.
pub fn check_policy_use(kind: BlockerKind, has_policy: bool) -> PyResult<()> {
    let plays_policy = matches!(
        kind,
        BlockerKind::Learned | BlockerKind::Forward | BlockerKind::Shuffled
    );
    match (plays_policy, has_policy) {
        (true, false) => Err(value_error(format!(
            "blocker `{kind}` needs a policy (fishpolo.load_policy)"
        ))),
        (false, true) => Err(value_error(format!(
            "blocker `{kind}` plays no policy: give the policy with blocker=\"learned\""
        ))),
        _ => Ok(()),
    }
}

/// The cores this process may use.
pub fn cores() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// Plays one trial of the Rust game (`strategies::run_trial`) and returns a dict: `steps`, `goal`,
/// `rewards` (numpy float64, one per step), `total_reward` and `observed` (numpy float64 of shape
/// (steps, 3, 3): each step's observed x, y (m) and heading (rad) of the three fish in the world frame,
/// only for a scripted blocker).
///
/// The blocker is `blocker` (`none`, `random`, `handcoded`, `learned` with `policy`), or, when
/// `actions` (indices 0..5) or `changes` (rad) are given, a brain scripted with those heading changes.
#[pyfunction]
#[pyo3(signature = (seed, blocker = "handcoded", policy = None, actions = None, changes = None,
    max_steps = 3000, noise = true, defender = true, reward = None, heading_reference = "blocking_point",
    substep = 0.01))]
#[allow(clippy::too_many_arguments)]
pub fn run_trial<'py>(
    py: Python<'py>,
    seed: u64,
    blocker: &str,
    policy: Option<PyRef<'_, LearnedPolicy>>,
    actions: Option<Vec<i64>>,
    changes: Option<Vec<f64>>,
    max_steps: u32,
    noise: bool,
    defender: bool,
    reward: Option<HashMap<String, f64>>,
    heading_reference: &str,
    substep: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let cfg = game_config(max_steps, noise, defender, reward.as_ref(), substep)?;
    let heading = heading_config(heading_reference)?;
    if policy.is_some() && (actions.is_some() || changes.is_some()) {
        return Err(value_error(
            "a scripted blocker (actions or changes) plays no policy: give one or the other",
        ));
    }
    let scripted = match (actions, changes) {
        (Some(_), Some(_)) => return Err(value_error("give either actions or changes, not both")),
        (Some(a), None) => {
            let indices = a
                .iter()
                .map(|&i| usize::try_from(i).map_err(|_| value_error(format!("action {i} < 0"))))
                .collect::<PyResult<Vec<_>>>()?;
            Some(ScriptedBlocker::from_actions(heading, &indices).map_err(to_py)?)
        }
        (None, Some(c)) => Some(ScriptedBlocker::new(heading, c).map_err(to_py)?),
        (None, None) => None,
    };
    let dict = PyDict::new(py);
    let (report, rewards, seen) = match scripted {
        Some(mut brain) => {
            let (report, rewards) = py
                .detach(|| metered_trial(&cfg, &mut brain, seed))
                .map_err(to_py)?;
            (report, rewards, Some(brain.seen))
        }
        None => {
            let kind = blocker_kind(blocker)?;
            check_policy_use(kind, policy.is_some())?;
            let policy = policy.as_ref().map(|p| p.policy().clone());
            let mut brain = make_brain(kind, policy.as_ref()).map_err(to_py)?;
            let (report, rewards) = metered_trial(&cfg, brain.as_mut(), seed).map_err(to_py)?;
            (report, rewards, None)
        }
    };
    dict.set_item("steps", report.steps)?;
    dict.set_item("goal", report.outcome.is_goal())?;
    dict.set_item("total_reward", rewards.iter().sum::<f64>())?;
    dict.set_item("rewards", PyArray1::from_vec(py, rewards))?;
    if let Some(seen) = seen {
        let flat: Vec<f64> = seen
            .iter()
            .flat_map(|o| {
                o.fish
                    .iter()
                    .flat_map(|p| [p.position.x, p.position.y, p.heading])
            })
            .collect();
        let array = PyArray1::from_vec(py, flat).reshape([seen.len(), 3, 3])?;
        dict.set_item("observed", array)?;
    }
    Ok(dict)
}

/// The offence's win rate with a Rust blocker over `trials` seeds from `first_seed` (the held-out seeds
/// from 1 000 000 by default), by `polo_lab::evaluation::play`: a dict with `blocker`, `trials`,
/// `wins`, `win_rate`, `ci95` (Wilson), `mean_steps_to_goal`, `mean_total_reward`, and per trial
/// `seeds` (uint64) and `goals` (bool: the offence scored), for paired comparisons. `threads`: 0 for
/// every core, and at most the cores are used. A policy goes with `learned` (`forward`, `shuffled`).
#[pyfunction]
#[pyo3(signature = (blocker, trials, first_seed = polo_lab::evaluation::HELD_OUT_SEED_BASE,
    policy = None, max_steps = 3000, noise = true, threads = 0, substep = 0.01))]
#[allow(clippy::too_many_arguments)]
pub fn evaluate<'py>(
    py: Python<'py>,
    blocker: &str,
    trials: u64,
    first_seed: u64,
    policy: Option<PyRef<'_, LearnedPolicy>>,
    max_steps: u32,
    noise: bool,
    threads: usize,
    substep: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let cfg = game_config(max_steps, noise, true, None, substep)?;
    let kind = blocker_kind(blocker)?;
    check_policy_use(kind, policy.is_some())?;
    let policy = policy.as_ref().map(|p| p.policy().clone());
    let end = first_seed
        .checked_add(trials)
        .ok_or_else(|| value_error("first_seed + trials overflows"))?;
    // Every core for 0, and never more threads than cores: the results do not depend on the thread
    // count, and more threads than cores would only take turns on them.
    let threads = if threads == 0 {
        cores()
    } else {
        threads.min(cores())
    };
    let results = py
        .detach(|| {
            polo_lab::evaluation::play(&cfg, kind, policy.as_ref(), first_seed..end, threads)
        })
        .map_err(to_py)?;
    let row = EvalRow::from_results(kind.name(), &results).map_err(to_py)?;
    let dict = PyDict::new(py);
    dict.set_item("blocker", row.blocker)?;
    dict.set_item("trials", row.trials)?;
    dict.set_item("wins", row.wins)?;
    dict.set_item("win_rate", row.win_rate)?;
    dict.set_item("ci95", row.ci95)?;
    dict.set_item("mean_steps_to_goal", row.mean_steps_to_goal)?;
    dict.set_item("mean_total_reward", row.mean_total_reward)?;
    let seeds: Vec<u64> = results.iter().map(|r| r.seed).collect();
    let goals: Vec<bool> = results.iter().map(TrialResult::won).collect();
    dict.set_item("seeds", PyArray1::from_vec(py, seeds))?;
    dict.set_item("goals", PyArray1::from_vec(py, goals))?;
    Ok(dict)
}

/// Paired comparison of two blockers from the offence's result on each shared seed (`first[i]` and
/// `second[i]` on the same seed), by `polo_lab::evaluation::PairedComparison`: a dict with `first`,
/// `second`, `trials`, `both`, `first_only`, `second_only`, `difference` (first's win rate minus the
/// second's), `ci95` (paired), `mcnemar_p` (exact, two-sided) and `detectable_difference` (the
/// smallest difference these discordant seeds could show at p < 0.05, or None).
#[pyfunction]
#[pyo3(signature = (first, second, first_name = "first", second_name = "second"))]
pub fn compare<'py>(
    py: Python<'py>,
    first: Vec<bool>,
    second: Vec<bool>,
    first_name: &str,
    second_name: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let c = PairedComparison::from_wins(first_name, &first, second_name, &second).map_err(to_py)?;
    let dict = PyDict::new(py);
    dict.set_item("first", &c.first)?;
    dict.set_item("second", &c.second)?;
    dict.set_item("trials", c.trials)?;
    dict.set_item("both", c.both)?;
    dict.set_item("first_only", c.first_only)?;
    dict.set_item("second_only", c.second_only)?;
    dict.set_item("difference", c.difference)?;
    dict.set_item("ci95", c.ci95)?;
    dict.set_item("mcnemar_p", c.mcnemar_p)?;
    dict.set_item("detectable_difference", c.detectable_difference(0.05))?;
    Ok(dict)
}

/// Wilson score interval (95%) of `wins` out of `trials`, as `evaluate`'s `ci95`.
#[pyfunction]
pub fn wilson_interval(wins: u64, trials: u64) -> PyResult<(f64, f64)> {
    if wins > trials {
        return Err(value_error(format!("wins {wins} exceed trials {trials}")));
    }
    Ok(polo_lab::evaluation::wilson_interval(
        wins,
        trials,
        polo_lab::evaluation::Z_95,
    ))
}

/// One trial of `cfg` with `brain`, and the blocker's reward of every step (the game's reward terms).
fn metered_trial(
    cfg: &GameConfig,
    brain: &mut dyn strategies::BlockerBrain,
    seed: u64,
) -> Result<(strategies::TrialReport, Vec<f64>), strategies::StrategyError> {
    let mut meter = strategies::blocker::RewardMeter::new(brain, cfg.reward.clone());
    let report = rust_run_trial(cfg, &mut meter, seed, false)?;
    Ok((report, meter.step_rewards().to_vec()))
}

#[cfg(test)]
mod tests {
    /// The Python keywords' default `substep = 0.01` is the Rust world's default sub-step.
    #[test]
    fn the_default_substep_is_the_worlds() {
        assert_eq!(polo_sim::WorldConfig::default().physics.dt, 0.01);
    }
}

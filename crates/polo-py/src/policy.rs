//! The learned fuzzy blocker from `cargo xtask train`, loadable and playable from Python.

use std::path::PathBuf;

use polo_lab::LabError;
use polo_lab::training::{TrainConfig, Trainer};
use polo_sim::FishCommand;
use pyo3::prelude::*;
use rand::SeedableRng;
use rand::rngs::Xoshiro256PlusPlus;
use strategies::blocker::{ControllerBlocker, Policy, Variant};
use strategies::game::BLOCKER_STREAM;
use strategies::{BlockerBrain, GameConfig, StrategyError};

use crate::core::Core;
use crate::error::{to_py, value_error};

/// A learned blocker policy (the greedy table and its settings) and its Mamdani controller.
///
/// `act(env)` gives the gait command the Rust game's learned blocker would give in the environment's
/// current state, as `numpy.array([speed_level, turn_level])`: step a `BlockerEnv(action_type="command")`
/// with it to play the Rust game's learned trial from Python. The controller's decision hold restarts
/// at the first step of every trial.
#[pyclass(module = "fishpolo._core", unsendable)]
#[derive(Clone)]
pub struct LearnedPolicy {
    policy: Policy,
    brain: ControllerBlocker,
    rng: Xoshiro256PlusPlus,
    path: PathBuf,
}

impl LearnedPolicy {
    /// The loaded policy.
    pub fn policy(&self) -> &Policy {
        &self.policy
    }

    /// A fresh controller brain of the policy.
    pub fn brain(&self) -> Result<ControllerBlocker, StrategyError> {
        ControllerBlocker::new(&self.policy)
    }
}

#[pymethods]
impl LearnedPolicy {
    /// The command `[speed_level, turn_level]` for the blocker of `env` (a `Core`) now.
    fn act(&mut self, env: PyRef<'_, Core>) -> PyResult<(u8, u8)> {
        if env.game.steps() == 0 {
            // A new trial: forget the held decision of the last one.
            self.brain.end_trial();
        }
        let FishCommand {
            speed_level,
            turn_level,
        } = self
            .brain
            .act(&env.observation(), &mut self.rng)
            .map_err(|e| value_error(format!("learned blocker: {e}")))?;
        Ok((speed_level, turn_level))
    }

    /// A copy that continues exactly, its held decision included (`copy.copy` / `copy.deepcopy`).
    fn __copy__(&self) -> Self {
        self.clone()
    }

    /// As `__copy__`: the policy shares nothing with Python objects.
    fn __deepcopy__(&self, _memo: &Bound<'_, PyAny>) -> Self {
        self.clone()
    }

    /// Forgets the held decision (the start of a trial).
    fn reset(&mut self) {
        self.brain.end_trial();
    }

    /// Number of joint states with a rule.
    #[getter]
    fn rules(&self) -> usize {
        self.policy.rules()
    }

    /// Control steps each decision is held.
    #[getter]
    fn hold_steps(&self) -> u32 {
        self.policy.heading.hold_steps
    }

    /// Distance (m) from the defender to the disk beyond which the blocker pushes the disk, or `None`
    /// when the policy never does (its policy selection kept blocking).
    #[getter]
    fn push_beyond(&self) -> Option<f64> {
        self.policy.support.map(|s| s.beyond)
    }

    /// Shift (m) of the blocking point toward the side of the defender's heading line the disk is on
    /// (0: the hand-coded interceptor's point).
    #[getter]
    fn block_lateral(&self) -> f64 {
        self.policy.block_lateral
    }

    /// The file the policy was read from.
    #[getter]
    fn path(&self) -> PathBuf {
        self.path.clone()
    }

    fn __repr__(&self) -> String {
        format!(
            "LearnedPolicy({:?}, rules={}, hold_steps={}, push_beyond={:?}, block_lateral={})",
            self.path,
            self.policy.rules(),
            self.policy.heading.hold_steps,
            self.push_beyond(),
            self.policy.block_lateral
        )
    }
}

/// Reads a policy file written by `cargo xtask train` (`runs/<name>/policy.bin`). Missing files
/// raise `OSError`; truncated, corrupt or wrong-version files `ValueError`, and so does a policy
/// learned for another tank or gate than the game of the Python environments (the default one): it
/// would steer against the wrong goal.
#[pyfunction]
pub fn load_policy(path: PathBuf) -> PyResult<LearnedPolicy> {
    let policy = Policy::load_for(&path, &GameConfig::default()).map_err(to_py)?;
    let brain = ControllerBlocker::new(&policy).map_err(to_py)?;
    Ok(LearnedPolicy {
        policy,
        brain,
        rng: Xoshiro256PlusPlus::seed_from_u64(BLOCKER_STREAM),
        path,
    })
}

/// Trains the fuzzy Q-learning blocker (`polo_lab::training::Trainer`, the paper's variant by
/// default, or `"fuzzyq"`) for `trials` trials of `max_steps` steps from run seed `seed` and writes its
/// policy to `path`, as `cargo xtask train` does (one replica); returns the number of rules.
#[pyfunction]
#[pyo3(signature = (path, trials, seed = 1, max_steps = 3000, variant = "paper"))]
pub fn train_policy(
    py: Python<'_>,
    path: PathBuf,
    trials: usize,
    seed: u64,
    max_steps: u32,
    variant: &str,
) -> PyResult<usize> {
    let variant: Variant = variant.parse().map_err(to_py)?;
    if trials < 1 {
        return Err(value_error("trials must be at least 1"));
    }
    let game = GameConfig {
        max_steps,
        ..GameConfig::default()
    };
    let policy = py
        .detach(|| -> Result<Policy, LabError> {
            let mut trainer = Trainer::new(TrainConfig::new(game, trials, seed, variant))?;
            trainer.run_to_end(&mut |_| {})?;
            trainer.policy()
        })
        .map_err(to_py)?;
    policy.save(&path).map_err(to_py)?;
    Ok(policy.rules())
}

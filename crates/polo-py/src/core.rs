//! `Core`: one game for `BlockerEnv` and the parallel environment.

use std::collections::HashMap;

use numpy::{PyArray1, PyArray2, PyArrayMethods};
use polo_sim::FishCommand;
use pyo3::prelude::*;
use strategies::blocker::{HeadingAction, HeadingActionConfig};
use strategies::env::{
    ATTACKER_ORDER, BLOCKER_ORDER, Control, DEFENDER_ORDER, OBSERVATION_LEN, TeamRewardConfig,
};
use strategies::game::BLOCKER;
use strategies::{BlockerBrain, Match, MatchStep};

use crate::error::{to_py, value_error};
use crate::game::{blocker_kind, check_policy_use, game_config, heading_config};
use crate::policy::LearnedPolicy;

/// Control kind codes shared with the Python side.
pub const STRATEGY: u8 = 0;
/// A gait command: `a` = speed level, `b` = turn level.
pub const COMMAND: u8 = 1;
/// A heading change of `value` rad.
pub const HEADING: u8 = 2;
/// One of the paper's five heading changes, index `a`.
pub const DISCRETE: u8 = 3;
/// Primitive action `a` (attacker or defender).
pub const PRIMITIVE: u8 = 4;
/// The paper's five heading changes (index `a` 0..=4) and the push (index 5, [`Control::Push`]).
pub const DISCRETE_PUSH: u8 = 5;
/// The index of the push in the `DISCRETE_PUSH` actions.
pub const PUSH_ACTION: i64 = strategies::blocker::BLOCKER_ACTIONS as i64;

/// A control from its Python encoding `(kind, a, b, value)`, checked for integer ranges (the match
/// checks the rest before anything moves).
pub fn control(kind: u8, a: i64, b: i64, value: f64) -> PyResult<Control> {
    let level = |v: i64, max: u8, what: &str| {
        u8::try_from(v)
            .ok()
            .filter(|&l| l <= max)
            .ok_or_else(|| value_error(format!("{what} {v} is outside 0..={max}")))
    };
    match kind {
        STRATEGY => Ok(Control::Strategy),
        COMMAND => Ok(Control::Command(FishCommand::new(
            level(a, FishCommand::MAX_SPEED, "speed level")?,
            level(b, FishCommand::SHARPEST_RIGHT, "turn level")?,
        ))),
        HEADING => Ok(Control::Heading(value)),
        DISCRETE => usize::try_from(a)
            .ok()
            .and_then(HeadingAction::from_index)
            .map(|h| Control::Heading(h.heading_change()))
            .ok_or_else(|| value_error(format!("blocker action {a} is not one of 0, 1, 2, 3, 4"))),
        DISCRETE_PUSH if a == PUSH_ACTION => Ok(Control::Push),
        DISCRETE_PUSH => control(DISCRETE, a, b, value).map_err(|_| {
            value_error(format!(
                "blocker action {a} is not one of 0, 1, 2, 3, 4 (heading changes) or 5 (push)"
            ))
        }),
        PRIMITIVE => Ok(Control::Primitive(level(a, 3, "primitive action")?)),
        other => Err(value_error(format!("unknown control kind {other}"))),
    }
}

/// A brain for the blocker's hand-coded strategy: a Rust baseline or a learned policy (`blocker`
/// `learned`, which needs `policy`; a policy with any other blocker raises).
pub fn strategy_brain(
    blocker: &str,
    policy: Option<&LearnedPolicy>,
) -> PyResult<Box<dyn BlockerBrain + Send>> {
    use strategies::blocker::{
        BlockerKind, IdleBlocker, InterceptorBlocker, InterceptorConfig, RandomBlocker,
    };
    let kind = blocker_kind(blocker)?;
    check_policy_use(kind, policy.is_some())?;
    Ok(match (kind, policy) {
        (BlockerKind::Learned, Some(p)) => Box::new(p.brain().map_err(to_py)?),
        (BlockerKind::None, _) => Box::new(IdleBlocker),
        (BlockerKind::Random, _) => {
            Box::new(RandomBlocker::new(HeadingActionConfig::default()).map_err(to_py)?)
        }
        (BlockerKind::HandCoded, _) => {
            Box::new(InterceptorBlocker::new(InterceptorConfig::default()).map_err(to_py)?)
        }
        (kind, _) => {
            return Err(value_error(format!(
                "blocker `{kind}` is a control of fishpolo.run_trial and fishpolo.evaluate; \
                 the environments play a policy as `learned`"
            )));
        }
    })
}

/// What `step_all` returns: observations, rewards, terminated, truncated.
type AllStep<'py> = (Bound<'py, PyArray2<f64>>, (f64, f64, f64), bool, bool);

/// Observation orders of the three roles, by fish index.
pub const ORDERS: [[usize; 3]; 3] = [ATTACKER_ORDER, BLOCKER_ORDER, DEFENDER_ORDER];

/// A game stepped from Python (see `fishpolo.BlockerEnv` and `fishpolo.parallel_env`).
#[pyclass(module = "fishpolo._core", unsendable)]
pub struct Core {
    pub(crate) game: Match,
    repeat: u32,
}

#[pymethods]
impl Core {
    /// A game of `max_steps` control steps (0.1 s each); `noise` keeps the default water currents and
    /// vision noise (off: calm water, exact vision); `defender` plays or parks; `reward` overrides
    /// blocker reward terms by name; `team_reward` = (goal, disk progress per m) for attacker and
    /// defender; `blocker` / `policy` drive the blocker when it is left to its strategy; `repeat` control
    /// steps per `step_blocker` call; `substep` is the physics sub-step (s).
    #[new]
    #[pyo3(signature = (max_steps = 3000, noise = true, defender = true, reward = None,
        team_reward = None, blocker = "handcoded", policy = None, repeat = 1,
        heading_reference = "blocking_point", substep = 0.01))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        max_steps: u32,
        noise: bool,
        defender: bool,
        reward: Option<HashMap<String, f64>>,
        team_reward: Option<(f64, f64)>,
        blocker: &str,
        policy: Option<PyRef<'_, LearnedPolicy>>,
        repeat: u32,
        heading_reference: &str,
        substep: f64,
    ) -> PyResult<Self> {
        if repeat == 0 {
            return Err(value_error("repeat must be at least 1"));
        }
        let cfg = game_config(max_steps, noise, defender, reward.as_ref(), substep)?;
        let (goal, disk_progress) = team_reward.unwrap_or((5.0, 1.0));
        let game = Match::new(cfg)
            .map_err(to_py)?
            .with_team_reward(TeamRewardConfig {
                goal,
                disk_progress,
            })
            .map_err(to_py)?
            .with_heading(heading_config(heading_reference)?)
            .map_err(to_py)?
            .with_brain(strategy_brain(blocker, policy.as_deref())?);
        Ok(Self { game, repeat })
    }

    /// A copy that continues bit-identically (`copy.copy` / `copy.deepcopy` of an environment: a
    /// planner's look-ahead), the hand-coded or learned blocker's state included.
    fn __copy__(&self) -> PyResult<Self> {
        Ok(Self {
            game: self.game.try_clone().map_err(to_py)?,
            repeat: self.repeat,
        })
    }

    /// As `__copy__`: the game shares nothing with Python objects.
    fn __deepcopy__(&self, _memo: &Bound<'_, PyAny>) -> PyResult<Self> {
        self.__copy__()
    }

    /// Starts the trial of `seed` (the Rust game's trial of that seed); returns the blocker's
    /// observation. `record` keeps frames for `render_html`.
    #[pyo3(signature = (seed, record = false))]
    fn reset<'py>(
        &mut self,
        py: Python<'py>,
        seed: u64,
        record: bool,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        self.game.reset(seed, record).map_err(to_py)?;
        self.observe(py, BLOCKER)
    }

    /// Steps with the blocker under control `(kind, a, b, value)` and the attacker and defender on
    /// their strategies, `repeat` times (stopping at the end of the trial); returns (observation,
    /// summed blocker reward, terminated, truncated).
    fn step_blocker<'py>(
        &mut self,
        py: Python<'py>,
        kind: u8,
        a: i64,
        b: i64,
        value: f64,
    ) -> PyResult<(Bound<'py, PyArray1<f64>>, f64, bool, bool)> {
        let controls = [
            Control::Strategy,
            control(kind, a, b, value)?,
            Control::Strategy,
        ];
        let mut reward = 0.0;
        let mut last = None;
        for _ in 0..self.repeat {
            let s = self.step_checked(controls)?;
            reward += s.rewards.blocker;
            let done = s.terminated || s.truncated;
            last = Some(s);
            if done {
                break;
            }
        }
        let (terminated, truncated) = last.map_or((false, false), |s| (s.terminated, s.truncated));
        Ok((self.observe(py, BLOCKER)?, reward, terminated, truncated))
    }

    /// Steps once with one control `(kind, a, b, value)` per fish (attacker, blocker, defender);
    /// returns (observations of shape (3, OBSERVATION_LEN), one per role in that order, rewards
    /// (attacker, blocker, defender), terminated, truncated).
    fn step_all<'py>(
        &mut self,
        py: Python<'py>,
        controls: [(u8, i64, i64, f64); 3],
    ) -> PyResult<AllStep<'py>> {
        let mut parsed = [Control::Strategy; 3];
        for (slot, (kind, a, b, value)) in parsed.iter_mut().zip(controls) {
            *slot = control(kind, a, b, value)?;
        }
        let s = self.step_checked(parsed)?;
        let r = s.rewards;
        Ok((
            self.observe_all(py)?,
            (r.attacker, r.blocker, r.defender),
            s.terminated,
            s.truncated,
        ))
    }

    /// The observation of `fish` (0 attacker, 1 blocker, 2 defender) in its own order.
    fn observe<'py>(&self, py: Python<'py>, fish: usize) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let order = *ORDERS
            .get(fish)
            .ok_or_else(|| value_error(format!("fish {fish} is not 0, 1 or 2")))?;
        let mut out = [0.0; OBSERVATION_LEN];
        self.game.observe(order, &mut out).map_err(to_py)?;
        Ok(PyArray1::from_slice(py, &out))
    }

    /// The three roles' observations, shape (3, OBSERVATION_LEN): attacker, blocker, defender.
    fn observe_all<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let mut out = vec![0.0; 3 * OBSERVATION_LEN];
        for (fish, chunk) in out.chunks_mut(OBSERVATION_LEN).enumerate() {
            self.game.observe(ORDERS[fish], chunk).map_err(to_py)?;
        }
        PyArray1::from_vec(py, out).reshape([3, OBSERVATION_LEN])
    }

    /// The observed poses now, shape (3, 3): x, y (m), heading (rad) of attacker, blocker, defender in
    /// the world frame (what the players see).
    fn observed_poses<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let o = self.game.snapshot().observed;
        let flat: Vec<f64> = o
            .fish
            .iter()
            .flat_map(|p| [p.position.x, p.position.y, p.heading])
            .collect();
        PyArray1::from_vec(py, flat).reshape([3, 3])
    }

    /// Control steps played in this trial.
    #[getter]
    fn steps(&self) -> u32 {
        self.game.steps()
    }

    /// Seed of the current trial.
    #[getter]
    fn seed(&self) -> u64 {
        self.game.seed()
    }

    /// Whether the trial is over.
    #[getter]
    fn done(&self) -> bool {
        self.game.is_done()
    }

    /// The step limit (control steps).
    #[getter]
    fn max_steps(&self) -> u32 {
        self.game.config().max_steps
    }

    /// The physics sub-step (s).
    #[getter]
    fn substep(&self) -> f64 {
        self.game.config().world.physics.dt
    }

    /// Control steps per `step_blocker` call.
    #[getter]
    fn repeat(&self) -> u32 {
        self.repeat
    }

    /// An RGB frame of the tank now, shape (height, width, 3), uint8.
    fn render_rgb<'py>(
        &self,
        py: Python<'py>,
        width: u32,
        height: u32,
    ) -> PyResult<Bound<'py, numpy::PyArray3<u8>>> {
        crate::render::rgb(py, self.game.world(), width, height)
    }

    /// The replay page (self-contained HTML) of the recorded trial so far.
    fn render_html(&self) -> PyResult<String> {
        let recording = self.game.recording().ok_or_else(|| {
            value_error("no recording: reset with record=True (render_mode=\"html\")")
        })?;
        let result = if self.game.is_done() {
            format!("{} steps, seed {}", self.game.steps(), self.game.seed())
        } else {
            format!(
                "{} steps so far, seed {}",
                self.game.steps(),
                self.game.seed()
            )
        };
        let scene = polo_report::scene_from_recording(recording, "fishpolo", &result)
            .map_err(|e| value_error(e.to_string()))?;
        polo_report::replay_html(&scene).map_err(|e| value_error(e.to_string()))
    }
}

impl Core {
    fn step_checked(&mut self, controls: [Control; 3]) -> PyResult<MatchStep> {
        self.game.step(controls).map_err(to_py)
    }

    /// The observed poses of the game now, for a learned policy.
    pub(crate) fn observation(&self) -> polo_sim::Observation {
        self.game.snapshot().observed
    }
}

/// (low, high) bounds of every observation value, as two float64 arrays.
#[pyfunction]
pub fn observation_bounds<'py>(
    py: Python<'py>,
) -> (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>) {
    let (low, high) = strategies::env::observation_bounds();
    (
        PyArray1::from_slice(py, &low),
        PyArray1::from_slice(py, &high),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn controls_are_decoded_and_checked() {
        assert_eq!(control(STRATEGY, 0, 0, 0.0).unwrap(), Control::Strategy);
        assert_eq!(
            control(COMMAND, 15, 14, 0.0).unwrap(),
            Control::Command(FishCommand::new(15, 14))
        );
        assert_eq!(
            control(DISCRETE, 0, 0, 0.0).unwrap(),
            Control::Heading(std::f64::consts::FRAC_PI_2)
        );
        assert_eq!(
            control(PRIMITIVE, 3, 0, 0.0).unwrap(),
            Control::Primitive(3)
        );
        assert_eq!(control(DISCRETE_PUSH, 5, 0, 0.0).unwrap(), Control::Push);
        assert_eq!(
            control(DISCRETE_PUSH, 2, 0, 0.0).unwrap(),
            control(DISCRETE, 2, 0, 0.0).unwrap()
        );
        for (kind, a, b) in [
            (COMMAND, 16, 7),
            (COMMAND, -1, 7),
            (COMMAND, 3, 15),
            (DISCRETE, 5, 0),
            (DISCRETE, -1, 0),
            (DISCRETE_PUSH, 6, 0),
            (DISCRETE_PUSH, -1, 0),
            (PRIMITIVE, 4, 0),
            (9, 0, 0),
        ] {
            assert!(control(kind, a, b, 0.0).is_err(), "{kind} {a} {b}");
        }
    }
}

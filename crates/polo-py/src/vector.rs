//! `VectorCore`: N games stepped in one call, over threads, with the GIL released.

use numpy::{
    PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2, PyReadwriteArray1,
    PyReadwriteArray2,
};
use std::sync::Mutex;

use pyo3::prelude::*;
use strategies::env::{BLOCKER_ORDER, Control, OBSERVATION_LEN, TeamRewardConfig};
use strategies::{Match, StrategyError};

use crate::core::{COMMAND, DISCRETE, DISCRETE_PUSH, HEADING, control};
use crate::error::{to_py, value_error};
use crate::game::{cores, game_config, heading_config};

/// Most worlds one vector environment holds. Each world takes about 10 KB, so the cap is about
/// 0.7 GB: far more than two cores can step at a useful rate, and a mistyped count fails with a
/// `ValueError` instead of exhausting the machine's memory.
pub(crate) const MAX_WORLDS: usize = 1 << 16;

/// Worlds per thread below which a step stays on the calling thread (spawning costs more).
const MIN_WORLDS_PER_THREAD: usize = 16;

/// N blocker games stepped together (see `fishpolo.VectorBlockerEnv`).
///
/// A world whose trial ends starts its next one as Gymnasium's autoreset modes say: `same_step`, in
/// the step that ends the trial (the step returns the new trial's first observation and the ended
/// trial's last one separately); `next_step`, in the next step (the ending step returns the ended
/// trial's last observation; the next one ignores the world's action and returns the new trial's first
/// observation, reward 0, neither terminated nor truncated); `disabled`, when `reset_worlds` names it
/// (stepping it before is an error). Trial k of world i after `reset(seed)` is the Rust game's trial
/// of seed `seed + i + k * N`; `reset_worlds` with a seed `s` for world i restarts its count there
/// (trial k: `s + k * N`).
#[pyclass(module = "fishpolo._core", unsendable)]
pub struct VectorCore {
    games: Vec<Match>,
    /// Seed of each world's trial 0 (trial k is `bases[i] + k * N`).
    bases: Vec<u64>,
    episodes: Vec<u64>,
    /// The worlds whose trial ended and whose next trial has not started: in their next step
    /// (`next_step`) or at `reset_worlds` (`disabled`).
    pending: Vec<bool>,
    autoreset: Autoreset,
    threads: usize,
    kind: u8,
}

/// When a world whose trial ended starts its next trial (Gymnasium's `AutoresetMode`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Autoreset {
    /// In the step that ended the trial.
    SameStep,
    /// In the next step.
    NextStep,
    /// When the caller resets the world (`reset_worlds`).
    Disabled,
}

impl Autoreset {
    fn parse(name: &str) -> PyResult<Self> {
        match name {
            "same_step" => Ok(Self::SameStep),
            "next_step" => Ok(Self::NextStep),
            "disabled" => Ok(Self::Disabled),
            other => Err(value_error(format!(
                "autoreset `{other}` is not same_step, next_step or disabled"
            ))),
        }
    }
}

struct WorldStep {
    reward: f64,
    terminated: bool,
    truncated: bool,
}

#[pymethods]
impl VectorCore {
    /// `num_envs` games with the settings of `Core`; `action_type` is `discrete` (one of the five
    /// heading changes), `discrete_push` (those and 5, the push), `continuous` (heading change, rad)
    /// or `command` (speed, turn levels);
    /// `threads` = 0 uses every core; `autoreset` is `same_step`, `next_step` or `disabled`.
    #[new]
    #[pyo3(signature = (num_envs, action_type = "discrete", max_steps = 3000, noise = true,
        defender = true, threads = 0, heading_reference = "blocking_point", substep = 0.01,
        autoreset = "same_step"))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        num_envs: usize,
        action_type: &str,
        max_steps: u32,
        noise: bool,
        defender: bool,
        threads: usize,
        heading_reference: &str,
        substep: f64,
        autoreset: &str,
    ) -> PyResult<Self> {
        let autoreset = Autoreset::parse(autoreset)?;
        if num_envs == 0 {
            return Err(value_error("num_envs must be at least 1"));
        }
        if num_envs > MAX_WORLDS {
            return Err(value_error(format!(
                "num_envs must be at most {MAX_WORLDS}, got {num_envs}"
            )));
        }
        let kind = match action_type {
            "discrete" => DISCRETE,
            "discrete_push" => DISCRETE_PUSH,
            "continuous" => HEADING,
            "command" => COMMAND,
            other => {
                return Err(value_error(format!(
                    "action_type `{other}` is not discrete, discrete_push, continuous or command"
                )));
            }
        };
        let cfg = game_config(max_steps, noise, defender, None, substep)?;
        let heading = heading_config(heading_reference)?;
        let first = Match::new(cfg)
            .map_err(to_py)?
            .with_team_reward(TeamRewardConfig::default())
            .map_err(to_py)?
            .with_heading(heading)
            .map_err(to_py)?;
        let mut games = Vec::with_capacity(num_envs);
        for _ in 0..num_envs {
            // Clones share the calibrated model (the blocker is always driven by the actions).
            games.push(first.clone());
        }
        let threads = if threads == 0 { cores() } else { threads };
        let mut core = Self {
            games,
            bases: vec![0; num_envs],
            episodes: vec![0; num_envs],
            pending: vec![false; num_envs],
            autoreset,
            threads,
            kind,
        };
        core.reset(py, 0)?;
        Ok(core)
    }

    /// Resets world i to the trial of seed `seed + i`; returns the observations, shape (N, OBSERVATION_LEN).
    /// The seeds must not pass 2**64 - 1 (later trials' seeds wrap modulo 2**64).
    fn reset<'py>(&mut self, py: Python<'py>, seed: u64) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let last = self.games.len().saturating_sub(1) as u64;
        if seed.checked_add(last).is_none() {
            return Err(value_error(format!(
                "seed {seed} + {last} (the last world's) passes 2**64 - 1"
            )));
        }
        for i in 0..self.games.len() {
            self.restart(i, seed.wrapping_add(i as u64))?;
        }
        self.observations(py)
    }

    /// Starts a new trial in each world `i` where `mask[i]` (bool, shape (N,), at least one set): the
    /// trial of seed `seeds[i]` (the world's trial count restarting there) where one is given, else
    /// the world's next trial. The other worlds are left as they are, mid-trial or ended. Returns every
    /// world's observation, shape (N, OBSERVATION_LEN).
    #[pyo3(signature = (mask, seeds = None))]
    fn reset_worlds<'py>(
        &mut self,
        py: Python<'py>,
        mask: PyReadonlyArray1<'py, bool>,
        seeds: Option<Vec<Option<u64>>>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let mask = mask.as_slice().map_err(|e| value_error(e.to_string()))?;
        let n = self.games.len();
        if mask.len() != n {
            return Err(value_error(format!(
                "reset_mask must have shape ({n},), got ({},)",
                mask.len()
            )));
        }
        if !mask.contains(&true) {
            return Err(value_error("reset_mask must set at least one world"));
        }
        let seeds = seeds.unwrap_or_else(|| vec![None; n]);
        if seeds.len() != n {
            return Err(value_error(format!(
                "seeds must name one seed (or None) per world: {n}, got {}",
                seeds.len()
            )));
        }
        for i in (0..n).filter(|&i| mask[i]) {
            match seeds[i] {
                Some(seed) => self.restart(i, seed)?,
                None => self.start_next(i)?,
            }
        }
        self.observations(py)
    }

    /// Steps every world once. `actions`: int64 of shape (N,) for `discrete` and `discrete_push`,
    /// float64 (N,) for `continuous`, int64 (N, 2) for `command`. Returns (observations (N, D),
    /// rewards (N,), terminated (N,), truncated (N,), final observations (N, D): the ended trials'
    /// last observations, zero elsewhere). All actions are checked before any world moves.
    #[allow(clippy::type_complexity)]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        actions: &Bound<'py, PyAny>,
    ) -> PyResult<(
        Bound<'py, PyArray2<f64>>,
        Bound<'py, PyArray1<f64>>,
        Bound<'py, PyArray1<bool>>,
        Bound<'py, PyArray1<bool>>,
        Bound<'py, PyArray2<f64>>,
    )> {
        let controls = self.controls(actions)?;
        if self.autoreset == Autoreset::Disabled
            && let Some(world) = self.pending.iter().position(|&p| p)
        {
            return Err(value_error(format!(
                "world {world}'s trial has ended: reset it (reset_mask) before stepping it"
            )));
        }
        let arrays = StepArrays::zeros(py, self.games.len());
        let stepped = {
            let mut views = arrays.views()?;
            let rows = views.rows()?;
            let plan = self.plan();
            let worlds = Worlds {
                games: &mut self.games,
                bases: &self.bases,
                episodes: &mut self.episodes,
                pending: &mut self.pending,
            };
            py.detach(|| step_all(worlds, plan, &controls, rows))
        };
        stepped.map_err(to_py)?;
        Ok(arrays.into_tuple())
    }

    /// A copy of every world that continues bit-identically (`copy.copy` / `copy.deepcopy`).
    fn __copy__(&self) -> PyResult<Self> {
        let games = self
            .games
            .iter()
            .map(Match::try_clone)
            .collect::<Result<Vec<_>, _>>()
            .map_err(to_py)?;
        Ok(Self {
            games,
            bases: self.bases.clone(),
            episodes: self.episodes.clone(),
            pending: self.pending.clone(),
            autoreset: self.autoreset,
            threads: self.threads,
            kind: self.kind,
        })
    }

    /// As `__copy__`: the worlds share nothing with Python objects.
    fn __deepcopy__(&self, _memo: &Bound<'_, PyAny>) -> PyResult<Self> {
        self.__copy__()
    }

    /// Number of worlds.
    #[getter]
    fn num_envs(&self) -> usize {
        self.games.len()
    }

    /// Threads a step may use (fewer when the system refuses to start some).
    #[getter]
    fn threads(&self) -> usize {
        self.threads
    }

    /// Seed of each world's current trial.
    fn seeds(&self) -> Vec<u64> {
        self.games.iter().map(Match::seed).collect()
    }
}

impl VectorCore {
    /// Starts world `i` on the trial of seed `seed`, its trial 0.
    fn restart(&mut self, i: usize, seed: u64) -> PyResult<()> {
        self.bases[i] = seed;
        self.episodes[i] = 0;
        self.pending[i] = false;
        self.games[i].reset(self.bases[i], false).map_err(to_py)
    }

    /// Starts world `i`'s next trial, as an autoreset would.
    fn start_next(&mut self, i: usize) -> PyResult<()> {
        let n = self.games.len();
        self.pending[i] = false;
        let mut trial = Trial {
            base: self.bases[i],
            episode: &mut self.episodes[i],
            pending: &mut self.pending[i],
        };
        trial.start_next(&mut self.games[i], n).map_err(to_py)
    }

    /// Every world's observation, shape (N, OBSERVATION_LEN).
    fn observations<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let mut obs = vec![0.0; self.games.len() * OBSERVATION_LEN];
        for (g, out) in self.games.iter().zip(obs.chunks_mut(OBSERVATION_LEN)) {
            g.observe(BLOCKER_ORDER, out).map_err(to_py)?;
        }
        PyArray1::from_vec(py, obs).reshape([self.games.len(), OBSERVATION_LEN])
    }

    /// One checked blocker control per world from the action array.
    fn controls(&self, actions: &Bound<'_, PyAny>) -> PyResult<Vec<Control>> {
        let n = self.games.len();
        let shape_error = |what: &str| {
            value_error(format!(
                "actions must be {what} for {n} worlds (got {})",
                actions
                    .getattr("shape")
                    .map(|s| s.to_string())
                    .unwrap_or_else(|_| "no shape".into())
            ))
        };
        let checked = |c: Control| -> PyResult<Control> {
            if let Control::Heading(change) = c {
                let (low, high) = strategies::blocker::heading::HEADING_CHANGE_RANGE;
                if !(change.is_finite() && (low..=high).contains(&change)) {
                    return Err(value_error(format!(
                        "heading change {change} rad is not finite or outside [{low}, {high}]"
                    )));
                }
            }
            Ok(c)
        };
        match self.kind {
            kind @ (DISCRETE | DISCRETE_PUSH) => {
                let a: PyReadonlyArray1<i64> = actions
                    .extract()
                    .map_err(|_| shape_error("an int64 array of shape (N,)"))?;
                let a = a.as_slice().map_err(|e| value_error(e.to_string()))?;
                if a.len() != n {
                    return Err(shape_error("shape (N,)"));
                }
                a.iter().map(|&i| control(kind, i, 0, 0.0)).collect()
            }
            HEADING => {
                let a: PyReadonlyArray1<f64> = actions
                    .extract()
                    .map_err(|_| shape_error("a float64 array of shape (N,)"))?;
                let a = a.as_slice().map_err(|e| value_error(e.to_string()))?;
                if a.len() != n {
                    return Err(shape_error("shape (N,)"));
                }
                a.iter()
                    .map(|&v| checked(control(HEADING, 0, 0, v)?))
                    .collect()
            }
            _ => {
                let a: PyReadonlyArray2<i64> = actions
                    .extract()
                    .map_err(|_| shape_error("an int64 array of shape (N, 2)"))?;
                let view = a.as_array();
                if view.shape() != [n, 2] {
                    return Err(shape_error("shape (N, 2)"));
                }
                view.rows()
                    .into_iter()
                    .map(|r| control(COMMAND, r[0], r[1], 0.0))
                    .collect()
            }
        }
    }
}

/// How a step runs: `n` worlds on `threads` threads, and the mode of the autoreset.
#[derive(Clone, Copy)]
struct Plan {
    n: usize,
    threads: usize,
    autoreset: Autoreset,
}

impl VectorCore {
    /// The threads of the next step: at most `threads`, each with at least [`MIN_WORLDS_PER_THREAD`].
    fn plan(&self) -> Plan {
        let n = self.games.len();
        Plan {
            n,
            threads: self.threads.min(n / MIN_WORLDS_PER_THREAD).max(1),
            autoreset: self.autoreset,
        }
    }
}

/// The five output arrays of a step, allocated by numpy (zeroed) and filled in place.
struct StepArrays<'py> {
    obs: Bound<'py, PyArray2<f64>>,
    rewards: Bound<'py, PyArray1<f64>>,
    terminated: Bound<'py, PyArray1<bool>>,
    truncated: Bound<'py, PyArray1<bool>>,
    finals: Bound<'py, PyArray2<f64>>,
}

/// Writable views of [`StepArrays`], held while the worlds step.
struct StepViews<'py> {
    obs: PyReadwriteArray2<'py, f64>,
    rewards: PyReadwriteArray1<'py, f64>,
    terminated: PyReadwriteArray1<'py, bool>,
    truncated: PyReadwriteArray1<'py, bool>,
    finals: PyReadwriteArray2<'py, f64>,
}

/// The output rows of a run of worlds: world k's observation is `obs[k * D..(k + 1) * D]`.
struct Rows<'a> {
    obs: &'a mut [f64],
    rewards: &'a mut [f64],
    terminated: &'a mut [bool],
    truncated: &'a mut [bool],
    finals: &'a mut [f64],
}

impl<'py> StepArrays<'py> {
    fn zeros(py: Python<'py>, n: usize) -> Self {
        Self {
            obs: PyArray2::zeros(py, [n, OBSERVATION_LEN], false),
            rewards: PyArray1::zeros(py, n, false),
            terminated: PyArray1::zeros(py, n, false),
            truncated: PyArray1::zeros(py, n, false),
            finals: PyArray2::zeros(py, [n, OBSERVATION_LEN], false),
        }
    }

    fn views(&self) -> PyResult<StepViews<'py>> {
        let busy = |e: numpy::BorrowError| value_error(format!("output array busy: {e}"));
        Ok(StepViews {
            obs: self.obs.try_readwrite().map_err(busy)?,
            rewards: self.rewards.try_readwrite().map_err(busy)?,
            terminated: self.terminated.try_readwrite().map_err(busy)?,
            truncated: self.truncated.try_readwrite().map_err(busy)?,
            finals: self.finals.try_readwrite().map_err(busy)?,
        })
    }

    #[allow(clippy::type_complexity)]
    fn into_tuple(
        self,
    ) -> (
        Bound<'py, PyArray2<f64>>,
        Bound<'py, PyArray1<f64>>,
        Bound<'py, PyArray1<bool>>,
        Bound<'py, PyArray1<bool>>,
        Bound<'py, PyArray2<f64>>,
    ) {
        (
            self.obs,
            self.rewards,
            self.terminated,
            self.truncated,
            self.finals,
        )
    }
}

impl StepViews<'_> {
    fn rows(&mut self) -> PyResult<Rows<'_>> {
        let contiguous = |e: numpy::AsSliceError| value_error(e.to_string());
        Ok(Rows {
            obs: self.obs.as_slice_mut().map_err(contiguous)?,
            rewards: self.rewards.as_slice_mut().map_err(contiguous)?,
            terminated: self.terminated.as_slice_mut().map_err(contiguous)?,
            truncated: self.truncated.as_slice_mut().map_err(contiguous)?,
            finals: self.finals.as_slice_mut().map_err(contiguous)?,
        })
    }
}

impl<'a> Rows<'a> {
    /// Splits off the rows of the first `k` worlds.
    fn split(self, k: usize) -> (Rows<'a>, Rows<'a>) {
        let d = OBSERVATION_LEN;
        let k = k.min(self.rewards.len());
        let (obs_a, obs_b) = self.obs.split_at_mut(k * d);
        let (rew_a, rew_b) = self.rewards.split_at_mut(k);
        let (term_a, term_b) = self.terminated.split_at_mut(k);
        let (trunc_a, trunc_b) = self.truncated.split_at_mut(k);
        let (fin_a, fin_b) = self.finals.split_at_mut(k * d);
        (
            Rows {
                obs: obs_a,
                rewards: rew_a,
                terminated: term_a,
                truncated: trunc_a,
                finals: fin_a,
            },
            Rows {
                obs: obs_b,
                rewards: rew_b,
                terminated: term_b,
                truncated: trunc_b,
                finals: fin_b,
            },
        )
    }
}

/// The worlds of a step and their autoreset state: world k is `games[k]`, with the seed of its trial
/// 0 `bases[k]`, its trial counter `episodes[k]` and `pending[k]` (its trial ended and its next one
/// has not started: it starts in this step with `next_step`, at `reset_worlds` with `disabled`).
struct Worlds<'a> {
    games: &'a mut [Match],
    bases: &'a [u64],
    episodes: &'a mut [u64],
    pending: &'a mut [bool],
}

impl<'a> Worlds<'a> {
    fn len(&self) -> usize {
        self.games.len()
    }

    /// Splits off the first `k` worlds.
    fn split(self, k: usize) -> (Worlds<'a>, Worlds<'a>) {
        let k = k.min(self.games.len());
        let (g, g_rest) = self.games.split_at_mut(k);
        let (b, b_rest) = self.bases.split_at(k);
        let (e, e_rest) = self.episodes.split_at_mut(k);
        let (p, p_rest) = self.pending.split_at_mut(k);
        (
            Worlds {
                games: g,
                bases: b,
                episodes: e,
                pending: p,
            },
            Worlds {
                games: g_rest,
                bases: b_rest,
                episodes: e_rest,
                pending: p_rest,
            },
        )
    }
}

/// A run of consecutive worlds, the unit of work of a thread: the index of its first world, the
/// worlds, their controls and output rows.
type Block<'a> = (usize, Worlds<'a>, &'a [Control], Rows<'a>);

/// Steps every world. With more than one thread the worlds are cut into blocks of [`BLOCK_WORLDS`]
/// that `plan.threads` threads (the calling one and scoped ones) take from a shared queue until none
/// is left, so the threads finish together. Each world writes only its own rows and depends only on
/// its own state, so the outputs do not depend on the thread count or on which thread took a block.
/// Returns the error of the lowest-numbered world that failed (the others have stepped).
fn step_all(
    worlds: Worlds<'_>,
    plan: Plan,
    controls: &[Control],
    rows: Rows<'_>,
) -> Result<(), StrategyError> {
    if plan.threads == 1 {
        return step_chunk(worlds, plan, controls, rows);
    }
    let queue = Mutex::new(blocks(worlds, controls, rows).into_iter());
    let work = || {
        let mut failed: Option<(usize, StrategyError)> = None;
        // A poisoned queue (another thread panicked) ends the work; that thread reports it.
        while let Some((first, w, c, r)) = queue.lock().ok().and_then(|mut q| q.next()) {
            if let Err(error) = step_chunk(w, plan, c, r) {
                earliest(&mut failed, (first, error));
            }
        }
        failed
    };
    let failed = std::thread::scope(|scope| {
        // A thread the system refuses (too many threads, no memory for a stack) is one fewer worker:
        // the others empty the queue.
        let spawned: Vec<_> = (1..plan.threads)
            .map_while(|_| std::thread::Builder::new().spawn_scoped(scope, work).ok())
            .collect();
        let mut failed = work();
        for handle in spawned {
            let joined = handle.join().unwrap_or_else(|_| {
                let panicked = StrategyError::WorkerPanicked { task: "stepping" };
                Some((0, panicked))
            });
            if let Some(f) = joined {
                earliest(&mut failed, f);
            }
        }
        failed
    });
    failed.map_or(Ok(()), |(_, error)| Err(error))
}

/// Worlds per block of a threaded step.
const BLOCK_WORLDS: usize = 8;

/// The worlds cut into [`Block`]s of [`BLOCK_WORLDS`] (the last may be shorter), in world order.
fn blocks<'a>(
    mut worlds: Worlds<'a>,
    mut controls: &'a [Control],
    mut rows: Rows<'a>,
) -> Vec<Block<'a>> {
    let mut out = Vec::with_capacity(worlds.len().div_ceil(BLOCK_WORLDS));
    let mut first = 0;
    while worlds.len() > 0 {
        let k = BLOCK_WORLDS.min(worlds.len());
        let (w, w_rest) = worlds.split(k);
        let (c, c_rest) = controls.split_at(k.min(controls.len()));
        let (r, r_rest) = rows.split(k);
        out.push((first, w, c, r));
        (worlds, controls, rows) = (w_rest, c_rest, r_rest);
        first += k;
    }
    out
}

/// Keeps in `failed` the failure of the lower world index.
fn earliest(failed: &mut Option<(usize, StrategyError)>, new: (usize, StrategyError)) {
    if failed.as_ref().is_none_or(|(world, _)| new.0 < *world) {
        *failed = Some(new);
    }
}

/// Steps a run of the `plan.n` worlds, resetting those whose trial ends as `plan.autoreset` says;
/// returns the first error.
fn step_chunk(
    worlds: Worlds<'_>,
    plan: Plan,
    controls: &[Control],
    rows: Rows<'_>,
) -> Result<(), StrategyError> {
    let d = OBSERVATION_LEN;
    let mut result = Ok(());
    let each = worlds
        .games
        .iter_mut()
        .zip(worlds.bases)
        .zip(worlds.episodes.iter_mut())
        .zip(worlds.pending.iter_mut())
        .zip(controls);
    for (k, ((((game, &base), episode), pending), control)) in each.enumerate() {
        let trial = Trial {
            base,
            episode,
            pending,
        };
        let stepped = step_world(
            game,
            trial,
            plan,
            *control,
            &mut rows.obs[k * d..(k + 1) * d],
            &mut rows.finals[k * d..(k + 1) * d],
        );
        match stepped {
            Ok(s) => {
                rows.rewards[k] = s.reward;
                rows.terminated[k] = s.terminated;
                rows.truncated[k] = s.truncated;
            }
            Err(e) if result.is_ok() => result = Err(e),
            Err(_) => {}
        }
    }
    result
}

/// Where one world is in its sequence of trials: the seed of its trial 0, its trial counter and
/// whether its next trial is due (`next_step` or `disabled` autoreset).
struct Trial<'a> {
    base: u64,
    episode: &'a mut u64,
    pending: &'a mut bool,
}

impl Trial<'_> {
    /// Starts the world's next trial of `n` worlds' sequence (seed `base + episode * n`).
    fn start_next(&mut self, game: &mut Match, n: usize) -> Result<(), StrategyError> {
        *self.episode += 1;
        let seed = self.base.wrapping_add(self.episode.wrapping_mul(n as u64));
        game.reset(seed, false)
    }
}

/// One world's step: the blocker's control, the hand-coded attacker and defender. At the end of a
/// trial, with `same_step` autoreset its last observation goes to `fin` and the world starts its next
/// trial at once; with `next_step` the world starts it in its next step, which ignores the control and
/// returns reward 0; with `disabled` it waits for `reset_worlds` (`step` refuses it until then). `obs`
/// receives the observation the agent acts on next.
fn step_world(
    game: &mut Match,
    mut trial: Trial<'_>,
    plan: Plan,
    control: Control,
    obs: &mut [f64],
    fin: &mut [f64],
) -> Result<WorldStep, StrategyError> {
    if std::mem::take(trial.pending) {
        trial.start_next(game, plan.n)?;
        game.observe(BLOCKER_ORDER, obs)?;
        return Ok(WorldStep {
            reward: 0.0,
            terminated: false,
            truncated: false,
        });
    }
    let s = game.step([Control::Strategy, control, Control::Strategy])?;
    if s.terminated || s.truncated {
        match plan.autoreset {
            Autoreset::SameStep => {
                game.observe(BLOCKER_ORDER, fin)?;
                trial.start_next(game, plan.n)?;
            }
            Autoreset::NextStep | Autoreset::Disabled => *trial.pending = true,
        }
    }
    game.observe(BLOCKER_ORDER, obs)?;
    Ok(WorldStep {
        reward: s.rewards.blocker,
        terminated: s.terminated,
        truncated: s.truncated,
    })
}

//! `VectorCore`: N games stepped in one call, over threads, with the GIL released.

use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use strategies::env::{BLOCKER_ORDER, Control, OBSERVATION_LEN, TeamRewardConfig};
use strategies::{Match, StrategyError};

use crate::core::{COMMAND, DISCRETE, HEADING, control};
use crate::error::{to_py, value_error};
use crate::game::{game_config, heading_config};

/// Worlds per thread below which a step stays on the calling thread (spawning costs more).
const MIN_WORLDS_PER_THREAD: usize = 16;

/// N blocker games stepped together (see `fishpolo.VectorBlockerEnv`).
///
/// Every world is reset automatically in the step that ends its trial (Gymnasium's same-step
/// autoreset): the step returns the new trial's first observation and the ended trial's last one
/// separately. Trial k of world i (k = 0 at `reset(seed)`) is the Rust game's trial of seed
/// `seed + i + k * N`.
#[pyclass(module = "fishpolo._core", unsendable)]
pub struct VectorCore {
    games: Vec<Match>,
    base_seed: u64,
    episodes: Vec<u64>,
    threads: usize,
    kind: u8,
}

struct WorldStep {
    reward: f64,
    terminated: bool,
    truncated: bool,
}

#[pymethods]
impl VectorCore {
    /// `num_envs` games with the settings of `Core`; `action_type` is `discrete` (one of the five
    /// heading changes), `continuous` (heading change, rad) or `command` (speed, turn levels);
    /// `threads` = 0 uses every core.
    #[new]
    #[pyo3(signature = (num_envs, action_type = "discrete", max_steps = 3000, noise = true,
        defender = true, threads = 0, heading_reference = "blocking_point"))]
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
    ) -> PyResult<Self> {
        if num_envs == 0 {
            return Err(value_error("num_envs must be at least 1"));
        }
        let kind = match action_type {
            "discrete" => DISCRETE,
            "continuous" => HEADING,
            "command" => COMMAND,
            other => {
                return Err(value_error(format!(
                    "action_type `{other}` is not discrete, continuous or command"
                )));
            }
        };
        let cfg = game_config(max_steps, noise, defender, None)?;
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
        let threads = if threads == 0 {
            std::thread::available_parallelism().map_or(1, |n| n.get())
        } else {
            threads
        };
        let mut core = Self {
            games,
            base_seed: 0,
            episodes: vec![0; num_envs],
            threads,
            kind,
        };
        core.reset(py, 0)?;
        Ok(core)
    }

    /// Resets world i to the trial of seed `seed + i`; returns the observations, shape (N, OBSERVATION_LEN).
    fn reset<'py>(&mut self, py: Python<'py>, seed: u64) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.base_seed = seed;
        self.episodes.fill(0);
        let mut obs = vec![0.0; self.games.len() * OBSERVATION_LEN];
        for (i, (g, out)) in self
            .games
            .iter_mut()
            .zip(obs.chunks_mut(OBSERVATION_LEN))
            .enumerate()
        {
            g.reset(seed.wrapping_add(i as u64), false).map_err(to_py)?;
            g.observe(BLOCKER_ORDER, out).map_err(to_py)?;
        }
        PyArray1::from_vec(py, obs).reshape([self.games.len(), OBSERVATION_LEN])
    }

    /// Steps every world once. `actions`: int64 of shape (N,) for `discrete`, float64 (N,) for
    /// `continuous`, int64 (N, 2) for `command`. Returns (observations (N, D), rewards (N,),
    /// terminated (N,), truncated (N,), final observations (N, D): the ended trials' last observations,
    /// zero elsewhere). All actions are checked before any world moves.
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
        let n = self.games.len();
        let controls = self.controls(actions)?;
        let mut obs = vec![0.0; n * OBSERVATION_LEN];
        let mut finals = vec![0.0; n * OBSERVATION_LEN];
        let mut results: Vec<Result<WorldStep, StrategyError>> = Vec::with_capacity(n);
        let threads = self.threads.min(n / MIN_WORLDS_PER_THREAD).max(1);
        let base = self.base_seed;
        let episodes = &mut self.episodes;
        let games = &mut self.games;
        py.detach(|| {
            if threads == 1 {
                step_worlds(
                    games,
                    episodes,
                    0,
                    n,
                    base,
                    &controls,
                    &mut obs,
                    &mut finals,
                    &mut results,
                );
                return;
            }
            let chunk = n.div_ceil(threads);
            let mut parts: Vec<Vec<Result<WorldStep, StrategyError>>> = Vec::new();
            std::thread::scope(|scope| {
                let handles: Vec<_> = games
                    .chunks_mut(chunk)
                    .zip(episodes.chunks_mut(chunk))
                    .zip(obs.chunks_mut(chunk * OBSERVATION_LEN))
                    .zip(finals.chunks_mut(chunk * OBSERVATION_LEN))
                    .zip(controls.chunks(chunk))
                    .enumerate()
                    .map(|(t, ((((g, e), o), f), c))| {
                        scope.spawn(move || {
                            let mut r = Vec::with_capacity(g.len());
                            step_worlds(g, e, t * chunk, n, base, c, o, f, &mut r);
                            r
                        })
                    })
                    .collect();
                for h in handles {
                    match h.join() {
                        Ok(r) => parts.push(r),
                        Err(_) => parts.push(vec![Err(StrategyError::InvalidInput(
                            "a stepping thread failed".into(),
                        ))]),
                    }
                }
            });
            results = parts.into_iter().flatten().collect();
        });
        let mut rewards = Vec::with_capacity(n);
        let mut terminated = Vec::with_capacity(n);
        let mut truncated = Vec::with_capacity(n);
        for r in results {
            let s = r.map_err(to_py)?;
            rewards.push(s.reward);
            terminated.push(s.terminated);
            truncated.push(s.truncated);
        }
        Ok((
            PyArray1::from_vec(py, obs).reshape([n, OBSERVATION_LEN])?,
            PyArray1::from_vec(py, rewards),
            PyArray1::from_vec(py, terminated),
            PyArray1::from_vec(py, truncated),
            PyArray1::from_vec(py, finals).reshape([n, OBSERVATION_LEN])?,
        ))
    }

    /// Number of worlds.
    #[getter]
    fn num_envs(&self) -> usize {
        self.games.len()
    }

    /// Threads a step may use.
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
            DISCRETE => {
                let a: PyReadonlyArray1<i64> = actions
                    .extract()
                    .map_err(|_| shape_error("an int64 array of shape (N,)"))?;
                let a = a.as_slice().map_err(|e| value_error(e.to_string()))?;
                if a.len() != n {
                    return Err(shape_error("shape (N,)"));
                }
                a.iter().map(|&i| control(DISCRETE, i, 0, 0.0)).collect()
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

/// Steps worlds `first..first + games.len()` of `n`, resetting those whose trial ends.
#[allow(clippy::too_many_arguments)]
fn step_worlds(
    games: &mut [Match],
    episodes: &mut [u64],
    first: usize,
    n: usize,
    base: u64,
    controls: &[Control],
    obs: &mut [f64],
    finals: &mut [f64],
    results: &mut Vec<Result<WorldStep, StrategyError>>,
) {
    for (k, ((g, e), c)) in games.iter_mut().zip(episodes).zip(controls).enumerate() {
        let o = &mut obs[k * OBSERVATION_LEN..(k + 1) * OBSERVATION_LEN];
        let f = &mut finals[k * OBSERVATION_LEN..(k + 1) * OBSERVATION_LEN];
        let r = (|| {
            let s = g.step([Control::Strategy, *c, Control::Strategy])?;
            if s.terminated || s.truncated {
                g.observe(BLOCKER_ORDER, f)?;
                *e += 1;
                let seed = base
                    .wrapping_add((first + k) as u64)
                    .wrapping_add(e.wrapping_mul(n as u64));
                g.reset(seed, false)?;
            }
            g.observe(BLOCKER_ORDER, o)?;
            Ok(WorldStep {
                reward: s.rewards.blocker,
                terminated: s.terminated,
                truncated: s.truncated,
            })
        })();
        results.push(r);
    }
}

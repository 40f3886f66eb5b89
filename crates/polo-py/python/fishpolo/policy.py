"""The learned fuzzy blocker and the Rust game's own trials and evaluation."""

from __future__ import annotations

import os
from collections.abc import Callable, Iterable
from typing import TYPE_CHECKING, Any, Union

import numpy as np
import numpy.typing as npt

from . import _actions, _core
from ._actions import setting

if TYPE_CHECKING:
    from .blocker_env import BlockerEnv

# What `load_policy` and `train_policy` take as a file path.
Path = Union[str, bytes, "os.PathLike[str]", "os.PathLike[bytes]"]
# What `evaluate`, `evaluate_agent` and `compare` return and take.
Result = dict[str, Any]


class LearnedBlocker:
    """The learned fuzzy blocker of a policy file (``cargo xtask train`` writes ``runs/<name>/policy.bin``).

    ``act(env)`` returns the gait command ``[speed_level, turn_level]`` (int64) the Rust game's learned
    blocker (its Mamdani controller, decisions held ``hold_steps`` control steps) gives in ``env``'s
    current state; step a ``BlockerEnv(action_type="command")`` with it. Played from ``reset(seed=s)``
    to the end, this is the Rust game's learned trial of seed ``s``, bit for bit.
    """

    def __init__(self, native: _core.LearnedPolicy) -> None:
        self._native = native

    def act(self, env: Any) -> npt.NDArray[np.int64]:
        from gymnasium.error import ClosedEnvironmentError, ResetNeeded

        env = getattr(env, "unwrapped", env)
        if getattr(env, "action_type", None) != "command":
            raise ValueError("the learned blocker acts through fish commands: use BlockerEnv(action_type='command')")
        if getattr(env, "_closed", False):
            raise ClosedEnvironmentError("act() on a closed BlockerEnv")
        if getattr(env, "_needs_reset", False):
            raise ResetNeeded("act() needs a trial in play: call reset() first, and after a trial ended")
        speed, turn = self._native.act(env.core)
        return np.array([speed, turn], dtype=np.int64)

    @property
    def rules(self) -> int:
        """Joint states with a rule."""
        return self._native.rules

    @property
    def hold_steps(self) -> int:
        """Control steps each decision is held."""
        return self._native.hold_steps

    @property
    def push_beyond(self) -> float | None:
        """Defender-to-disk distance (m) beyond which the blocker pushes the disk, or ``None`` if it never does."""
        return self._native.push_beyond

    @property
    def block_lateral(self) -> float:
        """Shift (m) of the blocking point toward the disk's side of the defender's heading line (0: the interceptor's point)."""
        return self._native.block_lateral

    def __repr__(self) -> str:
        return repr(self._native)


def _path(path: Any, what: str = "path") -> str:
    """A file path (str, bytes or ``os.PathLike``) as a str; anything else raises ``TypeError``."""
    try:
        return os.fsdecode(os.fspath(path))
    except TypeError:
        raise TypeError(f"{what} must be a file path (str, bytes or os.PathLike), got {path!r}") from None


def load_policy(path: Path) -> LearnedBlocker:
    """Reads a policy file written by ``cargo xtask train``; ``OSError`` if missing, ``ValueError`` if
    corrupt or learned for another tank or gate than the environments' game."""
    return LearnedBlocker(_core.load_policy(_path(path)))


def train_policy(path: Path, trials: int, seed: int = 1, max_steps: int = 3000, variant: str = "paper") -> int:
    """Trains the fuzzy Q-learning blocker in Rust (one replica of ``cargo xtask train``) and writes its
    policy to ``path``; returns its rule count. ``path`` is checked before training: a directory raises
    ``IsADirectoryError``, a missing folder ``FileNotFoundError``."""
    path = _path(path)
    trials = setting(trials, "trials", 1)
    seed = _actions.seed(seed)
    max_steps = _actions.max_steps(max_steps)
    if os.path.isdir(path):
        raise IsADirectoryError(f"cannot write the policy to {path}: it is a directory")
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise FileNotFoundError(f"cannot write the policy to {path}: no folder {folder}")
    return _core.train_policy(path, trials, seed=seed, max_steps=max_steps, variant=variant)


def run_trial(
    seed: int,
    blocker: str | None = None,
    policy: LearnedBlocker | None = None,
    actions: Iterable[int] | None = None,
    changes: Iterable[float] | None = None,
    max_steps: int = 3000,
    noise: bool = True,
    defender: bool = True,
    reward: dict[str, float] | None = None,
    heading_reference: str = "blocking_point",
    substep: float = _actions.DEFAULT_SUBSTEP,
) -> Result:
    """One trial of the Rust game (``strategies::run_trial``): a dict with ``steps``, ``goal``, ``rewards``,
    ``total_reward`` and, for a blocker scripted by ``actions`` (indices 0..5) or ``changes`` (rad), the
    ``observed`` world-frame poses (steps, 3, 3) the blocker saw.

    ``blocker`` defaults to ``"learned"`` with a ``policy`` and to ``"handcoded"`` without; a scripted
    blocker takes neither, and a policy with a blocker that plays none raises ``ValueError``.
    ``substep`` is the physics sub-step (s), as in :class:`fishpolo.BlockerEnv`."""
    native = _actions.native_policy(policy)
    if actions is not None or changes is not None:
        if blocker is not None:
            raise ValueError("a scripted blocker (actions or changes) takes no blocker name")
    if blocker is None:
        blocker = "handcoded" if policy is None else "learned"
    if actions is not None:
        actions = [_actions.integer(a, "a scripted blocker action") for a in actions]
    if changes is not None:
        changes = [_actions.real(c, "a scripted heading change (rad)") for c in changes]
    return _core.run_trial(_actions.seed(seed), blocker=blocker, policy=native, actions=actions, changes=changes,
                           max_steps=_actions.max_steps(max_steps), noise=noise, defender=defender,
                           reward=_actions.reward_overrides(reward), heading_reference=heading_reference,
                           substep=_actions.substep(substep))


def evaluate(
    blocker: str,
    trials: int,
    first_seed: int = _core.HELD_OUT_SEED_BASE,
    policy: LearnedBlocker | None = None,
    max_steps: int = 3000,
    noise: bool = True,
    threads: int = 0,
    substep: float = _actions.DEFAULT_SUBSTEP,
) -> Result:
    """The offence's win rate with a Rust blocker (``none``, ``random``, ``handcoded``, ``learned`` with
    ``policy``) on ``trials`` seeds from ``first_seed`` (the held-out evaluation seeds by default): a dict
    with ``blocker``, ``trials``, ``wins``, ``win_rate``, ``ci95`` (Wilson), ``mean_steps_to_goal``,
    ``mean_total_reward`` and, per trial, ``seeds`` and ``goals`` (for :func:`compare`).

    ``trials`` is an integer in [1, ``fishpolo.MAX_TRIALS``], ``threads`` one >= 0 (0: every core; at
    most the cores are used, and the results do not depend on it); ``substep`` is the physics sub-step
    (s), as in :class:`fishpolo.BlockerEnv`."""
    native = _actions.native_policy(policy)
    trials = setting(trials, "trials", 1, _core.MAX_TRIALS)
    first_seed = _actions.seed(first_seed, "first_seed")
    threads = setting(threads, "threads (0 = every core)", 0)
    return _core.evaluate(blocker, trials, first_seed=first_seed, policy=native,
                          max_steps=_actions.max_steps(max_steps), noise=noise, threads=threads,
                          substep=_actions.substep(substep))


def evaluate_agent(
    agent: Callable[[Any], Any] | LearnedBlocker,
    trials: int,
    first_seed: int = _core.HELD_OUT_SEED_BASE,
    name: str = "agent",
    **env_kwargs: Any,
) -> Result:
    """The offence's win rate with a Python blocker on ``trials`` seeds from ``first_seed``: the same
    seeds, and the same dict (``seeds`` and ``goals`` included), as :func:`evaluate` gives for a Rust
    blocker, so the two compare seed by seed with :func:`compare`.

    ``agent`` is called with each observation and returns the action of a
    ``BlockerEnv(**env_kwargs)`` (for example ``lambda obs: model.predict(obs, deterministic=True)[0]``
    for a Stable-Baselines3 model); a :class:`LearnedBlocker` acts through fish commands (its
    environment then defaults to ``action_type="command"``). ``mean_total_reward`` is the environment's
    reward summed over each trial.
    """
    from .blocker_env import BlockerEnv

    trials = setting(trials, "trials", 1, _core.MAX_TRIALS)
    first_seed = setting(first_seed, "first_seed", 0)
    if first_seed + trials > 2**64:
        raise ValueError("first_seed + trials overflows the seed range")
    if isinstance(agent, LearnedBlocker):
        env_kwargs.setdefault("action_type", "command")
        policy = agent

        def act(obs: Any, env: BlockerEnv) -> Any:
            return policy.act(env)
    elif callable(agent):
        def act(obs: Any, env: BlockerEnv) -> Any:
            return agent(obs)
    else:
        raise ValueError(f"agent must be callable (observation -> action) or a LearnedBlocker, got {agent!r}")
    env = BlockerEnv(**env_kwargs)
    seeds = np.arange(first_seed, first_seed + trials, dtype=np.uint64)
    goals = np.zeros(len(seeds), dtype=bool)
    goal_steps: list[int] = []
    totals: list[float] = []
    for i, seed in enumerate(seeds):
        obs, _ = env.reset(seed=int(seed))
        total = 0.0
        while True:
            obs, reward, terminated, truncated, info = env.step(act(obs, env))
            total += reward
            if terminated or truncated:
                break
        totals.append(total)
        goals[i] = terminated
        if terminated:
            goal_steps.append(info["steps"])
    env.close()
    wins = int(goals.sum())
    return {
        "blocker": name,
        "trials": len(seeds),
        "wins": wins,
        "win_rate": wins / len(seeds),
        "ci95": _core.wilson_interval(wins, len(seeds)),
        "mean_steps_to_goal": float(np.mean(goal_steps)) if goal_steps else None,
        "mean_total_reward": float(np.mean(totals)),
        "seeds": seeds,
        "goals": goals,
    }


def compare(first: Result, second: Result) -> Result:
    """Paired comparison of two blockers on shared seeds: ``first`` and ``second`` are dicts of
    :func:`evaluate` or :func:`evaluate_agent` (their ``seeds`` must agree). Returns a dict with the
    offence's win-rate ``difference`` (first minus second), its paired ``ci95``, the exact two-sided
    ``mcnemar_p``, the discordant counts ``first_only`` / ``second_only``, ``both``, ``trials`` and
    ``detectable_difference`` (the smallest difference these seeds could show at p < 0.05, or None).
    """
    for which, result in (("first", first), ("second", second)):
        if not isinstance(result, dict) or "goals" not in result or "seeds" not in result:
            raise ValueError(f"{which} must be a result of fishpolo.evaluate or evaluate_agent")
        seeds, goals = np.asarray(result["seeds"]), np.asarray(result["goals"])
        if seeds.ndim != 1 or (seeds.size and seeds.dtype.kind not in "iu"):
            raise ValueError(f"{which}['seeds'] must be a 1-D list of integer seeds, got {result['seeds']!r}")
        if goals.shape != seeds.shape or (goals.size and goals.dtype != bool):
            raise ValueError(f"{which}['goals'] must be one bool per seed (shape {seeds.shape}), got {result['goals']!r}")
    seeds_a, seeds_b = np.asarray(first["seeds"]), np.asarray(second["seeds"])
    if seeds_a.shape != seeds_b.shape or not np.array_equal(seeds_a, seeds_b):
        raise ValueError("a paired comparison needs both blockers played on the same seeds")
    return _core.compare(
        [bool(g) for g in first["goals"]],
        [bool(g) for g in second["goals"]],
        first_name=str(first.get("blocker", "first")),
        second_name=str(second.get("blocker", "second")),
    )

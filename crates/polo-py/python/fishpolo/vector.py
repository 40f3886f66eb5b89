"""``VectorBlockerEnv``: N blocker games stepped together in Rust, the GIL released."""

from __future__ import annotations

from typing import Any

import numpy as np
import numpy.typing as npt
from gymnasium.error import ClosedEnvironmentError
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from . import _actions, _core
from .blocker_env import blocker_action_space, observation_space

Array = npt.NDArray[Any]


class VectorBlockerEnv(VectorEnv[npt.NDArray[np.float64], Array, Array]):
    """``num_envs`` :class:`BlockerEnv` games in one native object (Gymnasium's vector API).

    ``step(actions)`` takes a numpy array (int64 of shape (N,) for ``"discrete"`` and
    ``"discrete_push"``, float32/64 of shape
    (N,) or (N, 1) in [-1, 1] for ``"continuous"``, int64 (N, 2) for ``"command"``), checks every
    action, then steps all worlds in Rust over ``threads`` threads (0 = every core) with the GIL
    released, and returns ``(obs (N, 29) float64, rewards (N,), terminated (N,), truncated (N,), infos)``.

    ``autoreset_mode`` is Gymnasium's ``AutoresetMode`` (or its value, ``"SameStep"``, ``"NextStep"`` or
    ``"Disabled"``). With ``SAME_STEP`` (the default) a world whose trial ends is reset within the step:
    the returned observation is the new trial's first, ``infos["final_obs"]`` holds the ended trial's
    last (masked by ``infos["_final_obs"]``). With ``NEXT_STEP`` (Gymnasium's own default, and what its
    vector observation wrappers such as ``NormalizeObservation`` require) the ending step returns the
    ended trial's last observation, and the world's next step ignores its action and returns the new
    trial's first observation with reward 0, neither terminated nor truncated. With ``DISABLED`` a
    world whose trial ended waits for ``reset(options={"reset_mask": mask})``; a step before that
    raises ``ValueError`` and moves no world. Trial k of world i after ``reset(seed=s)`` is the Rust
    game's trial of seed ``s + i + k * N`` modulo 2**64 (``s`` = 0 without a seed; ``s + N - 1`` must
    not pass 2**64 - 1).

    ``reset(seed=[s_0, ..., s_{N-1}])`` (Gymnasium's per-environment seeds) starts world i on the
    trial of seed ``s_i``, its later trials ``s_i + k * N``; a ``None`` entry gives that world its next
    trial. ``reset(options={"reset_mask": mask})`` (in any mode; ``mask`` a bool array of shape (N,)
    with at least one set, as Gymnasium's vector environments take it) starts a new trial in the masked
    worlds only: each world's next trial without a seed, trial ``s + i`` (world i's count restarting
    there) with ``seed=s``, ``s_i`` with a list. It returns every world's observation, the others'
    unchanged.

    ``num_envs`` is an integer in [1, ``fishpolo.MAX_VECTOR_WORLDS``] (65 536; a world takes about
    10 KB), ``threads`` an integer >= 0 (threads the system refuses to start leave their worlds to the
    others: the results do not depend on the thread count); anything else raises ``ValueError``.
    ``substep`` is the physics sub-step (s), as in :class:`BlockerEnv` (0.02: 1.2-2 times the
    throughput, in a coarser world). After ``close()``, ``reset``
    and ``step`` raise ``ClosedEnvironmentError``.
    """

    metadata = {"autoreset_mode": AutoresetMode.SAME_STEP, "render_modes": []}

    def __init__(
        self,
        num_envs: int,
        action_type: str = "discrete",
        max_steps: int = 3000,
        noise: bool = True,
        defender: bool = True,
        threads: int = 0,
        heading_reference: str = "blocking_point",
        substep: float = _actions.DEFAULT_SUBSTEP,
        autoreset_mode: AutoresetMode | str = AutoresetMode.SAME_STEP,
    ) -> None:
        # Checked before any space is batched: a mistyped count must not allocate.
        self.num_envs = _actions.setting(num_envs, "num_envs", 1, _core.MAX_VECTOR_WORLDS)
        self.autoreset_mode = _autoreset_mode(autoreset_mode)
        self.metadata = {**VectorBlockerEnv.metadata, "autoreset_mode": self.autoreset_mode}
        threads = _actions.setting(threads, "threads (0 = every core)", 0)
        self.action_type = action_type
        self.single_action_space = blocker_action_space(action_type)
        self.single_observation_space = observation_space()
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self._core = _core.VectorCore(
            self.num_envs,
            action_type=action_type,
            max_steps=_actions.max_steps(max_steps),
            noise=noise,
            defender=defender,
            threads=threads,
            heading_reference=heading_reference,
            substep=_actions.substep(substep),
            autoreset=_AUTORESET[self.autoreset_mode],
        )
        self._closed = False

    def reset(
        self, *, seed: int | list[int | None] | None = None, options: dict[str, Any] | None = None
    ) -> tuple[npt.NDArray[np.float64], dict[str, Any]]:
        if self._closed:
            raise ClosedEnvironmentError("reset() on a closed VectorBlockerEnv")
        mask = _reset_mask(options, self.num_envs)
        if isinstance(seed, (list, tuple)):
            seeds = _world_seeds(seed, self.num_envs)
            obs = self._core.reset_worlds(np.ones(self.num_envs, dtype=bool) if mask is None else mask, seeds)
        else:
            if seed is not None and (isinstance(seed, (bool, np.bool_)) or not isinstance(seed, (int, np.integer))):
                raise ValueError("VectorBlockerEnv.reset takes an integer seed (world i plays seed + i) or a list")
            first = None if seed is None else _actions.seed(seed, "seed (world i plays seed + i)")
            if first is not None and first + self.num_envs - 1 > _actions.MAX_SEED:
                raise ValueError(f"seed + num_envs - 1 must not pass 2**64 - 1 (world i plays seed + i), got seed {seed}")
            if mask is None:
                obs = self._core.reset(0 if first is None else first)
            else:
                each: list[int | None] | None = None
                if first is not None:
                    each = [first + i for i in range(self.num_envs)]
                obs = self._core.reset_worlds(mask, each)
        return obs, {"seed": np.array(self._core.seeds(), dtype=np.uint64)}

    def step(self, actions: Array) -> tuple[npt.NDArray[np.float64], Array, Array, Array, dict[str, Any]]:
        if self._closed:
            raise ClosedEnvironmentError("step() on a closed VectorBlockerEnv")
        actions = self._checked(actions)
        obs, rewards, terminated, truncated, finals = self._core.step(actions)
        done = terminated | truncated
        infos: dict[str, Any] = {}
        if self.autoreset_mode == AutoresetMode.SAME_STEP and done.any():
            final_obs = np.empty(self.num_envs, dtype=object)
            for i in np.flatnonzero(done):
                final_obs[i] = finals[i]
            infos = {"final_obs": final_obs, "_final_obs": done, "final_info": {}, "_final_info": done}
        return obs, rewards, terminated, truncated, infos

    def _checked(self, actions: npt.ArrayLike) -> Array:
        array = np.asarray(actions)
        if self.action_type == "continuous":
            if array.dtype.kind != "f":
                raise ValueError(f"continuous actions must be floats, got dtype {array.dtype}")
            if array.shape == (self.num_envs, 1):
                array = array[:, 0]
            if array.shape != (self.num_envs,):
                raise ValueError(f"continuous actions have shape ({self.num_envs},), got {array.shape}")
            if not np.all(np.isfinite(array)) or np.any(np.abs(array) > 1.0):
                raise ValueError("continuous actions must be finite and in [-1, 1]")
            return np.ascontiguousarray(array, dtype=np.float64) * _actions.MAX_CHANGE
        if array.dtype.kind not in "iu" or array.dtype == np.uint64:
            raise ValueError(f"{self.action_type} actions must be integers, got dtype {array.dtype}")
        return np.ascontiguousarray(array, dtype=np.int64)

    def close(self, **kwargs: Any) -> None:
        """Closes the environment (idempotent); later ``reset``/``step`` raise ``ClosedEnvironmentError``."""
        self._closed = True


_AUTORESET = {
    AutoresetMode.SAME_STEP: "same_step",
    AutoresetMode.NEXT_STEP: "next_step",
    AutoresetMode.DISABLED: "disabled",
}


def _world_seeds(seeds: list[int | None] | tuple[int | None, ...], n: int) -> list[int | None]:
    """A seed list of ``reset``: one integer seed or None per world."""
    if len(seeds) != n:
        raise ValueError(f"a seed list names one seed (or None) per world: {n}, got {len(seeds)}")
    return [None if s is None else _actions.seed(s, f"seed of world {i}") for i, s in enumerate(seeds)]


def _reset_mask(options: dict[str, Any] | None, n: int) -> npt.NDArray[np.bool_] | None:
    """``options["reset_mask"]`` checked as Gymnasium's vector environments check it (a numpy bool
    array of shape (n,) with at least one set: ``TypeError`` for the type, ``ValueError`` for the rest),
    or None without one. Other options are ignored, as :class:`BlockerEnv` ignores them."""
    if options is None or "reset_mask" not in options:
        return None
    mask = options["reset_mask"]
    if not isinstance(mask, np.ndarray):
        raise TypeError(f"options['reset_mask'] must be a numpy array, got {type(mask).__name__}")
    if mask.dtype != np.bool_:
        raise TypeError(f"options['reset_mask'] must have dtype bool, got {mask.dtype}")
    if mask.shape != (n,):
        raise ValueError(f"options['reset_mask'] must have shape ({n},), got {mask.shape}")
    if not mask.any():
        raise ValueError("options['reset_mask'] must set at least one world")
    return np.ascontiguousarray(mask)


def _autoreset_mode(mode: object) -> AutoresetMode:
    """``mode`` as a supported ``AutoresetMode`` (a member or its value); ``ValueError`` otherwise."""
    try:
        member = AutoresetMode(mode)
    except ValueError:
        raise ValueError(f"autoreset_mode must be an AutoresetMode (SAME_STEP, NEXT_STEP, DISABLED), got {mode!r}") from None
    return member

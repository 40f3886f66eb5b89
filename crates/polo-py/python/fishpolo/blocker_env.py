"""``BlockerEnv``: the blocker as a Gymnasium agent; the attacker and defender play their hand-coded strategies."""

from __future__ import annotations

from typing import Any, cast

import gymnasium as gym
import numpy as np
import numpy.typing as npt
from gymnasium import spaces
from gymnasium.error import ClosedEnvironmentError, ResetNeeded

from . import _actions, _core, _render

Observation = npt.NDArray[np.float64]


def observation_space() -> spaces.Space[Observation]:
    low, high = _core.observation_bounds()
    return cast("spaces.Space[Observation]", spaces.Box(low=low, high=high, dtype=np.float64))


def blocker_action_space(action_type: str) -> spaces.Space[Any]:
    if action_type == "discrete":
        return spaces.Discrete(_core.BLOCKER_ACTIONS)
    if action_type == "discrete_push":
        return spaces.Discrete(_core.BLOCKER_ACTIONS + 1)
    if action_type == "continuous":
        return spaces.Box(low=-1.0, high=1.0, shape=(1,), dtype=np.float32)
    if action_type == "command":
        return spaces.MultiDiscrete(np.array([16, 15], dtype=np.int64), dtype=np.int64)
    raise ValueError(f"action_type must be one of {_actions.ACTION_TYPES}, got {action_type!r}")


class BlockerEnv(gym.Env[Observation, Any]):
    """Water polo 2 vs 1 with the blocker as the agent (the paper's learned role).

    **Observation** (``Box`` of 29 float64, names in ``fishpolo.OBSERVATION_NAMES``), in the offence's
    disk frame: origin at the observed disk centre, +x toward the gate, +y to its left (m, rad, s).
    For the blocker, the defender and the attacker in turn: x, y (m), cos and sin of the heading, vx,
    vy (m/s), yaw rate (rad/s). Then the disk's velocity (m/s), its distance to the gate (m), cos and
    sin of the frame's direction in the world (the paper's beta), the disk's world x, y (m) and the
    fraction of the step limit played. Poses are what the players observe (vision noise included when
    ``noise``); velocities are the simulator's.

    **Actions** (``action_type``):

    - ``"discrete"`` (default): ``Discrete(5)``, the paper's five heading changes SHARP-LEFT (+pi/2),
      LEFT (+pi/4), FORWARD (0), RIGHT (-pi/4), SHARP-RIGHT (-pi/2), offsets from the bearing of the
      defender's blocking point (``heading_reference="blocking_point"``, the Rust game's default) or
      from the blocker's own heading (``"own_heading"``, the paper's literal reading);
    - ``"discrete_push"``: ``Discrete(6)``, those five and 5, the push: the blocker plays the game's
      attacker strategy for the step, as a second pusher (the learned blocker's support mode, chosen
      step by step; its waypoints carry over between a trial's pushing steps);
    - ``"continuous"``: ``Box(-1, 1, (1,))``, a heading change of ``action * 3 pi / 4`` rad;
    - ``"command"``: ``MultiDiscrete([16, 15])``, the fish's own gait command (speed level, turn level;
      7 is straight). :func:`fishpolo.load_policy` acts in this form.

    Each step is ``action_repeat`` control periods of 0.1 s (default 1) with the action held.

    **Reward**: the Rust game's blocker reward terms (``RewardConfig``: crossing between defender and
    disk, debounced, forcing the defender to turn away, the defender holding the disk, a goal, and the
    disk-touch penalty; the potential-based approach shaping is a learner's own and not included);
    ``reward={"goal": 10.0, ...}`` overrides terms by name.
    ``terminated`` at a goal, ``truncated`` at ``max_steps`` control steps.

    ``substep`` is the physics sub-step (s): 0.01 by default, the calibrated world the Rust game and
    the shipped policy play; 0.02 (five sub-steps per 0.1 s control step) simulates 1.2-2 times
    as fast, in a coarser world whose trials differ from the default's (README, Throughput).

    ``reset(seed=s)`` starts the Rust game's trial of seed ``s`` (``fishpolo.run_trial(s, ...)``
    plays the same trial). Without a seed, the next trial seed is drawn from the environment's
    ``np_random``, itself seeded with 0 if it never was, so unseeded runs are reproducible too.

    Render modes: ``"rgb_array"`` (``width`` x ``height`` RGB frames, for Gymnasium's video wrapper;
    each side an integer in [1, ``fishpolo._core.MAX_FRAME_SIDE``] = 4096 pixels) and ``"html"`` (the
    replay page of the trial so far, as a string).
    """

    metadata = {"render_modes": _render.RENDER_MODES, "render_fps": 10}

    def __init__(
        self,
        action_type: str = "discrete",
        max_steps: int = 3000,
        noise: bool = True,
        defender: bool = True,
        reward: dict[str, float] | None = None,
        action_repeat: int = 1,
        heading_reference: str = "blocking_point",
        render_mode: str | None = None,
        width: int = 480,
        height: int = 320,
        substep: float = _actions.DEFAULT_SUBSTEP,
    ) -> None:
        _render.check_mode(render_mode)
        self.action_type = action_type
        self.action_space = blocker_action_space(action_type)
        self.observation_space = observation_space()
        self.render_mode = render_mode
        self.width, self.height = _render.frame_size(width, height)
        self._core = _core.Core(
            max_steps=_actions.max_steps(max_steps),
            noise=noise,
            defender=defender,
            reward=_actions.reward_overrides(reward),
            blocker="none",
            repeat=_actions.setting(action_repeat, "action_repeat", 1, _actions.MAX_STEPS),
            heading_reference=heading_reference,
            substep=_actions.substep(substep),
        )
        self._needs_reset = True
        self._never_reset = True
        self._closed = False

    @property
    def core(self) -> _core.Core:
        """The native game (``fishpolo._core.Core``)."""
        return self._core

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[Observation, dict[str, Any]]:
        if self._closed:
            raise ClosedEnvironmentError("reset() on a closed BlockerEnv")
        if seed is not None:
            trial_seed = _actions.seed(seed)
            super().reset(seed=trial_seed)
        else:
            if self._np_random is None:
                super().reset(seed=0)
            trial_seed = int(self.np_random.integers(0, 2**63 - 1))
        obs = self._core.reset(trial_seed, record=self.render_mode == "html")
        self._needs_reset = False
        self._never_reset = False
        return obs, {"seed": trial_seed}

    def step(self, action: Any) -> tuple[Observation, float, bool, bool, dict[str, Any]]:
        if self._closed:
            raise ClosedEnvironmentError("step() on a closed BlockerEnv")
        if self._needs_reset:
            raise ResetNeeded("call reset() before step(), and after a trial terminated or was truncated")
        kind, a, b, value = _actions.blocker_control(self.action_type, action)
        obs, reward, terminated, truncated = self._core.step_blocker(kind, a, b, value)
        info: dict[str, Any] = {}
        if terminated or truncated:
            self._needs_reset = True
            info = {"steps": self._core.steps, "goal": terminated, "seed": self._core.seed}
        return obs, reward, terminated, truncated, info

    def render(self) -> Any:
        if self._never_reset and self.render_mode is not None:
            raise ResetNeeded("call reset() before render()")
        return _render.render(self._core, self.render_mode, self.width, self.height)

    def close(self) -> None:
        """Closes the environment (idempotent); later ``reset``/``step`` raise ``ClosedEnvironmentError``."""
        self._closed = True

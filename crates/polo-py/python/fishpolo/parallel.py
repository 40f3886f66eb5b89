"""``parallel_env()``: the three fish as PettingZoo agents."""

from __future__ import annotations

import functools
from collections.abc import Iterable, Mapping
from typing import TYPE_CHECKING, Any

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

from . import _actions, _core, _render
from .blocker_env import Observation, observation_space

if TYPE_CHECKING:
    from pettingzoo.utils.env import AECEnv

    from .policy import LearnedBlocker

ROLES = ("attacker", "blocker", "defender")


def parallel_env(**kwargs: Any) -> FishPoloParallelEnv:
    """A :class:`FishPoloParallelEnv` (PettingZoo ``ParallelEnv``); see its keywords."""
    return FishPoloParallelEnv(**kwargs)


def env(**kwargs: Any) -> AECEnv[str, Observation, Any]:
    """PettingZoo's conventional name for the turn-based form: :func:`aec_env`, so the module reads as
    a PettingZoo environment module (``fishpolo.env()``, ``fishpolo.parallel_env()``)."""
    return aec_env(**kwargs)


def aec_env(**kwargs: Any) -> AECEnv[str, Observation, Any]:
    """The same game as PettingZoo's turn-based ``AECEnv`` (``parallel_to_aec`` of
    :func:`parallel_env` with ``kwargs``): the agents act in turn, ``attacker``, ``blocker``,
    ``defender``, and the world steps once all live agents have acted."""
    from pettingzoo.utils.conversions import parallel_to_aec

    return parallel_to_aec(FishPoloParallelEnv(**kwargs))


class FishPoloParallelEnv(ParallelEnv[str, Observation, Any]):
    """Water polo 2 vs 1 with any of the three fish as agents.

    ``agents``: the roles controlled from Python (default all three: ``"attacker"``, ``"blocker"``,
    ``"defender"``); the others play their hand-coded Rust strategies (the blocker's is ``blocker``:
    ``"handcoded"`` interceptor (the default), ``"none"``, ``"random"``, or ``"learned"`` with a
    :func:`fishpolo.load_policy` ``policy``, the default when a policy is given). A policy with
    another ``blocker`` raises ``ValueError``.

    ``action_types``: per role, ``"command"`` (default: ``MultiDiscrete([16, 15])``, the fish's own
    speed and turn levels) or ``"role"``: for the blocker ``Discrete(5)``, the paper's five heading
    changes (as in :class:`fishpolo.BlockerEnv`), or with ``"role_push"`` ``Discrete(6)``, those and 5,
    the push (``action_type="discrete_push"`` of :class:`fishpolo.BlockerEnv`); for the attacker and
    the defender ``Discrete(4)``, the paper's primitive actions 0-3 aimed at the role's own target (the
    gate for the attacker, its clearing target for the defender): 0 swim to the pushing point, 1 push
    along the line, 2 shake the head, 3 tail pat.

    Observations: each agent's 29-value vector in the offence's disk frame (see
    :class:`fishpolo.BlockerEnv`), its own fish first: attacker (attacker, blocker, defender), blocker
    (blocker, defender, attacker), defender (defender, attacker, blocker).

    Rewards: the blocker's is the Rust game's blocker reward; the attacker earns ``team_reward[0]``
    (default 5) for a goal plus ``team_reward[1]`` (default 1) per metre the disk comes closer to the
    gate mouth; the defender earns the negative of the attacker's. All agents terminate at a goal and
    are truncated at ``max_steps`` control steps (default 3000; ``max_cycles``, PettingZoo's name for
    the limit, is accepted as well, and both with different values raise ``ValueError``).
    ``reset(seed=s)`` starts the Rust game's trial of seed ``s``.
    ``substep`` is the physics sub-step (s), as in :class:`fishpolo.BlockerEnv`.
    """

    metadata = {"name": "fishpolo_v0", "render_modes": _render.RENDER_MODES, "render_fps": 10, "is_parallelizable": True}

    def __init__(
        self,
        agents: Iterable[str] = ROLES,
        action_types: Mapping[str, str] | None = None,
        blocker: str | None = None,
        policy: LearnedBlocker | None = None,
        max_steps: int | None = None,
        noise: bool = True,
        reward: dict[str, float] | None = None,
        team_reward: Iterable[float] = (5.0, 1.0),
        render_mode: str | None = None,
        width: int = 480,
        height: int = 320,
        substep: float = _actions.DEFAULT_SUBSTEP,
        max_cycles: int | None = None,
    ) -> None:
        _render.check_mode(render_mode)
        max_steps = _step_limit(max_steps, max_cycles)
        agents = list(agents)
        if not agents:
            # With every fish hand-coded there is nobody to step the game.
            raise ValueError(f"agents must name at least one of {ROLES} (run_trial plays all hand-coded)")
        for a in agents:
            if a not in ROLES:
                raise ValueError(f"agent {a!r} is not one of {ROLES}")
        if len(set(agents)) != len(agents):
            raise ValueError(f"agents {agents} repeat a role")
        self.possible_agents = [r for r in ROLES if r in agents]
        self.agents: list[str] = []
        types = dict(action_types or {})
        for role in types:
            if role not in self.possible_agents:
                raise ValueError(f"action_types names {role!r}, which is not an agent")
            allowed = ("command", "role", "role_push") if role == "blocker" else ("command", "role")
            if types[role] not in allowed:
                raise ValueError(f"action type of {role!r} must be one of {allowed}, got {types[role]!r}")
        self.action_types = {a: types.get(a, "command") for a in self.possible_agents}
        self._obs_space = observation_space()
        self._action_spaces = {a: self._make_action_space(a) for a in self.possible_agents}
        self.render_mode = render_mode
        self.width, self.height = _render.frame_size(width, height)
        native_policy = _actions.native_policy(policy)
        if blocker is None:
            blocker = "handcoded" if policy is None else "learned"
        team = tuple(team_reward)
        if len(team) != 2:
            raise ValueError(f"team_reward is (goal, disk progress per m), got {team!r}")
        self._core = _core.Core(
            max_steps=_actions.max_steps(max_steps),
            noise=noise,
            reward=_actions.reward_overrides(reward),
            team_reward=(_actions.real(team[0], "team_reward"), _actions.real(team[1], "team_reward")),
            blocker=blocker,
            policy=native_policy,
            substep=_actions.substep(substep),
        )
        self._rng: np.random.Generator | None = None
        self._never_reset = True
        self._closed = False

    def _make_action_space(self, agent: str) -> spaces.Space[Any]:
        if self.action_types[agent] == "command":
            return spaces.MultiDiscrete(np.array([16, 15], dtype=np.int64), dtype=np.int64)
        if agent == "blocker":
            pushes = self.action_types[agent] == "role_push"
            return spaces.Discrete(_core.BLOCKER_ACTIONS + (1 if pushes else 0))
        return spaces.Discrete(_core.PRIMITIVE_ACTIONS)

    @functools.lru_cache(maxsize=None)
    def observation_space(self, agent: str) -> spaces.Space[Any]:
        if agent not in self.possible_agents:
            raise KeyError(f"{agent!r} is not one of the agents {self.possible_agents}")
        return self._obs_space

    @functools.lru_cache(maxsize=None)
    def action_space(self, agent: str) -> spaces.Space[Any]:
        if agent not in self.possible_agents:
            raise KeyError(f"{agent!r} is not one of the agents {self.possible_agents}")
        return self._action_spaces[agent]

    def reset(
        self, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, Observation], dict[str, dict[str, Any]]]:
        if self._closed:
            raise RuntimeError("reset() on a closed fishpolo parallel env")
        if seed is not None:
            trial_seed = _actions.seed(seed)
            self._rng = np.random.default_rng(trial_seed)
        else:
            if self._rng is None:
                self._rng = np.random.default_rng(0)
            trial_seed = int(self._rng.integers(0, 2**63 - 1))
        self._core.reset(trial_seed, record=self.render_mode == "html")
        self._never_reset = False
        self.agents = list(self.possible_agents)
        obs = self._core.observe_all()
        observations = {a: obs[ROLES.index(a)] for a in self.agents}
        infos = {a: {"seed": trial_seed} for a in self.agents}
        return observations, infos

    def _control(self, agent: str, action: object) -> _actions.Control:
        if self.action_types[agent] == "command":
            speed, turn = _actions.command(action)
            return _actions.COMMAND, speed, turn, 0.0
        if agent == "blocker":
            kind = _actions.DISCRETE_PUSH if self.action_types[agent] == "role_push" else _actions.DISCRETE
            return kind, _actions.integer(action, "the blocker's role action"), 0, 0.0
        return _actions.PRIMITIVE, _actions.integer(action, f"the {agent}'s role action"), 0, 0.0

    def step(self, actions: dict[str, Any]) -> tuple[
        dict[str, Observation],
        dict[str, float],
        dict[str, bool],
        dict[str, bool],
        dict[str, dict[str, Any]],
    ]:
        if self._closed:
            raise RuntimeError("step() on a closed fishpolo parallel env")
        if not self.agents:
            raise RuntimeError("the trial is over: call reset()")
        if not isinstance(actions, dict):
            raise ValueError(f"actions must be a dict of agent name to action, got {type(actions).__name__}")
        missing = [a for a in self.agents if a not in actions]
        if missing:
            raise ValueError(f"no action for {missing}")
        extra = [a for a in actions if a not in self.agents]
        if extra:
            raise ValueError(f"actions for {extra}, which are not live agents")
        controls = [
            self._control(role, actions[role]) if role in self.agents else (_actions.STRATEGY, 0, 0, 0.0)
            for role in ROLES
        ]
        obs, rewards, terminated, truncated = self._core.step_all(controls)
        agents = self.agents
        observations = {a: obs[ROLES.index(a)] for a in agents}
        reward = {a: rewards[ROLES.index(a)] for a in agents}
        terminations = {a: terminated for a in agents}
        truncations = {a: truncated for a in agents}
        infos: dict[str, dict[str, Any]] = {a: {} for a in agents}
        if terminated or truncated:
            self.agents = []
        return observations, reward, terminations, truncations, infos

    def render(self) -> Any:
        if self._never_reset and self.render_mode is not None:
            raise RuntimeError("call reset() before render()")
        return _render.render(self._core, self.render_mode, self.width, self.height)

    def state(self) -> Observation:
        """The blocker's observation vector (the whole scene in the disk frame)."""
        if self._never_reset:
            raise RuntimeError("call reset() before state()")
        return self._core.observe(1)

    def close(self) -> None:
        self._closed = True


def _step_limit(max_steps: int | None, max_cycles: int | None) -> int:
    """The trial's step limit (default 3000 control steps) from ``max_steps`` or PettingZoo's
    ``max_cycles``, which name the same limit."""
    if max_steps is not None and max_cycles is not None and max_steps != max_cycles:
        raise ValueError(f"max_steps ({max_steps!r}) and max_cycles ({max_cycles!r}) are one limit; give one")
    limit = max_cycles if max_steps is None else max_steps
    return 3000 if limit is None else limit

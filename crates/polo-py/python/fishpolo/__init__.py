"""fishpolo: fish-robot water polo (two attackers against one defender) from Python.

The tank, the fish, the hand-coded attacker and defender, the blocker's reward and the learned fuzzy
blocker are the Rust crates of the fishpolo workspace (``polo-sim`` and ``strategies``); this package
exposes them as

- :class:`BlockerEnv`: a Gymnasium environment whose agent is the blocker;
- :class:`VectorBlockerEnv`: N blocker games stepped in one call, in Rust, over threads;
- :func:`parallel_env`: a PettingZoo ``ParallelEnv`` with the attacker, blocker and defender as agents
  (:func:`aec_env`, or :func:`env` as PettingZoo modules name it: the same game as a turn-based
  ``AECEnv``);
- :func:`load_policy`: the learned fuzzy blocker written by ``cargo xtask train``;
- :func:`run_trial` and :func:`evaluate`: the Rust game's own trial and evaluation, for comparisons;
  :func:`evaluate_agent` plays a Python agent on the same seeds, and :func:`compare` pairs two
  evaluations seed by seed (difference, paired interval, exact McNemar p-value);
- :mod:`fishpolo.distributed`: training studies, study evaluations, probes and policy-search candidates
  as Ray tasks (a local Ray or a cluster) or local threads, writing the files of the xtask commands.

Units are SI (m, s, rad); one environment step is one control period of 0.1 s unless
``action_repeat`` says otherwise.
"""

from . import _core
from ._core import HELD_OUT_SEED_BASE, MAX_VECTOR_WORLDS, OBSERVATION_LEN, OBSERVATION_NAMES
from .blocker_env import BlockerEnv
from .parallel import FishPoloParallelEnv, aec_env, env, parallel_env
from .policy import LearnedBlocker, compare, evaluate, evaluate_agent, load_policy, run_trial, train_policy
from .vector import VectorBlockerEnv

__all__ = [
    "BlockerEnv",
    "VectorBlockerEnv",
    "FishPoloParallelEnv",
    "parallel_env",
    "aec_env",
    "env",
    "LearnedBlocker",
    "load_policy",
    "train_policy",
    "run_trial",
    "evaluate",
    "evaluate_agent",
    "compare",
    "OBSERVATION_LEN",
    "OBSERVATION_NAMES",
    "HELD_OUT_SEED_BASE",
    "MAX_VECTOR_WORLDS",
]
__version__ = _core.VERSION

try:
    import gymnasium

    if "fishpolo/Blocker-v0" not in gymnasium.registry:
        gymnasium.register(
            id="fishpolo/Blocker-v0",
            entry_point="fishpolo:BlockerEnv",
            vector_entry_point="fishpolo:VectorBlockerEnv",
        )
except ImportError:  # pragma: no cover - gymnasium is a dependency
    pass

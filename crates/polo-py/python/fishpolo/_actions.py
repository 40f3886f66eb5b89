"""Action checks shared by the environments: every bad action raises ValueError with the reason."""

from __future__ import annotations

import math
import numbers
from typing import TYPE_CHECKING

import numpy as np

from . import _core

if TYPE_CHECKING:
    from ._core import LearnedPolicy

# A native control: (kind, a, b, value), as `Core.step_blocker` and `Core.step_all` take it.
Control = tuple[int, int, int, float]

STRATEGY, COMMAND, HEADING, DISCRETE, PRIMITIVE, DISCRETE_PUSH = 0, 1, 2, 3, 4, 5
MAX_CHANGE = _core.HEADING_CHANGE_RANGE[1]
ACTION_TYPES = ("discrete", "discrete_push", "continuous", "command")
# The push of "discrete_push": after the paper's five heading changes.
PUSH_ACTION = _core.BLOCKER_ACTIONS


def setting(value: object, what: str, low: int | None = None, high: int | None = None) -> int:
    """A setting that must be an integer (an int or numpy integer, not a bool) in [low, high]."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise ValueError(f"{what} must be an integer, got {value!r}")
    value = int(value)
    if (low is not None and value < low) or (high is not None and value > high):
        bounds = f"[{'-inf' if low is None else low}, {'inf' if high is None else high}]"
        raise ValueError(f"{what} must be in {bounds}, got {value}")
    return value


# The integer range of the native controls; an action beyond it raises like any out-of-range action.
INT64 = (-(2**63), 2**63 - 1)
MAX_SEED = 2**64 - 1
MAX_STEPS = 2**32 - 1


def seed(value: object, what: str = "seed") -> int:
    """A trial seed: an integer (not a bool) in [0, 2**64 - 1]."""
    return setting(value, what, 0, MAX_SEED)


def max_steps(value: object) -> int:
    """The step limit: an integer (not a bool) in [1, 2**32 - 1] control steps."""
    return setting(value, "max_steps", 1, MAX_STEPS)


# The calibrated physics sub-step (s): ten per 0.1 s control step.
DEFAULT_SUBSTEP = 0.01


def substep(value: object) -> float:
    """The physics sub-step (s): a real number; the world checks it is positive, finite and divides the
    0.1 s control period (at most 0.02 s at the default speed cap and contact margin)."""
    return real(value, "substep")


def real(value: object, what: str) -> float:
    """A Python float from a real number (int, float or numpy real scalar; not a bool, str or complex)."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (numbers.Real, np.integer, np.floating)):
        raise ValueError(f"{what} must be a real number, got {value!r}")
    return float(value)


def reward_overrides(reward: object) -> dict[str, float] | None:
    """``None`` or a dict of reward term names (str) to real numbers (not bools)."""
    if reward is None:
        return None
    if not isinstance(reward, dict):
        raise ValueError(f"reward must be a dict of term name to value, got {reward!r}")
    return {name: real(value, f"reward term {name!r}") for name, value in reward.items()}


def native_policy(policy: object) -> LearnedPolicy | None:
    """The native policy of a :class:`fishpolo.LearnedBlocker`, or ``None``."""
    from .policy import LearnedBlocker

    if policy is None:
        return None
    if not isinstance(policy, LearnedBlocker):
        raise TypeError(f"policy must be a fishpolo.LearnedBlocker (fishpolo.load_policy), got {policy!r}")
    return policy._native


def _in_int64(value: int, what: str) -> int:
    if not INT64[0] <= value <= INT64[1]:
        raise ValueError(f"{what} {value} is out of range")
    return value


def integer(action: object, what: str) -> int:
    """A Python int from an int, a numpy integer or an integer array of shape () or (1,)."""
    if isinstance(action, (bool, np.bool_)):
        raise ValueError(f"{what} must be an integer, got the boolean {action!r}")
    if isinstance(action, numbers.Integral):
        return _in_int64(int(action), what)
    array = np.asarray(action)
    if array.dtype.kind not in "iu":
        raise ValueError(f"{what} must be an integer, got {action!r} of dtype {array.dtype}")
    if array.size != 1 or array.ndim > 1:
        raise ValueError(f"{what} must be a single integer (shape () or (1,)), got shape {array.shape}")
    return _in_int64(int(array.reshape(())), what)


def heading(action: object) -> float:
    """The heading change (rad) of a continuous action in [-1, 1] (times 3 pi / 4), shape (1,) or ()."""
    if isinstance(action, (bool, np.bool_)):
        raise ValueError(f"a continuous action must be a real number, got the boolean {action!r}")
    if isinstance(action, (float, int)):
        value = float(action)
    else:
        array = np.asarray(action)
        if array.dtype.kind not in "fiu":
            raise ValueError(f"a continuous action must be real numbers, got {action!r} of dtype {array.dtype}")
        if array.size != 1 or array.ndim > 1:
            raise ValueError(f"a continuous action has shape (1,), got shape {array.shape}")
        value = float(array.reshape(()))
    if not math.isfinite(value) or not -1.0 <= value <= 1.0:
        raise ValueError(f"a continuous action must be finite and in [-1, 1], got {value!r}")
    return value * MAX_CHANGE


def command(action: object) -> tuple[int, int]:
    """(speed level, turn level) of a command action of shape (2,)."""
    array = np.asarray(action)
    if array.shape != (2,):
        raise ValueError(f"a command action is [speed_level, turn_level] of shape (2,), got shape {array.shape}")
    if array.dtype.kind not in "iu":
        raise ValueError(f"a command action must be integers, got dtype {array.dtype}")
    return _in_int64(int(array[0]), "speed level"), _in_int64(int(array[1]), "turn level")


def blocker_control(action_type: str, action: object) -> Control:
    """The (kind, a, b, value) control of a blocker action."""
    if action_type == "discrete":
        return DISCRETE, integer(action, "a discrete blocker action"), 0, 0.0
    if action_type == "discrete_push":
        return DISCRETE_PUSH, integer(action, "a discrete blocker action"), 0, 0.0
    if action_type == "continuous":
        return HEADING, 0, 0, heading(action)
    speed, turn = command(action)
    return COMMAND, speed, turn, 0.0

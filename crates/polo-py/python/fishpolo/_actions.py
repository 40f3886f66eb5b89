"""Action checks shared by the environments: every bad action raises ValueError with the reason."""

import math
import numbers

import numpy as np

from . import _core

STRATEGY, COMMAND, HEADING, DISCRETE, PRIMITIVE, DISCRETE_PUSH = 0, 1, 2, 3, 4, 5
MAX_CHANGE = _core.HEADING_CHANGE_RANGE[1]
ACTION_TYPES = ("discrete", "discrete_push", "continuous", "command")
# The push of "discrete_push": after the paper's five heading changes.
PUSH_ACTION = _core.BLOCKER_ACTIONS


def setting(value, what, low=None, high=None):
    """A setting that must be an integer (an int or numpy integer, not a bool) in [low, high]."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise ValueError(f"{what} must be an integer, got {value!r}")
    value = int(value)
    if (low is not None and value < low) or (high is not None and value > high):
        bounds = f"[{'-inf' if low is None else low}, {'inf' if high is None else high}]"
        raise ValueError(f"{what} must be in {bounds}, got {value}")
    return value


def integer(action, what):
    """A Python int from an int, a numpy integer or a 0-d / one-element integer array."""
    if isinstance(action, (bool, np.bool_)):
        raise ValueError(f"{what} must be an integer, got the boolean {action!r}")
    if isinstance(action, numbers.Integral):
        return int(action)
    array = np.asarray(action)
    if array.dtype.kind not in "iu":
        raise ValueError(f"{what} must be an integer, got {action!r} of dtype {array.dtype}")
    if array.size != 1:
        raise ValueError(f"{what} must be a single integer, got shape {array.shape}")
    return int(array.reshape(()))


def heading(action):
    """The heading change (rad) of a continuous action in [-1, 1] (times 3 pi / 4), shape (1,) or ()."""
    array = np.asarray(action, dtype=np.float64) if not isinstance(action, float) else None
    if array is None:
        value = action
    else:
        if array.size != 1 or array.ndim > 1:
            raise ValueError(f"a continuous action has shape (1,), got shape {array.shape}")
        value = float(array.reshape(()))
    if not math.isfinite(value) or not -1.0 <= value <= 1.0:
        raise ValueError(f"a continuous action must be finite and in [-1, 1], got {value!r}")
    return value * MAX_CHANGE


def command(action):
    """(speed level, turn level) of a command action of shape (2,)."""
    array = np.asarray(action)
    if array.shape != (2,):
        raise ValueError(f"a command action is [speed_level, turn_level] of shape (2,), got shape {array.shape}")
    if array.dtype.kind not in "iu":
        raise ValueError(f"a command action must be integers, got dtype {array.dtype}")
    return int(array[0]), int(array[1])


def blocker_control(action_type, action):
    """The (kind, a, b, value) control of a blocker action."""
    if action_type == "discrete":
        return DISCRETE, integer(action, "a discrete blocker action"), 0, 0.0
    if action_type == "discrete_push":
        return DISCRETE_PUSH, integer(action, "a discrete blocker action"), 0, 0.0
    if action_type == "continuous":
        return HEADING, 0, 0, heading(action)
    speed, turn = command(action)
    return COMMAND, speed, turn, 0.0

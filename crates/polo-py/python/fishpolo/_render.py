"""Rendering shared by the environments."""

import numpy as np

from . import _core

RENDER_MODES = ["rgb_array", "html"]


def check_mode(render_mode):
    if render_mode is not None and render_mode not in RENDER_MODES:
        raise ValueError(f"render_mode must be None, 'rgb_array' or 'html', got {render_mode!r}")


def frame_size(width, height):
    """``(width, height)`` checked: integers (not bools) in [1, ``MAX_FRAME_SIDE``] pixels."""
    for name, side in (("width", width), ("height", height)):
        if isinstance(side, bool) or not isinstance(side, (int, np.integer)):
            raise ValueError(f"frame {name} must be an integer number of pixels, got {side!r}")
        if not 1 <= int(side) <= _core.MAX_FRAME_SIDE:
            raise ValueError(f"frame {name} must be in [1, {_core.MAX_FRAME_SIDE}] pixels, got {side}")
    return int(width), int(height)


def render(core, render_mode, width, height):
    """An RGB frame (height, width, 3) uint8, the replay page (str), or None without a render mode."""
    if render_mode == "rgb_array":
        return core.render_rgb(width, height)
    if render_mode == "html":
        return core.render_html()
    return None

"""Rendering shared by the environments."""

from . import _core
from ._actions import setting

RENDER_MODES = ["rgb_array", "html"]


def check_mode(render_mode):
    if render_mode is not None and render_mode not in RENDER_MODES:
        raise ValueError(f"render_mode must be None, 'rgb_array' or 'html', got {render_mode!r}")


def frame_size(width, height):
    """``(width, height)`` checked: integers (not bools) in [1, ``MAX_FRAME_SIDE``] pixels."""
    side = _core.MAX_FRAME_SIDE
    return setting(width, "frame width (pixels)", 1, side), setting(height, "frame height (pixels)", 1, side)


def render(core, render_mode, width, height):
    """An RGB frame (height, width, 3) uint8, the replay page (str), or None without a render mode."""
    if render_mode == "rgb_array":
        return core.render_rgb(width, height)
    if render_mode == "html":
        return core.render_html()
    return None

"""Rendering shared by the environments."""

from __future__ import annotations

from typing import Any

from . import _core
from ._actions import setting

RENDER_MODES = ["rgb_array", "html"]


def check_mode(render_mode: str | None) -> None:
    if render_mode is not None and render_mode not in RENDER_MODES:
        raise ValueError(f"render_mode must be None, 'rgb_array' or 'html', got {render_mode!r}")


def frame_size(width: object, height: object) -> tuple[int, int]:
    """``(width, height)`` checked: integers (not bools) in [1, ``MAX_FRAME_SIDE``] pixels."""
    side = _core.MAX_FRAME_SIDE
    return setting(width, "frame width (pixels)", 1, side), setting(height, "frame height (pixels)", 1, side)


def render(core: _core.Core, render_mode: str | None, width: int, height: int) -> Any:
    """An RGB frame (height, width, 3) uint8, the replay page (str), or None without a render mode."""
    if render_mode == "rgb_array":
        return core.render_rgb(width, height)
    if render_mode == "html":
        return core.render_html()
    return None

"""Rendering shared by the environments."""

RENDER_MODES = ["rgb_array", "html"]


def check_mode(render_mode):
    if render_mode is not None and render_mode not in RENDER_MODES:
        raise ValueError(f"render_mode must be None, 'rgb_array' or 'html', got {render_mode!r}")


def render(core, render_mode, width, height):
    """An RGB frame (height, width, 3) uint8, the replay page (str), or None without a render mode."""
    if render_mode == "rgb_array":
        return core.render_rgb(width, height)
    if render_mode == "html":
        return core.render_html()
    return None

"""A renderer for a robot's camera as perception uses it: cheap and plain.

MSAA off and coarser spheres and capsules (read when the GL context is made: at 160x120 an
object is a few dozen pixels wide; 12x8 facets cost half of MuJoCo's 28x16), no shadows,
reflections, skybox or haze, no textures (a plain floor segments alike and costs less).
"""

from __future__ import annotations

import mujoco

from .options import SimError

#: Chromaticity tests per colour (balls, cups) on int16 r, g, b planes: the rest of a scene is kept
#: unsaturated or of other hues, so ratios suffice.
COLOR_MASKS = {
    "red": lambda r, g, b: (r > 50) & (r > 2 * g) & (r > 2 * b),
    "green": lambda r, g, b: (g > 40) & (g > 2 * r) & (g > 2 * b),
    "blue": lambda r, g, b: (b > 50) & (b > 2 * r) & (2 * b > 3 * g),
    "yellow": lambda r, g, b: (r > 60) & (g > 50) & (2 * b < g) & (2 * b < r) & (4 * g > 3 * r),
}


def sensor_renderer(model, width: int, height: int) -> tuple[mujoco.Renderer, mujoco.MjvOption]:
    """(renderer, scene option) for ``width`` x ``height`` images; a :class:`SimError` without OpenGL."""
    quality = model.vis.quality
    saved = quality.offsamples, quality.numslices, quality.numstacks
    quality.offsamples, quality.numslices, quality.numstacks = 0, 12, 8
    try:
        renderer = mujoco.Renderer(model, height, width)
    except Exception as exc:  # no OpenGL
        raise SimError(f"perception=render needs headless OpenGL (MUJOCO_GL=egl or osmesa): {exc}") from None
    finally:
        quality.offsamples, quality.numslices, quality.numstacks = saved
    flags = renderer.scene.flags
    for flag in (mujoco.mjtRndFlag.mjRND_SHADOW, mujoco.mjtRndFlag.mjRND_REFLECTION,
                 mujoco.mjtRndFlag.mjRND_SKYBOX, mujoco.mjtRndFlag.mjRND_HAZE):
        flags[flag] = 0
    option = mujoco.MjvOption()
    option.flags[mujoco.mjtVisFlag.mjVIS_TEXTURE] = 0
    return renderer, option

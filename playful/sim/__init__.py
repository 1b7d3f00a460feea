"""Simulations behind ``playful run --sim NAME``.

- :mod:`.backend`: the narrow interface (:class:`Backend`) and ``none`` (:class:`NullBackend`);
- :mod:`.nao`: the MuJoCo Nao (scene, driver, perception, battery);
- :mod:`.apollo`: the MuJoCo Apollo (torque-controlled arms, IK, grasps, people, perception);
- :mod:`.session`: joins a backend to an engine (lock-step stepping, ``sample`` events);
- :mod:`.recording` (``--record``), :mod:`.viewer` (``--viewer``), :mod:`.summary`.

MuJoCo picks its OpenGL backend when it is first imported, so :func:`configure_gl` runs
before anything here imports it: headless EGL unless the user chose (``MUJOCO_GL``) or a
viewer needs a window.
"""

from __future__ import annotations

import os

from .backend import Backend, NullBackend, SimError

SIMS = ("apollo", "nao", "none")


def configure_gl(window: bool = False) -> None:
    """Choose MuJoCo's GL backend (only effective before ``import mujoco``)."""
    if "MUJOCO_GL" not in os.environ:
        os.environ["MUJOCO_GL"] = "glfw" if window else "egl"
    if os.environ.get("MUJOCO_GL") == "egl":
        os.environ.setdefault("PYOPENGL_PLATFORM", "egl")


def create(name: str, seed: int = 0, options: dict[str, str] | None = None) -> Backend:
    """The backend ``--sim name`` asks for; a :class:`SimError` for an unknown name or option."""
    if name in ("none", "null"):
        if options:
            raise SimError(f"--sim none takes no --sim-option (got {', '.join(sorted(options))})")
        return NullBackend()
    if name == "nao":
        configure_gl()
        from .nao import NaoBackend

        return NaoBackend(seed=seed, options=options)
    if name == "apollo":
        configure_gl()
        from .apollo import ApolloBackend

        return ApolloBackend(seed=seed, options=options)
    raise SimError(f"unknown simulation {name!r}; available: {', '.join(SIMS)}")


__all__ = ["Backend", "NullBackend", "SimError", "SIMS", "configure_gl", "create"]

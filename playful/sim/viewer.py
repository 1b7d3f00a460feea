"""``--viewer``: MuJoCo's interactive window, only where a display really exists.

MuJoCo's passive viewer ends the whole process when it cannot open a window, so the
display is probed first, in a child process: no ``DISPLAY``/``WAYLAND_DISPLAY`` (or a
display that GLFW cannot open) gives a clear message and the run goes on headless.
"""

from __future__ import annotations

import os
import subprocess
import sys

_PROBE = "import sys, glfw\nok = glfw.init()\nglfw.terminate() if ok else None\nsys.exit(0 if ok else 1)\n"


def display_problem(environ=None) -> str | None:
    """None when a window can be opened, else why not (one line)."""
    environ = os.environ if environ is None else environ
    if not environ.get("DISPLAY") and not environ.get("WAYLAND_DISPLAY"):
        return "no display (neither DISPLAY nor WAYLAND_DISPLAY is set)"
    try:
        done = subprocess.run([sys.executable, "-c", _PROBE], capture_output=True, timeout=10,
                              env=dict(environ))
    except (OSError, subprocess.TimeoutExpired) as exc:
        return f"cannot probe the display: {exc}"
    if done.returncode != 0:
        where = environ.get("DISPLAY") or environ.get("WAYLAND_DISPLAY")
        return f"cannot open a window on display {where!r}"
    return None


class Viewer:
    """A passive MuJoCo viewer synchronised after each engine tick."""

    def __init__(self, model, data, track_body: str | None = "torso") -> None:
        import mujoco
        import mujoco.viewer

        self.handle = mujoco.viewer.launch_passive(model, data, show_left_ui=False, show_right_ui=False)
        with self.handle.lock():
            cam = self.handle.cam
            cam.distance, cam.azimuth, cam.elevation = 2.6, 215.0, -30.0
            if track_body is not None:  # follow the robot (double-click elsewhere to look around)
                cam.type = mujoco.mjtCamera.mjCAMERA_TRACKING
                cam.trackbodyid = model.body(track_body).id

    def sync(self) -> None:
        handle = self.handle
        if handle is not None and handle.is_running():
            handle.sync()

    def close(self) -> None:
        handle, self.handle = self.handle, None
        if handle is not None:
            handle.close()

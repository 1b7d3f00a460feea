"""The video's head-camera inset: rendered at about 12 Hz, pasted on every frame."""

from __future__ import annotations

import numpy as np

from playful.sim.recording import Recorder


class CountingBackend:
    """A backend whose frames are black and whose head camera is a grey level that counts the renders."""

    robot = None

    def __init__(self) -> None:
        self.renders = 0

    def frame(self, width, height, marks=()):
        return np.zeros((height, width, 3), np.uint8)

    def head_camera(self, width, height):
        self.renders += 1
        return np.full((height, width, 3), self.renders % 256, np.uint8)


def test_the_inset_is_rendered_every_other_frame_and_on_the_last_frame(tmp_path):
    recorder = Recorder(tmp_path / "run.gif", size=(320, 240), fps=25, caption=False)
    backend = CountingBackend()
    for i in range(50):
        recorder.add(backend, engine=None, t=i / 25)
    assert backend.renders == 25  # 2 s of video at 25 fps
    recorder.add(backend, engine=None, t=2.0, final=True)
    assert backend.renders == 26
    recorder.close()
    assert recorder.frames == 51 and (tmp_path / "run.gif").stat().st_size > 0


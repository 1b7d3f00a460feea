"""``perception=remote``: the sim sees no ball itself; it publishes its head camera images so that
perception can run in a process (or on a machine) of its own and push the balls it finds into
the shared memory (``playful run --memory zenoh``; see ``examples/remote_perception``).

Each image goes to ``playful/<system>/sensors/nao/camera/<top|bottom>`` at ``RATE`` Hz of
engine time, as JSON: ``t`` (engine time), ``camera``, ``width``, ``height``, ``position``
(world, m) and ``rotation`` (camera-to-world, row-major 3x3; the camera looks along its -z) of
the camera, and ``rgb`` (base64 of the H x W x 3 bytes). :func:`detect` turns such a frame into
sightings as ``perception=render`` would.
"""

from __future__ import annotations

import base64
import json
import math
import sys
from typing import Any, Callable

import numpy as np

from . import scene
from .perception import MAX_RANGE, RenderPerception, Sighting, back_project, blobs

RATE = 15.0  # Hz of engine time: ball_detection's frequency


class CameraStream(RenderPerception):
    """Renders and publishes both head cameras; :meth:`sightings` is always empty."""

    mode = "remote"

    def __init__(self, driver, **kwargs) -> None:
        super().__init__(driver, **kwargs)
        self.publish: Callable[[str, bytes], None] | None = None
        self._next = 0

    def sightings(self) -> list[Sighting]:
        return []

    def connect(self, publish: Callable[[str, bytes], None] | None) -> None:
        """Where frames go: ``publish(camera_name, payload)`` (None: nowhere)."""
        self.publish = publish

    def after_step(self, t: float) -> None:
        """Publish both cameras when a frame is due at engine time ``t``."""
        if self.publish is None or t + 1e-9 < self._next / RATE:
            return
        self._next = math.floor(t * RATE + 1e-9) + 1
        for camera in self.cameras:
            position, rotation = camera.frame()
            image = self.image(camera)
            frame = {"t": t, "camera": camera.name, "width": camera.width, "height": camera.height,
                     "position": position.tolist(), "rotation": rotation.reshape(9).tolist(),
                     "rgb": base64.b64encode(np.ascontiguousarray(image).tobytes()).decode()}
            self.publish(camera.name, json.dumps(frame).encode())


def frame_publisher(memory) -> Callable[[str, bytes], None] | None:
    """Publishing into the system of a shared engine memory (None, with a warning, for a memory
    that is not shared)."""
    replica = getattr(memory, "replica", None)
    if replica is None:
        print("warning: perception=remote without --memory zenoh: no process sees the camera images, "
              "so no ball is detected", file=sys.stderr)
        return None
    prefix = f"playful/{replica.keys.system}/sensors/nao/camera/"
    session = replica.session

    def publish(camera: str, payload: bytes) -> None:
        try:
            session.put(prefix + camera, payload)
        except Exception:  # noqa: BLE001 - a closed session at the end of the run
            pass

    return publish


def decode_frame(payload: bytes) -> tuple[dict[str, Any], np.ndarray]:
    """A published frame: its fields and its image (H x W x 3 uint8)."""
    frame = json.loads(payload)
    image = np.frombuffer(base64.b64decode(frame["rgb"]), dtype=np.uint8)
    return frame, image.reshape(frame["height"], frame["width"], 3)


def detect(frame: dict[str, Any], image: np.ndarray, colors=scene.BALL_COLORS) -> list[Sighting]:
    """The balls a frame shows, as ``perception=render`` finds them."""
    out = []
    for color, u, v in blobs(image, colors):
        s = back_project(frame["position"], frame["rotation"], frame["width"], frame["height"],
                         frame["camera"], color, u, v)
        if s is not None and s.distance <= MAX_RANGE + 0.5:
            out.append(s)
    return out

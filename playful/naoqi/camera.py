"""Images from ``ALVideoDevice`` turned into ball sightings, in a thread of their own.

:class:`CameraReader` asks for the newest image of each subscribed head camera
(``getImageRemote``) at the camera's rate, finds the balls in it by colour as
``perception=render`` does in the MuJoCo Nao (the same segmentation and the same back-projection
onto the floor: :func:`playful.sim.nao.perception.blobs` and
:func:`~playful.sim.nao.perception.back_project`), with the camera placed where the robot's
odometry and head angles put it when the image was asked for. The engine's thread only takes the
newest result (:meth:`CameraReader.take`), so a slow or silent camera never holds up a tick.
"""

from __future__ import annotations

import threading
import time
from typing import Any, Callable, NamedTuple

import numpy as np

from ..stdlib.nao.robot import BallSighting
from .kinematics import BGR, RGB, camera_pose
from .link import Link, NaoqiError

State = tuple[tuple[float, float, float], tuple[float, float], str]  # pose, head angles, posture


class Image(NamedTuple):
    """One camera image: its pixels (H x W x 3 RGB uint8) and the robot's time stamp (s)."""

    pixels: np.ndarray
    stamp: float


def decode(value: Any) -> Image:
    """An image of ``getImageRemote``: ``[width, height, layers, colorspace, ts_s, ts_us, bytes,
    ...]``; a ValueError saying what is wrong with it."""
    if not isinstance(value, (list, tuple)) or len(value) < 7:
        raise ValueError("no image (ALVideoDevice.getImageRemote gave "
                         f"{'None' if value is None else type(value).__name__})")
    width, height, layers, colorspace, seconds, micros, data = value[:7]
    if isinstance(data, str):
        raise ValueError("the image's pixels came as text, not bytes (a service returning bytes needs a "
                         "signature with a raw field)")
    if not isinstance(data, (bytes, bytearray, memoryview)):
        raise ValueError(f"the image's pixels are a {type(data).__name__}, not bytes")
    if int(layers) != 3 or int(colorspace) not in (RGB, BGR):
        raise ValueError(f"an image of {layers} layers in colour space {colorspace}; the bridge asks for RGB "
                         f"({RGB}) images")
    width, height = int(width), int(height)
    if len(data) != width * height * 3:
        raise ValueError(f"an image of {len(data)} bytes for {width}x{height}x3")
    pixels = np.frombuffer(bytes(data), dtype=np.uint8).reshape(height, width, 3)
    if int(colorspace) == BGR:
        pixels = pixels[:, :, ::-1]
    return Image(pixels, float(seconds) + float(micros) * 1e-6)


def detect(image: np.ndarray, state: State, camera: str, colors) -> list[BallSighting]:
    """The balls an image of ``camera`` shows, the robot being in ``state`` when it was taken."""
    from ..sim.nao.perception import MAX_RANGE, back_project, blobs

    pose, head, posture = state
    position, rotation = camera_pose(pose, head, camera, posture)
    height, width = image.shape[:2]
    seen = []
    for color, u, v in blobs(image, colors):
        s = back_project(position, rotation, width, height, camera, color, u, v)
        if s is not None and s.distance <= MAX_RANGE + 0.5:
            seen.append(BallSighting(s.color, s.position, camera, s.ang_x, s.ang_y))
    return seen


class CameraReader:
    """Reads ``handles`` (camera name -> ALVideoDevice subscriber, top first) at ``fps`` and keeps
    the balls of the newest images; ``state()`` tells where the robot is now."""

    def __init__(self, link: Link, handles: dict[str, str], fps: float, colors,
                 state: Callable[[], State]) -> None:
        self.link = link
        self.handles = dict(handles)
        self.period = 1.0 / fps
        self.colors = tuple(colors)
        self.state = state
        self.problem: str | None = None       # why the last image could not be had (None: it could)
        self.last_image = time.monotonic()    # when the last new image came (monotonic seconds)
        self.images = 0
        self._stamps: dict[str, float] = {}
        self._latest: tuple[int, list[BallSighting]] = (0, [])
        self._lock = threading.Lock()
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name="playful-naoqi-camera", daemon=True)

    def start(self) -> "CameraReader":
        self.last_image = time.monotonic()
        self._thread.start()
        return self

    def stop(self) -> None:
        self._stop.set()
        if self._thread.is_alive():
            self._thread.join(self.link.timeout * len(self.handles) + 1.0)

    def take(self) -> tuple[int, list[BallSighting]]:
        """(number of the newest result, the balls it found)."""
        with self._lock:
            return self._latest

    def _run(self) -> None:
        while not self._stop.is_set():
            started = time.monotonic()
            self.read_once()
            self._stop.wait(max(0.0, self.period - (time.monotonic() - started)))

    def read_once(self) -> bool:
        """One image from each camera; True when at least one was new."""
        found: dict[str, BallSighting] = {}
        new = False
        for camera, handle in self.handles.items():
            if self._stop.is_set():
                break  # stopping: a robot that does not answer must not be asked again
            state = self.state()
            try:
                image = decode(self.link.call("ALVideoDevice", "getImageRemote", handle))
            except (NaoqiError, ValueError) as exc:
                self.problem = str(exc)
                continue
            if self._stamps.get(camera) == image.stamp:
                continue  # the same image again: the camera has nothing newer
            self._stamps[camera] = image.stamp
            new = True
            for sighting in detect(image.pixels, state, camera, self.colors):
                found.setdefault(sighting.color, sighting)  # the top camera's first
        if new:
            self.problem = None
            self.images += 1
            self.last_image = time.monotonic()
            with self._lock:
                self._latest = (self._latest[0] + 1, [found[c] for c in self.colors if c in found])
        return new

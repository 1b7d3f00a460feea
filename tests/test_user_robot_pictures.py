"""A user's robot (``--robot FILE.py:ATTR``, no MuJoCo) in the runs that show its pictures:
``--record`` encodes its ``frame()`` (and its ``head_camera()`` as the inset), ``--web`` serves its
``head_camera()``. A robot that draws nothing is said once; one whose picture goes wrong (it raises,
or gives the wrong shape or type) is refused before the run, or stops the video (or the page's
camera) with one line saying what was wrong while the run and its trace go on (docs/robots.md)."""

from __future__ import annotations

import io
import json
import queue
import subprocess
import sys
import threading
import time
import tomllib
from pathlib import Path
from types import SimpleNamespace

import pytest

from helpers import PLAYFUL, end, fetch, serve

np = pytest.importorskip("numpy")
imageio_ffmpeg = pytest.importorskip("imageio_ffmpeg")

TOY = '''
import numpy as np
from playful.robots import Backend


class Toy(Backend):
    """A cart on a rail, drawn as a white square that moves with its x."""

    name = "toy"
    settings = {"record_size": (320, 240), "record_fps": 10}

    def __init__(self, seed=0, options=None):
        self.x, self.v = 0.0, 0.0

    def drive(self, v):
        self.v = v

    def step(self, seconds):
        self.x += self.v * seconds

    def frame(self, width, height, marks=()):
        image = np.zeros((height, width, 3), np.uint8)
        left = int(self.x * 100)
        image[100:140, left:left + 40] = 255
        return image

    def head_camera(self, width, height):
        return np.full((height, width, 3), (200, 40, 10), np.uint8)


class Plain(Backend):
    """A robot that draws no pictures: frame() and head_camera() left as they are."""

    def __init__(self, seed=0, options=None):
        pass

    def drive(self, v):
        pass

    def step(self, seconds):
        pass


class NoFrame(Toy):
    def frame(self, width, height, marks=()):
        return None


def later(wrong):
    """A Toy whose frame() is right until the cart passes x = 0.22 (t = 0.44 s), then ``wrong(width, height)``."""
    class Later(Toy):
        def frame(self, width, height, marks=()):
            return super().frame(width, height, marks) if self.x < 0.22 else wrong(width, height)
    return Later


def lens_cap(width, height):
    raise ValueError("the lens cap is on")


RaisingLater = later(lens_cap)
FloatsLater = later(lambda width, height: np.zeros((height, width, 3), float))
Raising = type("Raising", (Toy,), {"frame": lambda self, width, height, marks=(): lens_cap(width, height)})
Small = type("Small", (Toy,), {"frame": lambda self, width, height, marks=(): np.zeros((10, 10, 3), np.uint8)})
Floats = type("Floats", (Toy,), {"frame": lambda self, width, height, marks=(): np.zeros((height, width, 3))})
Grey = type("Grey", (Toy,), {"frame": lambda self, width, height, marks=(): np.zeros((height, width), np.uint8)})
Words = type("Words", (Toy,), {"frame": lambda self, width, height, marks=(): "a picture"})
BadCamera = type("BadCamera", (Toy,), {"head_camera": lambda self, width, height: np.zeros((height, width, 3))})


class Once(Toy):
    """A Toy whose frame() draws only its first picture (the one checked before the run)."""

    drawn = 0

    def frame(self, width, height, marks=()):
        self.drawn += 1
        return super().frame(width, height, marks) if self.drawn == 1 else lens_cap(width, height)


class Interrupted(Toy):
    """A Toy whose first frame() is interrupted (Ctrl-C while it renders)."""

    def frame(self, width, height, marks=()):
        import os
        import signal

        os.kill(os.getpid(), signal.SIGINT)
        return super().frame(width, height, marks)


class CameraBreaks(Toy):
    """A Toy whose head camera gives its first picture, then raises."""

    pictures = 0

    def head_camera(self, width, height):
        self.pictures += 1
        return super().head_camera(width, height) if self.pictures == 1 else lens_cap(width, height)


class CameraLate(Toy):
    """A Toy whose head camera is not ready at first (None), then gives pictures."""

    asked = 0

    def head_camera(self, width, height):
        self.asked += 1
        return super().head_camera(width, height) if self.asked > 1 else None
'''

NODES = '''
from playful import Leaf


class drive(Leaf):
    """Drive the cart at ``speed``."""

    resources = ("wheels",)
    speed: float = 0.5

    def tick(self):
        self.robot.drive(self.speed)
'''


@pytest.fixture
def folder(tmp_path) -> Path:
    (tmp_path / "toy.py").write_text(TOY)
    (tmp_path / "nodes.py").write_text(NODES)
    (tmp_path / "drive.play").write_text('import "nodes.py"\n\ndrive\n')
    return tmp_path


def record(folder: Path, robot: str, duration: float = 1.0) -> subprocess.CompletedProcess:
    return subprocess.run(PLAYFUL + ["run", "drive.play", "--robot", f"toy.py:{robot}", "--fast", "--duration",
                                     str(duration), "--record", "out.mp4", "--trace", "t.jsonl"],
                          cwd=folder, capture_output=True, text=True, timeout=60)


def video(path: Path) -> tuple[dict, list]:
    """The video's metadata and its frames (H x W x 3 uint8), read back with the encoder's reader."""
    reader = imageio_ffmpeg.read_frames(str(path))
    meta = next(reader)
    width, height = meta["size"]
    return meta, [np.frombuffer(data, np.uint8).reshape(height, width, 3) for data in reader]


def square_left(frame) -> int:
    """The left edge of the white square on the row through its middle."""
    return int(np.nonzero(frame[120, :, 0] > 128)[0][0])


def trace_end(folder: Path) -> dict:
    return json.loads((folder / "t.jsonl").read_text().splitlines()[-1])


def test_the_video_is_the_robots_frames_at_its_rate_with_its_head_camera_inset(folder):
    done = record(folder, "Toy", duration=2)
    assert done.returncode == 0, done.stderr
    assert "out.mp4 (2.0 s of video)" in done.stderr
    meta, frames = video(folder / "out.mp4")
    assert meta["fps"] == 10 and meta["size"] == (320, 240)
    assert abs(len(frames) - 2 * 10) <= 1  # duration x the robot's record_fps
    lefts = [square_left(frame) for frame in frames]
    assert lefts[0] == 0 and lefts == sorted(lefts) and lefts[-1] >= 90  # 0.5 m/s for 2 s, 100 px a metre
    assert not np.array_equal(frames[0], frames[-1])
    inset = frames[0][240 - 8 - 30:240 - 8, 320 - 8 - 40:320 - 8]  # bottom right, a quarter of the size
    assert np.abs(inset.reshape(-1, 3).mean(axis=0) - (200, 40, 10)).max() < 12


@pytest.mark.parametrize("robot", ["Plain", "NoFrame"])
def test_a_robot_that_draws_nothing_records_nothing_and_says_so(folder, robot):
    done = record(folder, robot)
    assert done.returncode == 0, done.stderr
    said = f"--record out.mp4: the robot 'toy.py:{robot}' draws no pictures (its frame() gives none); nothing recorded"
    assert said in done.stderr and "Traceback" not in done.stderr
    assert "out.mp4" not in done.stderr.replace(said, "")  # not listed as written
    assert not (folder / "out.mp4").exists()
    assert trace_end(folder) == {"t": 1.0, "ev": "stop", "path": "drive"}


@pytest.mark.parametrize("robot, said", [
    ("Raising", "the robot's frame() raised ValueError: the lens cap is on"),
    ("Small", "the robot's frame() gave a 10 x 10 picture, not the 320 x 240 asked for"),
    ("Floats", "the robot's frame() gave a 240 x 320 x 3 float64 array, not H x W x 3 uint8"),
    ("Grey", "the robot's frame() gave a 240 x 320 uint8 array, not H x W x 3 uint8"),
    ("Words", "the robot's frame() gave a str, not an H x W x 3 uint8 array"),
    ("BadCamera", "the robot's head_camera() gave a 60 x 80 x 3 float64 array, not H x W x 3 uint8"),  # the inset
])
def test_a_first_frame_that_goes_wrong_is_refused_before_the_run(folder, robot, said):
    done = record(folder, robot)
    assert done.returncode == 1, done.stderr
    assert f"playful: --record out.mp4: {said}" in done.stderr
    assert "Traceback" not in done.stderr and "internal error" not in done.stderr
    assert not (folder / "out.mp4").exists() and not (folder / "t.jsonl").exists()  # nothing begun


@pytest.mark.parametrize("robot, said", [
    ("RaisingLater", "the robot's frame() raised ValueError: the lens cap is on"),
    ("FloatsLater", "the robot's frame() gave a 240 x 320 x 3 float64 array, not H x W x 3 uint8"),
])
def test_a_frame_that_goes_wrong_during_the_run_stops_the_video_and_not_the_run(folder, robot, said):
    done = record(folder, robot)
    assert done.returncode == 0, done.stderr
    assert f"playful: recording to out.mp4 stopped at t = 0.50 s: {said}" in done.stderr
    assert "Traceback" not in done.stderr and "internal error" not in done.stderr
    assert trace_end(folder) == {"t": 1.0, "ev": "stop", "path": "drive"}
    meta, frames = video(folder / "out.mp4")  # the frames before it, a video that plays
    assert len(frames) == 5 and "out.mp4 (0.5 s of video)" in done.stderr
    assert np.allclose([square_left(frame) for frame in frames], [0, 5, 10, 15, 20], atol=1)


def test_a_video_that_gets_no_frame_leaves_no_file(folder):
    done = record(folder, "Once")
    assert done.returncode == 0, done.stderr
    said = "playful: recording to out.mp4 stopped at t = 0.00 s: the robot's frame() raised ValueError: the lens cap is on"
    assert said in done.stderr and "out.mp4" not in done.stderr.replace(said, "")  # not listed as written
    assert not (folder / "out.mp4").exists()
    assert trace_end(folder) == {"t": 1.0, "ev": "stop", "path": "drive"}


def test_a_robot_named_in_the_project_is_named_so_when_it_draws_nothing(folder):
    (folder / "pyproject.toml").write_text('[tool.playful]\nrobot = "toy.py:NoFrame"\n')
    done = subprocess.run(PLAYFUL + ["run", "drive.play", "--fast", "--duration", "1", "--record", "out.mp4"],
                          cwd=folder, capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    assert "--record out.mp4: the robot 'toy.py:NoFrame' draws no pictures" in done.stderr


def test_ctrl_c_while_the_first_frame_renders_ends_the_command_as_ctrl_c(folder):
    done = record(folder, "Interrupted")
    assert done.returncode == 130, done.stderr  # as Ctrl-C before the run (docs/language.md#stopping)
    assert "raised" not in done.stderr and "Traceback" not in done.stderr
    assert not (folder / "out.mp4").exists() and not (folder / "t.jsonl").exists()


def served(folder: Path, robot: str, *pace: str):
    """A run serving its page: ``--fast`` for 1 s, or as ``pace`` says."""
    return serve(["run", "drive.play", "--robot", f"toy.py:{robot}", *(pace or ("--fast", "--duration", "1")),
                  "--trace", "t.jsonl", "--web", "0"], folder)


def camera_and_state(url: str) -> tuple[tuple[int, bytes], dict]:
    base, token = url.split("/?token=")
    return fetch(f"{base}/camera.jpg?token={token}"), json.loads(fetch(f"{base}/state?token={token}")[1])


def until_ended(process, timeout: float = 60.0) -> str:
    """What the run said on stderr up to the line saying it has ended (its page keeps serving);
    read in a thread of its own, so that a run that never says so fails the test in ``timeout``
    seconds instead of hanging the suite. The rest of stderr is left to read."""
    lines: queue.Queue[str | None] = queue.Queue()

    def read() -> None:
        for line in process.stderr:
            lines.put(line)
            if "the run has ended" in line:
                break
        lines.put(None)

    threading.Thread(target=read, daemon=True).start()
    deadline = time.monotonic() + timeout
    said: list[str] = []
    while True:
        try:
            line = lines.get(timeout=max(0.0, deadline - time.monotonic()))
        except queue.Empty:
            raise AssertionError(f"the run did not say it ended in {timeout} s: {''.join(said)}") from None
        if line is None:
            break
        said.append(line)
    assert said and "the run has ended (exit code 0)" in said[-1], "".join(said)
    return "".join(said)


def camera_at_the_end(folder, robot, *args):
    """Serve ``robot``'s run, wait for its end: ((status, body) of /camera.jpg, the page's state,
    everything the run said on stderr)."""
    process, url = served(folder, robot, *args)
    try:
        told = until_ended(process)
        answer, state = camera_and_state(url)
    finally:
        assert end(process) == 0
    return answer, state, told + process.stderr.read()


def test_the_page_serves_the_robots_head_camera(folder):
    from PIL import Image

    (status, body), state, _ = camera_at_the_end(folder, "Toy")
    assert status == 200 and state["camera"] is not None and state["finished"]
    picture = np.asarray(Image.open(io.BytesIO(body)).convert("RGB"))
    assert picture.shape == (240, 320, 3)
    assert np.abs(picture[120, 160].astype(int) - (200, 40, 10)).max() < 12


@pytest.mark.parametrize("robot, said", [
    ("Plain", ""),
    ("BadCamera", "playful: the web view shows no head camera: the robot's head_camera() gave a "
                  "240 x 320 x 3 float64 array, not H x W x 3 uint8"),
])
def test_a_robot_without_a_head_camera_leaves_the_page_without_a_picture(folder, robot, said):
    (status, body), state, told = camera_at_the_end(folder, robot)
    assert (status, body) == (404, b"no camera picture\n") and state["camera"] is None
    assert said in told and told.count("head camera") == (1 if said else 0)  # said once, or not at all
    assert "Traceback" not in told
    assert trace_end(folder) == {"t": 1.0, "ev": "stop", "path": "drive"}


def test_a_head_camera_that_breaks_takes_its_picture_off_the_page(folder):
    # At the wall clock's pace: the camera is asked every 0.5 s, so it gives a picture, then raises.
    (status, body), state, told = camera_at_the_end(folder, "CameraBreaks", "--duration", "1.5")
    assert (status, body) == (404, b"no camera picture\n") and state["camera"] is None  # not the old picture
    said = ("playful: the web view shows no head camera: the robot's head_camera() raised ValueError: "
            "the lens cap is on")
    assert said in told and told.count("head camera") == 1
    assert trace_end(folder) == {"t": 1.5, "ev": "stop", "path": "drive"}


def test_a_head_camera_not_ready_at_first_is_asked_again(folder):
    (status, body), state, told = camera_at_the_end(folder, "CameraLate", "--duration", "1.5")
    assert status == 200 and state["camera"] is not None, told
    assert "head camera" not in told


class Seeing:
    """A robot's head camera, in-process: a black picture."""

    def head_camera(self, width, height):
        return np.zeros((height, width, 3), np.uint8)


def test_a_page_without_pillow_names_the_extra_that_brings_it(monkeypatch):
    from playful.web.live import Camera

    monkeypatch.setitem(sys.modules, "PIL", None)  # not installed: its import fails
    engine, stderr = SimpleNamespace(after_tick=[]), io.StringIO()
    camera = Camera(engine, Seeing(), stderr=stderr)
    camera.after_tick(engine)
    assert stderr.getvalue() == ("playful: the web view shows no head camera: it needs Pillow "
                                 "(pip install 'playful-toolchain[web]')\n")
    assert camera.failed and camera.jpeg is None
    extras = tomllib.loads((Path(__file__).parent.parent / "pyproject.toml").read_text())["project"]["optional-dependencies"]
    assert any(requirement.startswith("pillow") for requirement in extras["web"])


class Interrupting:
    """A robot's camera under Ctrl-C: the signal lands in its head_camera() or head_camera_name()."""

    def __init__(self, where: str) -> None:
        self.where = where

    def head_camera(self, width, height):
        if self.where == "head_camera":
            raise KeyboardInterrupt
        return np.zeros((height, width, 3), np.uint8)

    def head_camera_name(self):
        if self.where == "head_camera_name":
            raise KeyboardInterrupt
        return "top"


@pytest.mark.parametrize("where", ["head_camera", "head_camera_name"])
def test_ctrl_c_while_the_page_asks_for_the_camera_is_not_the_robots_fault(where):
    pytest.importorskip("PIL")
    from playful.web.live import Camera

    engine, stderr = SimpleNamespace(after_tick=[]), io.StringIO()
    camera = Camera(engine, Interrupting(where), stderr=stderr)
    with pytest.raises(KeyboardInterrupt):
        camera.after_tick(engine)
    assert stderr.getvalue() == "" and not camera.failed

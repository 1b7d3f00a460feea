"""Perception in a process of its own (examples/remote_perception): the engine runs the paper's
Algorithm 2 unchanged on the nao sim with perception=remote and a memory shared over zenoh; the
example program turns the published camera images into ball schemes. Real processes on
127.0.0.1, waits polled with deadlines."""

from __future__ import annotations

import json
import math
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from helpers import free_endpoint

from playful.sim.nao import NaoBackend
from playful.sim.nao.camera_stream import decode_frame, detect

REPO = Path(__file__).parent.parent
ALG2 = REPO / "examples" / "algorithm2.play"
PERCEPTION = REPO / "examples" / "remote_perception" / "perception.py"


def test_a_published_frame_is_detected_as_the_render_perception_detects_it():
    sim = NaoBackend(seed=0, options={"perception": "remote", "red": "1.0,0.1"})
    try:
        frames = []
        sim.perception.connect(lambda camera, payload: frames.append(payload))
        sim.perception.after_step(0.0)
        assert sim.robot.sightings() == []  # the sim itself sees nothing
        assert len(frames) == 2  # both head cameras
        for payload, camera in zip(frames, sim.perception.cameras):
            frame, image = decode_frame(payload)
            assert frame["camera"] == camera.name and image.shape == (120, 160, 3)
            seen = detect(frame, image)
            rendered = sim.perception.detect(camera, ["red"])  # what perception=render finds
            assert [s.color for s in seen] == [s.color for s in rendered]
            for a, b in zip(seen, rendered):
                assert np.allclose(a.position, b.position)
                assert math.hypot(a.position[0] - 1.0, a.position[1] - 0.1) < 0.1
        assert any(detect(*decode_frame(payload)) for payload in frames)
    finally:
        sim.close()


@pytest.mark.slow
def test_algorithm2_follows_a_ball_detected_in_another_process(tmp_path):
    here = free_endpoint()
    trace = tmp_path / "t.jsonl"
    with open(tmp_path / "run.err", "w") as err:
        run = subprocess.Popen([sys.executable, "-m", "playful.cli.playful", "run", str(ALG2), "--sim", "nao",
                                "--sim-option", "perception=remote", "--sim-option", "red=0.8,0.0",
                                "--memory", "zenoh", "--zenoh-listen", here, "--trace", str(trace),
                                "--duration", "120"], stdout=subprocess.DEVNULL, stderr=err)
    perception = None
    try:
        def events():
            text = trace.read_text("utf-8") if trace.exists() else ""
            return [json.loads(line) for line in text.splitlines() if line.endswith("}")]

        def wait(found, what, within=60.0):
            deadline = time.monotonic() + within
            while not found(events()):
                assert run.poll() is None, (tmp_path / "run.err").read_text()
                assert time.monotonic() < deadline, f"no {what} after {within} s"
                time.sleep(0.1)
            return events()

        wait(lambda evs: any(e["ev"] == "run" for e in evs), "run event")
        perception = subprocess.Popen([sys.executable, str(PERCEPTION), "--connect", here],
                                      stdout=subprocess.PIPE, text=True)
        walking = "ball_chase/following[ball:red]/walk_to"
        evs = wait(lambda evs: any(e["ev"] == "start" and e["path"] == walking for e in evs), "walk_to the red ball")
        started = next(e["t"] for e in evs if e["ev"] == "start" and e["path"] == walking)

        def distance(sample):
            robot, ball = sample["robot"], sample["balls"][0]
            return math.hypot(ball["x"] - robot["x"], ball["y"] - robot["y"])

        first = next(e for e in evs if e["ev"] == "sample")
        wait(lambda evs: any(e["ev"] == "sample" and e["t"] > started and distance(e) < distance(first) - 0.2
                             for e in evs), "the robot walking towards the ball")
        run.send_signal(signal.SIGTERM)
        assert run.wait(timeout=30) == 0
        summary = (tmp_path / "run.err").read_text()
        assert "received from 1 writer; 0 malformed inputs dropped" in summary
    finally:
        for proc in (perception, run):
            if proc is not None and proc.poll() is None:
                proc.kill()
                proc.wait()
    assert "red ball at" in perception.stdout.read()

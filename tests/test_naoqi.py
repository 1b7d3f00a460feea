"""``--robot naoqi`` against NAOqi robots served with the real ``qi`` library in other processes:
a deliberately unreliable fake (tests/naoqi_fake.py: calls that fail, a connection that drops,
images that stop coming) and ``playful sim naoqi`` (the MuJoCo Nao behind NAOqi's services).
Every ending — the duration, SIGTERM, a fault with --on-fault stop, the robot lost — leaves a
complete trace and tells the robot to stop walking, sit and rest (docs/naoqi.md)."""

from __future__ import annotations

import json
import select
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from helpers import every_leaf_stopped

HERE = Path(__file__).parent
ROOT = HERE.parent
FAKE = HERE / "naoqi_fake.py"
ALGORITHM2 = ROOT / "examples" / "algorithm2.play"

needs_qi = pytest.mark.skipif(
    sys.version_info[:2] != (3, 11),
    reason=f"the qi package has no wheel for Python {sys.version_info.major}.{sys.version_info.minor} "
           "(qi 3.1.5: Python 3.11 only)")

LOOKING = "import nao\nlooking\n\nlooking:\n  ball_detection\n  turning\n  head_search\n"
END = ["ALMotion.stopMove", "ALRobotPosture.goToPosture Sit", "ALMotion.rest"]


def playful(*args, timeout: float = 90.0) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "playful.cli.playful", *map(str, args)], capture_output=True,
                          text=True, timeout=timeout, cwd=ROOT)


def start_playful(*args) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "playful.cli.playful", *map(str, args)], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, cwd=ROOT)


def trace_of(path: Path) -> list[dict]:
    """Every line of a trace, each a whole JSON object (a complete trace)."""
    return [json.loads(line) for line in path.read_text().splitlines()]


def wait_for_line(stream, marker: str, seconds: float) -> str:
    """The first line of ``stream`` holding ``marker`` (a failure after ``seconds``)."""
    deadline = time.monotonic() + seconds
    seen = []
    while time.monotonic() < deadline:
        ready, _, _ = select.select([stream], [], [], max(0.0, deadline - time.monotonic()))
        if not ready:
            break
        line = stream.readline()
        if not line:
            break
        seen.append(line)
        if marker in line:
            return line
    raise AssertionError(f"no line with {marker!r} within {seconds} s; got {''.join(seen)!r}")


def stop(process: subprocess.Popen) -> int:
    if process.poll() is None:
        process.send_signal(signal.SIGTERM)
        try:
            process.wait(10)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait(5)
    return process.returncode


class Fake:
    """The fake NAOqi robot in its own process: ``url``, and the calls it has seen."""

    def __init__(self, folder: Path, *options: str) -> None:
        self.calls_path = folder / "calls.txt"
        self.process = subprocess.Popen([sys.executable, str(FAKE), "--calls", str(self.calls_path), *options],
                                        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        self.url = wait_for_line(self.process.stdout, "ready", 30.0).split()[1]

    def calls(self) -> list[str]:
        return self.calls_path.read_text().splitlines() if self.calls_path.exists() else []

    def close(self) -> None:
        stop(self.process)
        for stream in (self.process.stdout, self.process.stderr):
            stream.close()


@pytest.fixture
def fake(tmp_path):
    made = []

    def make(*options: str) -> Fake:
        made.append(Fake(tmp_path, *options))
        return made[-1]

    yield make
    for one in made:
        one.close()


@pytest.fixture
def looking(tmp_path) -> Path:
    script = tmp_path / "looking.play"
    script.write_text(LOOKING)
    return script


def ends_safely(calls: list[str]) -> bool:
    """The last calls of a run told the robot to stop walking, sit and rest (in that order)."""
    motion = [c for c in calls if c in END]
    return motion[-3:] == END


# ---------------------------------------------------------------- the calls a Nao needs

@needs_qi
@pytest.mark.slow
def test_a_run_wakes_stands_walks_moves_the_head_reads_the_cameras_then_stops_sits_and_rests(fake, looking,
                                                                                           tmp_path):
    robot = fake()
    trace = tmp_path / "t.jsonl"
    done = playful("run", looking, "--robot", "naoqi", "--robot-option", f"url={robot.url}", "--duration", "2",
                   "--trace", trace)
    assert done.returncode == 0, done.stderr
    calls = robot.calls()
    assert calls[:2] == ["ALMotion.wakeUp", "ALRobotPosture.goToPosture StandInit"]
    for needed in ("ALMotion.moveToward", "ALMotion.setAngles", "ALMotion.getAngles", "ALMotion.getRobotPosition",
                   "ALBattery.getBatteryCharge", "ALVideoDevice.subscribeCamera", "ALVideoDevice.getImageRemote",
                   "ALVideoDevice.unsubscribe"):
        assert needed in calls, needed
    assert calls.index("ALVideoDevice.subscribeCamera") < calls.index("ALMotion.moveToward")
    assert ends_safely(calls), calls[-8:]
    assert calls.index("ALMotion.rest") > max(i for i, c in enumerate(calls) if c == "ALMotion.moveToward")
    events = trace_of(trace)
    assert every_leaf_stopped(events)
    samples = [e for e in events if e["ev"] == "sample"]
    # the pose is the odometry since the start: the fake's starts at (10, -4, 1), the run's at 0
    assert samples[0]["robot"]["x"] == pytest.approx(0.0, abs=0.01)
    assert samples[-1]["robot"]["yaw"] > 0.2  # turning left at 0.4 rad/s: moveToward's theta > 0
    assert samples[-1]["robot"]["battery"] == pytest.approx(0.87)


@needs_qi
@pytest.mark.slow
def test_sigterm_stops_every_leaf_and_the_robot_sits_and_rests(fake, looking, tmp_path):
    robot = fake()
    trace = tmp_path / "t.jsonl"
    run = start_playful("run", looking, "--robot", "naoqi", "--robot-option", f"url={robot.url}", "--trace", trace)
    try:
        deadline = time.monotonic() + 30
        while "ALMotion.moveToward" not in robot.calls():
            assert time.monotonic() < deadline and run.poll() is None, run.stderr.read() if run.poll() else ""
            time.sleep(0.05)
    finally:
        code = stop(run)
    assert code == 0, run.stderr.read()
    assert ends_safely(robot.calls())
    assert every_leaf_stopped(trace_of(trace))


@needs_qi
@pytest.mark.slow
def test_a_fault_with_on_fault_stop_ends_with_the_robot_sitting_and_resting(fake, tmp_path):
    robot = fake()
    (tmp_path / "boom.py").write_text(
        "from playful import Leaf\n\nclass Boom(Leaf):\n    frequency = 10.0\n\n    def tick(self):\n"
        "        if self.now() > 0.5:\n            raise ValueError('boom')\n")
    script = tmp_path / "s.play"
    script.write_text('import nao\nimport "boom.py"\nturning\nboom\n')
    trace = tmp_path / "t.jsonl"
    done = playful("run", script, "--robot", "naoqi", "--robot-option", f"url={robot.url}", "--duration", "10",
                   "--on-fault", "stop", "--trace", trace)
    assert done.returncode == 3, done.stderr
    assert ends_safely(robot.calls())
    events = trace_of(trace)
    assert any(e["ev"] == "fault" for e in events) and every_leaf_stopped(events)


# ---------------------------------------------------------------- an unreliable robot

def test_fast_is_refused_before_any_connection():
    done = playful("run", ALGORITHM2, "--robot", "naoqi", "--robot-option", "url=tcp://127.0.0.1:9", "--fast",
                   "--duration", "1")
    assert done.returncode == 2, done.stderr
    assert "realtime" in done.stderr and "--fast" in done.stderr
    assert "Traceback" not in done.stderr


@needs_qi
def test_an_unreachable_robot_is_a_clear_exit_1_with_the_trace_kept(tmp_path):
    trace = tmp_path / "t.jsonl"
    done = playful("run", ALGORITHM2, "--robot", "naoqi", "--robot-option", "url=tcp://127.0.0.1:9",
                   "--robot-option", "timeout=1", "--duration", "5", "--trace", trace)
    assert done.returncode == 1, done.stderr
    assert "cannot connect to NAOqi at tcp://127.0.0.1:9" in done.stderr
    assert "Traceback" not in done.stderr
    events = trace_of(trace)
    assert [e["ev"] for e in events] == ["run", "robot_lost"]
    assert "cannot connect" in events[1]["error"]


@needs_qi
@pytest.mark.slow
def test_a_call_that_fails_ends_the_run_exit_1_naming_it_and_the_robot_is_made_safe(fake, looking, tmp_path):
    robot = fake("--fail", "ALMotion.setAngles")
    trace = tmp_path / "t.jsonl"
    done = playful("run", looking, "--robot", "naoqi", "--robot-option", f"url={robot.url}", "--duration", "10",
                   "--trace", trace)
    assert done.returncode == 1, done.stderr
    assert "ALMotion.setAngles failed: ALMotion.setAngles: motors too hot" in done.stderr
    assert "Traceback" not in done.stderr
    events = trace_of(trace)
    lost = [e for e in events if e["ev"] == "robot_lost"]
    assert len(lost) == 1 and "setAngles" in lost[0]["error"] and lost[0]["t"] < 1.0
    assert every_leaf_stopped(events)
    assert ends_safely(robot.calls())


@needs_qi
@pytest.mark.slow
def test_a_connection_that_drops_ends_the_run_exit_1_with_the_trace_complete(fake, looking, tmp_path):
    robot = fake("--die-after", "1.0")
    trace = tmp_path / "t.jsonl"
    started = time.monotonic()
    done = playful("run", looking, "--robot", "naoqi", "--robot-option", f"url={robot.url}",
                   "--robot-option", "timeout=1", "--duration", "30", "--trace", trace)
    assert done.returncode == 1, done.stderr
    assert time.monotonic() - started < 25  # not the whole duration
    assert f"the connection to NAOqi at {robot.url} was lost" in done.stderr
    assert "could not be told to stop, sit and rest" in done.stderr
    assert "Traceback" not in done.stderr
    events = trace_of(trace)
    lost = [e for e in events if e["ev"] == "robot_lost"]
    assert len(lost) == 1 and 0.9 < lost[0]["t"] < 5.0
    assert every_leaf_stopped(events)
    assert events[-1]["t"] == pytest.approx(lost[0]["t"])


@needs_qi
@pytest.mark.slow
def test_images_that_stop_coming_are_traced_and_said_and_the_run_goes_on(fake, looking, tmp_path):
    robot = fake("--images-stop-after", "0.5")
    trace = tmp_path / "t.jsonl"
    done = playful("run", looking, "--robot", "naoqi", "--robot-option", f"url={robot.url}",
                   "--robot-option", "timeout=0.5", "--robot-option", "camera_timeout=1", "--duration", "3",
                   "--trace", trace)
    assert done.returncode == 0, done.stderr
    assert "no new camera image for 1 s" in done.stderr and "no answer within 0.5 s" in done.stderr
    events = trace_of(trace)
    stalled = [e for e in events if e["ev"] == "camera"]
    # The fake's 0.5 s count from its first image, which the bridge asks for while it connects:
    # before engine time 0, by as much as a loaded machine takes to start the engine.
    assert stalled and stalled[0]["state"] == "stalled" and 0.0 < stalled[0]["t"] <= 3.0
    assert every_leaf_stopped(events)
    assert ends_safely(robot.calls())


@needs_qi
@pytest.mark.slow
def test_the_watchdog_stops_the_walk_while_the_engine_stalls(fake, tmp_path):
    robot = fake()
    (tmp_path / "stall.py").write_text(
        "import time\n\nfrom playful import Leaf\n\nclass Stall(Leaf):\n    frequency = 10.0\n\n"
        "    def start(self):\n        self.done = False\n\n    def tick(self):\n"
        "        if not self.done and self.now() > 1.0:\n            self.done = True\n"
        "            time.sleep(1.5)  # the engine hangs\n")
    script = tmp_path / "s.play"
    script.write_text('import nao\nimport "stall.py"\nturning\nstall\n')
    trace = tmp_path / "t.jsonl"
    done = playful("run", script, "--robot", "naoqi", "--robot-option", f"url={robot.url}", "--duration", "3",
                   "--trace", trace)
    assert done.returncode == 0, done.stderr
    calls = [c for c in robot.calls() if c in ("ALMotion.moveToward", "ALMotion.stopMove")]
    # walking, stopped by the watchdog during the stall, walking again after it, stopped at the end
    first_stop = calls.index("ALMotion.stopMove")
    assert "ALMotion.moveToward" in calls[:first_stop] and "ALMotion.moveToward" in calls[first_stop:]
    watchdog = [e for e in trace_of(trace) if e["ev"] == "watchdog"]
    assert len(watchdog) == 1 and watchdog[0]["stalled"] > 1.0


# ---------------------------------------------------------------- the MuJoCo Nao behind NAOqi

@needs_qi
@pytest.mark.slow
def test_algorithm2_finds_its_ball_through_playful_sim_naoqi(tmp_path):
    """The bridge end to end: the MuJoCo Nao served in wall-clock time, driven over qi."""
    sim = start_playful("sim", "naoqi", "--listen", "tcp://127.0.0.1:0", "--robot-option", "red=1.0,0.2",
                        "--duration", "120")
    run = None
    try:
        url = wait_for_line(sim.stderr, "serving the MuJoCo Nao", 60.0).split(" at ")[1].split()[0]
        trace = tmp_path / "t.jsonl"
        run = start_playful("run", ALGORITHM2, "--robot", "naoqi", "--robot-option", f"url={url}", "--trace", trace)
        reached = None
        deadline = time.monotonic() + 80
        while reached is None and time.monotonic() < deadline and run.poll() is None:
            time.sleep(0.5)
            for line in trace.read_text().splitlines() if trace.exists() else ():
                try:
                    e = json.loads(line)
                except json.JSONDecodeError:
                    continue  # a line being written
                if e["ev"] == "sample" and ((e["robot"]["x"] - 1.0) ** 2 + (e["robot"]["y"] - 0.2) ** 2) < 0.4 ** 2:
                    reached = e["t"]
                    break
        code = stop(run)
        assert reached is not None, run.stderr.read()
        assert code == 0
        events = trace_of(trace)
        assert any(e["ev"] == "spawn" and e["key"] == "ball:red" for e in events)
        assert every_leaf_stopped(events)
        assert events[-1]["t"] > reached
    finally:
        if run is not None:
            stop(run)
        assert stop(sim) == 0


@needs_qi
@pytest.mark.slow
def test_playful_sim_naoqi_serves_a_qi_client_refuses_a_taken_address_and_exits_on_sigterm():
    sim = start_playful("sim", "naoqi", "--listen", "tcp://127.0.0.1:0", "--robot-option", "balls=0")
    try:
        url = wait_for_line(sim.stderr, "serving the MuJoCo Nao", 60.0).split(" at ")[1].split()[0]
        client = subprocess.run([sys.executable, "-c", CLIENT, url], capture_output=True, text=True, timeout=60)
        assert client.returncode == 0, client.stderr
        answers = json.loads(client.stdout)
        taken = playful("sim", "naoqi", "--listen", url, "--duration", "1", timeout=60)
        assert taken.returncode == 1 and f"cannot listen at {url}" in taken.stderr, taken.stderr
    finally:
        code = stop(sim)
    assert code == 0
    assert answers["stood"] is True and answers["sat"] is True
    assert answers["image"] == [160, 120, 3, 11, "bytearray", 160 * 120 * 3]
    assert answers["moved"] > 0.02 and answers["battery"] == 100
    assert answers["head"] == pytest.approx([0.3, 0.1], abs=0.02)


CLIENT = """
import json, sys, time
import qi
qi.logging.setLevel(qi.logging.ERROR)
session = qi.Session()
session.connect(sys.argv[1])
motion, posture = session.service("ALMotion"), session.service("ALRobotPosture")
video, battery = session.service("ALVideoDevice"), session.service("ALBattery")
motion.wakeUp()
answers = {"stood": posture.goToPosture("StandInit", 0.6)}
handle = video.subscribeCamera("test", 0, 0, 11, 15)
image = video.getImageRemote(handle)
answers["image"] = [image[0], image[1], image[2], image[3], type(image[6]).__name__, len(image[6])]
video.unsubscribe(handle)
start = motion.getRobotPosition(True)
motion.moveToward(1.0, 0.0, 0.0)
motion.setAngles(["HeadYaw", "HeadPitch"], [0.3, 0.1], 0.5)
time.sleep(1.5)
motion.stopMove()
end = motion.getRobotPosition(True)
answers["moved"] = end[0] - start[0]
answers["head"] = motion.getAngles(["HeadYaw", "HeadPitch"], True)
answers["battery"] = battery.getBatteryCharge()
answers["sat"] = posture.goToPosture("Sit", 0.6)
motion.rest()
session.close()
print(json.dumps(answers))
"""

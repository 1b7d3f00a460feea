"""``--robot naoqi`` judged from outside: a NAOqi robot of its own (tests/naoqi_plain_robot.py),
written from what docs/naoqi.md says a Nao must answer (never from the bridge's code), served
with the real ``qi`` library by ``qi.Application`` in another process, on a port of the test's
choosing.

Where tests/test_naoqi.py's fake is careful, this one is as a hurried author would write it:
plain Python classes with no signatures (every answer dynamic: lists, an ``int`` battery,
``None`` from the motions), a posture service that answers nothing, images with or without a
signature, a service missing. It logs every call with its arguments, one JSON object a line, so
the tests read what the robot was told, in order.
"""

from __future__ import annotations

import json
import math
import queue
import signal
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from helpers import every_leaf_stopped

ROOT = Path(__file__).resolve().parent.parent
ALGORITHM2 = ROOT / "examples" / "algorithm2.play"
PLAIN_ROBOT = Path(__file__).resolve().parent / "naoqi_plain_robot.py"
#: Seconds within which a run that should end on its own has ended: the property is "no hang",
#: and the bound is generous for a loaded machine (what the run waited for is a second or a few).
NO_HANG = 30.0


needs_qi = pytest.mark.skipif(
    sys.version_info[:2] != (3, 11),
    reason=f"the qi package has no wheel for Python {sys.version_info.major}.{sys.version_info.minor}")


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def playful_command(*args) -> list[str]:
    return [sys.executable, "-m", "playful.cli.playful", *map(str, args)]


def playful(*args, timeout: float = 90.0) -> subprocess.CompletedProcess:
    return subprocess.run(playful_command(*args), capture_output=True, text=True, timeout=timeout, cwd=ROOT)


def end(process: subprocess.Popen, signum: int = signal.SIGTERM, wait: float = 30.0) -> int:
    """Send ``signum`` to a process still running and wait for it; kill it if it will not end."""
    if process.poll() is None:
        process.send_signal(signum)
        try:
            process.wait(wait)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait(5)
    return process.returncode


def wait_until(condition, seconds: float, what: str) -> None:
    deadline = time.monotonic() + seconds
    while not condition():
        assert time.monotonic() < deadline, f"{what} not within {seconds} s"
        time.sleep(0.05)


def lines_of(path: Path, still_written: bool = False) -> list[dict]:
    """Every line of a JSON-lines file, each one whole. Of a file ``still_written`` (the robot's
    log while it serves), a last line without its newline is not one yet and is left out."""
    text = path.read_text() if path.exists() else ""
    lines = text.split("\n")[:-1] if still_written else text.splitlines()
    return [json.loads(line) for line in lines]


class Robot:
    """The fake robot in its own process: its ``url`` and the calls it was told (``calls()``)."""

    def __init__(self, folder: Path, *options: str) -> None:
        self.url = f"tcp://127.0.0.1:{free_port()}"
        self.log = folder / f"calls-{len(list(folder.glob('calls-*')))}.jsonl"
        self.process = subprocess.Popen([sys.executable, PLAIN_ROBOT, "--listen", self.url, "--log", self.log, *options],
                                        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        said: queue.Queue[str] = queue.Queue()
        threading.Thread(target=lambda: said.put(self.process.stdout.readline()), daemon=True).start()
        try:
            line = said.get(timeout=60)
        except queue.Empty:
            self.process.kill()
            raise AssertionError(f"the robot at {self.url} did not listen within 60 s") from None
        assert line.strip() == "listening", self.process.stderr.read() if self.process.poll() is not None else line

    def calls(self) -> list[dict]:
        return lines_of(self.log, still_written=True)

    def names(self) -> list[str]:
        return [c["call"] for c in self.calls()]


@pytest.fixture
def robot(tmp_path):
    made: list[Robot] = []

    def make(*options: str) -> Robot:
        made.append(Robot(tmp_path, *options))
        return made[-1]

    yield make
    for one in made:
        end(one.process, wait=5)
        one.process.stdout.close()
        one.process.stderr.close()


def run_on(robot: Robot, script: Path, trace: Path, *more) -> list[str]:
    return ["run", script, "--robot", "naoqi", "--robot-option", f"url={robot.url}", "--trace", trace, *more]


def made_safe_at_the_end(names: list[str], calls: list[dict]) -> bool:
    """After the last walk or head command: stopMove, then sitting, then rest."""
    last_command = max(i for i, n in enumerate(names) if n in ("ALMotion.moveToward", "ALMotion.setAngles"))
    after = [(c["call"], c["args"][:1]) for c in calls[last_command + 1:]
             if c["call"] in ("ALMotion.stopMove", "ALRobotPosture.goToPosture", "ALMotion.rest")]
    return after[-3:] == [("ALMotion.stopMove", []), ("ALRobotPosture.goToPosture", ["Sit"]), ("ALMotion.rest", [])]


# ---------------------------------------------------------------- the calls a Nao needs

@needs_qi
@pytest.mark.slow
def test_algorithm2_on_a_plain_robot_wakes_stands_looks_walks_reads_the_cameras_then_sits_and_rests(robot,
                                                                                                  tmp_path):
    nao = robot()
    trace = tmp_path / "t.jsonl"
    done = playful(*run_on(nao, ALGORITHM2, trace, "--duration", "3"))
    assert done.returncode == 0, done.stderr
    calls, names = nao.calls(), nao.names()
    assert names[:2] == ["ALMotion.wakeUp", "ALRobotPosture.goToPosture"] and calls[1]["args"][0] == "StandInit"
    walks = [c["args"] for c in calls if c["call"] == "ALMotion.moveToward"]
    assert walks and all(-1.0 <= v <= 1.0 for walk in walks for v in walk)
    heads = [c["args"] for c in calls if c["call"] == "ALMotion.setAngles"]
    assert heads and all(names_ == ["HeadYaw", "HeadPitch"] and len(angles) == 2 for names_, angles, _ in heads)
    cameras = [c["args"] for c in calls if c["call"] == "ALVideoDevice.subscribeCamera"]
    assert cameras and all(len(args) == 5 for args in cameras)
    handles = {f"{name}_{camera}" for name, camera, *_ in cameras}
    asked = {c["args"][0] for c in calls if c["call"] == "ALVideoDevice.getImageRemote"}
    assert asked and asked <= handles
    assert {c["args"][0] for c in calls if c["call"] == "ALVideoDevice.unsubscribe"} == handles
    assert "ALBattery.getBatteryCharge" in names
    assert ["ALMotion.getRobotPosition", [True]] in [[c["call"], c["args"]] for c in calls]
    assert made_safe_at_the_end(names, calls), names[-10:]
    events = lines_of(trace)
    assert every_leaf_stopped(events)
    samples = [e for e in events if e["ev"] == "sample"]
    assert samples and samples[-1]["robot"]["battery"] == pytest.approx(0.64)


@needs_qi
@pytest.mark.slow
def test_ctrl_c_stops_every_leaf_and_the_robot_stops_walking_sits_and_rests(robot, tmp_path):
    nao = robot("--postures", "true")
    trace = tmp_path / "t.jsonl"
    run = subprocess.Popen(playful_command(*run_on(nao, ALGORITHM2, trace)), cwd=ROOT, stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, text=True)
    try:
        wait_until(lambda: "ALMotion.moveToward" in nao.names() or run.poll() is not None, 30, "a walk")
    finally:
        code = end(run, signal.SIGINT)
    assert code == 0, run.stderr.read()
    assert made_safe_at_the_end(nao.names(), nao.calls())
    assert every_leaf_stopped(lines_of(trace))


# ---------------------------------------------------------------- refused, unreachable, missing, dying

def test_lock_step_runs_refuse_the_robot_before_touching_it(tmp_path):
    url = "url=tcp://127.0.0.1:9"  # nothing listens: refused before any connection is tried
    done = playful("sweep", ALGORITHM2, "--robot", "naoqi", "--robot-option", url, "--seeds", "1-2",
                   "--duration", "1")
    assert done.returncode == 2 and "realtime" in done.stderr, done.stderr
    from playful.testing import Scenario, ScenarioError

    with pytest.raises(ScenarioError, match="wall clock"):
        Scenario(ALGORITHM2, robot="naoqi").run(1.0)


@needs_qi
def test_fast_on_a_listening_robot_is_exit_2_and_the_robot_is_never_told_anything(robot, tmp_path):
    nao = robot()
    done = playful(*run_on(nao, ALGORITHM2, tmp_path / "t.jsonl", "--fast", "--duration", "1"))
    assert done.returncode == 2 and "--fast" in done.stderr, done.stderr
    assert nao.calls() == []


@needs_qi
@pytest.mark.parametrize("url, said", [
    ("tcp://127.0.0.1:{port}", "cannot connect to NAOqi at tcp://127.0.0.1:"),
    ("tcp://10.255.255.1:9559", "cannot connect to NAOqi at tcp://10.255.255.1:9559"),
    ("tcp://no-such-nao.invalid:9559", "cannot connect to NAOqi at tcp://no-such-nao.invalid:9559"),
])
def test_an_unreachable_robot_is_exit_1_within_seconds_with_the_trace_kept(url, said, tmp_path):
    trace = tmp_path / "t.jsonl"
    started = time.monotonic()
    done = playful("run", ALGORITHM2, "--robot", "naoqi", "--robot-option", f"url={url.format(port=free_port())}",
                   "--trace", trace, timeout=60)
    took = time.monotonic() - started
    assert done.returncode == 1, done.stderr
    assert said in done.stderr and "Traceback" not in done.stderr
    assert took < NO_HANG, took  # it ends on its default time limit: not a hang
    events = lines_of(trace)
    assert events[-1]["ev"] == "robot_lost" and said in events[-1]["error"]


@needs_qi
def test_a_robot_that_accepts_the_connection_and_never_speaks_is_exit_1_after_the_time_limit(tmp_path):
    trace = tmp_path / "t.jsonl"
    with socket.socket() as silent:  # TCP connects (the backlog), libqi's handshake never comes
        silent.bind(("127.0.0.1", 0))
        silent.listen(4)
        url = f"tcp://127.0.0.1:{silent.getsockname()[1]}"
        started = time.monotonic()
        done = playful("run", ALGORITHM2, "--robot", "naoqi", "--robot-option", f"url={url}",
                       "--robot-option", "timeout=1", "--trace", trace, timeout=60)
        took = time.monotonic() - started
    assert done.returncode == 1, done.stderr
    assert f"cannot connect to NAOqi at {url}: no answer within 1 s" in done.stderr, done.stderr
    assert 1.0 <= took < NO_HANG, took  # it waited the time limit, and did not hang
    assert [e["ev"] for e in lines_of(trace)] == ["run", "robot_lost"]


@needs_qi
def test_a_robot_without_a_battery_service_is_a_clear_exit_1_and_is_never_woken(robot, tmp_path):
    nao = robot("--without", "ALBattery")
    trace = tmp_path / "t.jsonl"
    done = playful(*run_on(nao, ALGORITHM2, trace, "--duration", "2"))
    assert done.returncode == 1, done.stderr
    assert f"NAOqi at {nao.url} has no ALBattery service" in done.stderr and "Traceback" not in done.stderr
    assert "ALMotion.wakeUp" not in nao.names()
    assert lines_of(trace)[-1]["ev"] == "robot_lost"


@needs_qi
@pytest.mark.slow
def test_a_robot_killed_mid_run_is_exit_1_soon_with_every_line_of_the_trace_whole(robot, tmp_path):
    nao = robot()
    trace = tmp_path / "t.jsonl"
    run = subprocess.Popen(playful_command(*run_on(nao, ALGORITHM2, trace)), cwd=ROOT, stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, text=True)
    try:
        wait_until(lambda: "ALMotion.moveToward" in nao.names() or run.poll() is not None, 30, "a walk")
        nao.process.kill()
        killed = time.monotonic()
        code = run.wait(30)
        took = time.monotonic() - killed
    finally:
        end(run)
    stderr = run.stderr.read()
    assert code == 1, stderr
    assert f"the connection to NAOqi at {nao.url} was lost" in stderr and "Traceback" not in stderr
    assert took < NO_HANG, took  # the loss is seen: not a hang
    events = lines_of(trace)  # each line whole JSON
    lost = [e for e in events if e["ev"] == "robot_lost"]
    assert len(lost) == 1 and every_leaf_stopped(events)


@needs_qi
@pytest.mark.slow
def test_images_without_a_signature_are_said_clearly_and_the_run_goes_on(robot, tmp_path):
    nao = robot("--images", "unsigned")
    trace = tmp_path / "t.jsonl"
    done = playful(*run_on(nao, ALGORITHM2, trace, "--duration", "3", "--robot-option", "camera_timeout=1"))
    assert done.returncode == 0, done.stderr
    assert "the image's pixels came as text, not bytes" in done.stderr, done.stderr
    events = lines_of(trace)
    assert [e["state"] for e in events if e["ev"] == "camera"][:1] == ["stalled"]
    assert made_safe_at_the_end(nao.names(), nao.calls())


@needs_qi
@pytest.mark.slow
def test_a_robot_that_freezes_mid_run_is_exit_1_within_a_few_time_limits(robot, tmp_path):
    """A pulled cable looks like this: no answer, no disconnection."""
    nao = robot()
    trace = tmp_path / "t.jsonl"
    run = subprocess.Popen(playful_command(*run_on(nao, ALGORITHM2, trace, "--robot-option", "timeout=1")),
                           cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        wait_until(lambda: "ALMotion.moveToward" in nao.names() or run.poll() is not None, 30, "a walk")
        nao.process.send_signal(signal.SIGSTOP)
        frozen = time.monotonic()
        code = run.wait(60)
        took = time.monotonic() - frozen
    finally:
        end(run)
        nao.process.kill()  # frozen: SIGTERM would wait for SIGCONT
    stderr = run.stderr.read()
    assert code == 1, stderr
    assert "failed: no answer within 1 s" in stderr and "could not be made safe at the end" in stderr, stderr
    # the call that went unanswered, the camera thread's, then stopMove: each at most 1 s, so a
    # few seconds on an idle machine; the bound only says it does not hang
    assert took < NO_HANG, took
    events = lines_of(trace)
    assert sum(e["ev"] == "robot_lost" for e in events) == 1 and every_leaf_stopped(events)


# ---------------------------------------------------------------- playful sim naoqi

CLIENT = """
import json, sys, time
import qi
qi.logging.setLevel(qi.logging.ERROR)
session = qi.Session()
deadline = time.monotonic() + 60
while True:  # the sim takes a while to listen
    try:
        session.connect(sys.argv[1])
        break
    except RuntimeError:
        if time.monotonic() > deadline:
            raise
        time.sleep(0.2)
motion, video = session.service("ALMotion"), session.service("ALVideoDevice")
answers = {"position": list(motion.getRobotPosition(True)), "angles": list(motion.getAngles(["HeadYaw", "HeadPitch"], True)),
           "battery": session.service("ALBattery").getBatteryCharge(),
           "stood": session.service("ALRobotPosture").goToPosture("StandInit", 0.5)}
handle = video.subscribeCamera("acceptance", 1, 1, 11, 5)
image = video.getImageRemote(handle)
answers["handle"] = type(handle).__name__
answers["image"] = [image[0], image[1], image[2], len(image[6]), isinstance(image[6], (bytes, bytearray))]
video.unsubscribe(handle)
session.close()
print(json.dumps(answers))
"""


def ball_of_seed(seed: int, tmp_path: Path) -> tuple[float, float]:
    """Where ``--robot nao`` puts its one ball for ``seed`` (the sim's ground truth)."""
    trace = tmp_path / "truth.jsonl"
    done = playful("run", ALGORITHM2, "--robot", "nao", "--seed", seed, "--fast", "--duration", "0.1",
                   "--trace", trace)
    assert done.returncode == 0, done.stderr
    ball = next(e for e in lines_of(trace) if e["ev"] == "sample")["balls"][0]
    return ball["x"], ball["y"]


@needs_qi
@pytest.mark.slow
def test_playful_sim_naoqi_serves_a_plain_qi_client_and_algorithm2_walks_to_its_ball(tmp_path):
    seed = 3
    ball = ball_of_seed(seed, tmp_path)
    url = f"tcp://127.0.0.1:{free_port()}"
    sim = subprocess.Popen(playful_command("sim", "naoqi", "--listen", url, "--sim-option", "balls=1",
                                           "--seed", seed), cwd=ROOT, stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, text=True)
    run = None
    try:
        client = subprocess.run([sys.executable, "-c", CLIENT, url], capture_output=True, text=True, timeout=90)
        assert client.returncode == 0, client.stderr + (sim.stderr.read() if sim.poll() is not None else "")
        answers = json.loads(client.stdout)
        assert len(answers["position"]) == 3 and all(isinstance(v, float) for v in answers["position"])
        assert len(answers["angles"]) == 2 and 0 <= answers["battery"] <= 100 and answers["stood"] is True
        assert answers["handle"] == "str" and answers["image"] == [320, 240, 3, 320 * 240 * 3, True]

        trace = tmp_path / "t.jsonl"
        run = subprocess.Popen(playful_command("run", ALGORITHM2, "--robot", "naoqi", "--robot-option", f"url={url}",
                                               "--trace", trace), cwd=ROOT, stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, text=True)

        def near_the_ball() -> bool:
            for line in trace.read_text().splitlines() if trace.exists() else ():
                try:
                    e = json.loads(line)
                except json.JSONDecodeError:
                    return False  # a line being written
                if e["ev"] == "sample" and math.dist((e["robot"]["x"], e["robot"]["y"]), ball) < 0.45:
                    return True
            return run.poll() is not None

        wait_until(near_the_ball, 90, "the robot near its ball")
        assert run.poll() is None, run.stderr.read()  # there while running, not at an end
        assert end(run, signal.SIGINT) == 0, run.stderr.read()
        events = lines_of(trace)
        assert any(e["ev"] == "spawn" and e["key"].startswith("ball:") for e in events)
        assert any(e["ev"] == "start" and e["path"].endswith("/walk_to") for e in events)
        assert every_leaf_stopped(events)
    finally:
        if run is not None:
            end(run)
        code = end(sim, signal.SIGINT)
    assert code == 0, sim.stderr.read()

"""``playful trace summary|timeline``: per-leaf and per-state facts of a trace, and its picture."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from click.testing import CliRunner

from playful.cli import playful
from playful.testing import Scenario, fake

from helpers import PAPER

REPO = Path(__file__).parent.parent
HELLO = REPO / "examples" / "hello.play"
FOLLOW = "ball_chase/following[ball:red]"


def cli(*args):
    return CliRunner().invoke(playful.main, [str(a) for a in args])


@pytest.fixture(scope="module")
def chase(tmp_path_factory):
    """Algorithm 2 on the fake Nao, with a battery that runs low, and a far() that faults once."""
    calls = {"n": 0}

    def far(target, memory, robot):
        calls["n"] += 1
        if calls["n"] == 40:
            raise ValueError("flaky range finder")
        scheme = memory.pull(target)
        x, y, _ = robot.pose()
        return ((scheme.position[0] - x) ** 2 + (scheme.position[1] - y) ** 2) ** 0.5 > 0.3

    robot = fake("nao", seed=1, battery=0.3, battery_drain=0.01, battery_charge=0.5)
    run = Scenario(PAPER / "algorithm2.play", imports=("nao",), robot=robot, evaluations={"far": far}).run(30)
    path = tmp_path_factory.mktemp("trace") / "chase.jsonl"
    run.write_trace(path)
    return run, path


def test_the_summary_agrees_with_the_run(chase):
    run, path = chase
    result = cli("trace", "summary", path, "--format", "json")
    assert result.exit_code == 0, result.output
    summary = json.loads(result.output)
    leaves = {leaf["path"]: leaf for leaf in summary["leaves"]}
    for path_, leaf in leaves.items():
        spans = run.intervals(path_)
        assert leaf["starts"] == len(run.of("start", path_))
        assert leaf["running"] == pytest.approx(sum(b - a for a, b in spans), abs=1e-6)
    turning = leaves["ball_chase/searching/turning"]
    assert turning["blocked"] > 0 and turning["blocked_by"][0]["by"] == f"{FOLLOW}/walk_to"
    assert turning["blocked_by"][0]["resource"] == "legs"
    (root,) = summary["machines"]
    states = {s["state"]: s["seconds"] for s in root["states"]}
    first, second = (e["t"] for e in run.of("switch", ""))
    assert root["path"] == "" and root["switches"] == 2
    assert states == pytest.approx({"ball_chase": first + 30.0 - second, "sit": second - first})
    assert [f["error"] for f in summary["faults"]] == ["ValueError: flaky range finder"]


def test_the_summary_as_text(chase):
    _, path = chase
    result = cli("trace", "summary", path)
    assert result.exit_code == 0, result.output
    text = result.output
    assert text.splitlines()[0] == f"{path}: 30.00 s of engine time at 50 Hz ({PAPER / 'algorithm2.play'})"
    line = next(line for line in text.splitlines() if line.startswith("ball_chase/searching/turning "))
    assert f"{FOLLOW}/walk_to (legs)" in line
    assert "(root): ball_chase " in text and "; 2 switches" in text
    assert f"faults: 1\n  " in text and f"{FOLLOW}/walk_to: ValueError: flaky range finder" in text


def test_the_summary_of_a_run_from_the_command_line(tmp_path):
    trace = tmp_path / "hello.jsonl"
    assert cli("run", HELLO, "--fast", "--duration", "6", "--trace", trace).exit_code == 0
    summary = json.loads(cli("trace", "summary", trace, "--format", "json").output)
    whisper = next(leaf for leaf in summary["leaves"] if leaf["path"] == "chatting/whisper")
    shout = next(leaf for leaf in summary["leaves"] if leaf["path"] == "chatting/shout")
    assert whisper["blocked_by"][0]["by"] == "chatting/shout" and whisper["blocked_by"][0]["resource"] == "voice"
    assert whisper["blocked"] == pytest.approx(shout["running"])
    assert whisper["running"] + whisper["blocked"] == pytest.approx(5.0)


def test_a_timeline_in_svg_and_png(chase, tmp_path):
    _, path = chase
    svg, png = tmp_path / "t.svg", tmp_path / "t.png"
    assert cli("trace", "timeline", path, "-o", svg).exit_code == 0
    text = svg.read_text()
    assert text.startswith("<?xml") and "<svg" in text
    for label in (f"{FOLLOW}/walk_to", "ball_chase/searching/turning", "(root) (states)", "running", "blocked",
                  "ball_chase", "sit", "fault"):
        assert f">{label}<" in text, label
    result = cli("trace", "timeline", path, "-o", png)
    assert result.exit_code == 0 and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "wrote" in result.output


def test_bad_input_is_a_clear_message(tmp_path):
    trace = tmp_path / "bad.jsonl"
    trace.write_text('{"t": 0, "ev": "run"}\n{"t": 1, "ev": "start"}\n')
    result = cli("trace", "summary", trace)
    assert result.exit_code == 1 and f"{trace}:2: a 'start' event needs the text field 'path'" in result.output
    result = cli("trace", "timeline", trace, "-o", tmp_path / "t.gif")
    assert result.exit_code == 2 and "the picture's format follows the suffix" in result.output
    result = cli("trace", "summary", tmp_path / "missing.jsonl")
    assert result.exit_code == 1 and "cannot read" in result.output

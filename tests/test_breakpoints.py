"""Breakpoints and forced values (docs/cli.md, docs/web.md, docs/trace.md): ``--break`` pauses
a lock-step run at the very tick, the trace gets ``break``, the page's commands set and
clear breakpoints and forces, and ``--commands`` replays all of it byte for byte."""

from __future__ import annotations

import io
import json
import os
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from playful.engine.breaks import BreakError, parse_break
from playful.engine.trace import TraceFile
from playful.web.live import CommandError, CommandReplay, LiveControl

from helpers import script_with_vocab

PLAYFUL = [sys.executable, "-m", "playful.cli.playful"]
FREQUENCY = 50.0

#: At 50 Hz: grabber starts at tick 0; worker takes the arm at 0.2 s (tick 10: grabber
#: blocked and stopped) until 0.6 s (tick 30); phases switches to two at 0.3 s (tick 15);
#: fragile raises at 0.4 s (tick 20); pusher pushes ball:green at 0.5 s (tick 25).
SCRIPT = '''import "debugging.py"

worker, whenever between | start=0.2, end=0.6
grabber, priority of 0.5
noop, whenever fragile | at=0.4
pusher | at=0.5
phases

phases:
  one, switch to two if between | start=0.3, end=9.0
  two

one:
  noop

two:
  noop
'''


@pytest.fixture
def script(tmp_path) -> Path:
    return script_with_vocab(tmp_path, SCRIPT, vocab="debugging.py")


def _engine(script: Path, duration: float = 1.0, trace=None, **options):
    from playful.engine import Engine, RunOptions
    from playful.pipeline import load

    loaded = load(script, str(script), ())
    return Engine(loaded.ir, RunOptions(fast=True, duration=duration, trace=trace, frequency=FREQUENCY,
                                        keep_trace=trace is None, **options))


def wait_for(predicate, timeout: float = 20.0, what: str = "condition"):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if predicate():
            return
        time.sleep(0.01)
    raise AssertionError(f"timed out waiting for {what}")


class Running:
    """An engine run in a thread of its own, with the page's control."""

    def __init__(self, engine) -> None:
        self.engine = engine
        self.control = LiveControl(engine)
        self.thread = threading.Thread(target=engine.run)

    def __enter__(self) -> "Running":
        self.thread.start()
        return self

    def __exit__(self, *exc) -> None:
        self.control.submit({"command": "resume"})
        for _ in range(100):  # each later break pauses it again: resume until the end
            self.thread.join(0.2)
            if not self.thread.is_alive():
                break
            self.control.submit({"command": "resume"})
        assert not self.thread.is_alive()

    def paused_at(self) -> int:
        """The last tick run before the run paused at a break."""
        wait_for(lambda: self.control.reason is not None and self.control.paused, what="the break")
        return self.engine.clock.tick


@pytest.mark.parametrize("text, tick, fields", [
    ("worker", 10, {"path": "worker", "on": "start", "pattern": "worker"}),
    ("worker:stop", 30, {"path": "worker", "on": "stop", "pattern": "worker"}),
    ("noop:fault", 20, {"path": "noop", "on": "fault", "pattern": "noop"}),
    ("grabber:blocked", 10, {"path": "grabber", "on": "blocked", "pattern": "grabber"}),
    ("*/two:enter", 15, {"path": "phases/two", "on": "enter", "pattern": "*/two"}),
    ("ball:*:push", 25, {"key": "ball:green", "on": "push", "pattern": "ball:*"}),
    ("**/one/noop:stop", 15, {"path": "phases/one/noop", "on": "stop", "pattern": "**/one/noop"}),
])
def test_a_break_pauses_the_run_after_the_very_tick(script, text, tick, fields):
    engine = _engine(script)
    engine.breakpoints.add(parse_break(text))
    with Running(engine) as run:
        assert run.paused_at() == tick
        events = engine.trace.events
        last = events[-1]
        assert last == {"t": tick / FREQUENCY, "ev": "break", **fields}
        assert run.control.reason["t"] == tick / FREQUENCY
        # standing still: a step runs exactly one more tick, then it waits again
        count = len(events)
        run.control.submit({"command": "step"})
        wait_for(lambda: engine.clock.tick == tick + 1 and run.control.paused and not run.control.stepping,
                 what="one step")
        assert engine.clock.tick == tick + 1
        assert all(e["t"] <= (tick + 1) / FREQUENCY for e in events[count:])
    assert engine.clock.now == 1.0  # resumed: the run went to its end


def test_the_page_is_told_where_the_break_is(script):
    engine = _engine(script)
    engine.breakpoints.add(parse_break("worker"))
    with Running(engine) as run:
        run.paused_at()
        state = run.control.debug_state()
        assert state["break"] == {"path": "worker", "on": "start", "pattern": "worker", "t": 0.2,
                                  "where": f"{script}:3:1"}
        assert state["breakpoints"] == [{"path": "worker", "on": "start"}]
        run.control.submit({"command": "resume"})
        wait_for(lambda: not run.control.paused, what="the resume")
        assert run.control.debug_state()["break"] is None


def test_breakpoints_set_and_cleared_from_the_page_are_traced_and_replay_exactly(script, tmp_path):
    live = tmp_path / "live.jsonl"
    with TraceFile(live) as out:
        engine = _engine(script, trace=out)
        run = Running(engine)
        control = run.control
        control.submit({"command": "pause"})  # before the run starts: applied before tick 0
        control.submit({"command": "break", "path": "worker", "on": "start"})
        control.submit({"command": "break", "key": "ball:green", "on": "push"})
        control.submit({"command": "break", "path": "phases/two", "on": "enter"})
        control.submit({"command": "resume"})
        with run:
            assert run.paused_at() == 10
            control.submit({"command": "unbreak", "path": "phases/two", "on": "enter"})
            control.submit({"command": "resume"})
            wait_for(lambda: engine.clock.tick > 10, what="the resume")
            assert run.paused_at() == 25    # the enter at tick 15 was cleared
    events = [json.loads(line) for line in live.read_text().splitlines()]
    breaks = [(e["t"], e.get("path") or e.get("key")) for e in events if e["ev"] == "break"]
    assert breaks == [(0.2, "worker"), (0.5, "ball:green")]
    commands = [(e["t"], e["command"]) for e in events if e["ev"] == "command"]
    assert commands[:6] == [(0.0, "pause"), (0.0, "break"), (0.0, "break"), (0.0, "break"), (0.0, "resume"),
                            (0.22, "unbreak")]
    replayed = tmp_path / "replayed.jsonl"
    with TraceFile(replayed) as out:
        engine = _engine(script, trace=out)
        CommandReplay(engine, enumerate(events, 1))
        engine.run()
    assert replayed.read_bytes() == live.read_bytes()


def test_a_forced_evaluation_holds_until_released_and_replays_exactly(script, tmp_path):
    live = tmp_path / "live.jsonl"
    with TraceFile(live) as out:
        engine = _engine(script, trace=out, trace_values=True)
        run = Running(engine)
        control = run.control
        control.submit({"command": "break", "path": "worker", "on": "start"})
        # worker only between 0.2 and 0.6 s: forced on at once, the run breaks at tick 0
        control.submit({"command": "force", "evaluation": "between", "path": "worker", "value": True})
        with run:
            assert run.paused_at() == 0
            assert "worker" in [leaf.path for leaf in engine.running_order]
            control.submit({"command": "release", "evaluation": "between", "path": "worker"})
            control.submit({"command": "step"})
            wait_for(lambda: engine.clock.tick == 1 and control.paused and not control.stepping, what="a step")
            assert "worker" not in [leaf.path for leaf in engine.running_order]  # released: back to 0.2 s
            assert [f for f in control.debug_state()["forced"]] == []
    events = [json.loads(line) for line in live.read_text().splitlines()]
    worker = [(e["t"], e["ev"]) for e in events if e.get("path") == "worker" and e["ev"] in ("start", "stop")]
    assert worker[:3] == [(0.0, "start"), (0.02, "stop"), (0.2, "start")]
    forced = [e for e in events if e["ev"] == "command" and e["command"] == "force"]
    assert forced == [{"t": 0.0, "ev": "command", "command": "force", "path": "worker",
                       "evaluation": "between", "value": True}]
    evals = [(e["t"], e["value"]) for e in events if e["ev"] == "eval" and e["path"] == "worker"]
    assert evals[:3] == [(0.0, True), (0.02, False), (0.2, True)]  # the page sees forced values
    replayed = tmp_path / "replayed.jsonl"
    with TraceFile(replayed) as out:
        engine = _engine(script, trace=out, trace_values=True)
        CommandReplay(engine, enumerate(events, 1))
        engine.run()
    assert replayed.read_bytes() == live.read_bytes()


def _replayed(script: Path, commands: list[dict], duration: float = 1.0):
    """A lock-step run applying ``commands`` (fields of ``command`` events, with their ``t``)."""
    engine = _engine(script, duration)
    CommandReplay(engine, enumerate(({"ev": "command", **c} for c in commands), 1))
    engine.run()
    return engine.trace.events


def test_a_forced_fault_is_a_fault_of_its_statement(script):
    events = _replayed(script, [
        {"t": 0.1, "command": "force", "path": "phases/one", "clause": "switch#1", "fault": "injected"},
        {"t": 0.5, "command": "release", "path": "phases/one", "clause": "switch#1"}])
    faults = [(e["t"], e["path"], e["error"]) for e in events if e["ev"] == "fault" and e["path"] != "noop"]
    assert faults == [(0.1, "phases/one", "ForcedFault: injected")]
    # backing off from the fault until 1.1 s: the switch of 0.3 s never came
    assert not [e for e in events if e["ev"] == "switch"]


def test_a_forced_condition_changes_the_run_and_its_release_gives_it_back(script):
    events = _replayed(script, [
        {"t": 0.1, "command": "force", "path": "phases/one", "clause": "switch#1", "value": False},
        {"t": 0.5, "command": "release", "path": "phases/one", "clause": "switch#1"},
        {"t": 0.0, "command": "force", "path": "noop", "clause": "whenever", "value": True},
    ])
    assert [(e["t"], e["to"]) for e in events if e["ev"] == "switch"] == [(0.5, "two")]
    # noop's whenever held true: fragile is never called, never raises
    assert not [e for e in events if e["ev"] == "fault"]


SHARED_BODY = '''import "debugging.py"

a
b

a:
  gate

b:
  gate

gate:
  noop, whenever between | start=0.0, end=0.6
'''


def test_releasing_a_force_in_a_definition_used_twice_gives_the_clause_back(tmp_path):
    shared = script_with_vocab(tmp_path, SHARED_BODY, vocab="debugging.py")
    events = _replayed(shared, [
        {"t": 0.1, "command": "force", "path": "a/gate/noop", "clause": "whenever", "value": False},
        {"t": 0.3, "command": "release", "path": "a/gate/noop", "clause": "whenever"}])
    assert [(e["t"], e["ev"], e["path"]) for e in events if e["ev"] in ("start", "stop")] == [
        (0.0, "start", "a/gate/noop"), (0.0, "start", "b/gate/noop"),
        (0.1, "stop", "a/gate/noop"),    # forced: only the instance the force names
        (0.3, "start", "a/gate/noop"),   # released: its own condition again
        (0.6, "stop", "a/gate/noop"), (0.6, "stop", "b/gate/noop")]


def test_forces_are_checked_against_the_program(script):
    engine = _engine(script, 0.1)
    control = LiveControl(engine)
    for message, says in [
        ({"command": "force", "evaluation": "nothing", "value": True}, "no evaluation 'nothing'"),
        ({"command": "force", "evaluation": "between", "value": 3}, "gives a Boolean, not 3"),
        ({"command": "force", "evaluation": "between", "path": "grabber", "value": True}, "evaluates"),
        ({"command": "force", "clause": "whenever", "path": "zzz", "value": True}, "matches no statement"),
        ({"command": "force", "clause": "priority#1", "path": "grabber", "value": True}, "has a priority#1 condition"),
        ({"command": "force", "clause": "when", "path": "worker", "value": True}, "whenever, priority#N"),
        ({"command": "force", "clause": "whenever", "path": "worker", "value": 1.5}, "true or false"),
        ({"command": "force", "clause": "whenever", "path": "worker"}, "give a value"),
        ({"command": "force", "path": "worker", "value": True}, "an evaluation or a clause"),
        ({"command": "break", "path": "a//b"}, "empty segment"),
        ({"command": "break", "path": "worker", "on": "never"}, "break on one of"),
        ({"command": "break", "key": "nocolon", "on": "push"}, "type:id"),
    ]:
        with pytest.raises(CommandError, match=says):
            control.submit(message)
    assert not control.queue


@pytest.mark.parametrize("text, pattern, on", [
    ("worker", "worker", "start"),
    ("a/**/b:fault", "a/**/b", "fault"),
    ("f[ball:green]/look", "f[ball:green]/look", "start"),
    ("f[ball:green]:blocked", "f[ball:green]", "blocked"),
    ("ball:green:delete", "ball:green", "delete"),
])
def test_break_texts_are_read(text, pattern, on):
    point = parse_break(text)
    assert (point.pattern, point.on) == (pattern, on)


@pytest.mark.parametrize("text", ["", ":stop", "a:bogus", "a//b", "a/", "x**/b", "f[ball/x]", "ball:push"])
def test_bad_break_texts_are_refused(text):
    with pytest.raises(BreakError):
        parse_break(text)


def _playful(args, cwd, **kwargs):
    return subprocess.run(PLAYFUL + args, cwd=cwd, capture_output=True, text=True, timeout=120,
                          stdin=subprocess.DEVNULL, env={**os.environ, "PYTHONUNBUFFERED": "1"}, **kwargs)


def test_the_command_line_breaks_and_without_a_terminal_goes_on(script, tmp_path):
    trace = tmp_path / "t.jsonl"
    done = _playful(["run", "s.play", "--fast", "--duration", "1", "--trace", str(trace),
                     "--break", "worker", "--break", "grabber:blocked", "--break", "nope/*:stop"], tmp_path)
    assert done.returncode == 0, done.stderr
    assert "--break nope/*:stop: 'nope/*' matches no statement of s.play" in done.stderr
    assert "no terminal and no --web" in done.stderr
    assert "break at t = 0.20 s: worker start (s.play:3:1) [--break worker:start]" in done.stderr
    events = [json.loads(line) for line in trace.read_text().splitlines()]
    assert [(e["t"], e["path"], e["on"]) for e in events if e["ev"] == "break"] == [
        (0.2, "grabber", "blocked"), (0.2, "worker", "start")]
    assert events[-1]["t"] == 1.0  # it went on to the end


@pytest.mark.parametrize("text, says", [
    ("worker:bogus", "'worker:bogus': break on one of start, stop, fault, blocked, enter, push, delete"),
    ("a//b", "'a//b': a path has no empty segment"),
    ("ball:push", "'ball:push': a key pattern is written type:id"),
])
def test_bad_break_options_are_usage_errors(script, tmp_path, text, says):
    done = _playful(["run", "s.play", "--fast", "--duration", "1", "--break", text], tmp_path)
    assert done.returncode == 2
    assert "Invalid value for '--break'" in done.stderr and says in done.stderr


def test_commands_of_a_trace_replay_through_the_command_line(script, tmp_path):
    """``playful run --commands`` of a trace with breakpoints and forces gives the same events."""
    commands = [{"t": 0.0, "ev": "command", "command": "break", "path": "worker", "on": "stop"},
                {"t": 0.0, "ev": "command", "command": "force", "path": "worker", "evaluation": "between",
                 "value": True},
                {"t": 0.1, "ev": "command", "command": "release", "path": "worker", "evaluation": "between"}]
    recorded = tmp_path / "commands.jsonl"
    recorded.write_text("".join(json.dumps(c) + "\n" for c in commands))
    first, second = tmp_path / "first.jsonl", tmp_path / "second.jsonl"
    for out, source in ((first, recorded), (second, first)):
        done = _playful(["run", "s.play", "--fast", "--duration", "1", "--trace", str(out),
                         "--commands", str(source)], tmp_path)
        assert done.returncode == 0, done.stderr
    assert second.read_bytes() == first.read_bytes()
    events = [json.loads(line) for line in first.read_text().splitlines()]
    assert [(e["t"], e["path"]) for e in events if e["ev"] == "break"] == [(0.1, "worker"), (0.6, "worker")]
    assert [(e["t"], e["ev"]) for e in events if e.get("path") == "worker" and e["ev"] in ("start", "stop")] \
        == [(0.0, "start"), (0.1, "stop"), (0.2, "start"), (0.6, "stop")]


def test_a_terminal_lets_a_break_go_on_step_by_step(script):
    from playful.cli.breaking import TerminalPause, attach_breaks

    engine = _engine(script)
    engine.breakpoints.add(parse_break("worker"))
    said = []
    read, write = os.pipe()
    os.write(write, b"s\n\n")
    os.close(write)
    stderr = io.StringIO()
    with os.fdopen(read) as stdin:
        assert attach_breaks(engine, said.append, web=False, replaying=False, stdin=stdin, stderr=stderr) \
            == "nobody"  # a pipe is no terminal
        TerminalPause(engine, stdin, stderr)
        assert engine.run() == "duration"
    assert said == ["break at t = 0.20 s: worker start (" + f"{script}:3:1) [--break worker:start]"]
    prompts = stderr.getvalue().count("Enter goes on")
    assert prompts == 2 and "[t = 0.20 s]" in stderr.getvalue() and "[t = 0.22 s]" in stderr.getvalue()


def test_q_at_a_terminal_ends_the_run_at_the_break(script):
    from playful.cli.breaking import TerminalPause

    engine = _engine(script)
    engine.breakpoints.add(parse_break("worker"))
    read, write = os.pipe()
    os.write(write, b"q\n")
    os.close(write)
    with os.fdopen(read) as stdin:
        TerminalPause(engine, stdin, io.StringIO())
        assert engine.run() == "interrupt"
    assert engine.clock.tick == 10


def test_idle_breakpoints_leave_the_tick_alone(script):
    """No breakpoint, no hook: the engine's trace and ticks are as they were."""
    engine = _engine(script, 0.1)
    hooks = (list(engine.after_tick), engine.trace.subscribed)
    point = parse_break("worker")
    engine.breakpoints.add(point)
    assert engine.after_tick != hooks[0]
    engine.breakpoints.remove(point)
    assert (list(engine.after_tick), engine.trace.subscribed) == hooks
    listeners = list(engine.memory._subscribers)
    key_point = parse_break("ball:*:push")
    engine.breakpoints.add(key_point)
    assert len(engine.memory._subscribers) == len(listeners) + 1  # a key breakpoint listens to memory
    engine.breakpoints.remove(key_point)
    assert engine.memory._subscribers == listeners   # and stops when it goes
    assert (list(engine.after_tick), engine.trace.subscribed) == hooks

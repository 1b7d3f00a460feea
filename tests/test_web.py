"""The web view's server and live commands (docs/web.md), without a browser: the token, the
loopback default, the state it serves, commands traced and replayed, and a ``--fast`` run
with ``--web`` that traces the same bytes as without it."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import threading
import time
from pathlib import Path

import pytest

from playful.web.server import AddressError, is_loopback, parse_address

from helpers import PLAYFUL, fetch, script_with_vocab

REPO = Path(__file__).parent.parent
HELLO = REPO / "examples" / "hello.play"

SCRIPT = ('import "memo.py"\n'
          "writer | update=0.5, gone=100\n"
          "targeting ball: watcher\n"
          "idle, priority of 0.5\n")


def wait_for(predicate, timeout: float = 20.0, what: str = "condition"):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        value = predicate()
        if value:
            return value
        time.sleep(0.02)
    raise AssertionError(f"timed out waiting for {what}")


@pytest.fixture
def script(tmp_path) -> Path:
    return script_with_vocab(tmp_path, SCRIPT)


def test_addresses_default_to_loopback_and_a_free_port():
    assert parse_address(None) == ("127.0.0.1", 0)
    assert parse_address("8080") == ("127.0.0.1", 8080)
    assert parse_address("0.0.0.0:81") == ("0.0.0.0", 81)
    assert parse_address("[::1]:9") == ("::1", 9)
    for bad in ("http", "70000", "host:", ":12", "1.2.3.4:x"):
        with pytest.raises(AddressError):
            parse_address(bad)
    assert is_loopback("127.0.0.1") and is_loopback("localhost") and is_loopback("::1")
    assert not is_loopback("0.0.0.0") and not is_loopback("192.0.2.1")


def test_a_non_loopback_host_gets_a_warning(capsys):
    from playful.cli.web import announce

    announce("http://0.0.0.0:1/?token=x", "0.0.0.0")
    captured = capsys.readouterr()
    assert captured.out == "http://0.0.0.0:1/?token=x\n" and "warning: serving on 0.0.0.0" in captured.err
    announce("http://127.0.0.1:1/?token=x", "127.0.0.1")
    assert "warning" not in capsys.readouterr().err


def _replay_server(trace: Path, script: Path):
    from playful.pipeline import load
    from playful.web.history import FileEvents, History, index_file
    from playful.web.server import WebServer

    history = History(FileEvents(trace))
    index_file(trace, history)
    loaded = load(script, str(script), ())
    return WebServer(loaded.ir, history, frequency=50.0, script=str(script))


def test_every_request_needs_the_token_and_the_server_binds_loopback(tmp_path):
    trace = tmp_path / "t.jsonl"
    subprocess.run(PLAYFUL + ["run", str(HELLO), "--fast", "--duration", "3", "--trace", str(trace)],
                   check=True, capture_output=True)
    server = _replay_server(trace, HELLO)
    url = server.start()
    try:
        assert url.startswith("http://127.0.0.1:") and server.address[0] == "127.0.0.1"
        base, token = url.split("?token=")
        assert len(token) >= 16
        for path in ("", "state", "ws", "camera.jpg"):
            assert fetch(base + path)[0] == 403
            assert fetch(f"{base}{path}?token=wrong{token}")[0] == 403
        status, page = fetch(url)
        assert status == 200 and b"<script src=\"app.js?token=" in page and b"id=\"scrubber\"" in page
        status, body = fetch(f"{base}state?token={token}&t=2.5")
        state = json.loads(body)
        assert status == 200 and state["running"] == ["chatting/count", "chatting/shout"]
        assert state["blocked"] == {"chatting/whisper": ["voice", "chatting/shout"]}
        assert state["holders"] == {"voice": "chatting/shout"}
        assert state["reasons"]["greeting"] == "not the current state (chatting is)"
        assert json.loads(fetch(f"{base}state?token={token}&t=0.5")[1])["running"] == ["greeting/say"]
    finally:
        server.stop()


def test_the_history_seeks_from_checkpoints_as_a_full_replay_does(tmp_path, monkeypatch):
    from playful.graph import read_trace, snapshot_at
    from playful.web import history as history_module
    from playful.web.history import FileEvents, History, index_file

    monkeypatch.setattr(history_module, "CHECKPOINT_EVERY", 7)
    trace = tmp_path / "t.jsonl"
    subprocess.run(PLAYFUL + ["run", str(HELLO), "--fast", "--duration", "12", "--trace", str(trace)],
                   check=True, capture_output=True)
    history = History(FileEvents(trace))
    index_file(trace, history)
    assert len(history.checkpoints) > 3
    events = read_trace(trace)
    for t in (0.0, 1.0, 2.0, 2.01, 3.99, 4.0, 7.3, 11.98):
        assert history.state_at(t).snapshot(t) == snapshot_at(events, t), t
    lanes = {lane["path"]: lane for lane in history.timeline(0, 12, 1000)["lanes"]}
    assert lanes["greeting/say"]["running"] == [[0.0, 1.0]]
    assert lanes["chatting/whisper"]["blocked"][0] == [2.0, 3.0]


def test_a_growing_trace_is_followed(tmp_path):
    from playful.web.history import FileEvents, History, index_file

    trace = tmp_path / "t.jsonl"
    trace.write_text('{"t":0.0,"ev":"run","frequency":50.0}\n{"t":0.0,"ev":"start","path":"a"}\n')
    history = History(FileEvents(trace))
    stop = threading.Event()
    reader = threading.Thread(target=index_file, args=(trace, history), kwargs={"follow": stop, "poll": 0.02})
    reader.start()
    try:
        wait_for(lambda: history.count == 2, what="the first events")
        with open(trace, "a") as f:
            f.write('{"t":1.5,"ev":"stop",')  # half a line: not read yet
            f.flush()
            time.sleep(0.1)
            assert history.count == 2
            f.write('"path":"a"}\n')
        wait_for(lambda: history.count == 3, what="the appended event")
        assert history.end == 1.5 and history.state_at(1.0).running == {"a": 0.0}
        assert history.state_at(None).running == {}
    finally:
        stop.set()
        reader.join(5)


def _engine(script: Path, duration: float, trace_file, **options):
    from playful.engine import Engine, RunOptions
    from playful.pipeline import load

    loaded = load(script, str(script), ())
    return Engine(loaded.ir, RunOptions(fast=True, duration=duration, trace=trace_file, frequency=50.0,
                                        **options)), loaded


def test_pause_step_resume_and_push_are_traced_and_replay_exactly(script, tmp_path):
    from playful.engine.trace import TraceFile
    from playful.web.history import History
    from playful.web.live import CommandReplay, LiveControl

    first = tmp_path / "live.jsonl"
    history = History()
    with TraceFile(first) as out:
        engine, _ = _engine(script, 1.0, out, observers=(history.add,))
        control = LiveControl(engine)
        control.submit({"command": "pause"})
        runner = threading.Thread(target=engine.run)
        runner.start()
        try:
            wait_for(lambda: control.paused, what="the pause")
            held = engine.clock.tick
            time.sleep(0.3)
            assert engine.clock.tick == held  # paused: no tick, engine time stands still
            control.submit({"command": "step"})
            wait_for(lambda: engine.clock.tick == held + 1, what="one step")
            time.sleep(0.2)
            assert engine.clock.tick == held + 1 and control.paused
            control.submit({"command": "push", "scheme_type": "ball", "id": "blue", "attributes": {"x": 1}})
            control.submit({"command": "delete", "key": "ball:red"})
            control.submit({"command": "resume"})
        finally:
            runner.join(30)
    events = [json.loads(line) for line in first.read_text().splitlines()]
    commands = [(e["t"], e["command"]) for e in events if e["ev"] == "command"]
    assert [c for _, c in commands] == ["pause", "step", "push", "delete", "resume"]
    assert commands[0][0] == 0.0 and commands[1][0] == 0.0 and commands[2][0] == 0.02
    spawned = [e for e in events if e["ev"] == "spawn"]
    # writer's push at tick 0 and the page's at tick 1 both spawn at tick 1; writer re-creates red at 0.5
    assert [(e["t"], e["key"]) for e in spawned] == [(0.02, "ball:red"), (0.02, "ball:blue"), (0.52, "ball:red")]
    assert any(e["ev"] == "despawn" and e["key"] == "ball:red" and e["t"] == 0.02 for e in events)
    assert history.state_at(None).memory["ball:blue"]["scheme"] == {"x": 1}  # the page's values, untraced
    assert not any(e["ev"] in ("eval", "push") for e in events)
    second = tmp_path / "replayed.jsonl"
    with TraceFile(second) as out:
        engine, _ = _engine(script, 1.0, out)
        CommandReplay(engine, enumerate(events, 1))
        engine.run()
    assert second.read_bytes() == first.read_bytes()


def test_bad_commands_are_refused_with_a_reason(script):
    from playful.web.live import CommandError, LiveControl

    engine, _ = _engine(script, 0.1, None)
    control = LiveControl(engine)
    for message, says in [({"command": "explode"}, "unknown command"),
                          ({"command": "push", "scheme_type": ""}, "needs a scheme type"),
                          ({"command": "push", "scheme_type": "a", "attributes": [1]}, "JSON object"),
                          ({"command": "delete", "key": "nokey"}, "type:id")]:
        with pytest.raises(CommandError, match=says):
            control.submit(message)
    assert not control.queue


#: tests/data/vocab/scheme_reader.py: ``read_both`` reads each ball as s["x"] and as s.x.
READER = 'import "scheme_reader.py"\n\ntargeting ball: read_both\n'
FIELDS = {"x": 1, "p": {"q": [{"r": 2}]}, "keys": "k"}
READ = {"item": 1, "attribute": 1, "nested": [2, 2], "clash": "k", "type": "Scheme"}


def test_a_scheme_pushed_from_the_page_reads_both_ways_live_and_replayed(tmp_path):
    from playful.api import Key
    from playful.web.live import CommandReplay, LiveControl

    script = script_with_vocab(tmp_path, READER, vocab="scheme_reader.py")
    engine, _ = _engine(script, 0.2, None, keep_trace=True)
    # as the page sends it: JSON text, parsed by the server
    LiveControl(engine).submit(json.loads(json.dumps(
        {"command": "push", "scheme_type": "ball", "id": "page", "attributes": FIELDS})))
    engine.run()
    replayed, _ = _engine(script, 0.2, None, keep_trace=True)
    CommandReplay(replayed, enumerate(json.loads(json.dumps(engine.trace.events)), 1))
    replayed.run()
    for run in (engine, replayed):
        assert run.memory.pull(Key("read", "page")) == READ
        assert not [e for e in run.trace.events if e["ev"] == "fault"]


def test_a_page_push_nested_too_deeply_is_refused():
    from playful.web.live import CommandError, command_event

    attributes = inner = {}
    for _ in range(5000):
        inner["a"] = inner = {}
    with pytest.raises(CommandError, match="nested over 100 levels"):
        command_event({"command": "push", "scheme_type": "ball", "attributes": attributes})


def _run_until_served(args: list[str], cwd: Path):
    process = subprocess.Popen(PLAYFUL + args, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               text=True, env={**os.environ, "PYTHONUNBUFFERED": "1"})
    url = process.stdout.readline().strip()
    return process, url


@pytest.mark.slow
def test_fast_runs_with_web_and_no_command_trace_the_same_bytes(script, tmp_path):
    plain, served = tmp_path / "plain.jsonl", tmp_path / "served.jsonl"
    common = ["run", str(script), "--fast", "--duration", "3", "--trace-values"]
    subprocess.run(PLAYFUL + common + ["--trace", str(plain)], check=True, capture_output=True)
    process, url = _run_until_served(common + ["--trace", str(served), "--web", "0"], tmp_path)
    try:
        assert url.startswith("http://127.0.0.1:") and "?token=" in url
        wait_for(lambda: served.exists() and served.read_bytes().count(b"\n") >= plain.read_bytes().count(b"\n")
                 and b'"t":3.0' in served.read_bytes(), what="the end of the run")
        state = wait_for(lambda: json.loads(fetch(url.replace("/?", "/state?"))[1]), what="the state")
        assert state["t"] == 3.0 and state["finished"]
        process.send_signal(signal.SIGTERM)
        assert process.wait(20) == 0
    finally:
        if process.poll() is None:
            process.kill()
    assert served.read_bytes() == plain.read_bytes()


@pytest.mark.slow
def test_playful_view_refuses_a_trace_of_another_script_and_serves_its_own(script, tmp_path):
    trace = tmp_path / "t.jsonl"
    subprocess.run(PLAYFUL + ["run", "s.play", "--fast", "--duration", "1", "--trace", str(trace)],
                   check=True, capture_output=True, cwd=tmp_path)
    refused = subprocess.run(PLAYFUL + ["view", str(trace), "--script", str(HELLO)], capture_output=True,
                             text=True, timeout=60)
    assert refused.returncode == 1 and "its ir_sha256 differs" in refused.stderr
    process, url = _run_until_served(["view", str(trace)], tmp_path)  # the trace's own script
    try:
        state = wait_for(lambda: json.loads(fetch(url.replace("/?", "/state?"))[1]), what="the state")
        assert state["t"] == 1.0 and "writer" in state["status"]
        assert fetch(url.split("?")[0])[0] == 403
        process.send_signal(signal.SIGINT)
        assert process.wait(20) == 0
    finally:
        if process.poll() is None:
            process.kill()


def test_a_reloaded_program_is_drawn_anew(script, tmp_path):
    from playful.engine.bind import bind
    from playful.engine.reload import replace_program
    from playful.pipeline import load
    from playful.web.history import History
    from playful.web.server import WebServer

    history = History()
    engine, loaded = _engine(script, 1.0, None, observers=(history.add,))
    server = WebServer(loaded.ir, history, frequency=50.0, script=str(script), now=lambda: engine.clock.now)
    engine.on_reload.append(lambda engine, report: server.set_program(engine.program))
    for k in range(3):
        engine.step(k)
    tree, state = server.compose(None, (), None)
    assert "idle" in tree["nodes"] and "extra" not in tree["nodes"]
    script.write_text(SCRIPT + "extra, priority of 0.1\nextra:\n  idle\n")
    changed = load(script, str(script), ()).ir
    replace_program(engine, changed, bind(changed), [str(script)])
    engine.step(3)
    tree, state = server.compose(None, (), tree["shape"])
    assert tree is not None and "extra/idle" in tree["nodes"] and state["status"]["extra"] == "active"


def test_the_memory_table_ages_a_key_from_its_last_push(script, tmp_path):
    """ball:red is pushed at 0 and again at 0.5 s: at 2 s it is 1.5 s old, created 2 s ago."""
    from playful.web.history import FileEvents, History, index_file
    from playful.web.view import memory_rows

    trace = tmp_path / "t.jsonl"
    subprocess.run(PLAYFUL + ["run", str(script), "--fast", "--duration", "3", "--trace", str(trace),
                              "--trace-values"], check=True, capture_output=True)
    history = History(FileEvents(trace))
    index_file(trace, history)
    rows = {row["key"]: row for row in memory_rows(history.state_at(2.0).memory, {}, 2.0)}
    assert (rows["ball:red"]["age"], rows["ball:red"]["since_created"]) == (1.5, 2.0)
    assert rows["point:1"]["age"] == rows["point:1"]["since_created"] == 2.0


def test_a_replay_says_the_break_traced_at_the_tick_shown_and_counts_ticks_as_a_live_run(tmp_path):
    trace = tmp_path / "hello.jsonl"
    ran = subprocess.run(PLAYFUL + ["run", str(HELLO), "--fast", "--duration", "3", "--trace", str(trace),
                                    "--break", "chatting/shout"], capture_output=True, text=True,
                         stdin=subprocess.DEVNULL, cwd=tmp_path)
    assert ran.returncode == 0, ran.stderr
    events = [json.loads(line) for line in trace.read_text().splitlines()]
    assert [(e["t"], e["path"]) for e in events if e["ev"] == "break"] == [(2.0, "chatting/shout")]
    server = _replay_server(trace, HELLO)
    _, state = server.compose(2.0, (), None)
    assert state["traced_break"] == {"path": "chatting/shout", "on": "start", "pattern": "chatting/shout",
                                     "t": 2.0, "where": f"{HELLO}:13:3"}
    assert "break" not in state  # a replay is never paused at one
    assert state["tick"] == 100  # the tick index of t = 2.00 s, as the live header says there
    for t in (1.98, 2.02, 3.0):
        _, state = server.compose(t, (), None)
        assert state["traced_break"] is None, t
        assert state["tick"] == round(t * 50)

"""Memory shared over zenoh (docs/memory.md): real zenoh sessions on 127.0.0.1, multicast scouting off
(every session names its endpoints). Engines run as `playful run` processes; writers are this
process (playful.remote) or processes of their own. Every wait polls with a deadline."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from helpers import DATA, free_endpoint, kill_process, stop_process

from playful import remote
from playful.api import Key

pytestmark = pytest.mark.slow

GREET = DATA / "remote" / "greet.play"
ANNOUNCE = DATA / "remote" / "announce.play"


class Run:
    """A `playful run --memory zenoh` process, its live trace and its stderr."""

    def __init__(self, tmp_path: Path, script: Path, *args: str, name: str = "run",
                 options: tuple[str, ...] = ("--memory", "zenoh")) -> None:
        self.trace, self.err = tmp_path / f"{name}.jsonl", tmp_path / f"{name}.err"
        with open(tmp_path / f"{name}.out", "w") as out, open(self.err, "w") as err:
            self.proc = subprocess.Popen(
                [sys.executable, "-m", "playful.cli.playful", "run", str(script), *options,
                 "--trace", str(self.trace), "--duration", "120", *args],
                stdout=out, stderr=err, cwd=tmp_path)
        self.wait(lambda events: any(e["ev"] == "run" for e in events), "the run event")

    def events(self) -> list[dict]:
        text = self.trace.read_text("utf-8") if self.trace.exists() else ""
        return [json.loads(line) for line in text.splitlines() if line.endswith("}")]

    def stderr(self) -> str:
        return self.err.read_text("utf-8")

    def wait(self, found, what: str, within: float = 60.0):
        deadline = time.monotonic() + within
        while True:
            events = self.events()
            if found(events):
                return events
            assert self.proc.poll() is None, f"the run ended early ({self.proc.returncode}): {self.stderr()}"
            assert time.monotonic() < deadline, f"no {what} after {within} s: {events[-3:]} {self.stderr()}"
            time.sleep(0.05)

    def wait_stderr(self, text: str, within: float = 60.0) -> str:
        deadline = time.monotonic() + within
        while text not in self.stderr():
            assert self.proc.poll() is None, f"the run ended early: {self.stderr()}"
            assert time.monotonic() < deadline, f"no {text!r} on stderr after {within} s: {self.stderr()}"
            time.sleep(0.05)
        return self.stderr()

    def stop(self) -> int:
        return stop_process(self.proc)

    def kill(self) -> None:
        kill_process(self.proc)


def has(ev: str, **fields):
    return lambda events: any(e["ev"] == ev and all(e.get(k) == v for k, v in fields.items()) for e in events)


def poll(predicate, what: str, within: float = 60.0) -> None:
    deadline = time.monotonic() + within
    while not predicate():
        assert time.monotonic() < deadline, f"no {what} after {within} s"
        time.sleep(0.02)


@pytest.fixture
def runs():
    started: list[Run] = []
    yield started
    for run in started:
        run.kill()


def test_a_remote_push_spawns_and_a_remote_delete_despawns(tmp_path, runs):
    here = free_endpoint()
    runs.append(engine := Run(tmp_path, GREET, "--zenoh-listen", here))
    with remote.connect(connect=[here]) as memory:
        memory.push("person", {"name": "Ann"}, id="ann")
        engine.wait(has("start", path="greet[person:ann]"), "greet of ann")
        # the engine's own push comes back: greet pulled the remote scheme's field
        poll(lambda: Key("greeted", "ann") in memory, "greeted:ann from the engine")
        assert memory.pull(Key("greeted", "ann")).name == "Ann"
        memory.delete(Key("person", "ann"))
        engine.wait(has("despawn", key="person:ann"), "despawn of ann")
    assert engine.stop() == 0
    assert "1 put and 1 delete received" in engine.stderr()


def test_a_late_joiner_sees_every_live_key(tmp_path, runs):
    here = free_endpoint()
    with remote.connect(listen=[here]) as memory:
        memory.push("person", {"name": "Ann"}, id="ann")
        memory.push("person", {"name": "Bo"}, id="bo")
        memory.delete(Key("person", "ann"))
        runs.append(engine := Run(tmp_path, GREET, "--zenoh-connect", here))
        events = engine.wait(has("start", path="greet[person:bo]"), "greet of bo")
        assert not any(e.get("key") == "person:ann" for e in events)
        poll(lambda: Key("greeted", "bo") in memory, "greeted:bo from the engine")
        # a process joining later still: the engine's queryable answers for the keys it holds
        with remote.connect(connect=[here]) as later:
            assert set(later.all_keys()) >= {Key("person", "bo"), Key("greeted", "bo")}
            assert later.pull(Key("greeted", "bo")).by == "greet"
    assert engine.stop() == 0


def test_a_run_reads_a_remote_scheme_both_ways_and_shares_what_it_pushed_as_a_scheme(tmp_path, runs):
    from helpers import script_with_vocab

    script = script_with_vocab(tmp_path, 'import "scheme_reader.py"\ntargeting ball: read_both\n',
                               vocab="scheme_reader.py")
    here = free_endpoint()
    runs.append(engine := Run(tmp_path, script, "--zenoh-listen", here))
    with remote.connect(connect=[here]) as memory:
        memory.push("ball", {"x": 1, "p": {"q": [{"r": 2}]}, "keys": "k"}, id="red")
        poll(lambda: Key("read", "red") in memory, "read:red from the engine")
        read = memory.pull(Key("read", "red"))
        assert read == {"item": 1, "attribute": 1, "nested": [2, 2], "clash": "k", "type": "Scheme"}
        assert read.nested == read["nested"]
    assert engine.stop() == 0
    assert not [e for e in engine.events() if e["ev"] == "fault"]


WRITER = """
import sys, time
from playful import remote
memory = remote.connect(connect=[sys.argv[1]])
memory.push("person", {"name": "Wes"}, id="wes")
print("pushed", flush=True)
time.sleep(600)
"""


@pytest.mark.parametrize("policy", ["delete", "keep"])
def test_a_writer_killed_leaves_its_keys_per_the_policy(tmp_path, runs, policy):
    here = free_endpoint()
    runs.append(engine := Run(tmp_path, GREET, "--zenoh-listen", here, "--on-writer-lost", policy))
    writer = subprocess.Popen([sys.executable, "-c", WRITER, here], stdout=subprocess.PIPE, text=True)
    try:
        assert writer.stdout.readline().strip() == "pushed"
        engine.wait(has("start", path="greet[person:wes]"), "greet of wes")
        writer.send_signal(signal.SIGKILL)
        writer.wait(timeout=10)
        verb = "deleted" if policy == "delete" else "kept"
        engine.wait_stderr(f"its 1 key was {verb} (--on-writer-lost {policy})")
    finally:
        if writer.poll() is None:
            writer.kill()
            writer.wait()
    if policy == "delete":
        engine.wait(has("despawn", key="person:wes"), "despawn of wes")
    else:
        with remote.connect(connect=[here]) as later:
            assert later.pull(Key("person", "wes")).name == "Wes"
        assert not has("despawn", key="person:wes")(engine.events())
    assert engine.stop() == 0


def test_two_engines_share_one_memory(tmp_path, runs):
    here = free_endpoint()
    runs.append(first := Run(tmp_path, ANNOUNCE, "--zenoh-listen", here, name="announce"))
    runs.append(second := Run(tmp_path, GREET, "--zenoh-connect", here, name="greet"))
    # bob, pushed by the first engine, is greeted by the second; its greeting noticed by the first
    second.wait(has("start", path="greet[person:bob]"), "greet of bob")
    first.wait(has("start", path="noticed[greeted:bob]"), "noticed of greeted:bob")
    # a writer connected to the first engine reaches the second through it, from its first push
    with remote.connect(connect=[here]) as memory:
        memory.push("person", {"name": "Cy"}, id="cy")
    second.wait(has("start", path="greet[person:cy]"), "greet of cy")
    first.wait(has("start", path="noticed[greeted:cy]"), "noticed of greeted:cy")
    assert first.stop() == 0 and second.stop() == 0


def test_malformed_input_is_dropped_with_one_warning_per_writer(tmp_path, runs):
    from playful.remote.session import open_session

    here = free_endpoint()
    runs.append(engine := Run(tmp_path, GREET, "--zenoh-listen", here))
    session = open_session(connect=[here])  # a plain zenoh session: returns once connected
    try:
        prefix = "playful/default/memory/"
        def value(scheme, writer="w1", stamp=1.0):
            return json.dumps({"scheme": scheme, "stamp": stamp, "writer": writer})
        bad = [
            (prefix + "person/x", b"not json {", b"raw"),                  # not JSON (attachment names it)
            (prefix + "person/x", b"[1, 2]", b"raw"),                      # not an object
            (prefix + "person/x", value([1]), None),                       # scheme not an object
            (prefix + "person/x", value({"a": 1}, stamp="soon"), None),    # stamp not a number
            (prefix + "person/x", b'{"scheme": {}, "stamp": NaN, "writer": "w1"}', None),
            (prefix + "person/x", value({"blob": "x" * (2 << 20)}), None),  # oversized
            (prefix + "person", value({"a": 1}, writer="w2"), None),        # not <type>/<id>
            (prefix + "9lives/x", value({"a": 1}, writer="w2"), None),      # type not a name
            ("playful/default/memorial/person/x", value({"a": 1}, writer="w3"), None),  # not ours:
        ]
        import zenoh

        for expr, payload, attachment in bad:  # blocking: a busy link must not drop the 2 MiB one
            session.put(expr, payload, attachment=attachment, congestion_control=zenoh.CongestionControl.BLOCK)
        session.put(prefix + "person/ok", value({"name": "Ok"}, writer="w4"))
        engine.wait(has("start", path="greet[person:ok]"), "greet of ok")  # after the bad ones
    finally:
        session.close()
    warnings = [line for line in engine.stderr().splitlines() if line.startswith("warning: dropped")]
    # one per writer: "raw" (the attachment), w1, w2, and the oversized value's unreadable writer
    assert len(warnings) == 4, warnings
    assert warnings[0].endswith("on playful/default/memory/person/x: not JSON "
                                "(Expecting value: line 1 column 1 (char 0))")
    assert any('"scheme" is not an object' in w for w in warnings)
    assert any("larger than" in w for w in warnings), warnings
    assert any(w.endswith("memory/person: not <type>/<id>") for w in warnings)
    assert engine.stop() == 0
    assert "8 malformed inputs dropped" in engine.stderr()
    assert not any(e["ev"] == "fault" for e in engine.events())


def playful_memory(*args: str, timeout: float = 30) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "playful.cli.playful", "memory", *args],
                          capture_output=True, text=True, timeout=timeout)


def test_playful_memory_lists_watches_pushes_and_deletes(tmp_path):
    here = free_endpoint()
    with remote.connect(listen=[here]) as memory:
        memory.push("person", {"name": "Ann", "pos": [1, 2]}, id="a/1")
        listed = playful_memory("list", "--json", "--connect", here)
        assert listed.returncode == 0, listed.stderr
        assert json.loads(listed.stdout) == {"type": "person", "id": "a/1", "writer": memory.writer,
                                             "scheme": {"name": "Ann", "pos": [1, 2]}}
        out = tmp_path / "watch.out"
        with open(out, "w") as stdout:
            watch = subprocess.Popen([sys.executable, "-m", "playful.cli.playful", "memory", "watch", "person",
                                      "--connect", here], stdout=stdout, stderr=subprocess.PIPE, text=True)
        try:
            assert "watching playful/default/memory" in watch.stderr.readline()
            pushed = playful_memory("push", "person", "bo", '{"name": "Bo"}', "--connect", here)
            assert pushed.returncode == 0 and "pushed person:bo" in pushed.stderr
            poll(lambda: Key("person", "bo") in memory, "person:bo pushed from the shell")
            assert memory.pull(Key("person", "bo")).name == "Bo"
            deleted = playful_memory("delete", "person:a/1", "--connect", here)
            assert deleted.returncode == 0, deleted.stderr
            poll(lambda: Key("person", "a/1") not in memory, "person:a/1 deleted from the shell")
            poll(lambda: "delete person:a/1" in out.read_text(), "the delete in the watch")
            watch.send_signal(signal.SIGINT)
            assert watch.wait(timeout=30) == 0
        finally:
            if watch.poll() is None:
                watch.kill()
                watch.wait()
    lines = out.read_text().splitlines()
    changes = [line for line in lines if not line.startswith("writer lost ")]
    assert changes == ['put person:bo {"name": "Bo"}', "delete person:a/1"], lines
    # the push's process left: when the watch heard of it after its put, it names the key
    assert all(line.endswith(": person:bo kept") for line in lines if line.startswith("writer lost ")), lines


def test_the_project_table_sets_the_memory_of_a_run(tmp_path):
    here = free_endpoint()
    vocab = DATA / "vocab" / "remote_probe.py"
    (tmp_path / "greet.play").write_text(f'import "{vocab}"\n\ntargeting person: greet\n')
    # multicast scouting off: no other zenoh process on the machine (a test running beside this
    # one, in this suite or another) joins the run's memory
    (tmp_path / "zenoh.json5").write_text(f'{{ listen: {{ endpoints: ["{here}"] }},'
                                          ' scouting: { multicast: { enabled: false } } }\n')
    (tmp_path / "pyproject.toml").write_text('[tool.playful]\nmemory = "zenoh"\nsystem = "lab"\n'
                                             'zenoh-config = "zenoh.json5"\n')
    runs = []
    try:
        runs.append(engine := Run(tmp_path, tmp_path / "greet.play", options=()))  # all from the table
        assert engine.events()[0]["system"] == "lab"
        with remote.connect(connect=[here], system="lab") as memory:
            memory.push("person", {"name": "Lee"}, id="lee")
            engine.wait(has("start", path="greet[person:lee]"), "greet of lee")
        assert engine.stop() == 0
        assert "memory over zenoh (system lab): 1 put" in engine.stderr()
    finally:
        for run in runs:
            run.kill()


def test_memory_list_ages_a_key_by_its_writers_stamp(tmp_path):
    """The age is the time since the writer pushed (its stamp), not since this process heard it."""
    from playful.remote.session import open_session

    here = free_endpoint()
    with remote.connect(listen=[here]) as memory:
        session = open_session(connect=[here])
        try:
            old = json.dumps({"scheme": {"name": "Old"}, "stamp": time.time() - 300, "writer": "w-old"})
            session.put("playful/default/memory/person/old", old)
            poll(lambda: Key("person", "old") in memory, "person:old put")
        finally:
            session.close()
        assert 299 < time.time() - memory.pushed_at(Key("person", "old")) < 400
        listed = playful_memory("list", "--connect", here)
    assert listed.returncode == 0, listed.stderr
    key, writer, age, scheme = listed.stdout.strip().split("\t")
    assert (key, writer, json.loads(scheme)) == ("person:old", "w-old", {"name": "Old"})
    assert age.endswith("s") and 299 < float(age[:-1]) < 400


def test_a_shell_push_outlives_its_process_without_a_note(tmp_path, runs):
    """`playful memory push` pushes and leaves: the run neither deletes its key (even under
    --on-writer-lost delete) nor notes that its writer is gone."""
    here = free_endpoint()
    runs.append(engine := Run(tmp_path, GREET, "--zenoh-listen", here, "--on-writer-lost", "delete"))
    pushed = playful_memory("push", "person", "sh", '{"name": "Sh"}', "--connect", here)
    assert pushed.returncode == 0, pushed.stderr
    engine.wait(has("start", path="greet[person:sh]"), "greet of sh")
    with remote.connect(connect=[here]) as writer:  # a writer that leaves after it: noted, deleted
        writer.push("person", {"name": "Wy"}, id="wy")
        engine.wait(has("start", path="greet[person:wy]"), "greet of wy")
    engine.wait(has("despawn", key="person:wy"), "despawn of wy")
    assert engine.stop() == 0
    assert engine.stderr().count("is gone") == 1 and "its 1 key was deleted" in engine.stderr()
    assert not has("despawn", key="person:sh")(engine.events())

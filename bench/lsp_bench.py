"""Benchmark of ``playc lsp``: diagnostics latency after an edit, measured at the client.

What it measures
----------------
A real server process (``playc lsp`` next to ``sys.executable``, else ``python -m
playful.cli.playc lsp``) is driven over stdio by a small JSON-RPC client in this
file. It opens the 500-line script of ``bench/check_bench.py`` (on the ``nao``
vocabulary: chases, strikers, patrols, definition parameters, comments), waits
for its first diagnostics, then edits it ``--edits`` times (default 100), as an
editor does on a keystroke: an incremental ``didChange`` (the changed range in
UTF-16 units) of one small edit (a config number changed or a comment added, a
different one each time). The latency of an edit is the time from writing the
``didChange`` to reading the ``publishDiagnostics`` of that version, both taken
at the client with ``time.perf_counter`` (a reader thread stamps each message as
it arrives).

Rows:

* ``edit, then wait``: one edit, wait for its diagnostics, the next edit: the
  latency a user sees after a keystroke. Target: median <= 50 ms.
* ``typing burst``: ``--burst`` edits (default 8) written 15 ms apart, like fast
  typing; the latency is from the *last* edit of a burst to the diagnostics of
  its version (the server coalesces edits that arrive while it checks; stale
  results are not published). For information.
* ``check_file (in-process)``: the checker alone on the same edits, warm, for
  comparison: what the server adds is the rest.

How to run
----------
::

    .venv/bin/python bench/lsp_bench.py
    .venv/bin/python bench/lsp_bench.py --edits 300 --json lsp_bench.json

The exit code is 0 even when the target is missed (the verdict says so); it is
non-zero only when the benchmark itself cannot run.
"""

from __future__ import annotations

import argparse
import json
import os
import queue
import shutil
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from check_bench import NaoScriptGenerator, edited_text  # noqa: E402

TARGET_MS = 50.0


class Client:
    """A minimal LSP client over a subprocess's stdio; every message read is time-stamped."""

    def __init__(self, command: list[str], cwd: Path) -> None:
        self.proc = subprocess.Popen(command, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                     stderr=subprocess.DEVNULL, cwd=cwd)
        self.messages: queue.Queue = queue.Queue()
        self.next_id = 0
        self.reader = threading.Thread(target=self._read, daemon=True)
        self.reader.start()

    def _read(self) -> None:
        stream = self.proc.stdout
        while True:
            length = None
            while True:
                line = stream.readline()
                if not line:
                    self.messages.put((time.perf_counter(), None))
                    return
                if line in (b"\r\n", b"\n"):
                    break
                name, _, value = line.decode("ascii").partition(":")
                if name.strip().lower() == "content-length":
                    length = int(value.strip())
            body = stream.read(length or 0)
            self.messages.put((time.perf_counter(), json.loads(body)))

    def send(self, message: dict) -> float:
        data = json.dumps(message).encode("utf-8")
        t = time.perf_counter()
        self.proc.stdin.write(b"Content-Length: %d\r\n\r\n%s" % (len(data), data))
        self.proc.stdin.flush()
        return t

    def notify(self, method: str, params: dict) -> float:
        return self.send({"jsonrpc": "2.0", "method": method, "params": params})

    def request(self, method: str, params: dict | None) -> dict:
        self.next_id += 1
        self.send({"jsonrpc": "2.0", "id": self.next_id, "method": method, "params": params})
        while True:
            _, message = self.wait()
            if message.get("id") == self.next_id and "method" not in message:
                return message

    def wait(self, timeout: float = 30.0):
        stamp, message = self.messages.get(timeout=timeout)
        if message is None:
            raise RuntimeError("the server closed its output")
        return stamp, message

    def diagnostics(self, uri: str, version: int, timeout: float = 30.0) -> tuple[float, list]:
        """Wait for the publishDiagnostics of ``uri`` at ``version``: (arrival time, diagnostics)."""
        deadline = time.perf_counter() + timeout
        while True:
            stamp, message = self.wait(max(0.1, deadline - time.perf_counter()))
            if message.get("method") == "textDocument/publishDiagnostics":
                params = message["params"]
                if params["uri"] == uri and params.get("version") == version:
                    return stamp, params["diagnostics"]

    def close(self) -> None:
        try:
            self.request("shutdown", None)
            self.notify("exit", {})
            self.proc.wait(timeout=10)
        except Exception:  # noqa: BLE001
            self.proc.kill()


def server_command() -> list[str]:
    playc = Path(sys.executable).with_name("playc")
    if playc.exists():
        return [str(playc), "lsp"]
    return [sys.executable, "-m", "playful.cli.playc", "lsp"]


def utf16_position(text: str, offset: int) -> dict:
    line = text.count("\n", 0, offset)
    start = text.rfind("\n", 0, offset) + 1
    return {"line": line, "character": len(text[start:offset].encode("utf-16-le")) // 2}


def incremental_change(old: str, new: str) -> dict:
    """The one-range change turning ``old`` into ``new`` (common prefix and suffix kept)."""
    start = 0
    limit = min(len(old), len(new))
    while start < limit and old[start] == new[start]:
        start += 1
    end_old, end_new = len(old), len(new)
    while end_old > start and end_new > start and old[end_old - 1] == new[end_new - 1]:
        end_old -= 1
        end_new -= 1
    return {"range": {"start": utf16_position(old, start), "end": utf16_position(old, end_old)},
            "text": new[start:end_new]}


def summary(samples: list[float]) -> dict:
    ordered = sorted(samples)
    return {"n": len(samples), "median_ms": statistics.median(samples) * 1000,
            "p90_ms": ordered[int(0.9 * (len(ordered) - 1))] * 1000,
            "min_ms": ordered[0] * 1000, "max_ms": ordered[-1] * 1000}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    parser.add_argument("--edits", type=int, default=100, help="edits for the main row [100]")
    parser.add_argument("--bursts", type=int, default=15, help="typing bursts [15]")
    parser.add_argument("--burst", type=int, default=8, help="edits per burst [8]")
    parser.add_argument("--json", type=Path, default=None, help="also write the results as JSON")
    args = parser.parse_args(argv)

    folder = Path(tempfile.mkdtemp(prefix="playful-lsp-bench-"))
    try:
        return run(args, folder)
    finally:
        shutil.rmtree(folder, ignore_errors=True)


def run(args, folder: Path) -> int:
    path = folder / "bench_nao.play"
    text = NaoScriptGenerator().script()
    path.write_text(text, "utf-8")
    uri = path.as_uri()
    lines = text.count("\n")

    client = Client(server_command(), folder)
    t0 = time.perf_counter()
    client.request("initialize", {"processId": os.getpid(), "rootUri": folder.as_uri(),
                                  "capabilities": {}})
    client.notify("initialized", {})
    sent = client.notify("textDocument/didOpen", {"textDocument": {
        "uri": uri, "languageId": "playful", "version": 1, "text": text}})
    arrived, diagnostics = client.diagnostics(uri, 1, timeout=120)
    errors = [d for d in diagnostics if d.get("severity") == 1]
    if errors:
        print(f"lsp_bench: the generated script has errors: {errors[:3]}", file=sys.stderr)
        client.close()
        return 2
    first = arrived - sent
    started = arrived - t0

    # one edit, then wait for its diagnostics
    version, current = 1, text
    latencies = []
    for i in range(args.edits):
        new = edited_text(text, i)
        version += 1
        sent = client.notify("textDocument/didChange", {
            "textDocument": {"uri": uri, "version": version},
            "contentChanges": [incremental_change(current, new)]})
        arrived, diagnostics = client.diagnostics(uri, version)
        if any(d.get("severity") == 1 for d in diagnostics):
            print(f"lsp_bench: edit {i} made errors: {diagnostics[:2]}", file=sys.stderr)
            client.close()
            return 2
        latencies.append(arrived - sent)
        current = new

    # typing bursts: edits 15 ms apart; the latency of the last one
    bursts = []
    k = args.edits
    for _ in range(args.bursts):
        for j in range(args.burst):
            new = edited_text(text, k)
            k += 1
            version += 1
            sent = client.notify("textDocument/didChange", {
                "textDocument": {"uri": uri, "version": version},
                "contentChanges": [incremental_change(current, new)]})
            current = new
            if j < args.burst - 1:
                time.sleep(0.015)
        arrived, _ = client.diagnostics(uri, version)
        bursts.append(arrived - sent)
        time.sleep(0.1)
    client.close()

    # the checker alone, in this process, on the same kind of edits (warm)
    from playful.check import check_file

    check_file(path, display=str(path), text=text)
    checks = []
    for i in range(args.edits):
        new = edited_text(text, i)
        t = time.perf_counter()
        check_file(path, display=str(path), text=new)
        checks.append(time.perf_counter() - t)

    rows = [
        ("edit, then wait (didChange -> publishDiagnostics)", summary(latencies), TARGET_MS),
        (f"typing burst ({args.burst} edits 15 ms apart; last edit ->)", summary(bursts), None),
        ("check_file in-process (the checker alone)", summary(checks), None),
    ]
    print(f"playc lsp on a {lines}-line script (nao vocabulary); server ready and first "
          f"diagnostics {started * 1000:.0f} ms after start (didOpen -> diagnostics {first * 1000:.0f} ms)\n")
    header = f"{'case':<58} {'n':>4} {'median':>8} {'p90':>8} {'max':>8} {'target':>8}  verdict"
    print(header)
    print("-" * len(header))
    results = {"lines": lines, "startup_ms": started * 1000, "open_ms": first * 1000, "rows": []}
    for name, s, target in rows:
        verdict = "" if target is None else ("ok" if s["median_ms"] <= target else "MISSED")
        target_text = f"{target:.0f} ms" if target is not None else "-"
        print(f"{name:<58} {s['n']:>4} {s['median_ms']:>6.1f}ms {s['p90_ms']:>6.1f}ms "
              f"{s['max_ms']:>6.1f}ms {target_text:>8}  {verdict}")
        results["rows"].append({"case": name, **s, "target_ms": target, "verdict": verdict})
    if args.json is not None:
        args.json.write_text(json.dumps(results, indent=2) + "\n", "utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())

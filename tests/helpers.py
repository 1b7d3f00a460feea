"""Shared test helpers: parsing, tree outlines, running the CLIs in-process."""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import urllib.error
import urllib.request
from pathlib import Path

from playful.syntax import ast, dump, parse_text

PLAYFUL = [sys.executable, "-m", "playful.cli.playful"]


def fetch(url: str) -> tuple[int, bytes]:
    """(status, body) of a GET of ``url`` (an HTTP error's too)."""
    try:
        with urllib.request.urlopen(url, timeout=10) as response:
            return response.status, response.read()
    except urllib.error.HTTPError as exc:
        return exc.code, exc.read()


def serve(args: list[str], cwd: Path):
    """(the process, the page's address) of ``playful ARGS`` serving a page (``--web 0``, ``view``)."""
    process = subprocess.Popen(PLAYFUL + args, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                               env={**os.environ, "PYTHONUNBUFFERED": "1"})
    url = process.stdout.readline().strip()
    assert url.startswith("http://127.0.0.1:"), (url, process.stderr.read() if process.poll() is not None else "")
    return process, url


def end(process) -> int:
    """Stop a process :func:`serve` started (SIGTERM, then killed after 20 s): its exit code."""
    process.send_signal(signal.SIGTERM)
    try:
        return process.wait(20)
    finally:
        if process.poll() is None:
            process.kill()

DATA = Path(__file__).parent / "data"
PAPER = DATA / "paper"


def parse_ok(text: str, path: str = "t.play") -> ast.Module:
    module, diagnostics = parse_text(text, path)
    assert diagnostics == [], [d.message for d in diagnostics]
    return module


def outline(module: ast.Module) -> str:
    """The behavior tree as one would draw it: definitions expanded under their uses."""
    definitions = {d.name.text: d for d in module.definitions}
    roots = module.statements or (definitions["program"].body if "program" in definitions else ())
    lines: list[str] = []

    def visit(statement: ast.Statement, depth: int, seen: tuple[str, ...]) -> None:
        lines.append("  " * depth + dump.statement(statement))
        name = statement.node.text
        if name in definitions and name not in seen:
            for child in definitions[name].body:
                visit(child, depth + 1, seen + (name,))

    for statement in roots:
        visit(statement, 0, ())
    return "\n".join(lines) + "\n"


def golden(path: Path, text: str) -> None:
    """Compare with a golden file; ``PLAYFUL_UPDATE_GOLDEN=1`` rewrites it instead."""
    if os.environ.get("PLAYFUL_UPDATE_GOLDEN"):
        path.write_text(text, "utf-8")
    assert path.exists(), f"missing golden {path}; run with PLAYFUL_UPDATE_GOLDEN=1"
    assert text == path.read_text("utf-8")


def free_endpoint() -> str:
    """A zenoh endpoint on a free TCP port of 127.0.0.1 (``tcp/127.0.0.1:PORT``)."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return f"tcp/127.0.0.1:{s.getsockname()[1]}"


def script_with_vocab(folder: Path, text: str, vocab: str = "memo.py") -> Path:
    """``s.play`` holding ``text`` in ``folder``, beside a copy of ``tests/data/vocab/VOCAB``."""
    import shutil

    shutil.copy(DATA / "vocab" / vocab, folder / vocab)
    path = folder / "s.play"
    path.write_text(text)
    return path


def stop_process(proc, within: float = 30.0) -> int:
    """Ask ``proc`` (a :class:`subprocess.Popen`) to end with SIGTERM; its exit code. It is
    killed when it has not ended within ``within`` seconds (or the wait is interrupted)."""
    if proc.poll() is None:
        proc.terminate()
    try:
        return proc.wait(timeout=within)
    finally:
        kill_process(proc)


def kill_process(proc) -> None:
    """Kill ``proc`` if it still runs, and reap it."""
    if proc.poll() is None:
        proc.kill()
        proc.wait()


def every_leaf_stopped(events: list[dict]) -> bool:
    """A trace's ``events`` started leaves and every leaf that started was stopped."""
    running: set[str] = set()
    for e in events:
        if e["ev"] == "start":
            running.add(e["path"])
        elif e["ev"] == "stop":
            running.discard(e["path"])
    return not running and any(e["ev"] == "start" for e in events)

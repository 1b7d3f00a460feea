"""``playful run``: from a request to an exit code (kept out of the click layer)."""

from __future__ import annotations

import sys
from dataclasses import dataclass, field
from pathlib import Path

from .common import EXIT_FAILED, EXIT_FAULT_STOP, EXIT_OK, EXIT_USAGE

SIMS = ("nao",)


@dataclass
class RunRequest:
    file: Path
    display: str
    imports: tuple[str, ...] = ()
    sim: str | None = None
    fast: bool = False
    duration: float | None = None
    frequency: float = 50.0
    trace_path: str | None = None
    seed: int = 0
    sim_options: dict[str, str] = field(default_factory=dict)
    record: str | None = None
    viewer: bool = False
    monitor: bool = False
    on_fault: str = "isolate"
    diagnostics_format: str = "text"
    color: bool = False


def _fail(message: str, code: int) -> int:
    print(f"playful: {message}", file=sys.stderr)
    return code


def _show_diagnostics(loaded, request: RunRequest) -> None:
    from playful.diagnostics.render import render

    if loaded.diagnostics:
        sys.stderr.write(render(loaded.diagnostics, loaded.result.sources, request.diagnostics_format,
                                color=request.color))


def execute(request: RunRequest) -> int:
    from playful.engine import BindError, Engine, RunOptions
    from playful.engine.bind import bind
    from playful.runner import LoadError, load

    try:
        loaded = load(request.file, request.display, request.imports)
    except LoadError as exc:
        return _fail(str(exc), EXIT_USAGE if exc.usage else EXIT_FAILED)
    _show_diagnostics(loaded, request)
    if loaded.ir is None:
        return _fail(f"{request.display} has errors; nothing was run", EXIT_FAILED)
    if request.sim is not None and request.sim not in SIMS:
        return _fail(f"unknown simulation {request.sim!r}; available: {', '.join(SIMS)}", EXIT_USAGE)
    try:
        bindings = bind(loaded.ir)
    except BindError as exc:
        return _fail(str(exc), EXIT_FAILED)
    needed = bindings.requires_sim() - ({request.sim} if request.sim else set())
    if needed:
        sims = ", ".join(sorted(needed))
        return _fail(f"the vocabulary of {request.display} drives a robot: run it with --sim {sims}",
                     EXIT_FAILED)
    if request.sim is not None:
        return _fail(f"the {request.sim!r} simulation backend is not available in this installation",
                     EXIT_FAILED)
    trace_file = None
    try:
        if request.trace_path:
            try:
                trace_file = open(request.trace_path, "w", encoding="utf-8")
            except OSError as exc:
                return _fail(f"cannot write {request.trace_path}: {exc.strerror or exc}", EXIT_USAGE)
        options = RunOptions(frequency=request.frequency, duration=request.duration, fast=request.fast,
                             on_fault=request.on_fault, trace=trace_file,
                             metadata={"seed": request.seed, "fast": request.fast})
        engine = Engine(loaded.ir, options, bindings=bindings)
        if request.monitor:
            from playful.engine.monitor import attach_monitor

            with attach_monitor(engine):
                reason = engine.run()
        else:
            reason = engine.run()
    finally:
        if trace_file is not None:
            trace_file.close()
    if reason == "fault":
        return _fail("a fault ended the run (--on-fault stop)", EXIT_FAULT_STOP)
    if reason == "interrupt":
        print("playful: interrupted; every leaf was stopped", file=sys.stderr)
    return EXIT_OK

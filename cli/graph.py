"""``playful graph``: from a request to files written and an exit code."""

from __future__ import annotations

import sys
from dataclasses import dataclass
from pathlib import Path

from .common import EXIT_FAILED, EXIT_OK, EXIT_USAGE


@dataclass
class GraphRequest:
    file: Path | None  # None: the trace's own script
    display: str | None
    imports: tuple[str, ...]
    output: Path | None
    trace: Path | None
    times: tuple[float, ...]
    frames: Path | None
    every: float
    frame_format: str
    rankdir: str
    diagnostics_format: str
    color: bool


def _fail(message: str, code: int) -> int:
    print(f"playful: {message}", file=sys.stderr)
    return code


def _targets(request: GraphRequest) -> list[tuple[float | None, Path]]:
    """(snapshot time or None for the static tree, output path) for every file to write."""
    output = request.output or request.file.with_suffix(".svg")
    if len(request.times) == 1:
        return [(request.times[0], output)]
    if request.times:
        return [(t, output.with_name(f"{output.stem}_t{t:g}{output.suffix}")) for t in request.times]
    return [(None, output)]


def _complete_from_trace(request: GraphRequest) -> int | None:
    """Take what the request leaves out from the trace's ``run`` event: the script (when no FILE
    is given) and the vocabularies the run's script saw; an exit code when that cannot be done."""
    from playful.traces.lines import TraceError
    from playful.traces.origin import first_run_event, imports_of, no_script_reason, script_of

    try:
        run = first_run_event(request.trace)
    except OSError as exc:
        return _fail(f"cannot read {request.trace}: {exc.strerror or exc}", EXIT_USAGE)
    except TraceError as exc:
        return _fail(str(exc), EXIT_FAILED)
    if request.file is None:
        found = script_of(run, request.trace)
        if found is None:
            return _fail(no_script_reason(run, request.trace) + "; give it: playful graph FILE --trace ...",
                         EXIT_FAILED)
        request.file, request.display = found, str(found)
    if request.file.suffix != ".json":
        request.imports = imports_of(run, request.imports)
    return None


def draw(request: GraphRequest) -> int:
    from playful.graph import RenderError, TraceError, build_graph, read_trace, snapshot_at, to_dot, write
    from playful.graph.dot import choose_rankdir
    from playful.graph.snapshot import check_trace, snapshot_times
    from playful.pipeline import LoadError, load

    if (request.times or request.frames) and request.trace is None:
        return _fail("--at and --frames need --trace T.jsonl (from `playful run --trace`)", EXIT_USAGE)
    if request.trace is not None:
        problem = _complete_from_trace(request)
        if problem is not None:
            return problem
    elif request.file is None:
        return _fail("give the script to draw: playful graph FILE (or --trace T.jsonl, whose script is "
                     "drawn)", EXIT_USAGE)
    try:
        loaded = load(request.file, request.display, request.imports)
    except LoadError as exc:
        return _fail(str(exc), EXIT_USAGE if exc.usage else EXIT_FAILED)
    if loaded.ir is None:
        from playful.diagnostics.render import render

        sys.stderr.write(render(loaded.diagnostics, loaded.sources, request.diagnostics_format,
                                color=request.color))
        return _fail(f"{request.display} has errors; no graph was drawn", EXIT_FAILED)
    try:
        events = read_trace(request.trace) if request.trace else []
        if request.trace:
            check_trace(events, loaded.ir, str(request.trace), request.times)
        jobs = _targets(request)
        if request.frames is not None:
            jobs = [(t, request.frames / f"frame_{i:04d}.{request.frame_format}")
                    for i, t in enumerate(snapshot_times(events, request.every))]
        static = build_graph(loaded.ir)
        # Snapshots keep the static tree's direction, so a sequence does not flip as instances come and go.
        rankdir = choose_rankdir(static) if request.rankdir == "auto" else request.rankdir
        for t, path in jobs:
            graph = static if t is None else build_graph(loaded.ir, snapshot_at(events, t))
            write(to_dot(graph, rankdir=rankdir), path)
    except TraceError as exc:
        return _fail(str(exc), EXIT_FAILED)
    except RenderError as exc:
        return _fail(str(exc), EXIT_USAGE if exc.usage else EXIT_FAILED)
    except OSError as exc:
        return _fail(f"cannot write: {exc.strerror or exc}", EXIT_USAGE)
    written = [str(path) for _, path in jobs]
    print(f"wrote {written[0]}" if len(written) == 1 else f"wrote {len(written)} files to "
          f"{Path(written[0]).parent}", file=sys.stderr)
    return EXIT_OK

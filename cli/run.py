"""``playful run``: from a request to an exit code (kept out of the click layer)."""

from __future__ import annotations

import sys
from dataclasses import dataclass, field
from pathlib import Path

from .common import EXIT_FAILED, EXIT_FAULT_STOP, EXIT_OK, EXIT_USAGE
from .stopping import Signalled, StopOnSignal

SIMS = ("apollo", "nao", "none")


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
    coverage_path: str | None = None
    watch: bool = False
    trace_values: bool = False
    web: str | None = None              # [HOST:]PORT of a live web view
    commands_path: str | None = None    # a trace whose commands are re-applied
    memory: dict = field(default_factory=dict)  # the memory options (cli/memory.py), over [tool.playful]


def _fail(message: str, code: int) -> int:
    print(f"playful: {message}", file=sys.stderr)
    return code


def execute(request: RunRequest) -> int:
    """Check warnings and run-time diagnostics go to stderr in ``diagnostics_format``: a line
    format (text, github) as each comes, a document (json, sarif) once, when the run ends."""
    from playful.diagnostics.render.stream import DiagnosticStream

    diagnostics = DiagnosticStream(request.diagnostics_format, sys.stderr, color=request.color,
                                   tool="playful")
    try:
        with StopOnSignal() as signals:
            return _execute(request, diagnostics, signals)
    except Signalled as exc:  # before the run began: nothing to stop
        print("playful: interrupted", file=sys.stderr)
        return exc.exit_code
    finally:
        diagnostics.close()


def _unknown_sim(name: str) -> str:
    from playful.suggest import closest

    suggestion = closest(name, SIMS)
    maybe = f"did you mean {suggestion!r}? " if suggestion else ""
    return f"unknown simulation {name!r}; {maybe}available: {', '.join(SIMS)}"


def _execute(request: RunRequest, diagnostics, signals: StopOnSignal) -> int:
    from playful.engine import BindError
    from playful.engine.bind import bind
    from playful.pipeline import LoadError, load

    imports = _imports(request)
    memory = _memory_settings(request)
    if isinstance(memory, int):
        return memory
    try:
        loaded = load(request.file, request.display, imports)
    except LoadError as exc:
        return _fail(str(exc), EXIT_USAGE if exc.usage else EXIT_FAILED)
    diagnostics.extend(loaded.diagnostics, loaded.sources)
    if loaded.ir is None:
        return _fail(f"{request.display} has errors; nothing was run", EXIT_FAILED)
    if request.sim is not None and request.sim not in SIMS + ("null",):
        return _fail(_unknown_sim(request.sim), EXIT_USAGE)
    try:
        bindings = bind(loaded.ir)
    except BindError as exc:
        return _fail(str(exc), EXIT_FAILED)
    sim = request.sim if request.sim not in ("none", "null") else None
    needed = bindings.requires_sim() - ({sim} if sim else set())
    if needed:
        sims = ", ".join(sorted(needed))
        return _fail(f"the vocabulary of {request.display} drives a robot: run it with --sim {sims}",
                     EXIT_FAILED)
    if sim is None and (request.record or request.viewer or request.sim_options):
        what = "--record" if request.record else "--viewer" if request.viewer else "--sim-option"
        return _fail(f"{what} needs a simulation: add --sim nao or --sim apollo", EXIT_FAILED)
    if request.record:
        from playful.sim.recording import suffix_problem

        problem = suffix_problem(request.record)
        if problem is not None:
            return _fail(problem, EXIT_USAGE)
    if request.coverage_path:
        from playful.output import OutputError, output_target

        try:
            output_target(Path(request.coverage_path))
        except OutputError as exc:
            return _fail(f"cannot write {request.coverage_path}: {exc}", EXIT_USAGE)
    if sim is None:
        return _run(request, loaded, bindings, diagnostics, signals, None, memory=memory)
    return _run_sim(request, loaded, bindings, diagnostics, signals, sim, memory)


def _memory_settings(request: RunRequest):
    """The run's shared memory settings (None for the local memory), or the exit code of a bad
    option or ``[tool.playful]`` key."""
    from playful.remote.session import RemoteError
    from playful.remote.settings import resolve

    try:
        settings = resolve(request.file.parent, request.memory)
    except RemoteError as exc:
        return _fail(str(exc), EXIT_USAGE if exc.usage else EXIT_FAILED)
    return settings if settings.shared else None


def _imports(request: RunRequest) -> tuple[str, ...]:
    """The vocabularies a .play script sees (--sim none: no robot, and no vocabulary of that name)."""
    if request.sim in ("none", "null"):
        return tuple(i for i in request.imports if i != request.sim)
    return request.imports


def _run(request: RunRequest, loaded, bindings, diagnostics, signals: StopOnSignal, robot, session=None,
         summary=None, memory=None) -> int:
    from playful.engine import Engine, RunOptions
    from playful.engine.trace import TraceFile

    trace_file = None
    reason = "duration"
    coverage = None
    watcher = None
    engine = None
    web = None
    if request.web is not None or request.commands_path:
        from .web import LiveWeb, WebSetupError

        try:
            web = LiveWeb(request)
        except WebSetupError as exc:
            if session is not None:
                session.close_unused()
            return _fail(str(exc), exc.code)
    zenoh_session, shared = None, []
    try:
        if request.trace_path:
            try:
                Path(request.trace_path).parent.mkdir(parents=True, exist_ok=True)
                trace_file = TraceFile(request.trace_path)
            except OSError as exc:
                if session is not None:
                    session.close_unused()
                return _fail(f"cannot write {request.trace_path}: {exc.strerror or exc}", EXIT_USAGE)
        metadata = {"script": request.display, "seed": request.seed, "fast": request.fast}
        if request.sim is not None:
            metadata.update(sim=request.sim, sim_options=dict(sorted(request.sim_options.items())))
        if memory is not None:
            metadata.update(memory="zenoh", system=memory.system)
        options = RunOptions(frequency=request.frequency, duration=request.duration, fast=request.fast,
                             on_fault=request.on_fault, trace=trace_file, report=diagnostics,
                             metadata=metadata, trace_values=request.trace_values,
                             observers=web.observers if web is not None else ())
        if memory is not None:
            from playful.remote import RemoteError
            from playful.remote.settings import open_shared

            try:
                zenoh_session, options.memory, shared = open_shared(memory)
            except RemoteError as exc:
                if session is not None:
                    session.close_unused()
                return _fail(str(exc), EXIT_USAGE if exc.usage else EXIT_FAILED)
        engine = Engine(loaded.ir, options, bindings=bindings, robot=robot)
        coverage = _coverage(request, engine)
        if request.watch:
            from .watching import start_watch

            watcher = start_watch(engine, request, _imports(request), diagnostics)
        if web is not None:
            try:
                web.attach(engine, loaded, session.backend if session is not None else None)
            except WebSetupError as exc:
                web = None
                return _fail(str(exc), exc.code)
        diagnostics.include_later(lambda: engine.sources)
        if session is not None:
            if summary is not None:
                summary.listen(engine.trace)
            session.attach(engine)
        signals.attach(engine)
        if request.monitor:
            from playful.engine.monitor import attach_monitor

            with attach_monitor(engine):
                reason = engine.run()
        else:
            reason = engine.run()
    finally:
        if watcher is not None:
            watcher.stop()
        if session is not None:
            session.finish(engine)
        if trace_file is not None:
            trace_file.close()
        if zenoh_session is not None:
            from .memory import CLOSE_SECONDS, close_within

            close_within(lambda: _close_memory(zenoh_session, shared), CLOSE_SECONDS)
    if shared:
        print(f"playful: {shared[0].replica.stats.text(memory.system)}", file=sys.stderr)
    code = _outcome(request, engine, reason, session, summary, coverage)
    if web is not None:
        web.finish(signals, reason)
    return code


def _outcome(request: RunRequest, engine, reason: str, session, summary, coverage) -> int:
    """What the run reports when it ends, and its exit code."""
    trace_error = engine.trace.error if engine is not None else None
    if session is not None and summary is not None and engine is not None:
        print(summary.text(sim=request.sim, seed=request.seed, engine_seconds=engine.clock.now,
                           wall_seconds=session.wall_seconds, outputs=session.outputs(request, trace_error is None)),
              file=sys.stderr)
    if trace_error is not None:
        return _fail(f"cannot write {request.trace_path}: {trace_error.strerror or trace_error}", EXIT_FAILED)
    if coverage is not None:
        from playful.output import OutputError

        try:
            coverage.write(Path(request.coverage_path))
        except OutputError as exc:
            return _fail(f"cannot write {request.coverage_path}: {exc}", EXIT_FAILED)
    if reason == "fault":
        return _fail("a fault ended the run (--on-fault stop)", EXIT_FAULT_STOP)
    if reason == "interrupt":
        print("playful: interrupted; every leaf was stopped" +
              ("; the robot is in its safe posture" if session is not None else ""), file=sys.stderr)
    return EXIT_OK


def _coverage(request: RunRequest, engine):
    """``--coverage``: a collector counting the engine's ticks (None without the option)."""
    if not request.coverage_path:
        return None
    from playful.coverage import Coverage

    coverage = Coverage()
    coverage.attach(engine)
    return coverage


class _CliSession:
    """The sim side of one ``playful run --sim``: backend, recorder, viewer, progress bar."""

    def __init__(self, request: RunRequest, backend, recorder, viewer) -> None:
        self.request = request
        self.backend = backend
        self.recorder = recorder
        self.viewer = viewer
        self.session = None

    def attach(self, engine) -> None:
        from playful.sim.session import Progress, SimSession, wants_progress

        progress = None
        if not self.request.monitor and not self.viewer and wants_progress(self.request.duration, self.request.fast):
            progress = Progress(self.request.duration)
        self.session = SimSession(engine, self.backend, recorder=self.recorder, viewer=self.viewer,
                                  progress=progress)

    def finish(self, engine) -> None:
        if self.session is not None:
            self.backend.set_event_sink(None)  # the trace is closed: the safe posture is not traced
            self.session.finish()
        else:
            self.close_unused()

    def close_unused(self) -> None:
        for thing in (self.recorder, self.viewer, self.backend):
            if thing is not None:
                thing.close()

    @property
    def wall_seconds(self) -> float:
        return self.session.wall_seconds if self.session is not None else 0.0

    def outputs(self, request: RunRequest, trace_written: bool = True) -> list[str]:
        out = []
        if request.trace_path and trace_written:
            out.append(request.trace_path)
        if self.recorder is not None and not self.recorder.failed:
            out.append(f"{self.recorder.path} ({self.recorder.seconds:.1f} s of video)")
        return out


def _close_memory(zenoh_session, shared: list) -> None:
    """Leave the shared memory (the others see this writer go)."""
    for made in shared:
        made.close()
    zenoh_session.close()


def _run_sim(request: RunRequest, loaded, bindings, diagnostics, signals: StopOnSignal, name: str,
             memory=None) -> int:
    from playful.sim import SimError, configure_gl, create
    from playful.sim.summary import RunSummary

    viewer_wanted = request.viewer
    if viewer_wanted:
        from playful.sim.viewer import display_problem

        problem = display_problem()
        if problem is not None:
            print(f"playful: --viewer: {problem}; running headless "
                  "(--record run.mp4 writes a video instead)", file=sys.stderr)
            viewer_wanted = False
        else:
            configure_gl(window=True)
    try:
        backend = create(name, seed=request.seed, options=request.sim_options)
    except SimError as exc:
        return _fail(str(exc), EXIT_FAILED)
    recorder = viewer = None
    try:
        backend.check_period(request.frequency)
        if request.record:
            from playful.sim.recording import Recorder

            settings = backend.settings
            try:
                Path(request.record).parent.mkdir(parents=True, exist_ok=True)
                recorder = Recorder(request.record, settings.get("record_size", (640, 480)),
                                    settings.get("record_fps", 25.0))
            except OSError as exc:
                backend.close()
                return _fail(f"cannot write {request.record}: {exc.strerror or exc}", EXIT_USAGE)
            if backend.frame(recorder.width, recorder.height) is None:
                print(f"playful: the {name!r} simulation draws no pictures; nothing recorded", file=sys.stderr)
                recorder.close()
                recorder = None
        if viewer_wanted:
            target = backend.viewer_target()
            if target is not None:
                from playful.sim.viewer import Viewer

                viewer = Viewer(*target)
    except SimError as exc:
        _CliSession(request, backend, recorder, viewer).close_unused()
        return _fail(str(exc), EXIT_FAILED)
    session = _CliSession(request, backend, recorder, viewer)
    return _run(request, loaded, bindings, diagnostics, signals, backend.robot, session=session,
                summary=RunSummary(backend.summary_hints()), memory=memory)

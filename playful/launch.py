"""``playful run``: a request (what the command line asked) turned into one assembled
:class:`~playful.assembly.Run` with its outputs — the trace file, the run summary, coverage,
the web view, ``--watch``, the shared memory, the video and the viewer — and, when it ends,
into an exit code.

The command line (``playful.cli.run``) parses options into a :class:`RunRequest`, calls
:func:`launch` and :meth:`Launched.execute`, and prints. This module never prints: what it
has to say goes to ``say(message)``, diagnostics to the caller's diagnostic stream.
"""

from __future__ import annotations

import gc
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

EXIT_OK, EXIT_FAILED, EXIT_USAGE, EXIT_FAULT_STOP = 0, 1, 2, 3
#: Why a run ended when its robot stopped answering (a bridge to hardware asks
#: ``Engine.request_stop(ROBOT_LOST)``, and says why in its ``lost`` attribute): exit 1.
ROBOT_LOST = "robot-lost"


@dataclass
class RunRequest:
    """What ``playful run`` was asked (docs/cli.md)."""

    file: Path
    display: str
    imports: tuple[str, ...] = ()
    robot: str | None = None            # --robot / --sim: NAME, MODULE:ATTR or FILE.py:ATTR
    robot_flag: str = "--robot"         # how the command line named it (the summary says it back)
    robot_options: dict[str, str] = field(default_factory=dict)
    fast: bool = False
    duration: float | None = None
    frequency: float = 50.0
    trace_path: str | None = None
    seed: int = 0
    record: str | None = None
    viewer: bool = False
    monitor: bool = False
    on_fault: str = "isolate"
    coverage_path: str | None = None
    watch: bool = False
    trace_values: bool = False
    web: str | None = None              # [HOST:]PORT of a live web view
    commands_path: str | None = None    # a trace whose commands are re-applied
    breaks: tuple = ()                  # --break: playful.engine.breaks.Breakpoint, checked
    memory: dict = field(default_factory=dict)  # the memory options, over [tool.playful]
    ros: dict | None = None             # --ros and the --ros-* options (None: not a ROS node)


class LaunchError(Exception):
    """A run that cannot start: the message, and the exit code."""

    def __init__(self, message: str, code: int = EXIT_FAILED) -> None:
        super().__init__(message)
        self.code = code


Say = Callable[[str], None]


def launch(request: RunRequest, diagnostics, say: Say) -> "Launched":
    """Check the request, load the program and make its robot and outputs: a run ready to
    :meth:`Launched.execute`. ``diagnostics`` (a
    :class:`~playful.diagnostics.render.stream.DiagnosticStream`) gets the check's and the
    run's diagnostics. A :class:`LaunchError` when it cannot start; nothing is left open then."""
    plan = _Plan(request, diagnostics, say)
    try:
        return plan.launch()
    except BaseException:
        plan.close_unused()
        raise


class _Plan:
    """The steps of :func:`launch`, with what they made so far (closed if a later step fails)."""

    def __init__(self, request: RunRequest, diagnostics, say: Say) -> None:
        self.request = request
        self.diagnostics = diagnostics
        self.reported: set = set()  # each diagnostic is said once per command, reloads included
        self.say = say
        self.opened: list[Callable[[], None]] = []  # closers of what was made, newest last

    def close_unused(self) -> None:
        for close in reversed(self.opened):
            close()
        self.opened.clear()

    def launch(self) -> "Launched":
        from .assembly import PrepareError, factory_says, needs_robot, prepare
        from .robots import NullBackend

        request = self.request
        memory = self._memory_settings()
        choice, factory = self._robot()
        imports = self._imports(choice, factory)
        try:
            prepared = prepare(request.file, request.display, imports)
        except PrepareError as exc:
            raise LaunchError(str(exc), EXIT_USAGE if exc.usage else EXIT_FAILED) from None
        self.diagnostics.extend(_not_yet_said(prepared.loaded.diagnostics, self.reported),
                                prepared.loaded.sources)
        if not prepared.ok:
            raise LaunchError(f"{request.display} has errors; nothing was run")
        backend = None
        says = factory_says(factory) if factory is not None else None
        problem = needs_robot(prepared.bindings, says, request.display) if says is not None else None
        if problem is None and factory is not None:
            backend = self._make_robot(choice, factory)
            problem = needs_robot(prepared.bindings, backend, request.display)
        elif problem is None:
            problem = needs_robot(prepared.bindings, None, request.display)
        if problem is not None:
            raise LaunchError(problem)
        if backend is not None and isinstance(backend, NullBackend):
            if request.record or request.viewer:
                raise LaunchError(f"{'--record' if request.record else '--viewer'} needs a robot: "
                                  "add --robot nao or --robot apollo")
        elif backend is None and (request.record or request.viewer or choice.options):
            what = "--record" if request.record else "--viewer" if request.viewer else "--robot-option"
            raise LaunchError(f"{what} needs a robot: add --robot nao or --robot apollo")
        self._check_outputs()
        recorder, viewer = self._recorder_and_viewer(backend, choice.spec)
        return self._assemble(prepared, backend, recorder, viewer, memory, imports, choice)

    # -- the steps

    def _memory_settings(self):
        from .remote.session import RemoteError
        from .remote.settings import resolve

        try:
            settings = resolve(self.request.file.parent, self.request.memory, ros=self.request.ros is not None)
        except RemoteError as exc:
            raise LaunchError(str(exc), EXIT_USAGE if exc.usage else EXIT_FAILED) from None
        return settings if settings.shared else None

    def _robot(self):
        """The robot chosen (options over [tool.playful]) and its factory (None: no robot)."""
        from .robots import RobotError, realtime_refusal, resolve, says_realtime
        from .robots.settings import choose

        request = self.request
        try:
            choice = choose(request.file.parent, request.robot, request.robot_options)
            factory = resolve(choice.spec, choice.base) if choice.spec is not None else None
        except RobotError as exc:
            raise LaunchError(str(exc), EXIT_USAGE if exc.usage else EXIT_FAILED) from None
        if factory is not None and request.fast and says_realtime(factory):
            raise LaunchError(realtime_refusal(choice.spec, "--fast"), EXIT_USAGE)
        return choice, factory

    def _imports(self, choice, factory) -> tuple[str, ...]:
        """The vocabularies a .play script sees: -I, and the one the robot implies."""
        from .robots import implied_vocabulary

        imports = tuple(self.request.imports)
        implied = implied_vocabulary(factory) if factory is not None else None
        if implied and implied not in imports:
            imports += (implied,)
        return imports

    def _make_robot(self, choice, factory):
        from .robots import RobotError, make, realtime_refusal

        request = self.request
        if getattr(factory, "vocabulary", None) in ("nao", "apollo") or request.viewer:
            from .sim import configure_gl

            configure_gl(window=request.viewer and self._viewer_possible())
        try:
            backend = make(factory, seed=request.seed, options=choice.options, spec=choice.spec)
        except RobotError as exc:
            raise LaunchError(str(exc), EXIT_USAGE if exc.usage else EXIT_FAILED) from None
        self.opened.append(backend.close)
        if backend.realtime and request.fast:
            raise LaunchError(realtime_refusal(choice.spec, "--fast"), EXIT_USAGE)
        try:
            backend.check_period(request.frequency)
        except RobotError as exc:
            raise LaunchError(str(exc)) from None
        return backend

    def _viewer_possible(self) -> bool:
        from .sim.viewer import display_problem

        problem = display_problem()
        if problem is not None:
            self.say(f"--viewer: {problem}; running headless (--record run.mp4 writes a video instead)")
            self.request.viewer = False
        return problem is None

    def _check_outputs(self) -> None:
        request = self.request
        if request.record:
            from .sim.recording import encoder_problem, output_problem, suffix_problem

            problem = suffix_problem(request.record) or encoder_problem(request.record)
            if problem is not None:
                raise LaunchError(problem, EXIT_USAGE)
            problem = output_problem(request.record)
            if problem is not None:
                raise LaunchError(f"cannot write {request.record}: {problem}", EXIT_USAGE)
        if request.coverage_path:
            from .output import OutputError, output_target

            try:
                output_target(Path(request.coverage_path))
            except OutputError as exc:
                raise LaunchError(f"cannot write {request.coverage_path}: {exc}", EXIT_USAGE) from None

    def _recorder_and_viewer(self, backend, robot_name: str | None):
        """The run's recorder and viewer (each None when not asked for); ``robot_name``: the robot
        as the command line or [tool.playful] named it."""
        request = self.request
        recorder = viewer = None
        if backend is None:
            return None, None
        if request.record:
            from .robots.pictures import PictureError
            from .sim.recording import Recorder, first_frame

            settings = backend.settings
            size = settings.get("record_size", (640, 480))
            try:  # before the file is made: a robot that draws nothing, or wrongly, leaves none
                drawn = first_frame(backend, size)
            except PictureError as exc:  # no OpenGL, a picture larger than the scene renders, a robot's bug
                raise LaunchError(f"--record {request.record}: {exc}") from None
            if drawn is None:
                self.say(f"--record {request.record}: the robot {robot_name!r} "
                         "draws no pictures (its frame() gives none); nothing recorded")
            else:
                try:
                    Path(request.record).parent.mkdir(parents=True, exist_ok=True)
                    recorder = Recorder(request.record, size, settings.get("record_fps", 25.0))
                except OSError as exc:
                    raise LaunchError(f"cannot write {request.record}: {exc.strerror or exc}", EXIT_USAGE) from None
                self.opened.append(recorder.close)
        if request.viewer:
            target = backend.viewer_target()
            if target is not None:
                from .sim.viewer import Viewer

                viewer = Viewer(*target)
                self.opened.append(viewer.close)
        return recorder, viewer

    def _assemble(self, prepared, backend, recorder, viewer, memory, imports, choice) -> "Launched":
        from .assembly import Run
        from .engine import RunOptions
        from .engine.trace import TraceFile
        from .robots import NullBackend, RobotError

        request = self.request
        web = None
        if request.web is not None or request.commands_path:
            from .web.attached import LiveWeb, WebSetupError

            try:
                web = LiveWeb(request.web, request.commands_path, script=request.display, duration=request.duration)
            except WebSetupError as exc:
                raise LaunchError(str(exc), EXIT_USAGE if exc.usage else EXIT_FAILED) from None
        trace_file = None
        if request.trace_path:
            try:
                Path(request.trace_path).parent.mkdir(parents=True, exist_ok=True)
                trace_file = TraceFile(request.trace_path)
            except OSError as exc:
                raise LaunchError(f"cannot write {request.trace_path}: {exc.strerror or exc}", EXIT_USAGE) from None
            self.opened.append(trace_file.close)
        metadata: dict[str, Any] = {"script": request.display, **_cwd_of(request.display),
                                    "seed": request.seed, "fast": request.fast}
        if imports:  # what the script saw besides its own imports: `playful view` sees them too
            metadata["imports"] = list(imports)
        robot_name = choice.spec  # as the command line or [tool.playful] named it
        if robot_name is not None:
            # the run event's names for the robot (a trace of `--sim nao` reads as before)
            metadata.update(sim=robot_name, sim_options=dict(sorted(choice.options.items())))
        if memory is not None:
            metadata.update(memory="zenoh", system=memory.system)
        options = RunOptions(frequency=request.frequency, duration=request.duration, fast=request.fast,
                             on_fault=request.on_fault, trace=trace_file, report=self.diagnostics,
                             metadata=metadata, trace_values=request.trace_values)
        shared = self._open_memory(memory, options)
        ros = self._open_ros(memory, shared, options)
        summary = None
        listeners = ()
        moving = backend is not None and not isinstance(backend, NullBackend)
        if moving:
            from .sim.summary import RunSummary

            summary = RunSummary(backend.summary_hints())
            listeners = (summary,)
        progress = self._progress(moving, viewer)
        try:
            run = Run(prepared, options, robot=backend, listeners=listeners,
                      observers=web.observers if web is not None else (), recorder=recorder, viewer=viewer,
                      progress=progress)
        except RobotError as exc:
            if progress is not None:
                progress.close()
            raise LaunchError(str(exc), EXIT_USAGE if exc.usage else EXIT_FAILED) from None
        self.opened.clear()  # the run owns the robot, recorder and viewer now; finish() closes them
        launched = Launched(request, run, trace_file=trace_file, summary=summary, robot_name=robot_name,
                            recorder=recorder, shared=shared, memory=memory, web=web, say=self.say)
        launched.ros = ros
        engine = run.engine
        launched.coverage = self._coverage(engine)
        self._breakpoints(engine)
        self.diagnostics.include_later(lambda: engine.sources)
        if request.watch:
            launched.watcher = _start_watch(engine, request, imports, self.diagnostics, self.say,
                                            self.reported)
        return launched

    def _breakpoints(self, engine) -> None:
        """``--break``: each set; one that can match no statement of the program is said."""
        from .engine.breaks import matches_nothing, statement_paths

        for point in self.request.breaks:
            engine.breakpoints.add(point)
            if matches_nothing(engine.root.body, point):
                paths = sorted(path for path, _ in statement_paths(engine.root.body))[:6]
                what = "state" if point.on == "enter" else "statement"
                self.say(f"--break {point.text}: {point.pattern!r} matches no {what} of {self.request.display}"
                         f" (its paths are like {', '.join(paths) or 'none'})")

    def _open_memory(self, memory, options):
        if memory is None:
            return None
        from .remote import RemoteError
        from .remote.settings import open_shared

        try:
            zenoh_session, options.memory, shared = open_shared(memory)
        except RemoteError as exc:
            raise LaunchError(str(exc), EXIT_USAGE if exc.usage else EXIT_FAILED) from None
        self.opened.append(lambda: _close_memory(zenoh_session, shared))
        return zenoh_session, shared

    def _open_ros(self, memory, shared, options):
        """The run's ROS node (``--ros``), over the shared memory's session when there is one;
        its memory factory wraps the run's. None without ``--ros``."""
        if self.request.ros is None:
            return None
        from .ros.launching import open_ros

        try:
            link = open_ros(self.request, memory, shared[0] if shared else None)
        except ValueError as exc:  # a RosLaunchError, with its exit code
            raise LaunchError(str(exc), getattr(exc, "code", EXIT_FAILED)) from None
        self.opened.append(link.close)
        options.memory = link.memory_factory(options.memory)
        options.metadata.update(ros=link.node.name, ros_domain=link.settings.domain)
        return link

    def _progress(self, moving: bool, viewer):
        from .sim.session import Progress, wants_progress

        request = self.request
        if moving and not request.monitor and viewer is None and wants_progress(request.duration, request.fast):
            return Progress(request.duration)
        return None

    def _coverage(self, engine):
        if not self.request.coverage_path:
            return None
        from .coverage import Coverage

        coverage = Coverage()
        coverage.attach(engine)
        return coverage


class Launched:
    """A run ready to go, with its outputs. :meth:`execute` runs it and returns the exit code;
    ``engine`` is there before (a signal handler stops it)."""

    def __init__(self, request: RunRequest, run, *, trace_file, summary, robot_name, recorder, shared, memory,
                 web, say: Say) -> None:
        self.request = request
        self.run = run
        self.trace_file = trace_file
        self.summary = summary
        self.robot_name = robot_name
        self.recorder = recorder
        self.shared = shared
        self.memory = memory
        self.web = web
        self.say = say
        self.coverage = None
        self.watcher = None
        self.ros = None
        self.reason: str | None = None

    @property
    def engine(self):
        return self.run.engine

    def start_web(self, announce: Callable[[str, str], None]) -> None:
        """Serve the web view (``announce(url, host)`` once it does); a LaunchError if it cannot."""
        if self.web is None:
            return
        from .web.attached import WebSetupError

        try:
            self.web.attach(self.engine, self.engine.program, self.run.backend
                            if self.run.session is not None else None, announce)
        except WebSetupError as exc:
            self.web = None
            self.close()
            raise LaunchError(str(exc), EXIT_USAGE if exc.usage else EXIT_FAILED) from None

    def execute(self) -> int:
        """Run to the end, leave the robot in its safe posture, close the outputs; the exit code."""
        reason = "duration"
        # What the program, the robot and the engine made is here to stay: out of the cyclic
        # collector's way while this process's one run goes on (a full pass over a sim's objects
        # costs a few ticks' physics); a library run (Scenario, a sweep's seed) leaves it alone.
        gc.freeze()
        try:
            if self.request.monitor:
                from .engine.monitor import attach_monitor

                with attach_monitor(self.engine):
                    reason = self.run.run()
            else:
                reason = self.run.run()
        finally:
            self.reason = reason
            try:
                self.close()
            finally:  # whatever a close raised: the collector sees the run's objects again
                gc.unfreeze()
        return self._outcome(reason)

    def close(self) -> None:
        """Stop watching, leave the robot safe, close the trace and the shared memory."""
        if self.watcher is not None:
            self.watcher.stop()
            self.watcher = None
        self.run.finish()
        if self.trace_file is not None:
            self.trace_file.close()
        if self.ros is not None:
            from .remote.closing import CLOSE_SECONDS, close_within

            ros, self.ros = self.ros, None
            close_within(ros.close, CLOSE_SECONDS)
            self.say(ros.summary())
        if self.shared is not None:
            from .remote.closing import CLOSE_SECONDS, close_within

            zenoh_session, shared = self.shared
            close_within(lambda: _close_memory(zenoh_session, shared), CLOSE_SECONDS)
            if shared:
                self.say(shared[0].replica.stats.text(self.memory.system))
            self.shared = None

    def _outcome(self, reason: str) -> int:
        request, engine = self.request, self.engine
        trace_error = engine.trace.error
        if self.summary is not None:
            outputs = []
            if request.trace_path and trace_error is None:
                outputs.append(request.trace_path)
            if self.recorder is not None and not self.recorder.failed and self.recorder.frames:
                outputs.append(f"{self.recorder.path} ({self.recorder.seconds:.1f} s of video)")
            text = self.summary.text(robot=f"{request.robot_flag} {self.robot_name or '?'}", seed=request.seed,
                                     engine_seconds=engine.clock.now, wall_seconds=self.run.wall_seconds,
                                     outputs=outputs)
            self.say(text.removeprefix("playful: "))
        if trace_error is not None:
            reason = getattr(trace_error, "strerror", None) or trace_error
            self.say(f"cannot write {request.trace_path}: {reason}")
            return EXIT_FAILED
        if self.coverage is not None:
            from .output import OutputError

            try:
                self.coverage.write(Path(request.coverage_path))
            except OutputError as exc:
                self.say(f"cannot write {request.coverage_path}: {exc}")
                return EXIT_FAILED
        backend = self.run.backend
        lost = getattr(backend, "lost", None)  # a bridge to hardware says why it lost its robot
        if reason == ROBOT_LOST or lost:
            self.say(f"{lost or 'the robot was lost'}; every leaf was stopped"
                     + ("" if reason == ROBOT_LOST else f" (after the run ended: {reason})"))
        for note in getattr(backend, "notes", ()):  # and what else it has to say at the end
            self.say(note)
        if reason == ROBOT_LOST or lost:
            return EXIT_FAILED
        if reason == "fault":
            self.say("a fault ended the run (--on-fault stop)")
            return EXIT_FAULT_STOP
        if reason == "interrupt":
            self.say("interrupted; every leaf was stopped" +
                     ("; the robot is in its safe posture" if self.run.session is not None else ""))
        return EXIT_OK


def _close_memory(zenoh_session, shared: list) -> None:
    """Leave the shared memory (the others see this writer go)."""
    for made in shared:
        made.close()
    zenoh_session.close()


def _not_yet_said(diagnostics, reported: set) -> list:
    """The diagnostics not in ``reported`` (which they join): a warning a reload finds again
    is not printed again."""
    fresh = [d for d in dict.fromkeys(diagnostics) if d not in reported]
    reported.update(fresh)
    return fresh


def _start_watch(engine, request: RunRequest, imports: tuple[str, ...], diagnostics, say: Say,
                 reported: set):
    """Watch the program of ``request`` and swap good saves into ``engine`` (a started
    :class:`playful.watch.Reloader`); what happens is said through ``say``, and the
    diagnostics not ``reported`` yet to ``diagnostics``."""
    from .watch import Reloader

    display = request.display

    def shown(path: str) -> str:
        try:
            return str(Path(path).relative_to(Path.cwd()))
        except ValueError:
            return path

    def report(pending, swapped) -> None:
        t = engine.clock.now
        changed = ", ".join(shown(path) for path in pending.files)
        if pending.blocked is not None:
            say(f"warning: reloading {display} ({changed} changed) has taken more than {pending.blocked:g} s "
                "(a vocabulary's import that waits?); the old tree keeps running, and the reload is "
                "taken when it returns")
            return
        if pending.error is not None:
            say(f"{pending.error}; the old tree keeps running")
            return
        loaded = pending.loaded
        diagnostics.renew(loaded.sources)
        diagnostics.extend(_not_yet_said(loaded.diagnostics, reported))
        if swapped is None:
            say(f"{display} has errors (after {changed} changed); the old tree keeps running")
            return
        say(f"reloaded {display} at t = {t:.2f} s ({changed} changed): {len(swapped.kept)} "
            f"running lea{'f' if len(swapped.kept) == 1 else 'ves'} kept, {len(swapped.stopped)} stopped")

    return Reloader(engine, request.file, display, imports, report).start()


def _cwd_of(script: str) -> dict[str, str]:
    """The run event's ``cwd`` for a script given by a relative path (the folder it is relative
    to, so `playful view` and `playful graph --trace` find the script from anywhere)."""
    import os

    if Path(script).is_absolute():
        return {}
    try:
        return {"cwd": os.getcwd()}
    except OSError:  # the folder was removed under us: the path stays as given
        return {}

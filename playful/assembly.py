"""One run, assembled once: a program, the robot it drives, its memory, its trace and its
listeners, joined into one thing that runs (docs/robots.md).

    from playful.assembly import Run, prepare
    from playful.engine import RunOptions
    from playful.robots import load

    prepared = prepare(Path("examples/algorithm2.play"), imports=("nao",))
    with Run(prepared, RunOptions(duration=30, fast=True), robot=load("nao", seed=3)) as run:
        reason = run.run()

``playful run`` (with ``--watch`` and ``--web``), ``playful sweep`` and
:class:`playful.testing.Scenario` make their runs here, so a robot, a listener or a memory
works the same in every one of them. Listeners subscribe to the engine's one event stream
(:class:`playful.engine.trace.Trace`) before its first event.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, Callable, Iterable

from .engine import Engine, RunOptions
from .engine.bind import Bindings
from .robots import Backend, NullBackend, RobotError, realtime_refusal  # noqa: F401 - NullBackend: Run's check

__all__ = ["Prepared", "PrepareError", "Run", "needs_robot", "prepare"]


class PrepareError(Exception):
    """A program that cannot be loaded or bound (a clear message); ``usage`` for a file named
    on the command line that cannot be read."""

    def __init__(self, message: str, usage: bool = False) -> None:
        super().__init__(message)
        self.usage = usage


@dataclass
class Prepared:
    """A program checked, compiled and bound: ``loaded`` (its diagnostics and sources, and the
    IR when it has no errors) and ``bindings`` (None when it has errors)."""

    loaded: Any
    bindings: Bindings | None

    @property
    def ok(self) -> bool:
        return self.loaded.ir is not None and self.bindings is not None

    @property
    def ir(self):
        return self.loaded.ir


def prepare(file: Path, display: str | None = None, imports: Iterable[str] = (), *, text: str | None = None,
            fresh: bool = False) -> Prepared:
    """Load (check and compile, or read an IR) and bind a program. A program with check errors
    comes back with ``bindings`` None and its diagnostics; a file that cannot be loaded or a
    vocabulary that cannot be bound is a :class:`PrepareError`. ``fresh`` imports the file
    vocabularies afresh (a sweep's next seed starts from their code, not from what the last
    seed left in them)."""
    from .engine import BindError
    from .engine.bind import bind, forget_file_vocabularies
    from .pipeline import LoadError, load

    try:
        loaded = load(file, display or str(file), tuple(imports), text=text)
    except LoadError as exc:
        raise PrepareError(str(exc), usage=exc.usage) from None
    if loaded.ir is None:
        return Prepared(loaded, None)
    if fresh:
        forget_file_vocabularies(v.path for v in loaded.ir.vocabularies if v.kind == "file" and v.path)
    try:
        bindings = bind(loaded.ir)
    except BindError as exc:
        raise PrepareError(str(exc)) from None
    return Prepared(loaded, bindings)


def needs_robot(bindings: Bindings, backend: Backend | None, script: str = "the program") -> str | None:
    """Why the vocabularies of ``script`` cannot run with this robot (a vocabulary that drives
    a robot, ``REQUIRES_SIM``, run without it or with another), or None."""
    needed = bindings.requires_sim()
    if not needed:
        return None
    wanted = ", ".join(sorted(needed))
    if backend is None:
        return f"the vocabulary of {script} drives a robot: run it with --robot {wanted}"
    if needed <= {backend.vocabulary, backend.name} - {None}:
        return None
    return (f"the vocabulary of {script} drives a {wanted} robot, not the {backend.name!r} one given: "
            f"run it with --robot {wanted}")


def factory_says(factory: Callable[..., Any]) -> Any:
    """What a robot factory says of the robot before it is made — a stand-in with its
    ``vocabulary`` and ``name`` for :func:`needs_robot` — or None when it says nothing (a plain
    function: only the robot made can tell)."""
    vocabulary = getattr(factory, "vocabulary", None)
    name = getattr(factory, "name", None) if isinstance(factory, type) else None  # a Backend class's
    if vocabulary is None and name is None:
        return None
    return _Says(vocabulary, name or vocabulary)


@dataclass(frozen=True)
class _Says:
    vocabulary: str | None
    name: str | None


class Run:
    """One run: an :class:`~playful.engine.Engine` made from ``prepared`` with ``options``,
    driving ``robot`` in step.

    ``robot`` is a :class:`~playful.robots.Backend` (stepped after every tick, ``sample``\\ d
    at 10 Hz, left in its safe posture and closed by :meth:`finish`), any other object (handed
    to the leaves as ``self.robot`` as it is: a test's recorder), or None. ``listeners``
    subscribe to every event, ``observers`` to the values too (a live view); both before the
    first event. ``recorder``, ``viewer`` and ``progress`` go to the robot's session.

    A realtime robot (hardware) cannot run lock-step: ``options.fast`` with one is a
    :class:`~playful.robots.RobotError` (``usage``). A vocabulary that drives a robot, run
    without one or with another, is a :class:`~playful.robots.RobotError` too."""

    def __init__(self, prepared: Prepared, options: RunOptions | None = None, *, robot: Any = None,
                 script: str | None = None,
                 listeners: Iterable[Callable[[dict], None]] = (), observers: Iterable[Callable[[dict], None]] = (),
                 substitute: Callable[[str, Any], Any] | None = None, recorder=None, viewer=None,
                 progress=None) -> None:
        options = options or RunOptions()
        self.backend: Backend | None = robot if isinstance(robot, Backend) else None
        if self.backend is not None and self.backend.realtime and options.fast:
            raise RobotError(realtime_refusal(self.backend.name, "--fast, playful sweep, playful.testing.Scenario"),
                             usage=True)
        if self.backend is not None or robot is None:
            problem = needs_robot(prepared.bindings, self.backend, script or "the program")
            if problem is not None:
                raise RobotError(problem)
        options = replace(options, listeners=tuple(options.listeners) + tuple(listeners),
                          observers=tuple(options.observers) + tuple(observers))
        leaves_robot = self.backend.robot if self.backend is not None else robot
        self.prepared = prepared
        self.engine = Engine(prepared.ir, options, bindings=prepared.bindings, robot=leaves_robot,
                             substitute=substitute)
        self.session = None
        if self.backend is not None and not isinstance(self.backend, NullBackend):
            from .sim.session import SimSession

            self.session = SimSession(self.engine, self.backend, recorder=recorder, viewer=viewer,
                                      progress=progress)
        self.reason: str | None = None
        self._finished = False
        self._wall: tuple[float, float | None] = (time.perf_counter(), None)

    @property
    def trace(self):
        """The run's event stream (subscribe to it before :meth:`run` to hear everything)."""
        return self.engine.trace

    def run(self) -> str:
        """Run until the duration, a stop or a fault with ``on_fault="stop"``; why it ended
        (as :meth:`Engine.run`). The robot stays as it is until :meth:`finish`."""
        self._wall = (time.perf_counter(), None)
        try:
            self.reason = self.engine.run()
        finally:
            self._wall = (self._wall[0], time.perf_counter())
        return self.reason

    def finish(self) -> None:
        """Leave the robot in its safe posture and close it (and the recorder and viewer).
        Idempotent; the robot's events are no longer traced once the run is over."""
        if self._finished:
            return
        self._finished = True
        if self.backend is None:
            return
        self.backend.set_event_sink(None)  # the trace may be closed: the safe posture is not traced
        if self.session is not None:
            self.session.finish()
        else:
            self.backend.close()

    @property
    def wall_seconds(self) -> float:
        """Wall seconds :meth:`run` took (so far, while it runs)."""
        start, end = self._wall
        return (end if end is not None else time.perf_counter()) - start

    def __enter__(self) -> "Run":
        return self

    def __exit__(self, *exc: object) -> None:
        self.finish()

"""Testing behaviors: run a script lock-step, inject memory events, assert on the trace.

    from playful.testing import Scenario, fake

    run = (Scenario("chase.play", imports=("my_nodes.py",))
           .push(1.0, "ball", {"x": 1}, id="red")
           .delete(3.0, "ball:red")
           .run(duration=5))
    assert run.running_at(2.0) >= {"chase/following[ball:red]/look_at"}
    assert run.state_at("", 4.0) == "sit"
    assert run.holder("legs", 2.0) == "chase/following[ball:red]/walk_to"
    run.never_both("**/look_at", "**/head_search")          # temporal assertions
    run.eventually(lambda r, t: r.ran("chase/sit"), within=4)

Runs are always lock-step (``--fast``) and deterministic. ``robot=`` names a robot as
``--robot`` does (``robot="nao"``, ``"my_robots:Cart"``, ``"cart.py:Cart"``; made afresh for
each run with ``seed=`` and ``robot_options=``), or gives a :class:`playful.robots.Backend` —
:func:`fake` (``fake("nao", balls=2)``: kinematic, no MuJoCo) or one of your own — which is
stepped with the engine and traces ``sample`` events; such a run returns a
:class:`playful.testing.simulated.SimResult`. Any other object is handed to the leaves as
``self.robot`` as it is (a recorder the test inspects afterwards). A vocabulary that drives a
robot (``import nao``) needs one: without ``robot=`` the scenario is refused with a
:class:`ScenarioError` before anything runs, as ``playful run`` refuses it without ``--robot``.

``mocks={PATTERN: LeafClass}`` and ``evaluations={NAME: callable}`` replace leaves and
evaluations (:mod:`playful.testing.mocks`); the pytest plugin
(:mod:`playful.testing.pytest_plugin`) adds fixtures, ``--playful-trace-on-failure`` and
``--playful-coverage``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Iterable

from ..api import Key
from ..engine import Engine, RunOptions
from . import session, temporal
from .fakes import fake, register_fake
from .mocks import MockError, Mocks, override_evaluations


class ScenarioError(AssertionError):
    """The script did not compile (the message holds its diagnostics), its vocabulary drives a
    robot and no ``robot=`` was given (the message ``playful run`` gives without ``--sim``), or
    a mock or an evaluation override cannot apply."""


def _key(key: Key | str | tuple) -> Key:
    if isinstance(key, Key):
        return key
    if isinstance(key, str):
        type_name, _, ident = key.partition(":")
        return Key(type_name, ident)
    return Key(*key)


@dataclass
class _Action:
    at: float
    kind: str
    args: tuple


class Scenario:
    """A script (path or text), its vocabularies, a robot, mocks, and memory events at chosen
    engine times.

    ``robot`` is a robot's name as ``--robot`` takes it (``"nao"``, ``"pkg.mod:Robot"``,
    ``"robots.py:Robot"``: a fresh one is made for each run with ``seed`` and
    ``robot_options``), a :class:`playful.robots.Backend`, any other object (handed to the
    leaves as ``self.robot`` as it is), or None. A named robot or a backend implies its
    vocabulary, as ``--robot`` does. A realtime robot (hardware) is refused: a scenario runs
    lock-step."""

    def __init__(self, script: str | Path, *, text: str | None = None, imports: Iterable[str] = (),
                 robot: Any = None, mocks: dict[str, type] | None = None,
                 evaluations: dict[str, Callable[..., Any]] | None = None, frequency: float = 50.0,
                 seed: int = 0, robot_options: dict[str, str] | None = None) -> None:
        self.path = Path(script)
        self.text = text
        self.imports = tuple(imports)
        self.robot = robot
        self.seed = seed
        self.robot_options = {str(k): str(v) for k, v in (robot_options or {}).items()}
        try:
            self.mocks = Mocks(dict(mocks or {}))
        except MockError as exc:
            raise ScenarioError(str(exc)) from None
        self.evaluations = dict(evaluations or {})
        self.frequency = frequency
        self.actions: list[_Action] = []
        self.backend = None  # the robot backend of the last run made
        self._run = None

    def push(self, at: float, type_name: str, scheme: Any, id: Any = None) -> "Scenario":
        """``memory.push(type_name, scheme, id)`` just before the first tick at or after ``at``."""
        self.actions.append(_Action(at, "push", (type_name, scheme, id)))
        return self

    def delete(self, at: float, key: Key | str | tuple) -> "Scenario":
        """``memory.delete(key)`` just before the first tick at or after ``at`` (``"type:id"`` works)."""
        self.actions.append(_Action(at, "delete", (_key(key),)))
        return self

    def engine(self, duration: float, trace=None) -> Engine:
        """The engine of one run (its robot, when it is a backend, joined to it and stepped)."""
        from ..assembly import PrepareError, Run, prepare
        from ..robots import RobotError

        backend = self._backend()
        imports = self.imports
        vocabulary = backend.vocabulary if backend is not None else None
        if vocabulary and vocabulary not in imports:
            imports += (vocabulary,)
        try:
            prepared = prepare(self.path, str(self.path), imports, text=self.text)
        except PrepareError as exc:
            raise ScenarioError(str(exc)) from None
        if not prepared.ok:
            from ..diagnostics.render import render

            raise ScenarioError(render(prepared.loaded.diagnostics, prepared.loaded.sources, "text"))
        try:
            prepared.bindings = override_evaluations(prepared.bindings, self.evaluations)
        except MockError as exc:
            raise ScenarioError(str(exc)) from None
        options = RunOptions(frequency=self.frequency, duration=duration, fast=True,
                             keep_trace=True, trace=trace, watchdog=0)
        robot = backend if backend is not None else self.robot
        try:
            self._run = Run(prepared, options, robot=robot, script=str(self.path),
                            substitute=self.mocks.substitute if self.mocks else None)
        except RobotError as exc:
            if backend is not None and backend is not self.robot:
                backend.close()
            raise ScenarioError(str(exc)) from None
        engine = self._run.engine
        pending = sorted(self.actions, key=lambda a: a.at)

        def inject(engine: Engine) -> None:
            while pending and pending[0].at <= engine.clock.now + 1e-9:
                action = pending.pop(0)
                getattr(engine.memory, action.kind)(*action.args)

        engine.before_tick.append(inject)
        session.engine_made(engine)
        return engine

    def _backend(self):
        """The robot backend of the next run: a named robot made afresh, a Backend as given."""
        from ..robots import Backend, RobotError, make, realtime_refusal, resolve, says_realtime

        if isinstance(self.robot, str):
            try:
                factory = resolve(self.robot)
                if says_realtime(factory):  # refused before it is made (connected)
                    raise RobotError(realtime_refusal(self.robot, "playful.testing.Scenario"))
                self.backend = make(factory, seed=self.seed, options=self.robot_options, spec=self.robot)
            except RobotError as exc:
                raise ScenarioError(str(exc)) from None
        elif isinstance(self.robot, Backend):
            self.backend = self.robot
        else:
            self.backend = None
        return self.backend

    def run(self, duration: float) -> "RunResult":
        """Run for ``duration`` seconds of engine time, lock-step."""
        engine = self.engine(duration)
        run = self._run
        try:
            reason = run.run()
        finally:
            run.finish()
        if run.session is not None:
            from .simulated import SimResult

            result = SimResult(engine.trace.events, engine, reason, wall_seconds=run.wall_seconds)
        else:
            result = RunResult(engine.trace.events, engine, reason)
        result.mocked = {pattern: sorted(paths) for pattern, paths in self.mocks.matched.items()}
        session.result_made(result, self)
        return result


@dataclass
class RunResult:
    """The trace of a run, with questions a test asks of it."""

    events: list[dict[str, Any]]
    engine: Engine | None = None
    reason: str = "duration"
    _intervals: dict[str, list[list[float]]] = field(default_factory=dict, repr=False)
    mocked: dict[str, list[str]] = field(default_factory=dict, repr=False)  # pattern -> leaf paths replaced

    def __post_init__(self) -> None:
        open_at: dict[str, float] = {}
        for e in self.events:
            if e["ev"] == "start":
                open_at[e["path"]] = e["t"]
            elif e["ev"] == "stop" and e["path"] in open_at:
                self._intervals.setdefault(e["path"], []).append([open_at.pop(e["path"]), e["t"]])

    @property
    def frequency(self) -> float:
        """The engine's tick rate (Hz), from the ``run`` event."""
        return float(self.events[0].get("frequency") or 50.0) if self.events else 50.0

    @property
    def duration(self) -> float:
        """The run's engine seconds (``--duration``, else the time of its last event)."""
        given = self.events[0].get("duration") if self.events else None
        return float(given) if given is not None else max((e["t"] for e in self.events), default=0.0)

    def of(self, ev: str, path: str | None = None) -> list[dict[str, Any]]:
        """Events of one kind (optionally for one path)."""
        return [e for e in self.events if e["ev"] == ev and (path is None or e.get("path") == path)]

    def intervals(self, path: str) -> list[tuple[float, float]]:
        """[start, stop) engine-time intervals during which a leaf ran."""
        return [tuple(i) for i in self._intervals.get(path, [])]

    def ran(self, path: str) -> bool:
        return bool(self._intervals.get(path))

    def running_at(self, t: float) -> set[str]:
        """Leaves running during the tick at engine time ``t``."""
        return {path for path, spans in self._intervals.items()
                if any(start <= t + 1e-9 and t + 1e-9 < stop for start, stop in spans)}

    def state_at(self, machine_path: str, t: float) -> str | None:
        """The current state of the machine under ``machine_path`` at ``t`` (None before it ran)."""
        return self.states_at(t).get(machine_path)

    def states_at(self, t: float) -> dict[str, str]:
        """Every machine's current state at ``t``, by the path of its parent."""
        states: dict[str, str] = {}
        for e in self.events:
            if e["t"] > t + 1e-9:
                break
            if e["ev"] == "initial":
                states[e["path"]] = e["state"]
            elif e["ev"] == "switch":
                states[e["path"]] = e["to"]
        return states

    def holder(self, resource: str, t: float) -> str | None:
        """The running leaf that held ``resource`` at ``t``."""
        if self.engine is None:
            raise ValueError("holder() needs the engine (resources of leaves)")
        resources = {name: leaf.resources for name, leaf in self.engine.program.leaves.items()}
        for path in sorted(self.running_at(t)):
            node = path.rsplit("/", 1)[-1].split("[")[0].split("#")[0]
            if resource in resources.get(node, ()):
                return path
        return None

    def faults(self, path: str | None = None) -> list[dict[str, Any]]:
        return self.of("fault", path)

    def write_trace(self, path: str | Path) -> Path:
        """Write the run's events as a ``--trace`` file (JSON lines)."""
        from ..engine.trace import Trace

        path = Path(path)
        with path.open("w", encoding="utf-8") as stream:
            trace = Trace(stream)
            for event in self.events:
                trace.now = event["t"]
                trace.event(event["ev"], **{k: v for k, v in event.items() if k not in ("t", "ev")})
            trace.flush()
        return path

    # -- temporal assertions (docs/development.md): pred(result, t) at every tick's engine time

    def always(self, pred: temporal.Predicate) -> bool:
        """``pred(self, t)`` holds at every tick; else an AssertionError naming the first tick
        it failed and what ran then. ``pred`` may also be a leaf path (it runs)."""
        return temporal.always(self, pred)

    def eventually(self, pred: temporal.Predicate, within: float) -> bool:
        """``pred(self, t)`` holds at some tick with t <= ``within`` (from t = 0)."""
        return temporal.eventually(self, pred, within)

    def never_both(self, path_a: str, path_b: str) -> bool:
        """No tick has both leaves running (each a path, or a pattern with ``*``/``**``)."""
        return temporal.never_both(self, path_a, path_b)


__all__ = ["Scenario", "RunResult", "ScenarioError", "fake", "register_fake"]

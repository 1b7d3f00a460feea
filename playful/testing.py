"""Testing behaviors: run a script lock-step, inject memory events, assert on the trace.

    from playful.testing import Scenario

    run = (Scenario("chase.play", imports=("my_nodes.py",))
           .push(1.0, "ball", {"x": 1}, id="red")
           .delete(3.0, "ball:red")
           .run(duration=5))
    assert run.running_at(2.0) >= {"chase/following[ball:red]/look_at"}
    assert run.state_at("", 4.0) == "sit"
    assert run.holder("legs", 2.0) == "chase/following[ball:red]/walk_to"

Runs are always lock-step (``--fast``) and deterministic. ``robot=`` hands any
object to the leaves as ``self.robot`` (a fake robot, or a recorder the test
inspects afterwards). A vocabulary that drives a robot (``import nao``) needs one:
without ``robot=`` the scenario is refused with a :class:`ScenarioError` before anything runs,
as ``playful run`` refuses it without ``--sim``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterable

from .api import Key
from .engine import Engine, RunOptions
from .pipeline import load


class ScenarioError(AssertionError):
    """The script did not compile (the message holds its diagnostics), or its vocabulary drives a
    robot and no ``robot=`` was given (the message ``playful run`` gives without ``--sim``)."""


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
    """A script (path or text), its vocabularies, and memory events at chosen engine times."""

    def __init__(self, script: str | Path, *, text: str | None = None, imports: Iterable[str] = (),
                 robot: Any = None, frequency: float = 50.0) -> None:
        self.path = Path(script)
        self.text = text
        self.imports = tuple(imports)
        self.robot = robot
        self.frequency = frequency
        self.actions: list[_Action] = []

    def push(self, at: float, type_name: str, scheme: Any, id: Any = None) -> "Scenario":
        """``memory.push(type_name, scheme, id)`` just before the first tick at or after ``at``."""
        self.actions.append(_Action(at, "push", (type_name, scheme, id)))
        return self

    def delete(self, at: float, key: Key | str | tuple) -> "Scenario":
        """``memory.delete(key)`` just before the first tick at or after ``at`` (``"type:id"`` works)."""
        self.actions.append(_Action(at, "delete", (_key(key),)))
        return self

    def engine(self, duration: float, trace=None) -> Engine:
        loaded = load(self.path, str(self.path), self.imports, text=self.text)
        if loaded.ir is None:
            from .diagnostics.render import render

            raise ScenarioError(render(loaded.diagnostics, loaded.sources, "text"))
        from .engine.bind import bind

        bindings = bind(loaded.ir)
        needed = bindings.requires_sim()
        if needed and self.robot is None:
            raise ScenarioError(f"the vocabulary of {self.path} drives a robot: run it with "
                                f"--sim {', '.join(sorted(needed))}")
        options = RunOptions(frequency=self.frequency, duration=duration, fast=True,
                             keep_trace=True, trace=trace, watchdog=0)
        engine = Engine(loaded.ir, options, bindings=bindings, robot=self.robot)
        pending = sorted(self.actions, key=lambda a: a.at)

        def inject(engine: Engine) -> None:
            while pending and pending[0].at <= engine.clock.now + 1e-9:
                action = pending.pop(0)
                getattr(engine.memory, action.kind)(*action.args)

        engine.before_tick.append(inject)
        return engine

    def run(self, duration: float) -> "RunResult":
        """Run for ``duration`` seconds of engine time, lock-step."""
        engine = self.engine(duration)
        reason = engine.run()
        return RunResult(engine.trace.events, engine, reason)


@dataclass
class RunResult:
    """The trace of a run, with questions a test asks of it."""

    events: list[dict[str, Any]]
    engine: Engine | None = None
    reason: str = "duration"
    _intervals: dict[str, list[list[float]]] = field(default_factory=dict, repr=False)

    def __post_init__(self) -> None:
        open_at: dict[str, float] = {}
        for e in self.events:
            if e["ev"] == "start":
                open_at[e["path"]] = e["t"]
            elif e["ev"] == "stop" and e["path"] in open_at:
                self._intervals.setdefault(e["path"], []).append([open_at.pop(e["path"]), e["t"]])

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
        state = None
        for e in self.events:
            if e["t"] > t + 1e-9:
                break
            if e.get("path") == machine_path:
                if e["ev"] == "initial":
                    state = e["state"]
                elif e["ev"] == "switch":
                    state = e["to"]
        return state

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

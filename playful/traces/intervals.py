"""Intervals of a trace: when each leaf ran and was blocked (and by whom), each machine's
states, the faults — the facts ``playful trace`` reports and draws.

Everything left open when the trace ends (a run killed mid-way, or the final stops of a run
not yet written) is closed at the trace's end: the run's ``duration`` when it has one and
reached it, else the time of the last event.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Iterable


@dataclass
class Leaf:
    """One leaf instance's story."""

    path: str
    starts: int = 0
    running: list[tuple[float, float]] = field(default_factory=list)
    blocked: list[tuple[float, float, str, str]] = field(default_factory=list)  # (from, to, resource, by)
    faults: list[tuple[float, str]] = field(default_factory=list)

    @property
    def running_seconds(self) -> float:
        return sum(b - a for a, b in self.running)

    @property
    def blocked_seconds(self) -> float:
        return sum(b - a for a, b, _, _ in self.blocked)

    def blocked_by(self) -> dict[tuple[str, str], float]:
        """Seconds blocked per (holder, resource), longest first."""
        by: dict[tuple[str, str], float] = {}
        for a, b, resource, holder in self.blocked:
            by[(holder, resource)] = by.get((holder, resource), 0.0) + b - a
        return dict(sorted(by.items(), key=lambda item: (-item[1], item[0])))


@dataclass
class Machine:
    """One state machine (by the path of its parent): its states over time."""

    path: str
    states: list[tuple[float, float, str]] = field(default_factory=list)
    switches: int = 0

    def seconds(self) -> dict[str, float]:
        """Seconds per state, in the order the states were first current."""
        out: dict[str, float] = {}
        for a, b, state in self.states:
            out[state] = out.get(state, 0.0) + b - a
        return out


@dataclass
class Story:
    """What a whole trace says."""

    start: float
    end: float
    frequency: float | None
    script: str | None
    leaves: dict[str, Leaf]
    machines: dict[str, Machine]
    faults: list[dict[str, Any]]
    reloads: list[dict[str, Any]]


def _end_of(events: list[dict[str, Any]]) -> float:
    last = max((e["t"] for e in events), default=0.0)
    run = events[0] if events and events[0]["ev"] == "run" else {}
    duration = run.get("duration")
    return float(duration) if isinstance(duration, (int, float)) and abs(last - duration) < 1e-6 else last


def story(events: Iterable[dict[str, Any]]) -> Story:
    """The intervals of a trace's events (as :func:`playful.graph.snapshot.read_trace` reads them)."""
    events = list(events)
    end = _end_of(events)
    run = events[0] if events and events[0]["ev"] == "run" else {}
    leaves: dict[str, Leaf] = {}
    machines: dict[str, Machine] = {}
    running: dict[str, float] = {}
    blocked: dict[str, tuple[float, str, str]] = {}
    current: dict[str, tuple[float, str]] = {}
    faults, reloads = [], []

    def leaf(path: str) -> Leaf:
        return leaves.setdefault(path, Leaf(path))

    def unblock(path: str, t: float) -> None:
        if path in blocked:
            since, resource, holder = blocked.pop(path)
            leaf(path).blocked.append((since, t, resource, holder))

    def leave_state(path: str, t: float) -> None:
        if path in current:
            since, state = current.pop(path)
            machines[path].states.append((since, t, state))

    for e in events:
        ev, t, path = e["ev"], e["t"], e.get("path")
        if ev == "start":
            leaf(path).starts += 1
            running[path] = t
            unblock(path, t)
        elif ev == "stop":
            if path in running:
                leaf(path).running.append((running.pop(path), t))
        elif ev == "blocked":
            unblock(path, t)
            blocked[path] = (t, e["resource"], e["by"])
        elif ev == "unblocked":
            unblock(path, t)
        elif ev == "initial":
            machines.setdefault(path, Machine(path))
            leave_state(path, t)
            current[path] = (t, e["state"])
        elif ev == "switch":
            machine = machines.setdefault(path, Machine(path))
            machine.switches += 1
            leave_state(path, t)
            current[path] = (t, e["to"])
        elif ev == "despawn":  # the machines inside the instance end with it
            for inner in [p for p in current if p == path or p.startswith(path + "/")]:
                leave_state(inner, t)
        elif ev == "fault":
            faults.append(e)
        elif ev == "reload":
            reloads.append(e)
    for path, since in running.items():
        leaf(path).running.append((since, end))
    for path in list(blocked):
        unblock(path, end)
    for path in list(current):
        leave_state(path, end)
    for e in faults:  # a leaf's own faults (a composite's or an evaluation's statement has no lane)
        if e.get("path") in leaves:
            leaves[e["path"]].faults.append((e["t"], str(e.get("error", ""))))
    frequency = run.get("frequency")
    return Story(events[0]["t"] if events else 0.0, end, float(frequency) if frequency else None,
                 run.get("script"), dict(sorted(leaves.items())), dict(sorted(machines.items())), faults, reloads)

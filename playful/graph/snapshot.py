"""Activation snapshots from a trace (SPEC §8): the tree as it was at one engine time."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any, Iterable

from ..ir.model import is_finite_number
from .model import Snapshot


class TraceError(Exception):
    """A trace file that cannot be read (the message says where)."""


# The fields a snapshot reads, by event (SPEC §8); other events need only ``t`` and ``ev``.
_FIELDS = {
    "start": ("path",), "stop": ("path",), "active": ("path",), "inactive": ("path",),
    "unblocked": ("path",), "fault": ("path",), "blocked": ("path", "resource", "by"),
    "spawn": ("path", "key"), "despawn": ("path", "key"), "initial": ("path", "state"),
    "switch": ("path", "to"),
}
MAX_FRAMES = 10_000


def _event_problem(event: Any) -> str | None:
    if not isinstance(event, dict) or "t" not in event or "ev" not in event:
        return "not a trace event (needs 't' and 'ev')"
    t = event["t"]
    if not is_finite_number(t):
        return "'t' is not a finite number"
    missing = [f for f in _FIELDS.get(event["ev"], ()) if not isinstance(event.get(f), str)]
    if missing:
        return f"a {event['ev']!r} event needs the text field {missing[0]!r}"
    return None


def read_trace(path: Path) -> list[dict[str, Any]]:
    """The events of a trace file; a :class:`TraceError` names the first line that is not one."""
    events = []
    try:
        lines = path.read_text("utf-8").splitlines()
    except (OSError, UnicodeDecodeError) as exc:
        raise TraceError(f"{path}: cannot read: {getattr(exc, 'strerror', None) or exc}") from exc
    for number, line in enumerate(lines, 1):
        if not line.strip():
            continue
        try:
            event = json.loads(line)
        except json.JSONDecodeError as exc:
            raise TraceError(f"{path}:{number}: not JSON: {exc.msg}") from exc
        except (RecursionError, ValueError) as exc:
            raise TraceError(f"{path}:{number}: not JSON this tool reads: {type(exc).__name__}") from exc
        problem = _event_problem(event)
        if problem is not None:
            raise TraceError(f"{path}:{number}: {problem}")
        events.append(event)
    return events


def snapshot_at(events: Iterable[dict[str, Any]], t: float) -> Snapshot:
    """Replay events up to and including engine time ``t``.

    A stop at ``t`` (the end of a run) is applied too, so ask for a time
    inside the run to see what ran then.
    """
    snap = Snapshot(t)
    fault_until: dict[str, float] = {}
    instances: dict[str, str] = {}  # live targeted instance path -> its key, in spawn order
    for e in events:
        if e["t"] > t + 1e-9:
            break
        ev, path = e["ev"], e.get("path")
        if ev == "start":
            snap.running.add(path)
        elif ev == "stop":
            snap.running.discard(path)
        elif ev == "active":
            snap.active.add(path)
        elif ev == "inactive":
            snap.active.discard(path)
        elif ev == "blocked":
            snap.blocked[path] = (e["resource"], e["by"])
        elif ev == "unblocked":
            snap.blocked.pop(path, None)
        elif ev == "spawn":
            instances[path] = e["key"]
        elif ev == "despawn":
            instances.pop(path, None)
        elif ev == "initial":
            snap.states[path] = e["state"]
        elif ev == "switch":
            snap.states[path] = e["to"]
        elif ev == "fault":
            fault_until[path] = e["t"] + 1.0
    snap.faulted = {p for p, until in fault_until.items() if until > t}
    for key in dict.fromkeys(instances.values()):  # a key lives while any instance of it does
        snap.keys.setdefault(key.split(":", 1)[0], []).append(key)
    for path in list(snap.blocked):
        if path in snap.running:
            del snap.blocked[path]
    return snap


def snapshot_times(events: list[dict[str, Any]], every: float) -> list[float]:
    """Evenly spaced times over a trace, for ``--frames`` (at most :data:`MAX_FRAMES`)."""
    end = max((e["t"] for e in events), default=0.0)
    count = int(end / every + 1e-9)
    if count + 1 > MAX_FRAMES:
        raise TraceError(f"--every {every:g} over {end:g} s of trace would be {count + 1:,} frames, more "
                         f"than {MAX_FRAMES:,}; use a larger --every")
    return [round(i * every, 9) for i in range(count + 1)]

"""What the page shows at one time, as JSON: every node's status, the running leaves,
why nodes are inactive or blocked, priorities, the machines' states, memory, resources."""

from __future__ import annotations

import math
from typing import Any

from ..graph.snapshot import Replay
from ..graph.why import inactive_reason, is_on, priority


def node_status(graph, snapshot, node: str) -> str:
    if node in snapshot.faulted:
        return "faulted"
    kind = graph.nodes[node]["kind"]
    if kind == "root":
        return "active"
    if kind == "leaf":
        if node in snapshot.running:
            return "running"
        return "blocked" if node in snapshot.blocked else "inactive"
    return "active" if node in snapshot.active else "inactive"


def _json_number(value: Any) -> Any:
    if isinstance(value, float) and not math.isfinite(value):
        return str(value)
    return value


def state_message(replay: Replay, t: float, drawn: dict[str, Any], *, frequency: float,
                  end: float, live: bool, paused: bool, tick: int | None = None) -> dict[str, Any]:
    """The ``state`` message for the page at engine time ``t``."""
    snapshot = replay.snapshot(t)
    graph = drawn["graph"]
    status, reasons, priorities = {}, {}, {}
    for node in graph.nodes:
        status[node] = node_status(graph, snapshot, node)
        if node == "":
            continue
        reason = inactive_reason(graph, snapshot, node)
        if reason is not None:
            reasons[node] = reason
        if is_on(graph, snapshot, node):
            value = priority(snapshot, node)
            if value is not None:
                priorities[node] = _json_number(value)
    holders: dict[str, str | None] = {}
    for node, data in graph.nodes(data=True):
        for resource in data.get("resources") or ():
            holders.setdefault(resource, None)
            if node in snapshot.running:
                holders[resource] = node
    memory = []
    for key, held in replay.memory.items():
        type_name, _, ident = key.partition(":")
        memory.append({"key": key, "type": type_name, "id": ident, "scheme": held["scheme"],
                       "age": round(t - held["created"], 6), "since_push": round(t - held["stamp"], 6)})
    if not replay.memory:  # a trace without values: the keys targeting saw, no schemes
        for type_name, keys in snapshot.keys.items():
            for key in keys:
                memory.append({"key": key, "type": type_name, "id": key.partition(":")[2], "scheme": None,
                               "age": None, "since_push": None})
    return {
        "type": "state", "t": t, "end": end, "live": live, "paused": paused,
        "tick": tick if tick is not None else int(round(t * frequency)),
        "running": sorted(snapshot.running), "status": status,
        "blocked": {p: list(why) for p, why in snapshot.blocked.items()},
        "reasons": reasons, "priorities": priorities, "states": snapshot.states,
        "values": {p: {c: _json_number(v) for c, v in values.items()} for p, values in snapshot.values.items()},
        "memory": memory, "holders": holders,
        "since": {p: since for p, since in snapshot.since.items()},
    }

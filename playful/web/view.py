"""What the page shows at one time, as JSON: every node's status, the running leaves,
why nodes are inactive or blocked, priorities, the machines' states, memory, resources."""

from __future__ import annotations

import math
from typing import Any

from ..graph.snapshot import Replay
from ..graph.why import inactive_reason, priority


def _json_number(value: Any) -> Any:
    if isinstance(value, float) and not math.isfinite(value):
        return str(value)
    return value


def state_message(replay: Replay, snapshot, drawn: dict[str, Any], *, frequency: float,
                  end: float, live: bool, paused: bool, tick: int | None = None) -> dict[str, Any]:
    """The ``state`` message for the page at the snapshot's time (``snapshot``: the replay's,
    ``drawn``: the tree drawn by :class:`~.tree.TreeDrawer`, with its index)."""
    t = snapshot.t
    index = drawn["index"]
    running, blocked, active, faulted = snapshot.running, snapshot.blocked, snapshot.active, snapshot.faulted
    values = snapshot.values
    status, reasons, priorities = {}, {}, {}
    for node, info in index.items():
        kind = info.kind
        if node in faulted:
            state = "faulted"
        elif kind == "leaf":
            state = "running" if node in running else "blocked" if node in blocked else "inactive"
        elif kind == "root" or node in active:
            state = "active"
        else:
            state = "inactive"
        status[node] = state
        if state == "inactive":
            reason = inactive_reason(index, snapshot, node)
            if reason is not None:
                reasons[node] = reason
        elif node in values and state != "faulted":
            value = priority(snapshot, node)
            if value is not None:
                priorities[node] = _json_number(value)
    holders: dict[str, str | None] = {}
    for node, resources in drawn["resources"]:
        for resource in resources:
            if node in running:
                holders[resource] = node
            else:
                holders.setdefault(resource, None)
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
        "running": sorted(running), "status": status,
        "blocked": {p: list(why) for p, why in blocked.items()},
        "reasons": reasons, "priorities": priorities, "states": snapshot.states,
        "memory": memory, "holders": holders,
        "since": {p: since for p, since in snapshot.since.items()},
    }

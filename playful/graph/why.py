"""Why a node of a snapshot is as it is: its priority, and why it is inactive (SPEC §12).

Read from the snapshot (a trace's events, values included when the run traced them)
and the tree: a faulted statement backs off; a state that is not its machine's current
one waits; a ``whenever`` that is False or a negative priority switches a node off. A
node under an inactive parent is inactive for its parent's reason (nothing is said).
"""

from __future__ import annotations

from typing import Any

from .model import ROOT


def parent_of(graph, node: str) -> str | None:
    """The tree parent (not a ``switch to`` neighbour) of a node."""
    for source, _, data in graph.in_edges(node, data=True):
        if not data.get("transition"):
            return source
    return None


def priority(snapshot, node: str) -> float | None:
    """The priority a node had, from its traced ``priority#N`` values (None: unknown or constant)."""
    values = snapshot.values.get(node)
    if not values:
        return None
    clauses = sorted((c for c in values if c.startswith("priority#")), key=lambda c: int(c[9:] or 0))
    for clause in clauses:
        value = values[clause]
        if value is not False and value is not None:
            return _number(value)
    return 0.0 if clauses else None


def _number(value: Any) -> float | None:
    try:
        return float(value)
    except (TypeError, ValueError):
        return None


def is_on(graph, snapshot, node: str) -> bool:
    """Active (a composite) or running or blocked (a leaf) in the snapshot; the root always."""
    if node == ROOT:
        return True
    if graph.nodes[node]["kind"] == "leaf":
        return node in snapshot.running or node in snapshot.blocked
    return node in snapshot.active


def inactive_reason(graph, snapshot, node: str) -> str | None:
    """Why an inactive node whose parent is active is inactive, or None (active, under an
    inactive parent, or not known from this trace)."""
    if node == ROOT or is_on(graph, snapshot, node):
        return None
    if node in snapshot.faulted:
        return "faulted: backing off"
    parent = parent_of(graph, node)
    if parent is None or not is_on(graph, snapshot, parent):
        return None
    data = graph.nodes[node]
    if data.get("state"):
        current = snapshot.states.get(parent)
        segment = node.rsplit("/", 1)[-1]
        if current is not None and current != segment:
            return f"not the current state ({current} is)"
    values = snapshot.values.get(node, {})
    if values.get("whenever") is False:
        return "whenever is False"
    value = priority(snapshot, node)
    if value is None:
        value = _constant_priority(graph, parent, node)
    if value is not None and value < 0:
        return f"priority {value:g} < 0"
    return None


def _constant_priority(graph, parent: str, node: str) -> float | None:
    return graph.edges[parent, node].get("priority")

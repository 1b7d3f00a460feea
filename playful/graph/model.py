"""The behavior tree as a graph (networkx), built from the IR.

Definitions are expanded at each use (a shared definition is drawn once per
use, as in the paper's Figure 1). Node ids are instance paths in the trace's
syntax (SPEC §8), so a snapshot can mark the same nodes the engine named.
A ``targeting T`` statement is a template (``[T]``) in a static graph; a
snapshot draws one instance per live key instead.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..ir.paths import segments
from .expr import clause_text, expr_text

ROOT = ""


@dataclass
class Snapshot:
    """What a trace says about one engine time (see :mod:`.snapshot`)."""

    t: float
    active: set[str] = field(default_factory=set)      # composite instance paths
    running: set[str] = field(default_factory=set)     # leaf instance paths
    blocked: dict[str, tuple[str, str]] = field(default_factory=dict)  # path -> (resource, holder)
    keys: dict[str, list[str]] = field(default_factory=dict)           # scheme type -> live keys
    states: dict[str, str] = field(default_factory=dict)               # machine path -> state
    faulted: set[str] = field(default_factory=set)


def _edge_label(statement: dict[str, Any]) -> str:
    parts = [f"whenever {expr_text(e)}" for e in statement["whenever"]]
    parts += [clause_text(p) for p in statement["priority"]]
    return "\n".join(parts)


class _Builder:
    def __init__(self, ir: dict[str, Any], snapshot: Snapshot | None, max_depth: int) -> None:
        import networkx as nx

        self.ir = ir
        self.snapshot = snapshot
        self.max_depth = max_depth
        self.graph = nx.DiGraph(title=ir["sources"][0]["path"], snapshot=snapshot)
        self.definitions = {d["name"]: d for d in ir["definitions"]}
        self.files = {d["name"]: Path(ir["sources"][d["source"]]["path"]).name
                      for d in ir["definitions"] if d["origin"] == "include"}

    def build(self):
        self.graph.add_node(ROOT, kind="root", label="program", cluster=None)
        self.body(ROOT, self.ir["root"]["statements"], depth=0, cluster=None, trail=())
        return self.graph

    def body(self, parent: str, statements: list[dict[str, Any]], depth: int,
             cluster: str | None, trail: tuple[str, ...]) -> None:
        names = segments(statements)
        states = {s["node"]: seg for s, seg in zip(statements, names) if s["switch"]}
        for statement, segment in zip(statements, names):
            for path, key in self.instances(parent, statement, segment):
                self.statement(parent, path, statement, key, depth, cluster, trail)
        self.transitions(parent, statements, names, states)

    def instances(self, parent: str, statement: dict[str, Any], segment: str):
        prefix = f"{parent}/" if parent else ""
        t = statement["targeting"]
        if t is None:
            yield prefix + segment, None
        elif self.snapshot is None:
            yield f"{prefix}{segment}[{t}]", f"[{t}]"
        else:
            for key in self.snapshot.keys.get(t, ()):
                yield f"{prefix}{segment}[{key}]", key

    def statement(self, parent: str, path: str, statement: dict[str, Any], key: str | None,
                  depth: int, cluster: str | None, trail: tuple[str, ...]) -> None:
        name = statement["node"]
        is_leaf = statement["kind"] == "leaf"
        leaf = self.ir["leaves"].get(name, {}) if is_leaf else {}
        node_cluster = self.files.get(name, cluster) if not is_leaf else cluster
        self.graph.add_node(
            path, kind="leaf" if is_leaf else "composite", label=name, key=key,
            resources=tuple(leaf.get("resources", ())), cluster=cluster,
            state=bool(statement["switch"]) or None)
        self.graph.add_edge(parent, path, label=_edge_label(statement),
                            targeting=statement["targeting"], template=key is not None and self.snapshot is None)
        if is_leaf or name in trail:
            return
        definition = self.definitions.get(name)
        if definition is None or depth + 1 > self.max_depth:
            return
        if definition["origin"] == "include":
            node_cluster = self.files[name]
        self.body(path, definition["statements"], depth + 1, node_cluster, trail + (name,))

    def transitions(self, parent: str, statements, names, states) -> None:
        prefix = f"{parent}/" if parent else ""
        for statement, segment in zip(statements, names):
            for switch in statement["switch"]:
                target = states.get(switch["to"]) or switch["to"]
                source, destination = prefix + segment, prefix + target
                if source in self.graph and destination in self.graph:
                    self.graph.add_edge(source, destination, label=expr_text(switch["if"]),
                                        transition=True)


def build_graph(ir: dict[str, Any], snapshot: Snapshot | None = None, max_depth: int = 64):
    """The tree of an IR as a ``networkx.DiGraph`` (a snapshot's instances, if given).

    Node attributes: ``kind`` (root/composite/leaf), ``label``, ``key``,
    ``resources``, ``cluster`` (the included file it comes from), ``state``.
    Edge attributes: ``label`` (clauses), ``targeting``, ``template``,
    ``transition`` (a state machine's ``switch to`` arrow).
    """
    return _Builder(ir, snapshot, max_depth).build()

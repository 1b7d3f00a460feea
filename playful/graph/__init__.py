"""``playful graph``: behavior trees as the paper draws them, static or as activation snapshots.

    graph = build_graph(ir)                      # networkx.DiGraph
    write(to_dot(graph), Path("tree.svg"))
"""

from .dot import to_dot
from .model import Snapshot, build_graph
from .render import RenderError, write
from .snapshot import TraceError, read_trace, snapshot_at

__all__ = ["build_graph", "to_dot", "write", "Snapshot", "snapshot_at", "read_trace",
           "RenderError", "TraceError"]

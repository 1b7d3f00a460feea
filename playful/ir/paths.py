"""Instance paths (SPEC §8), shared by the engine, the trace readers and the graph."""

from __future__ import annotations

from typing import Any

_PERCENT = {c: f"%{ord(c):02X}" for c in "/[]#%"}


def segments(statements: list[dict[str, Any]]) -> list[str]:
    """Path segments of sibling IR statements: a later sibling with the same name gets ``#N``."""
    seen: dict[str, int] = {}
    out = []
    for s in statements:
        n = seen[s["node"]] = seen.get(s["node"], 0) + 1
        out.append(s["node"] if n == 1 else f"{s['node']}#{n}")
    return out


def key_text(type_name: str, ident: Any) -> str:
    """``type:id`` as traces write a key; ``/ [ ] # %`` of the id percent-encoded."""
    return f"{type_name}:" + "".join(_PERCENT.get(c, c) for c in str(ident))

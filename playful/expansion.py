"""How large a program's expanded tree is (SPEC §14), on plain data shared by checker and IR."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping, Sequence

MAX_INSTANCES = 100_000


@dataclass(frozen=True)
class Overflow:
    """The expanded tree passes the limit: ``count`` (capped at the limit + 1) and the chain of
    bodies from the root that multiplies it."""

    count: int
    chain: tuple[str, ...]


def expanded_size(bodies: Mapping[str, Sequence[str | None]], root: str,
                  limit: int = MAX_INSTANCES) -> Overflow | None:
    """None when expanding ``root`` gives at most ``limit`` statement instances.

    ``bodies`` lists, per body, what each statement expands: a body name, or None for a leaf.
    A body that is missing or on a cycle counts as a leaf (cycles are reported elsewhere).
    """
    size: dict[str, int] = {}
    on_path: set[str] = set()
    stack = [(root, iter(bodies.get(root, ())))]
    on_path.add(root)
    while stack:
        name, children = stack[-1]
        child = next(children, False)
        if child is False:
            stack.pop()
            on_path.discard(name)
            total = sum(1 + (size.get(c, 0) if c is not None else 0) for c in bodies.get(name, ()))
            size[name] = min(total, limit + 1)
            continue
        if child is not None and child not in size and child not in on_path and child in bodies:
            on_path.add(child)
            stack.append((child, iter(bodies[child])))
    if size.get(root, 0) <= limit:
        return None
    chain = [root]
    while True:
        children = [c for c in bodies.get(chain[-1], ()) if c is not None and c not in chain]
        if not children:
            break
        chain.append(max(children, key=lambda c: size.get(c, 0)))
    return Overflow(size[root], tuple(chain))

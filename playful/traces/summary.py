"""``playful trace summary``: per leaf (starts, running time, blocked time and by whom), per
machine (time in each state, switches), and the faults — as text or JSON."""

from __future__ import annotations

import json
from typing import Any

from .intervals import Story


def as_json(story: Story) -> dict[str, Any]:
    """The summary as one JSON document (seconds rounded to microseconds)."""
    r = lambda x: round(x, 6)  # noqa: E731
    return {
        "start": r(story.start), "end": r(story.end), "frequency": story.frequency, "script": story.script,
        "leaves": [{"path": leaf.path, "starts": leaf.starts, "running": r(leaf.running_seconds),
                    "blocked": r(leaf.blocked_seconds),
                    "blocked_by": [{"by": by, "resource": resource, "seconds": r(seconds)}
                                   for (by, resource), seconds in leaf.blocked_by().items()],
                    "faults": len(leaf.faults)}
                   for leaf in story.leaves.values()],
        "machines": [{"path": m.path, "switches": m.switches,
                      "states": [{"state": s, "seconds": r(x)} for s, x in m.seconds().items()]}
                     for m in story.machines.values()],
        "faults": [{"t": e["t"], "path": e.get("path"), "error": e.get("error")} for e in story.faults],
        "reloads": len(story.reloads),
    }


def _seconds(x: float) -> str:
    return f"{x:.2f} s"


def as_text(story: Story, name: str) -> str:
    """An aligned plain-text report."""
    span = story.end - story.start
    head = f"{name}: {_seconds(span)} of engine time"
    if story.frequency:
        head += f" at {story.frequency:g} Hz"
    if story.script:
        head += f" ({story.script})"
    lines = [head, ""]
    leaves = list(story.leaves.values())
    if leaves:
        width = max(len("leaf"), *(len(leaf.path) for leaf in leaves))
        lines.append(f"{'leaf':<{width}}  {'starts':>6}  {'running':>10}  {'blocked':>10}  blocked by")
        for leaf in leaves:
            by = "; ".join(f"{holder} ({resource}) {_seconds(x)}" for (holder, resource), x in leaf.blocked_by().items())
            lines.append(f"{leaf.path:<{width}}  {leaf.starts:>6}  {_seconds(leaf.running_seconds):>10}  "
                         f"{_seconds(leaf.blocked_seconds):>10}  {by}".rstrip())
    else:
        lines.append("no leaf ran")
    if story.machines:
        lines += ["", "machine (parent path): time in each state"]
        for machine in story.machines.values():
            parts = ", ".join(f"{state} {_seconds(x)}" + (f" ({100 * x / span:.0f}%)" if span > 0 else "")
                              for state, x in machine.seconds().items())
            lines.append(f"{machine.path or '(root)'}: {parts}; {machine.switches} "
                         f"switch{'es' if machine.switches != 1 else ''}")
    lines += ["", _faults(story)]
    if story.reloads:
        lines.append(f"reloads: {len(story.reloads)} (at {', '.join(_seconds(e['t']) for e in story.reloads)})")
    return "\n".join(lines) + "\n"


def _faults(story: Story) -> str:
    if not story.faults:
        return "faults: none"
    grouped: dict[tuple[str, str], list[float]] = {}
    for e in story.faults:
        grouped.setdefault((str(e.get("path")), str(e.get("error"))), []).append(e["t"])
    lines = [f"faults: {len(story.faults)}"]
    for (path, error), times in grouped.items():
        more = f" (x{len(times)}, last at {_seconds(times[-1])})" if len(times) > 1 else ""
        lines.append(f"  {_seconds(times[0])} {path}: {error}{more}")
    return "\n".join(lines)


def render(story: Story, name: str, fmt: str = "text") -> str:
    return json.dumps(as_json(story), indent=1) + "\n" if fmt == "json" else as_text(story, name)

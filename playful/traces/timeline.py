"""``playful trace timeline``: a picture of a trace drawn with matplotlib — one lane per
leaf (running in blue, blocked in orange, faults as red crosses), one lane per state
machine (its states as labelled bands), reloads as dashed lines.

The figure is made without pyplot (no global state, no display needed); the format follows
the output's suffix (``.svg``, ``.png``, ``.pdf``).
"""

from __future__ import annotations

import io
from pathlib import Path

from .intervals import Story

FORMATS = (".svg", ".png", ".pdf")
RUNNING, BLOCKED, FAULT = "#1f77b4", "#ff9f1c", "#d62728"
STATE_COLORS = ("#c7e9c0", "#fdd0a2", "#dadaeb", "#c6dbef", "#fcbba1", "#d9d9d9")
MAX_LANES = 400


class TimelineError(Exception):
    """The picture cannot be drawn as asked (a clear message)."""


def check_output(output: Path) -> None:
    """A :class:`TimelineError` unless ``output``'s suffix names a format drawn."""
    if output.suffix.lower() not in FORMATS:
        raise TimelineError(f"{output}: the picture's format follows the suffix: {', '.join(FORMATS)}")


def draw(story: Story, output: Path, title: str = "") -> bytes:
    """The picture's bytes, in the format of ``output``'s suffix (an SVG keeps its text as text)."""
    check_output(output)
    suffix = output.suffix.lower()
    import matplotlib
    from matplotlib.figure import Figure
    from matplotlib.patches import Patch

    machines = list(story.machines.values())
    leaves = list(story.leaves.values())
    lanes = len(machines) + len(leaves)
    if lanes > MAX_LANES:
        raise TimelineError(f"{lanes} lanes are more than {MAX_LANES}; the picture would be unreadable")
    labels = [f"{m.path or '(root)'} (states)" for m in machines] + [leaf.path for leaf in leaves]
    width = max(8.0, min(20.0, 6.0 + 0.12 * max((len(label) for label in labels), default=10)))
    figure = Figure(figsize=(width, 1.2 + 0.32 * max(lanes, 1)), layout="constrained")
    axes = figure.add_subplot()
    colors: dict[str, str] = {}
    y = lanes - 1
    for machine in machines:
        for a, b, state in machine.states:
            color = colors.setdefault(state, STATE_COLORS[len(colors) % len(STATE_COLORS)])
            axes.broken_barh([(a, b - a)], (y - 0.4, 0.8), facecolors=color, edgecolors="#666666", linewidth=0.5)
            if b - a > (story.end - story.start) / 40:
                axes.text(a + (b - a) / 2, y, state, ha="center", va="center", fontsize=7, clip_on=True)
        y -= 1
    for leaf in leaves:
        axes.broken_barh([(a, b - a) for a, b in leaf.running], (y - 0.3, 0.6), facecolors=RUNNING)
        axes.broken_barh([(a, b - a) for a, b, _, _ in leaf.blocked], (y - 0.15, 0.3), facecolors=BLOCKED)
        if leaf.faults:
            axes.plot([t for t, _ in leaf.faults], [y] * len(leaf.faults), "x", color=FAULT, markersize=6)
        y -= 1
    for reload in story.reloads:
        axes.axvline(reload["t"], color="#555555", linestyle="--", linewidth=0.8)
    axes.set_yticks(range(lanes - 1, -1, -1), labels, fontsize=7)
    axes.set_ylim(-0.7, max(lanes, 1) - 0.3)
    axes.set_xlim(story.start, story.end if story.end > story.start else story.start + 1)
    axes.set_xlabel("engine time (s)")
    axes.grid(axis="x", alpha=0.3)
    axes.set_title(title, fontsize=9, loc="left")
    legend = [Patch(color=RUNNING, label="running"), Patch(color=BLOCKED, label="blocked")]
    if any(leaf.faults for leaf in leaves):
        legend.append(Patch(color=FAULT, label="fault"))
    axes.legend(handles=legend, loc="lower right", bbox_to_anchor=(1.0, 1.0), ncol=len(legend), fontsize=7,
                frameon=False)
    buffer = io.BytesIO()
    metadata = {"Date": None} if suffix == ".svg" else {}
    with matplotlib.rc_context({"svg.fonttype": "none", "svg.hashsalt": "playful"}):
        figure.savefig(buffer, format=suffix[1:], metadata=metadata)
    return buffer.getvalue()

"""The short summary ``playful run --sim ...`` prints at the end: what the robot did.

It listens to the trace as it is written (``sample``, ``switch``, ``bump``, ``kick``,
``fault`` events), so it needs no copy of the trace in memory.
"""

from __future__ import annotations

import math
from typing import Any

REACHED = 0.35  # m, robot centre to ball centre


class RunSummary:
    def __init__(self) -> None:
        self.first: dict[str, Any] | None = None
        self.last: dict[str, Any] | None = None
        self.reached: dict[str, float] = {}
        self.closest: dict[str, float] = {}
        self.switches: list[tuple[float, str, str, str]] = []
        self.counts: dict[str, int] = {}
        self.events = 0
        self.sat_at: list[float] = []
        self._sitting = False

    def listen(self, trace) -> None:
        """Wrap ``trace.event`` so every event written also reaches :meth:`note`."""
        write = trace.event

        def event(ev: str, **fields: Any) -> None:
            self.note(trace.now, ev, fields)
            write(ev, **fields)

        trace.event = event

    def note(self, t: float, ev: str, fields: dict[str, Any]) -> None:
        self.events += 1
        if ev == "sample":
            self._sample(t, fields)
        elif ev == "switch":
            self.switches.append((t, fields.get("path", ""), str(fields.get("from")), str(fields.get("to"))))
        elif ev in ("bump", "kick", "fault", "battery_empty"):
            self.counts[ev] = self.counts.get(ev, 0) + 1

    def _sample(self, t: float, s: dict[str, Any]) -> None:
        robot = s.get("robot")
        if robot is None:
            return
        if self.first is None:
            self.first = {"t": t, **s}
        self.last = {"t": t, **s}
        if robot.get("sitting") and not self._sitting:
            self.sat_at.append(t)
        self._sitting = bool(robot.get("sitting"))
        for ball in s.get("balls", ()):
            d = math.hypot(ball["x"] - robot["x"], ball["y"] - robot["y"])
            color = ball["color"]
            self.closest[color] = min(self.closest.get(color, math.inf), d)
            if d < REACHED and color not in self.reached:
                self.reached[color] = t

    def text(self, *, sim: str, seed: int, engine_seconds: float, wall_seconds: float,
             outputs: list[str]) -> str:
        rtf = engine_seconds / wall_seconds if wall_seconds > 0 else math.inf
        speed = f"{rtf:.0f}x" if rtf >= 10 else f"{rtf:.1f}x"
        lines = [f"playful: --sim {sim} --seed {seed}: {engine_seconds:.1f} s of engine time in "
                 f"{wall_seconds:.1f} s of wall time ({speed} real time)"]
        for color in sorted(self.closest, key=lambda c: self.reached.get(c, math.inf)):
            if color in self.reached:
                lines.append(f"  {color} ball: reached at {self.reached[color]:.1f} s "
                             f"(closest {self.closest[color]:.2f} m)")
            else:
                lines.append(f"  {color} ball: not reached (closest {self.closest[color]:.2f} m)")
        if self.first and len(self.last.get("balls", ())) >= 2:
            def pair(sample):
                balls = sample["balls"]
                return min(((math.hypot(a["x"] - b["x"], a["y"] - b["y"]), a["color"], b["color"])
                            for i, a in enumerate(balls) for b in balls[i + 1:]))
            d1, a, b = pair(self.last)
            start = pair(self.first)[0]
            lines.append(f"  closest balls at the end: {a} and {b}, {d1:.2f} m apart "
                         f"(closest pair at the start: {start:.2f} m)")
        if self.switches:
            shown = [f"{a}->{b} at {t:.1f} s" for t, _, a, b in self.switches[:6]]
            more = f" (+{len(self.switches) - 6} more)" if len(self.switches) > 6 else ""
            lines.append("  switches: " + ", ".join(shown) + more)
        if self.first and self.last:
            b0, b1 = self.first["robot"]["battery"], self.last["robot"]["battery"]
            extra = f"; sat down {len(self.sat_at)}x" if self.sat_at else ""
            lines.append(f"  battery {b0:.2f} -> {b1:.2f}{extra}")
        counts = ", ".join(f"{n} {ev}{'s' if n > 1 else ''}" for ev, n in sorted(self.counts.items()))
        if counts:
            lines.append(f"  events: {counts}")
        if outputs:
            lines.append("  wrote " + ", ".join(outputs))
        return "\n".join(lines)

"""Run-time health: wall-clock pacing and overrun warnings, a watchdog for blocking hooks,
and a note when a leaf is starved of a resource for long. Everything here goes to
stderr, never into the trace (so lock-step traces stay identical)."""

from __future__ import annotations

import threading
import time

from .instances import LeafInstance


class Health:
    def __init__(self, engine) -> None:
        self.engine = engine
        self.in_call: LeafInstance | None = None  # the leaf whose tick() runs now
        self.calls = 0                             # ticks begun, for the watchdog's sampling
        self.overruns = 0
        self.last_report = time.perf_counter()
        self.slowest: dict[str, float] = {}
        self._watchdog: threading.Thread | None = None
        self._stop = threading.Event()
        self._warned_calls: set[str] = set()

    # -- ticking a leaf (the watchdog reads in_call); timed in wall-clock mode only
    def timed_tick(self, leaf: LeafInstance, now: float) -> None:
        self.calls += 1
        self.in_call = leaf
        if self.engine.options.fast:
            self.engine.lifecycle.tick(leaf, now)
            self.in_call = None
            return
        start = time.perf_counter()
        self.engine.lifecycle.tick(leaf, now)
        self.in_call = None
        spent = time.perf_counter() - start
        if spent > self.slowest.get(leaf.path, 0.0):
            self.slowest[leaf.path] = spent

    # -- wall-clock pacing
    def pace(self, start_wall: float, k: int) -> None:
        target = start_wall + k / self.engine.frequency
        lag = time.perf_counter() - target
        if lag < 0:
            time.sleep(-lag)
            return
        if k and lag > 1.0 / self.engine.frequency:
            self.overruns += 1
            self.report_overruns()

    def report_overruns(self) -> None:
        now = time.perf_counter()
        if now - self.last_report < self.engine.options.overrun_report_every:
            return
        period_ms = 1000.0 / self.engine.frequency
        slow = sorted(self.slowest.items(), key=lambda item: -item[1])[:3]
        named = ", ".join(f"{path} ({seconds * 1000:.1f} ms)" for path, seconds in slow) or "none measured"
        print(f"warning: {self.overruns} engine ticks overran their {period_ms:.1f} ms period in the "
              f"last {now - self.last_report:.0f} s; slowest leaf ticks: {named}",
              file=self.engine.stderr)
        self.overruns = 0
        self.slowest.clear()
        self.last_report = now

    # -- starvation
    def starving(self, leaf: LeafInstance, resource: str, holder: LeafInstance, now: float) -> None:
        since = leaf.blocked_since
        limit = self.engine.options.starvation_note
        if since is not None and now - since >= limit and not leaf.starved_noted:
            leaf.starved_noted = True
            print(f"note: {leaf.path} has waited {now - since:.0f} s for resource '{resource}', "
                  f"held by {holder.path}", file=self.engine.stderr)

    # -- watchdog for a hook that blocks the engine
    def start_watchdog(self) -> None:
        limit = self.engine.options.watchdog
        if limit is None or limit <= 0:
            return
        self._stop.clear()
        self._watchdog = threading.Thread(target=self._watch, args=(limit,), daemon=True,
                                          name="playful-watchdog")
        self._watchdog.start()

    def stop_watchdog(self) -> None:
        self._stop.set()

    def _watch(self, limit: float) -> None:
        seen = None          # (call number, leaf) of the tick in progress at the last look
        since = 0.0
        while not self._stop.wait(min(0.25, limit / 2)):
            leaf, number = self.in_call, self.calls
            if leaf is None:
                seen = None
                continue
            if seen != (number, leaf):
                seen, since = (number, leaf), time.perf_counter()
                continue
            path = leaf.path
            if time.perf_counter() - since > limit and path not in self._warned_calls:
                self._warned_calls.add(path)
                print(f"warning: tick() of {path} has blocked the engine for more than {limit:g} s; "
                      "a leaf doing blocking I/O should set `threaded = True`",
                      file=self.engine.stderr)

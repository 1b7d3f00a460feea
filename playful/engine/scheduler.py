"""Leaf lifecycle: ``start``, ``tick`` at the leaf's frequency, ``stop`` — with faults isolated.

A leaf ticks in the tick it starts, then at the first engine tick at or after
each multiple of 1/frequency of engine time while it runs. Threaded leaves
run ``tick()`` in a worker thread; in lock-step the engine waits for each due
tick to return, so runs stay deterministic.
"""

from __future__ import annotations

import math
import threading
from typing import TYPE_CHECKING, Any, Callable

from .instances import LeafInstance, StatementInstance

if TYPE_CHECKING:
    from .loop import Clock
    from .memory import Memory
    from .trace import Trace

EPSILON = 1e-9

Fault = Callable[[StatementInstance, BaseException], None]
"""Isolates a fault of a statement instance (``Engine.fault``)."""


class Worker:
    """A thread that runs one threaded leaf's ``tick()`` on request."""

    def __init__(self, leaf: LeafInstance, on_error) -> None:
        self.leaf = leaf
        self.on_error = on_error
        self.go = threading.Event()
        self.done = threading.Event()
        self.done.set()
        self.alive = True
        self.thread = threading.Thread(target=self._loop, name=f"playful:{leaf.path}", daemon=True)
        self.thread.start()

    def _loop(self) -> None:
        while True:
            self.go.wait()
            self.go.clear()
            if not self.alive:
                return
            try:
                self.leaf.obj.tick()
            except Exception as exc:  # reported by the engine thread
                self.on_error(self.leaf, exc)
            finally:
                self.done.set()

    @property
    def busy(self) -> bool:
        return not self.done.is_set()

    def request(self) -> None:
        self.done.clear()
        self.go.set()

    def wait(self, timeout: float | None = None) -> bool:
        return self.done.wait(timeout)

    def close(self) -> None:
        self.alive = False
        self.go.set()


class Lifecycle:
    """Starts, ticks and stops leaf objects; owns the set of running leaves.

    A leaf object gets ``memory``, ``robot`` and the engine's clock; a hook that
    raises goes to ``fault(statement instance, exception)``. ``stop_grace``: wall
    seconds ``stop()`` waits for a threaded tick still under way.
    """

    def __init__(self, clock: "Clock", memory: "Memory", robot: Any, trace: "Trace", fault: Fault,
                 stop_grace: float) -> None:
        self.clock = clock
        self.memory = memory
        self.robot = robot
        self.trace = trace
        self.fault = fault
        self.stop_grace = stop_grace
        self.running: set[LeafInstance] = set()
        self.thread_errors: list[tuple[LeafInstance, BaseException]] = []
        self._errors_lock = threading.Lock()

    # -- objects
    def materialize(self, leaf: LeafInstance) -> bool:
        """Create the leaf object on first start; False (and a fault) if its class fails."""
        if leaf.obj is not None:
            return True
        try:
            obj = leaf.bound.cls()
        except Exception as exc:
            self.fault(leaf.statement, exc)
            return False
        obj.memory = self.memory
        obj.robot = self.robot
        obj.target = leaf.statement.key
        clock = self.clock
        obj._clock = lambda: clock.now
        leaf.obj = obj
        return True

    def start(self, leaf: LeafInstance) -> bool:
        if not self.materialize(leaf):
            return False
        obj = leaf.obj
        for name, default in leaf.bound.params.items():
            setattr(obj, name, leaf.params.get(name, getattr(type(obj), name, default)))
        leaf.running = True
        self.running.add(leaf)
        self.trace.event("start", path=leaf.path)
        leaf.next_due = self.clock.now
        try:
            obj.start()
        except Exception as exc:
            self.fault(leaf.statement, exc)
            self.stop(leaf)
            return False
        if leaf.bound.threaded and leaf.worker is None:
            leaf.worker = Worker(leaf, self._thread_error)
        return True

    def stop(self, leaf: LeafInstance) -> None:
        if not leaf.running:
            return
        leaf.running = False
        self.running.discard(leaf)
        if leaf.worker is not None:
            leaf.worker.wait(self.stop_grace)
        try:
            leaf.obj.stop()
        except Exception as exc:
            self.fault(leaf.statement, exc)
        self.trace.event("stop", path=leaf.path)

    # -- ticking
    def tick(self, leaf: LeafInstance, now: float) -> None:
        period = leaf.period
        leaf.next_due = now if period is None else (math.floor(now / period + EPSILON) + 1) * period
        if leaf.worker is not None:
            if not leaf.worker.busy:
                leaf.worker.request()
            return
        try:
            leaf.obj.tick()
        except Exception as exc:
            self.fault(leaf.statement, exc)
            self.stop(leaf)

    def wait_for_threads(self, leaves) -> None:
        """Lock-step: every threaded tick requested this tick has returned."""
        for leaf in leaves:
            if leaf.worker is not None:
                leaf.worker.wait()
        self.report_thread_errors()

    def _thread_error(self, leaf: LeafInstance, exc: BaseException) -> None:
        with self._errors_lock:
            self.thread_errors.append((leaf, exc))

    def report_thread_errors(self) -> None:
        with self._errors_lock:
            errors, self.thread_errors = self.thread_errors, []
        for leaf, exc in errors:
            self.fault(leaf.statement, exc)
            self.stop(leaf)

    def close(self, leaf: LeafInstance) -> None:
        if leaf.worker is not None:
            leaf.worker.close()
            leaf.worker = None

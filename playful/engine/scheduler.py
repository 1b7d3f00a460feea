"""Leaf lifecycle: ``start``, ``tick`` at the leaf's frequency, ``stop`` — with faults isolated.

A leaf ticks in the tick it starts, then at the first engine tick at or after
each multiple of 1/frequency of engine time while it runs. Threaded leaves
run ``tick()`` in a worker thread; in lock-step the engine waits for each due
tick to return, so runs stay deterministic.
"""

from __future__ import annotations

import math
import threading
import time
from typing import TYPE_CHECKING, Any, Callable

from .instances import START, STOP, LeafInstance, StatementInstance, Watch

if TYPE_CHECKING:
    from .loop import Clock
    from .memory import Memory
    from .trace import Trace

EPSILON = 1e-9

Fault = Callable[[StatementInstance, BaseException], None]
"""Isolates a fault of a statement instance (``Engine.fault``)."""


class Worker:
    """A thread that runs one threaded leaf's ``tick()`` on request.

    Whatever the tick raises (``SystemExit`` included) goes to ``on_error``, and the
    thread goes on. Should the thread die all the same, ``done`` is set (so the engine
    never waits for it), the death goes to ``on_error``, and the next request starts a
    new thread. ``began`` is the wall time the tick under way began (None: idle), which
    the watchdog reads; ``watch.workers`` holds the worker while it lives.
    """

    def __init__(self, leaf: LeafInstance, on_error, watch: Watch) -> None:
        self.leaf = leaf
        self.on_error = on_error
        self.watch = watch
        self.go = threading.Event()
        self.done = threading.Event()
        self.done.set()
        self.alive = True
        self.began: float | None = None
        watch.workers.add(self)
        self._spawn()

    def _spawn(self) -> None:
        self.thread = threading.Thread(target=self._loop, name=f"playful:{self.leaf.path}", daemon=True)
        self.thread.start()

    def _loop(self) -> None:
        try:
            while True:
                self.go.wait()
                self.go.clear()
                if not self.alive:
                    return
                self.began = time.perf_counter()
                try:
                    self.leaf.obj.tick()
                except BaseException as exc:  # user code: anything is a fault, reported by the engine thread
                    self.on_error(self.leaf, exc)
                self.began = None
                self.done.set()
        except BaseException as exc:  # the thread itself dies: the engine must not wait for it
            try:
                self.on_error(self.leaf, exc)
            except BaseException:  # noqa: B036 — dying anyway; done is set below
                pass
        finally:
            self.began = None
            self.thread = None  # the next request starts a new one
            self.done.set()

    @property
    def busy(self) -> bool:
        return not self.done.is_set()

    def request(self) -> None:
        if self.thread is None:  # died: replaced
            self._spawn()
        self.done.clear()
        self.go.set()

    def wait(self, timeout: float | None = None) -> bool:
        return self.done.wait(timeout)

    def close(self) -> None:
        self.alive = False
        self.watch.workers.discard(self)
        self.go.set()


class Lifecycle:
    """Starts, ticks and stops leaf objects; owns the set of running leaves.

    A leaf object gets ``memory``, ``robot`` and the engine's clock; a hook (or the
    leaf's class) that raises anything — any ``BaseException``: user code cannot end
    the run — goes to ``fault(statement instance, exception)``. Each hook marks
    ``watch`` while it runs. ``stop_grace``: wall seconds ``stop()`` waits for a
    threaded tick still under way.
    """

    def __init__(self, clock: "Clock", memory: "Memory", robot: Any, trace: "Trace", fault: Fault,
                 stop_grace: float, watch: Watch) -> None:
        self.watch = watch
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
        clock, watch = self.clock, self.watch
        watch.calls += 1
        watch.call = (START, leaf, None)
        try:
            obj = leaf.bound.cls()
            obj.memory = self.memory  # attributes: a user __setattr__ runs here too
            obj.robot = self.robot
            obj.target = leaf.statement.key
            obj._clock = lambda: clock.now
        except BaseException as exc:
            self.fault(leaf.statement, exc)
            return False
        finally:
            watch.call = None
        leaf.obj = obj
        return True

    def start(self, leaf: LeafInstance) -> bool:
        if not self.materialize(leaf):
            return False
        obj = leaf.obj
        leaf.running = True
        self.running.add(leaf)
        self.trace.event("start", path=leaf.path)
        leaf.next_due = self.clock.now
        watch = self.watch
        watch.calls += 1
        watch.call = (START, leaf, None)
        try:
            for name, default in leaf.bound.params.items():
                setattr(obj, name, leaf.params.get(name, getattr(type(obj), name, default)))
            obj.start()
        except BaseException as exc:
            watch.call = None
            self.fault(leaf.statement, exc)
            self.stop(leaf)
            return False
        watch.call = None
        if leaf.bound.threaded and leaf.worker is None:
            leaf.worker = Worker(leaf, self._thread_error, watch)
        return True

    def stop(self, leaf: LeafInstance) -> None:
        if not leaf.running:
            return
        leaf.running = False
        self.running.discard(leaf)
        if leaf.worker is not None:
            leaf.worker.wait(self.stop_grace)
            self._report_thread_errors_of(leaf)  # a tick that ended meanwhile (at shutdown too)
        watch = self.watch
        watch.calls += 1
        watch.call = (STOP, leaf, None)
        try:
            leaf.obj.stop()
        except BaseException as exc:
            watch.call = None
            self.fault(leaf.statement, exc)
        watch.call = None
        self.trace.event("stop", path=leaf.path)

    # -- ticking
    def tick(self, leaf: LeafInstance, now: float) -> None:
        period = leaf.period
        leaf.next_due = now if period is None else (math.floor(now / period + EPSILON) + 1) * period
        if leaf.worker is not None:
            if not leaf.worker.busy:
                leaf.worker.request()
            return
        watch = self.watch
        watch.calls += 1
        watch.call = leaf.tick_mark
        try:
            leaf.obj.tick()
        except BaseException as exc:
            watch.call = None
            self.fault(leaf.statement, exc)
            self.stop(leaf)
        watch.call = None

    def wait_for_threads(self, leaves) -> None:
        """Lock-step: every threaded tick requested this tick has returned."""
        if self.watch.workers:  # else no leaf has a worker
            for leaf in leaves:
                if leaf.worker is not None:
                    leaf.worker.wait()
        self.report_thread_errors()

    def _thread_error(self, leaf: LeafInstance, exc: BaseException) -> None:
        with self._errors_lock:
            self.thread_errors.append((leaf, exc))

    def report_thread_errors(self) -> None:
        if not self.thread_errors:  # one read: an error added meanwhile is reported next time
            return
        with self._errors_lock:
            errors, self.thread_errors = self.thread_errors, []
        for leaf, exc in errors:
            self.fault(leaf.statement, exc)
            self.stop(leaf)

    def _report_thread_errors_of(self, leaf: LeafInstance) -> None:
        with self._errors_lock:
            mine = [exc for errant, exc in self.thread_errors if errant is leaf]
            if mine:
                self.thread_errors = [entry for entry in self.thread_errors if entry[0] is not leaf]
        for exc in mine:
            self.fault(leaf.statement, exc)

    def close(self, leaf: LeafInstance) -> None:
        if leaf.worker is not None:
            leaf.worker.close()
            leaf.worker = None

"""Events indexed by engine time, for the page's "now" and any time scrubbed to.

A :class:`History` applies events one after another to a :class:`~playful.graph.snapshot.Replay`
(the state now) and keeps, every :data:`CHECKPOINT_EVERY` events, a copy of that state
with the position of the next event. The state at any time t is the last checkpoint at or
before t, with the events after it re-read up to t: from memory for a live run
(:class:`MemoryEvents`), or from the trace file at a byte offset (:class:`FileEvents`), so
a long trace is never held whole. It also keeps the timeline: one lane per leaf with its
running and blocked intervals, the machines' switches, faults and commands.
"""

from __future__ import annotations

import bisect
import itertools
import os
import threading
from collections import deque
from pathlib import Path
from typing import Any, Iterator

from .. import fs
from ..graph.snapshot import Replay
from ..traces.lines import TraceError, parse_line

CHECKPOINT_EVERY = 2048
_LANE_EVENTS = frozenset(("start", "stop", "blocked", "unblocked", "switch", "fault", "command", "initial",
                          "break"))
MAX_MARKS = 20_000  # switches/faults/commands kept for the timeline
REWRITTEN = "was truncated or replaced while viewed"
#: The lanes' summaries: gaps shorter than each of these (seconds) merged, a factor 2 apart.
RESOLUTIONS = tuple(0.05 * 2 ** j for j in range(14))
MERGED_PIXELS = 2   # a timeline merges gaps of up to this many pixels
MAX_LANES = 400     # lanes a timeline sends at most (the page asks for those it shows)


class MemoryEvents:
    """A live run's events, kept in memory; a position is an index."""

    def __init__(self) -> None:
        self.events: list[dict[str, Any]] = []

    def add(self, event: dict[str, Any]) -> int:
        self.events.append(event)
        return len(self.events) - 1

    def read_from(self, position: int) -> Iterator[dict[str, Any]]:
        events = self.events
        for i in range(position, len(events)):
            yield events[i]


class FileEvents:
    """A trace file's events, read where they are; a position is a byte offset. The file read
    is the one first read (a trace replaced since, by the next run's, is a :class:`TraceError`)."""

    def __init__(self, path: Path) -> None:
        self.path = path
        self.identity: tuple[int, int] | None = None  # (device, inode) of the file indexed
        self.length = 0                               # bytes of it indexed so far

    def read_from(self, position: int) -> Iterator[dict[str, Any]]:
        with fs.open_regular(self.path) as f:
            info = os.fstat(f.fileno())
            if self.identity is None:
                self.identity = (info.st_dev, info.st_ino)
            if (info.st_dev, info.st_ino) != self.identity or info.st_size < max(position, self.length):
                raise TraceError(f"{self.path} {REWRITTEN}")
            f.seek(position)
            for line in f:
                if not line.endswith(b"\n"):
                    return  # a line still being written
                if line.strip():
                    try:
                        yield parse_line(line)
                    except ValueError as exc:  # the file changed under the index (rewritten)
                        raise TraceError(f"{self.path} {REWRITTEN} ({exc})") from None


class Lane:
    """One leaf's running and blocked intervals ([start, end]; end None while it lasts)."""

    __slots__ = ("running", "blocked")

    def __init__(self) -> None:
        self.running = Intervals()
        self.blocked = Intervals()


class Track(list):
    """[start, end] pairs in time order (end None while the last one lasts), with their
    starts (to bisect) kept alongside."""

    __slots__ = ("starts",)

    def __init__(self) -> None:
        super().__init__()
        self.starts: list[float] = []

    def add(self, start: float, end: float | None) -> None:
        self.append([start, end])
        self.starts.append(start)


class Summary(Track):
    """A track's intervals with the gaps shorter than ``resolution`` seconds merged, made from
    its closed intervals as they come (``seen``: how many of them it holds)."""

    __slots__ = ("resolution", "seen")

    def __init__(self, resolution: float) -> None:
        super().__init__()
        self.resolution = resolution
        self.seen = 0

    def catch_up(self, track: Track, closed: int) -> None:
        resolution = self.resolution
        for i in range(self.seen, closed):
            start, end = track[i]
            if self and start - self[-1][1] < resolution:
                self[-1][1] = max(self[-1][1], end)
            else:
                self.add(start, end)
        self.seen = closed


class Intervals(Track):
    """One kind of a lane's intervals (running or blocked) at full resolution, and summaries
    of them at each of :data:`RESOLUTIONS`, each made the first time a timeline reads it and
    kept up to date after (adding an event costs nothing more): a timeline of any span reads
    the coarsest summary whose merged gaps are under :data:`MERGED_PIXELS` of its pixels, so
    the whole run of a long trace is about as quick to answer as a second of it."""

    __slots__ = ("summaries",)

    def __init__(self) -> None:
        super().__init__()
        self.summaries: dict[float, Summary] = {}

    def open(self, t: float) -> None:
        self.add(t, None)

    def close(self, t: float) -> None:
        if self and self[-1][1] is None:
            self[-1][1] = t

    @property
    def is_open(self) -> bool:
        return bool(self) and self[-1][1] is None

    def at(self, step: float) -> tuple[Track, list[list]]:
        """(the coarsest track whose merged gaps are under ``MERGED_PIXELS * step``, the
        intervals after it: the last one while it lasts). Call under the history's lock."""
        index = bisect.bisect_right(RESOLUTIONS, MERGED_PIXELS * step)
        if index == 0:
            return self, []
        resolution = RESOLUTIONS[index - 1]
        summary = self.summaries.get(resolution)
        if summary is None:
            summary = self.summaries[resolution] = Summary(resolution)
        closed = len(self) - 1 if self.is_open else len(self)
        summary.catch_up(self, closed)
        return summary, self[closed:]


class History:
    """Every event of one run, applied in order. A live engine's thread only queues its
    events (:meth:`add`, cheap); readers apply what is queued (:meth:`catch_up`) before they
    read, under :attr:`lock`."""

    def __init__(self, source=None) -> None:
        self.source = source if source is not None else MemoryEvents()
        self.head = Replay()
        self.lock = threading.Lock()
        self.checkpoints: list[tuple[float, int, Replay]] = [(0.0, 0, Replay())]
        self.count = 0
        self._version = 0
        self._queue: deque[dict[str, Any]] = deque()
        self.lanes: dict[str, Lane] = {}
        self._sorted_paths: list[str] = []
        self._summaries = threading.Lock()
        self.marks: list[dict[str, Any]] = []   # switch, fault, command, break events
        self.breaks: list[dict[str, Any]] = []  # the break events (the banner at their tick)
        self.faults: dict[str, list[tuple[float, str]]] = {}  # path -> (time, error) of its faults
        self._end = 0.0
        self.finished = False     # the run has ended (or the trace is complete)
        self.error: str | None = None

    @property
    def version(self) -> int:
        """Changes whenever an event is added (applied or not yet)."""
        return self._version + len(self._queue)

    def touch(self) -> None:
        """Say that something else changed (the run ended): readers redraw."""
        self._version += 1

    @property
    def end(self) -> float:
        self.catch_up()
        return self._end

    # -- writing
    def add(self, event: dict[str, Any]) -> None:
        """Queue one event of a live run (kept by :class:`MemoryEvents`); any thread."""
        self._queue.append(event)

    def add_at(self, event: dict[str, Any], position: int) -> None:
        """Apply one event found at ``position`` of a file source."""
        with self.lock:
            self._apply(event, position)
        self._version += 1

    def catch_up(self) -> None:
        """Apply the queued events, in order."""
        queue = self._queue
        if not queue:
            return
        with self.lock:
            while queue:
                event = queue.popleft()
                self._apply(event, self.source.add(event))
                self._version += 1

    def _apply(self, event: dict[str, Any], position: int) -> None:
        count = self.count
        if count and not count % CHECKPOINT_EVERY:
            self.checkpoints.append((self.head.t, position, self.head.copy()))
        self.head.apply(event)
        if event["ev"] in _LANE_EVENTS:
            self._lanes(event)
        self.count = count + 1
        t = event["t"]
        if t > self._end:
            self._end = t

    def _lanes(self, e: dict[str, Any]) -> None:
        ev = e["ev"]
        if ev in ("start", "stop", "blocked", "unblocked"):
            lane = self.lanes.get(e["path"])
            if lane is None:
                lane = self.lanes[e["path"]] = Lane()
            t = e["t"]
            if ev == "start":
                lane.blocked.close(t)
                lane.running.open(t)
            elif ev == "stop":
                lane.running.close(t)
            elif ev == "blocked":
                if not lane.blocked.is_open:
                    lane.blocked.open(t)
            else:
                lane.blocked.close(t)
        else:
            if ev == "fault":
                self.faults.setdefault(e["path"], []).append((e["t"], str(e.get("error", ""))))
            elif ev == "break" and len(self.breaks) < MAX_MARKS:
                self.breaks.append(e)
            if len(self.marks) < MAX_MARKS:
                self.marks.append(e)

    # -- reading
    def state_at(self, t: float | None = None) -> Replay:
        """The state at engine time ``t`` (None: now, the last event's)."""
        self.catch_up()
        with self.lock:
            if t is None or t >= self._end:
                return self.head.copy()
            times = [c[0] for c in self.checkpoints]
            index = max(0, bisect.bisect_right(times, t - 1e-9) - 1)
            _, position, state = self.checkpoints[index]
            state = state.copy()
            limit = self.count
            seen = (index * CHECKPOINT_EVERY) if index else 0
        try:
            for event in self.source.read_from(position):
                if event["t"] > t + 1e-9 or seen >= limit:
                    break
                state.apply(event)
                seen += 1
        except (TraceError, OSError) as exc:  # the page says so, and shows what was read
            self.fail(str(exc))
        state.t = t
        return state

    def fail(self, reason: str) -> None:
        """Say on the page why the events stop here (the first reason is kept)."""
        if self.error is None:
            self.error = reason
        self.touch()

    def timeline(self, t0: float, t1: float, width: int = 1000, first: int = 0,
                 count: int = MAX_LANES) -> dict[str, Any]:
        """The lanes ``first`` to ``first + count`` (in path order) between ``t0`` and ``t1``,
        gaps shorter than a pixel (of ``width``) merged, read from the lanes' summaries; every
        lane's path, and the switches, faults and commands in that span."""
        # Read without the lock: the writer only appends intervals and closes the last one.
        step = max((t1 - t0) / max(width, 1), 1e-9)
        end = self.end  # caught up
        paths = self._paths()
        first = max(0, min(first, len(paths)))
        shown_lanes = paths[first:first + max(0, min(count, MAX_LANES))]
        lanes = self.lanes
        marks = self.marks
        begin = bisect.bisect_left(marks, t0 - 1e-9, key=_time)
        shown = []
        for m in itertools.islice(marks, begin, None):
            if m["t"] > t1 + 1e-9 or len(shown) >= 2000:
                break
            shown.append(m)
        return {"t0": t0, "t1": t1, "end": end, "paths": paths, "first": first,
                "lanes": [self._lane(path, lanes[path], t0, t1, step, end) for path in shown_lanes],
                "marks": shown}

    def _lane(self, path: str, lane: Lane, t0: float, t1: float, step: float, end: float) -> dict[str, Any]:
        with self._summaries:  # two pages may read the same summary
            running, blocked = lane.running.at(step), lane.blocked.at(step)
        return {"path": path, "running": _window(*running, t0, t1, step, end),
                "blocked": _window(*blocked, t0, t1, step, end)}

    def breaks_at(self, t: float, within: float) -> list[dict[str, Any]]:
        """The ``break`` events traced less than ``within`` seconds from ``t`` (the tick shown)."""
        self.catch_up()
        breaks = self.breaks
        begin = bisect.bisect_left(breaks, t - within + 1e-9, key=_time)
        return list(itertools.takewhile(lambda e: e["t"] < t + within - 1e-9, itertools.islice(breaks, begin, None)))

    def fault_error(self, path: str, t: float) -> str | None:
        """The error of ``path``'s last fault at or before ``t``, or None."""
        faults = self.faults.get(path)
        if not faults:
            return None
        i = bisect.bisect_right(faults, t + 1e-9, key=_first)
        return faults[i - 1][1] if i else None

    def _paths(self) -> list[str]:
        """Every lane's path, sorted (kept while no lane is added)."""
        cached = self._sorted_paths
        if len(cached) != len(self.lanes):
            cached = self._sorted_paths = sorted(self.lanes)
        return cached


def _time(event: dict[str, Any]) -> float:
    return event["t"]


def _first(pair: tuple[float, str]) -> float:
    return pair[0]


def _window(intervals: Track, tail: list[list], t0: float, t1: float, step: float,
            end: float) -> list[list[float]]:
    """Intervals (``intervals``, then ``tail``) overlapping [t0, t1], clipped, and merged where
    a gap is under ``step``."""
    count = len(intervals.starts)
    first = max(0, bisect.bisect_right(intervals.starts, t0, 0, count) - 1)
    out: list[list[float]] = []
    for start, stop in itertools.chain(itertools.islice(intervals, first, None), tail):
        if start > t1:
            break
        stop = end if stop is None else stop
        if stop < t0:
            continue
        a, b = max(start, t0), min(stop, t1)
        if out and a - out[-1][1] < step:
            out[-1][1] = max(out[-1][1], b)
        else:
            out.append([a, b])
    return out


def _rewritten(path: Path, opened: os.stat_result, read: int) -> bool:
    """Whether the file at ``path`` is no longer the one opened, or was cut below what was read."""
    try:
        now = os.stat(path)
    except OSError:
        return True
    return (now.st_dev, now.st_ino) != (opened.st_dev, opened.st_ino) or now.st_size < read


def index_file(path: Path, history: History, follow: threading.Event | None = None,
               poll: float = 0.25) -> None:
    """Read a trace file into ``history`` by byte offset (no copy of its events is kept);
    with ``follow`` (an Event that ends it when set), go on reading what is appended."""
    position = 0
    number = 0
    pending = b""
    source = history.source if isinstance(history.source, FileEvents) else FileEvents(path)
    with fs.open_regular(path) as f:
        opened = os.fstat(f.fileno())
        source.identity = (opened.st_dev, opened.st_ino)
        while True:
            chunk = f.readline()
            if chunk:
                pending += chunk
                if not pending.endswith(b"\n"):
                    continue  # a line still being written
                line, start = pending, position
                position += len(pending)
                source.length = position
                pending = b""
                number += 1
                if not line.strip():
                    continue
                try:
                    event = parse_line(line)
                except ValueError as exc:
                    raise TraceError(f"{path}:{number}: {exc}") from None
                history.add_at(event, start)
                continue
            if follow is None or follow.wait(poll):
                break
            if _rewritten(path, opened, position + len(pending)):
                raise TraceError(f"{path} {REWRITTEN}")
    history.finished = True
    history.touch()

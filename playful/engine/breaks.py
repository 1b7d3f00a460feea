"""Breakpoints (docs/cli.md, docs/web.md): the run pauses at the tick where something happens.

A breakpoint is a pattern and what it waits for (``on``):

- ``start``, ``stop``, ``fault``, ``blocked``: a statement instance whose path matches the
  pattern (``*`` within one segment, ``**`` any number of segments, as ``playful.testing``'s
  mocks read them) starts or stops running (a leaf; for a composite: becomes active or
  inactive), faults, or is denied a resource;
- ``enter``: the state whose path matches is entered (its machine's first state, or a switch to it);
- ``push``, ``delete``: a memory key matching the pattern (``ball:*``) is pushed or deleted.

Nothing is on the engine's path while there is no breakpoint: the first one subscribes to
the trace (and, for keys, to the memory) and adds an ``after_tick`` hook; the last one
removed takes them away again. What matched during a tick is traced at its end as
``break`` events (``path`` or ``key``, ``on``, ``pattern``), then every ``on_break``
listener hears of it: a live view pauses there, a terminal asks what to do.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Any, Callable, NamedTuple

from ..ir.paths import any_key_pattern, compile_pattern
from .compile import CDefinition, CStatement
from .instances import key_text, walk_instances

ON_PATH = ("start", "stop", "fault", "blocked", "enter")
ON_KEY = ("push", "delete")
ON = ON_PATH + ON_KEY
DEFAULT_ON = "start"

#: The trace events each kind of breakpoint answers.
_EVENTS = {"start": ("start", "active"), "stop": ("stop", "inactive"), "fault": ("fault",),
           "blocked": ("blocked",), "enter": ("initial", "switch")}
_MISSING = object()
_CACHE_SIZE = 10_000


class BreakError(ValueError):
    """A breakpoint that cannot be read (the message names it and says why)."""


@dataclass(frozen=True)
class Breakpoint:
    """A pattern (a path, or for ``push``/``delete`` a key) and what to break on."""

    pattern: str
    on: str = DEFAULT_ON

    @property
    def keyed(self) -> bool:
        """Whether it watches memory keys (else statement paths)."""
        return self.on in ON_KEY

    @property
    def text(self) -> str:
        """As ``--break`` takes it: ``PATTERN:ON``."""
        return f"{self.pattern}:{self.on}"

    def as_fields(self) -> dict[str, str]:
        return {"key" if self.keyed else "path": self.pattern, "on": self.on}


def parse_break(text: str) -> Breakpoint:
    """``PATH[:ON]`` (``ON`` one of :data:`ON`, default ``start``), checked. A key's own ``:``
    sits inside ``[...]`` in a path, so only a last ``:`` outside brackets names ``ON``."""
    pattern, on = text, DEFAULT_ON
    head, colon, tail = text.rpartition(":")
    if colon and "]" not in tail and "/" not in tail:
        pattern, on = head, tail
    return checked(pattern, on, shown=text)


def checked(pattern: Any, on: Any, shown: str | None = None) -> Breakpoint:
    """A breakpoint of ``pattern`` and ``on``, or a :class:`BreakError` saying what is wrong."""
    shown = shown if shown is not None else f"{pattern}:{on}"
    if on not in ON:
        raise BreakError(f"{shown!r}: break on one of {', '.join(ON)}, not {on!r}")
    if not isinstance(pattern, str) or not pattern:
        raise BreakError(f"{shown!r}: the {'key' if on in ON_KEY else 'path'} pattern is empty")
    problem = key_problem(pattern) if on in ON_KEY else path_problem(pattern)
    if problem is not None:
        raise BreakError(f"{shown!r}: {problem}")
    return Breakpoint(pattern, on)


def path_problem(pattern: str) -> str | None:
    """Why ``pattern`` is not a path pattern, or None."""
    if len(pattern) > 4096 or any(ord(c) < 32 for c in pattern):
        return "not a path pattern (too long, or control characters)"
    for segment in pattern.split("/"):
        if not segment:
            return "a path has no empty segment (no '//', no '/' at either end)"
        if "**" in segment and segment != "**":
            return "'**' stands alone between slashes"
        if segment.count("[") != segment.count("]") or not _BRACKETS.fullmatch(segment):
            return "a key in a path is written [type:id], after the node's name"
    return None


_BRACKETS = re.compile(r"[^\[\]]*(\[[^\[\]/]+:[^\[\]/]*\])?")


def key_problem(pattern: str) -> str | None:
    """Why ``pattern`` is not a key pattern (``type:id``, ``*`` for any part), or None."""
    type_name, colon, _ = pattern.partition(":")
    if not colon or not type_name or "/" in pattern or len(pattern) > 4096:
        return "a key pattern is written type:id ('ball:*' for every ball)"
    return None


class Hit(NamedTuple):
    """What a breakpoint matched: its path (or key) and the breakpoint."""

    point: Breakpoint
    where: str   # the statement instance's path, or the key


class Breakpoints:
    """The breakpoints of one engine, and the hooks that watch for them while there are any.

    ``on_break`` listeners get the hits of one tick (or of the page's commands applied
    between two ticks) after their ``break`` events are traced."""

    def __init__(self, engine) -> None:
        self.engine = engine
        self.points: tuple[Breakpoint, ...] = ()
        self.on_break: list[Callable[[list[Hit]], None]] = []
        self._hits: list[Hit] = []
        self._by_event: dict[str, list[tuple[re.Pattern[str], Breakpoint]]] = {}
        self._keys: list[tuple[re.Pattern[str], Breakpoint]] = []
        self._seen: dict[tuple[str, str], Breakpoint | None] = {}
        self._listening = False
        self._memory_heard = False

    # -- the set
    def add(self, point: Breakpoint) -> bool:
        """Watch for ``point`` too; False when it is there already."""
        if point in self.points:
            return False
        self.points += (point,)
        self._rebuild()
        return True

    def remove(self, point: Breakpoint) -> bool:
        """Stop watching for ``point``; False when it was not there."""
        if point not in self.points:
            return False
        self.points = tuple(p for p in self.points if p != point)
        self._rebuild()
        return True

    def _rebuild(self) -> None:
        self._by_event, self._keys, self._seen = {}, [], {}
        for point in self.points:
            if point.keyed:
                self._keys.append((compile_pattern(point.pattern), point))
                continue
            regex = compile_pattern(point.pattern)
            for ev in _EVENTS[point.on]:
                self._by_event.setdefault(ev, []).append((regex, point))
        self._hook(bool(self.points))

    def _hook(self, wanted: bool) -> None:
        engine = self.engine
        if wanted and not self._listening:
            engine.trace.subscribe(self._heard)
            engine.after_tick.append(self._after_tick)
            self._listening = True
        elif not wanted and self._listening:
            engine.trace.unsubscribe(self._heard)
            engine.after_tick.remove(self._after_tick)
            self._listening = False
        if bool(self._keys) != self._memory_heard:
            if self._keys:
                engine.memory.subscribe(self._memory)
            else:
                engine.memory.unsubscribe(self._memory)
            self._memory_heard = bool(self._keys)

    # -- hearing
    def _heard(self, record: dict[str, Any]) -> None:
        ev = record["ev"]
        matchers = self._by_event.get(ev)
        if matchers is None:
            return
        path = record.get("path")
        if ev == "initial" or ev == "switch":  # the path of the state entered
            state = record["state" if ev == "initial" else "to"]
            path = f"{path}/{state}" if path else state
        if not isinstance(path, str):
            return
        seen = self._seen
        point = seen.get((ev, path), _MISSING)
        if point is _MISSING:
            point = next((p for regex, p in matchers if regex.match(path)), None)
            if len(seen) >= _CACHE_SIZE:
                seen.clear()
            seen[(ev, path)] = point
        if point is not None:
            self._hits.append(Hit(point, path))

    def _memory(self, event: str, key, scheme) -> None:
        if not self._keys:
            return
        text = key_text(key)
        for regex, point in self._keys:
            if point.on == event and regex.match(text):
                self._hits.append(Hit(point, text))
                return

    def _after_tick(self, engine) -> None:
        if self._hits:
            self.flush()

    def flush(self) -> list[Hit]:
        """Trace what matched since the last flush as ``break`` events, at the trace's time,
        and tell the ``on_break`` listeners; the hits."""
        hits, self._hits = self._hits, []
        if not hits:
            return hits
        event = self.engine.trace.event
        for point, where in hits:
            event("break", **{"key" if point.keyed else "path": where}, on=point.on, pattern=point.pattern)
        for listener in list(self.on_break):
            listener(hits)
        return hits

    # -- where, for people
    def location(self, hit: Hit) -> str | None:
        """``file:line:column`` of the statement a hit is at (None for a key)."""
        if hit.point.keyed:
            return None
        engine = self.engine
        for _, inst in walk_instances(engine.root):
            if inst.path == hit.where:
                span = inst.statement.span
                if span is None:
                    return None
                sources = engine.program.sources
                name = sources[span.source].path if span.source < len(sources) else "?"
                return f"{name}:{span.line}:{span.column}"
        return None


def statement_paths(root: CDefinition) -> list[tuple[str, CStatement]]:
    """Every statement of the program under ``root`` with its path; a targeting statement's
    key is ``[type:*]`` (its instances come and go with the memory)."""
    found: list[tuple[str, CStatement]] = []
    stack: list[tuple[CDefinition, str, int]] = [(root, "", 0)]
    while stack:
        body, prefix, depth = stack.pop()
        for statement in body.statements:
            segment = statement.segment + (f"[{statement.targeting}:*]" if statement.targeting else "")
            path = f"{prefix}/{segment}" if prefix else segment
            found.append((path, statement))
            if statement.definition is not None and depth < 256:
                stack.append((statement.definition, path, depth + 1))
    return found


def matches_nothing(root: CDefinition, point: Breakpoint) -> bool:
    """Whether a path breakpoint can never match a statement of the program (``enter``: a
    state); a key breakpoint may match any key pushed, so never."""
    if point.keyed:
        return False
    regex = any_key_pattern(point.pattern)
    return not any(regex.match(path) and (point.on != "enter" or statement.state)
                   for path, statement in statement_paths(root))

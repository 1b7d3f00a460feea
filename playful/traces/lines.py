"""The shape of a trace line (docs/trace.md), checked in one place for every tool that reads
traces: snapshots (``playful graph --trace``), ``playful trace summary|timeline``, the web
view, ``playful run --commands``.

A trace is input like any other (docs/trust.md): a line is a JSON object of bounded size and
nesting, ``t`` a finite engine time from 0 to :data:`MAX_TIME`, ``ev`` a name, and the fields an
event of that name is read for of the type they are written with (:data:`FIELDS`). A line that is
not is a :class:`TraceError` naming the file and the line; nothing a trace holds reaches a tool
as a shape it does not expect.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator
from pathlib import Path
from typing import Any

from .. import fs
from .. import untrusted
from ..untrusted import InputError, loads

MAX_TIME = 1e12            # engine seconds: no run is longer (a run refuses over 10^12 ticks)
MAX_FREQUENCY = 1e6        # Hz, as ``playful run --frequency`` allows
MAX_LINE_BYTES = 64 << 20  # one event's JSON text (a scheme of a camera picture fits)
MAX_DEPTH = 200            # arrays and objects inside one another in one event


class TraceError(Exception):
    """A trace file that cannot be read (the message says where)."""


def _text(value: Any) -> bool:
    return isinstance(value, str)


def _text_or_none(value: Any) -> bool:
    return value is None or isinstance(value, str)


def _number(value: Any) -> bool:
    """A JSON number a float holds, finite (never a bool): what :func:`untrusted.number` takes."""
    try:
        untrusted.number(value, "a value")
    except InputError:
        return False
    return True


def _frequency(value: Any) -> bool:
    return _number(value) and 0 < value <= MAX_FREQUENCY


def _duration(value: Any) -> bool:
    return value is None or (_number(value) and 0 <= value <= MAX_TIME)


def _object(value: Any) -> bool:
    return isinstance(value, dict)


def _list(value: Any) -> bool:
    return isinstance(value, list)


# event -> field -> (required, check, what it must be). Each event is read for these fields only;
# other fields, and events not named here (samples, a robot's own), need only ``t`` and ``ev``.
# A new event kind a tool reads joins this table.
Check = Callable[[Any], bool]
_PATH = {"path": (True, _text, "text")}
FIELDS: dict[str, dict[str, tuple[bool, Check, str]]] = {
    "run": {"frequency": (False, _frequency, f"a number above 0 and at most {MAX_FREQUENCY:g}"),
            "duration": (False, _duration, f"null or a number from 0 to {MAX_TIME:g}"),
            "script": (False, _text_or_none, "text"), "ir_sha256": (False, _text_or_none, "text"),
            "imports": (False, _list, "a list"), "sim": (False, _text_or_none, "text")},
    "start": _PATH, "stop": _PATH, "active": _PATH, "inactive": _PATH, "unblocked": _PATH,
    "fault": {**_PATH, "error": (False, _text, "text")},
    "blocked": {**_PATH, "resource": (True, _text, "text"), "by": (True, _text, "text")},
    "spawn": {**_PATH, "key": (True, _text, "text")},
    "despawn": {**_PATH, "key": (True, _text, "text")},
    "initial": {**_PATH, "state": (True, _text, "text")},
    "switch": {**_PATH, "to": (True, _text, "text"), "from": (False, _text_or_none, "text")},
    "eval": {**_PATH, "clause": (False, _text, "text")},
    "push": {"key": (True, _text, "text")},
    "delete": {"key": (True, _text, "text")},
    "command": {"command": (True, _text, "text"), "key": (False, _text, "text"),
                "scheme": (False, _object, "an object")},
    "break": {"on": (True, _text, "text"), "pattern": (True, _text, "text"),
              "path": (False, _text, "text"), "key": (False, _text, "text")},
    "reload": {"ir_sha256": (False, _text_or_none, "text"), "files": (False, _list, "a list")},
}


def event_problem(event: Any) -> str | None:
    """Why ``event`` (a line's JSON value) is not a trace event a tool can read, or None."""
    if not isinstance(event, dict) or "t" not in event or "ev" not in event:
        return "not a trace event (needs 't' and 'ev')"
    ev, t = event["ev"], event["t"]
    if not isinstance(ev, str):
        return "'ev' is not text"
    if not _number(t):
        return "'t' is not a finite number"
    if not 0 <= t <= MAX_TIME:
        return f"'t' is {t:g}, outside 0 to {MAX_TIME:g} s"
    for name, (required, check, what) in FIELDS.get(ev, {}).items():
        if (name not in event and not required) or (name in event and check(event[name])):
            continue
        if what == "text":
            return f"{_a(ev)} event needs the text field {name!r}"
        if name not in event:
            return f"{_a(ev)} event needs the field {name!r} ({what})"
        return f"the {name!r} of {_a(ev)} event must be {what}"
    return None


def _a(ev: str) -> str:
    return f"{'an' if ev[:1] in 'aeiou' else 'a'} {ev!r}"


def parse_line(line: bytes | str) -> dict[str, Any]:
    """One line's event; a :class:`ValueError` says why it is not one (not JSON, too large,
    nested too deeply, a shape :func:`event_problem` refuses)."""
    try:
        event = loads(line, max_bytes=MAX_LINE_BYTES, max_depth=MAX_DEPTH)
    except InputError as exc:
        reason = str(exc)
        if not reason.startswith("not JSON"):  # too large or too deep to read
            reason = f"not JSON this tool reads ({reason.replace('message ', 'a line ')})"
        raise ValueError(reason) from None
    problem = event_problem(event)
    if problem is not None:
        raise ValueError(problem)
    return event


def numbered_events(lines: Iterable[bytes], where: str) -> Iterator[tuple[int, dict[str, Any]]]:
    """(line number, event) of ``lines`` (blank lines skipped); a :class:`TraceError` names
    ``where`` and the number of the first line that is not an event."""
    for number, line in enumerate(lines, 1):
        if not line.strip():
            continue
        try:
            yield number, parse_line(line)
        except ValueError as exc:
            raise TraceError(f"{where}:{number}: {exc}") from None


def read_numbered(path: Path) -> list[tuple[int, dict[str, Any]]]:
    """(line number, event) of every event of a trace file; a :class:`TraceError` says why it
    cannot be read (a FIFO, a device, a name too long) or names the first line that is not one."""
    try:
        data = fs.read_regular(path)
    except OSError as exc:
        raise TraceError(f"{path}: cannot read: {exc.strerror or exc}") from exc
    return list(numbered_events(data.splitlines(), str(path)))


def read_trace(path: Path) -> list[dict[str, Any]]:
    """The events of a trace file (:func:`read_numbered`, without the numbers)."""
    return [event for _, event in read_numbered(path)]

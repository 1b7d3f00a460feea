"""Trace values (SPEC §12): what each clause evaluated to, and what memory held.

``eval`` events (``path`` of the statement instance, ``clause``: ``whenever``,
``priority#N`` or ``switch#N``, 1-based, and ``value``) at a clause's first evaluation
and whenever its value changes; ``push`` / ``delete`` events (``key``; ``scheme``: the
scheme's fields as JSON). A ``priority#N`` clause's value is the priority it gives when
its ``if`` holds (or it has none), else ``false``. Constant priorities are never
evaluated and give no event (the IR says them).

Nothing here is on the engine's path unless asked for: :func:`record_values` wraps the
compiled clauses and the memory's ``push``/``delete`` of one engine, and only then.
Values go to ``emit`` (the trace's ``event`` to record them, or its ``note`` to tell
only its listeners) and stay readable in :attr:`ValueRecorder.last`.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any, Callable

from ..api import Key
from .instances import Composite, key_text

_UNSEEN = object()
MAX_DEPTH = 32


def to_json(value: Any, depth: int = 0) -> Any:
    """A scheme (or a value in it) as JSON data: dataclass, named tuple, mapping or ``vars()``;
    numpy values as numbers or lists; anything else as its ``str``."""
    if value is None or isinstance(value, (bool, int, str)):
        return value
    if isinstance(value, float):
        return value if math.isfinite(value) else str(value)
    if depth > MAX_DEPTH:
        return str(value)
    depth += 1
    if isinstance(value, dict):
        return {str(k): to_json(v, depth) for k, v in value.items()}
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {f.name: to_json(getattr(value, f.name), depth) for f in dataclasses.fields(value)}
    if isinstance(value, tuple) and hasattr(value, "_asdict"):
        return {k: to_json(v, depth) for k, v in value._asdict().items()}
    if isinstance(value, (list, tuple, set, frozenset)):
        return [to_json(v, depth) for v in value]
    if type(value).__module__ == "numpy":
        tolist = getattr(value, "tolist", None)
        if tolist is not None:
            return to_json(tolist(), depth)
    try:
        fields = vars(value)
    except TypeError:
        return str(value)
    return {str(k): to_json(v, depth) for k, v in fields.items() if not str(k).startswith("_")}


def _scalar(value: Any) -> Any:
    """A clause's value as JSON: bool, number, or the strings ``inf``/``-inf``/``nan``."""
    if value is True or value is False:
        return value
    try:
        number = float(value)
    except (TypeError, ValueError):
        return str(value)
    if not math.isfinite(number):
        return str(number)
    return int(number) if isinstance(value, int) or (type(value).__module__ == "numpy"
                                                      and getattr(value, "dtype", None) is not None
                                                      and value.dtype.kind in "iu") else number


class ValueRecorder:
    """Records one engine's clause values and memory changes into ``emit(ev, **fields)``.

    ``last``: statement instance path -> {clause: its latest value}."""

    def __init__(self, emit: Callable[..., None]) -> None:
        self.emit = emit
        self.last: dict[str, dict[str, Any]] = {}
        self._owner: dict[str, Any] = {}  # path -> the instance the values belong to

    def note(self, inst, clause: str, value: Any) -> None:
        path = inst.path
        values = self.last.get(path)
        if values is None or self._owner.get(path) is not inst:  # a new instance at this path
            values = self.last[path] = {}
            self._owner[path] = inst
        value = _scalar(value)
        previous = values.get(clause, _UNSEEN)
        if previous is _UNSEEN or previous != value or type(previous) is not type(value):
            values[clause] = value
            self.emit("eval", path=path, clause=clause, value=value)

    def clause(self, fn: Callable[[Any], Any], clause: str) -> Callable[[Any], Any]:
        def recorded(inst):
            value = fn(inst)
            self.note(inst, clause, value)
            return value
        return recorded

    def condition(self, fn: Callable[[Any], Any], clause: str) -> Callable[[Any], Any]:
        """A priority clause's ``if``: a False one is the clause's value ``false``."""
        def recorded(inst):
            holds = fn(inst)
            if not holds:
                self.note(inst, clause, False)
            return holds
        return recorded

    def forget(self, path: str) -> None:
        self.last.pop(path, None)
        self._owner.pop(path, None)

    # -- memory
    def wrap_memory(self, memory) -> None:
        push, delete = memory.push, memory.delete
        emit = self.emit

        def recorded_push(type_name, scheme, id=None):
            key = push(type_name, scheme, id)
            emit("push", key=key_text(key), scheme=to_json(scheme))
            return key

        def recorded_delete(key):
            present = key in memory
            delete(key)
            if present:
                emit("delete", key=key_text(Key(*key)))

        memory.push, memory.delete = recorded_push, recorded_delete


def _bodies(root: Composite):
    """Every compiled body of the program (each once), from the root composite's."""
    seen, stack = set(), [root.body]
    while stack:
        body = stack.pop()
        if id(body) in seen:
            continue
        seen.add(id(body))
        yield body
        stack.extend(s.definition for s in body.statements if s.definition is not None)


def record_values(engine, emit: Callable[..., None]) -> ValueRecorder:
    """Wrap ``engine``'s compiled clauses and memory so their values go to ``emit``."""
    recorder = ValueRecorder(emit)
    for body in _bodies(engine.root):
        for statement in body.statements:
            if statement.whenever is not None:
                statement.whenever = recorder.clause(statement.whenever, "whenever")
            if statement.constant_priority is None:
                statement.priorities = [
                    (recorder.condition(condition, f"priority#{n}") if condition is not None else None,
                     recorder.clause(value, f"priority#{n}"))
                    for n, (condition, value) in enumerate(statement.priorities, 1)]
            statement.transitions = [(target, recorder.clause(condition, f"switch#{n}"))
                                     for n, (target, condition) in enumerate(statement.transitions, 1)]
    recorder.wrap_memory(engine.memory)
    return recorder

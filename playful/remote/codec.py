"""Values of a shared memory on the wire (docs/memory.md): JSON ``{"scheme": {...}, "stamp": writer's
time.time(), "writer": id}``.

A local scheme is written as its fields, as ``--trace-values`` writes them (dataclass, named
tuple, mapping or ``vars()``; numpy values as numbers or lists; a non-finite number as the
string ``"inf"``, ``"-inf"`` or ``"nan"``; a scheme that has no fields as ``{"value": ...}``). A received
scheme is read as a :class:`~playful.api.Scheme` of its JSON fields (``s["x"]`` or ``s.x``, nested
likewise), as a local push of a ``dict`` is.
"""

from __future__ import annotations

import json
import time
from typing import Any, NamedTuple

from ..api import Scheme
from ..engine.values import to_json
from ..untrusted import MAX_DEPTH, InputError, json_depth, loads, number

#: Larger values from the network are dropped (bytes of JSON).
MAX_VALUE_BYTES = 1 << 20


class ValueProblem(ValueError):
    """A received value that is not a memory value (the reason as message)."""


class Value(NamedTuple):
    """A decoded memory value."""

    scheme: Scheme
    stamp: float
    writer: str


def scheme_fields(scheme: Any) -> dict[str, Any]:
    """The JSON object a scheme is written as (its fields, as the trace writes them)."""
    fields = to_json(scheme)
    return fields if isinstance(fields, dict) else {"value": fields}


def encode(scheme: Any, writer: str, stamp: float | None = None) -> bytes:
    """The wire value of a local push."""
    value = {"scheme": scheme_fields(scheme), "stamp": time.time() if stamp is None else stamp,
             "writer": writer}
    return json.dumps(value, separators=(",", ":"), allow_nan=False).encode()


def readable_writer(payload: bytes) -> str | None:
    """The ``writer`` of a value that could not be decoded, when it can still be read."""
    try:
        text = payload.decode("utf-8")
        data = json.loads(text) if json_depth(text) <= MAX_DEPTH + 1 else None  # NaN or not
    except (ValueError, RecursionError):
        return None
    writer = data.get("writer") if isinstance(data, dict) else None
    return writer if isinstance(writer, str) and writer else None


def decode(payload: bytes) -> Value:
    """A received value, checked (:class:`ValueProblem` saying why it is not one)."""
    if len(payload) > MAX_VALUE_BYTES:
        raise ValueProblem(f"value of {len(payload)} bytes is larger than {MAX_VALUE_BYTES}")
    try:
        data = loads(payload, max_bytes=MAX_VALUE_BYTES, max_depth=MAX_DEPTH + 1)  # the scheme: 100
    except InputError as exc:
        if "nested" in str(exc):
            raise ValueProblem(f"value nested over {MAX_DEPTH} levels inside its scheme") from None
        raise ValueProblem(str(exc)) from None
    if not isinstance(data, dict):
        raise ValueProblem("not a JSON object")
    scheme, stamp, writer = data.get("scheme"), data.get("stamp"), data.get("writer")
    if not isinstance(scheme, dict):
        raise ValueProblem('"scheme" is not an object')
    try:
        stamp = number(stamp, '"stamp"')
    except InputError as exc:
        raise ValueProblem(str(exc) if "too large" in str(exc) else '"stamp" is not a finite number') from None
    if not isinstance(writer, str) or not writer:
        raise ValueProblem('"writer" is not a non-empty string')
    return Value(Scheme(scheme), stamp, writer)

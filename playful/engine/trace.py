"""The trace (SPEC §8): one JSON object per line, each with ``t`` (engine time) and ``ev``.

Events: ``start``/``stop`` (a leaf began/ceased running), ``switch`` (a
machine's parent ``path``, ``from``, ``to``), ``spawn``/``despawn`` (targeted
instance ``path``, ``key``), ``fault`` (``path``, ``error``), ``active``/
``inactive`` (a composite statement instance's activation changed),
``blocked``/``unblocked`` (an active leaf denied a resource: ``resource``, ``by``),
``initial`` (a machine's first state, ``path``, ``state``), ``sample`` (a
sim's ground truth), and a first ``run`` record with the run's settings. Nothing in a lock-step trace varies between runs.
"""

from __future__ import annotations

import json
from typing import IO, Any

_dumps = json.JSONEncoder(ensure_ascii=False, separators=(",", ":"), allow_nan=False).encode


class Trace:
    """Collects events; writes them to a file when one is given, keeps them for tests."""

    def __init__(self, stream: IO[str] | None = None, keep: bool = False) -> None:
        self.stream = stream
        self.keep = keep
        self.events: list[dict[str, Any]] = []
        self.now = 0.0
        self._pending: list[str] = []

    def event(self, ev: str, **fields: Any) -> None:
        record = {"t": self.now, "ev": ev, **fields}
        if self.keep:
            self.events.append(record)
        if self.stream is not None:
            self._pending.append(_dumps(_finite(record)))
            if len(self._pending) >= 512:
                self.flush()

    def flush(self) -> None:
        if self.stream is not None and self._pending:
            self.stream.write("\n".join(self._pending) + "\n")
            self._pending = []
            self.stream.flush()


def _finite(record: dict[str, Any]) -> dict[str, Any]:
    """JSON has no infinities or NaN: such numbers are written as strings."""
    for key, value in record.items():
        if isinstance(value, float) and (value != value or value in (float("inf"), float("-inf"))):
            record[key] = str(value)
    return record

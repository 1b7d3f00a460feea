"""Shared memory (docs/memory.md): schemes under keys, with creation/deletion events for targeting.

A pushed ``dict`` is stored as a :class:`~playful.api.Scheme` (read-only, read as ``s["x"]``
or ``s.x``), the type schemes arriving as JSON have, so a leaf reads a scheme the same way
whoever pushed it; any other object is stored as it is.

Safe to call from any thread. The engine drains :meth:`Memory.take_events` at the start of
each tick and applies them in the order they happened.
"""

from __future__ import annotations

import threading
from typing import Any, Callable

from ..api import Key, Scheme

CREATED, DELETED = "created", "deleted"   # targeting's events (take_events)
PUSHED, REMOVED = "push", "delete"          # what subscribers hear (subscribe)


class Memory:
    """``push``/``pull``/``keys``/``stamp``/``delete``; keys are ``Key(type, id)``."""

    def __init__(self, clock: Callable[[], float]) -> None:
        self._clock = clock
        self._lock = threading.Lock()
        self._schemes: dict[Key, Any] = {}
        self._stamps: dict[Key, float] = {}
        self._by_type: dict[str, dict[Key, None]] = {}  # insertion order = creation order
        self._events: list[tuple[str, Key]] = []
        self._subscribers: list[Callable[[str, Key, Any], None]] = []

    def subscribe(self, listener: Callable[[str, Key, Any], None]) -> None:
        """Call ``listener("push", key, scheme)`` after every push (with the scheme as stored) and
        ``listener("delete", key, None)`` after every delete of a live key, in the pushing thread:
        the trace's values, a ROS publisher. A listener must not push or delete itself."""
        self._subscribers = [*self._subscribers, listener]  # a new list: a push iterating the old goes on

    def unsubscribe(self, listener: Callable[[str, Key, Any], None]) -> None:
        """Stop calling ``listener`` (nothing happens if it was not subscribed)."""
        self._subscribers = [known for known in self._subscribers if known != listener]

    def push(self, type_name: str, scheme: Any, id: Any = None) -> Key:
        """Store ``scheme`` under ``(type_name, id)``; the first push creates the key. A ``dict``
        is stored as a :class:`~playful.api.Scheme` of its fields."""
        if type(scheme) is dict:  # exactly a dict: the cheapest test on the tick's path
            scheme = Scheme(scheme)
        key = Key(str(type_name), id)
        with self._lock:
            if key not in self._schemes:
                self._by_type.setdefault(key.type, {})[key] = None
                self._events.append((CREATED, key))
            self._schemes[key] = scheme
            self._stamps[key] = self._clock()
        for listener in self._subscribers:
            listener(PUSHED, key, scheme)
        return key

    def pull(self, key: Key) -> Any:
        """The latest scheme of a key, or None."""
        return self._schemes.get(key)

    def keys(self, type_name: str) -> list[Key]:
        """Live keys of a scheme type, in creation order."""
        with self._lock:
            return list(self._by_type.get(type_name, ()))

    def stamp(self, key: Key) -> float | None:
        """Engine time of the key's last push, or None."""
        return self._stamps.get(key)

    def delete(self, key: Key) -> None:
        """Remove a key (targeting removes its instances). Deleting a missing key does nothing."""
        key = Key(*key)
        with self._lock:
            if key not in self._schemes:
                return
            del self._schemes[key]
            del self._stamps[key]
            self._by_type[key.type].pop(key, None)
            self._events.append((DELETED, key))
        for listener in self._subscribers:
            listener(REMOVED, key, None)

    def take_events(self) -> list[tuple[str, Key]]:
        """Creation/deletion events since the last call, oldest first."""
        if not self._events:  # one read: an event added meanwhile is taken next time
            return []
        with self._lock:
            events, self._events = self._events, []
        return events

    def __contains__(self, key: Key) -> bool:
        return key in self._schemes

"""The engine's memory when it is shared over zenoh (``playful run --memory zenoh``).

:class:`SharedMemory` is the engine's :class:`~playful.engine.memory.Memory` with its pushes
and deletes also published; what others publish waits in a queue and is applied when the
engine takes the memory's events at the start of a tick, on the engine thread, so remote
changes feed targeting exactly as local ones and ``pull`` stays a local read.
"""

from __future__ import annotations

from collections import deque
from typing import IO, Any, Callable

from ..api import Key
from ..engine.memory import Memory
from .replica import Replica, Update


class SharedMemory(Memory):
    """A :class:`Memory` kept in step with the other processes of one system."""

    def __init__(self, clock: Callable[[], float], session, system: str, *,
                 on_writer_lost: str = "keep", stderr: IO[str] | None = None) -> None:
        super().__init__(clock)
        self._inbox: deque[Update] = deque()
        self.replica = Replica(session, system, self, self._inbox.append, on_writer_lost=on_writer_lost,
                               stderr=stderr)
        self.replica.open()

    def push(self, type_name: str, scheme: Any, id: Any = None) -> Key:
        key = super().push(type_name, scheme, id)
        if not self.replica.applying():
            self.replica.published_put(key, scheme)
        return key

    def delete(self, key: Key) -> None:
        key = Key(*key)
        if key in self:
            super().delete(key)
            if not self.replica.applying():
                self.replica.published_delete(key)

    def take_events(self):
        """Apply what arrived from the network, then the creation/deletion events since the
        last call, oldest first."""
        inbox, apply = self._inbox, self.replica.apply
        while inbox:
            apply(inbox.popleft())
        return super().take_events()

    def close(self) -> None:
        """Leave the system (the others see this writer go)."""
        self.replica.close()


def shared_memory_factory(session, system: str, *, on_writer_lost: str = "keep",
                          stderr: IO[str] | None = None, made: list | None = None):
    """A ``RunOptions.memory`` factory: the engine's memory, shared over ``session``. The memory
    made is appended to ``made`` (so the caller can close it and read its statistics)."""

    def make(clock: Callable[[], float]) -> SharedMemory:
        memory = SharedMemory(clock, session, system, on_writer_lost=on_writer_lost, stderr=stderr)
        if made is not None:
            made.append(memory)
        return memory

    return make

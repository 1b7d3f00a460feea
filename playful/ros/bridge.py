"""``playful run --ros``: the run's node, topics into memory and memory onto topics (docs/ros.md).

:class:`RosLink` is made before the engine, and declares the publishers and subscriptions
then, so that one zenoh refuses fails the launch with a clear message; its
:meth:`memory_factory` wraps the run's memory factory, joining the memory to the node when it
is made, before the trace's ``run`` event. A received message is pushed from zenoh's thread,
like any push from another thread: the engine applies it at the start of its next tick. What
arrives before the memory exists (a transient_local topic's history, sent as soon as the
subscription is declared) waits, the latest message of each memory key, and is pushed when
the memory is joined.
"""

from __future__ import annotations

import threading
from typing import IO, Any, Callable

from ..api import Key
from ..engine.memory import Memory
from .messages import MessageError, Types
from .node import Node, RosError
from .settings import Publication, RosSettings, Subscription
from .wire import QoS

_current: "RosLink | None" = None
_current_lock = threading.Lock()


def current() -> "RosLink | None":
    """The link of the run with ``--ros`` in this process, if one is running."""
    return _current


class RosLink:
    """The ROS side of one run: a :class:`~playful.ros.node.Node` over ``session`` (closed at
    the end when ``owns_session``) with the settings' subscriptions and publications."""

    def __init__(self, settings: RosSettings, session, *, owns_session: bool, stderr: IO[str] | None = None) -> None:
        self.settings = settings
        self.types = Types(settings.distro, settings.msg_paths)
        for entry in (*settings.subscribe, *settings.publish):
            self.types.check(entry.ros_type)
        self.session, self.owns_session = session, owns_session
        self.node = Node(session, self.types, name=settings.node, namespace=settings.namespace,
                         domain=settings.domain, stderr=stderr)
        for entry in (*settings.subscribe, *settings.publish):
            self.node._qualified(entry.topic)  # a bad topic name fails here, not in the engine
        self.memory: Memory | None = None
        self._memory_lock = threading.Lock()
        self._waiting: dict[tuple[str, str], tuple[str, Any]] = {}  # (scheme, id) -> (topic, message)
        self._publishers: dict[str, list] = {}
        try:  # declared now, so that one zenoh refuses fails before the run, not in it
            for entry in settings.publish:
                self._publishers.setdefault(entry.scheme, []).append(
                    (entry, self.node.publisher(entry.topic, entry.ros_type, _qos(entry))))
            for entry in settings.subscribe:
                self.node.subscribe(entry.topic, entry.ros_type, self._into_memory(entry), _qos(entry))
        except RosError:
            self.node.close()
            raise
        self._warned: set[tuple[str, Any]] = set()
        self._closed = False

    def memory_factory(self, inner: Callable[[Callable[[], float]], Memory] | None):
        """A ``RunOptions.memory`` factory: ``inner``'s memory (a local one without it), joined
        to the node."""

        def make(clock: Callable[[], float]) -> Memory:
            memory = (inner or Memory)(clock)
            self.attach(memory)
            return memory

        return make

    def attach(self, memory: Memory) -> None:
        """Publish ``memory``'s pushes of the published schemes, push what the subscriptions
        receive, and answer ``playful.ros.publish``/``call`` from here on."""
        global _current
        publishers = self._publishers
        if publishers:
            def published(event: str, key: Key, scheme: Any) -> None:
                if event == "push":
                    for entry, publisher in publishers.get(key.type, ()):
                        self._publish(entry, publisher, key, scheme)

            memory.subscribe(published)
        with self._memory_lock:  # what arrived before, in order; a later message waits for this
            for (scheme_name, ident), (topic, message) in self._waiting.items():
                self._push(memory, topic, scheme_name, message, ident)
            self._waiting.clear()
            self.memory = memory
        with _current_lock:
            _current = self

    def _publish(self, entry: Publication, publisher, key: Key, scheme: Any) -> None:
        try:
            publisher.publish(scheme)
        except MessageError as exc:
            if (publisher.topic, key) not in self._warned:
                self._warned.add((publisher.topic, key))
                self.node.say(f"warning: memory key {key} is not published on {publisher.topic} as "
                              f"{entry.ros_type}: {exc}")

    def _into_memory(self, entry: Subscription):
        topic = self.node._qualified(entry.topic)

        def received(scheme, _attachment) -> None:
            ident = topic if entry.id_field is None else str(_field_at(scheme, entry.id_field))
            with self._memory_lock:
                memory = self.memory
                if memory is None:
                    self._waiting[(entry.scheme, ident)] = (topic, scheme)
                    return
            memory.push(entry.scheme, scheme, ident)

        return received

    def _push(self, memory: Memory, topic: str, scheme_name: str, message: Any, ident: str) -> None:
        try:
            memory.push(scheme_name, message, ident)
        except Exception as exc:  # noqa: BLE001 - as a subscription drops what its callback refuses
            self.node.drop(topic, f"{type(exc).__name__}: {exc}")

    # -- from Python

    def publish(self, topic: str, ros_type: str, message: Any) -> int:
        publisher = self.node.publisher(topic, ros_type)
        try:
            return publisher.publish(message)
        except MessageError as exc:
            raise RosError(f"{publisher.topic}: {exc}") from None

    def call(self, service: str, ros_type: str, request: Any, timeout: float) -> Any:
        return self.node.client(service, ros_type).call(request, timeout)

    def summary(self) -> str:
        return self.node.stats.text(self.node.name, self.settings.domain)

    def close(self) -> None:
        """Leave the ROS graph (the node's tokens go); close the session when it is ours."""
        global _current
        if self._closed:
            return
        self._closed = True
        with _current_lock:
            if _current is self:
                _current = None
        self.node.close()
        if self.owns_session:
            try:
                self.session.close()
            except Exception:  # noqa: BLE001 - closing is best effort
                pass


def _qos(entry) -> QoS:
    return QoS(durability=entry.durability, depth=entry.depth)


def _field_at(scheme: Any, path: str) -> Any:
    """The field at a dotted path (``header.frame_id``); a :class:`MessageError` when missing."""
    value = scheme
    for part in path.split("."):
        try:
            value = value[part]
        except (KeyError, TypeError, IndexError):
            raise MessageError(f"the message has no field {path!r} (its id field)") from None
    return value

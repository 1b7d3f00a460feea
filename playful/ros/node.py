"""A ROS 2 node over rmw_zenoh's wire format (docs/ros.md): its liveliness tokens, topic
publishers and subscribers, service clients, and what it drops.

A :class:`Node` holds an open zenoh session it does not own; everything it declares is
undeclared by :meth:`Node.close`. Publishing and calling are safe from any thread; what arrives
is decoded on zenoh's threads and handed to the subscriber's callback there.
"""

from __future__ import annotations

import sys
import threading
import time
from typing import IO, Any, Callable

from ..remote.session import zenoh_reason
from .messages import MAX_MESSAGE_BYTES, MessageError, Types
from .wire import (CLIENT, PUBLISHER, SUBSCRIPTION, TRANSIENT_LOCAL, VOLATILE, Attachment, QoS, WireError,
                   entity_token, gid, node_token, parse_attachment, qualified_name, topic_key)

Received = Callable[[Any, Attachment], None]


class RosError(Exception):
    """A topic, type or call that cannot be made (the message says why)."""


class Stats:
    """What a node received, published and dropped (for the run summary)."""

    def __init__(self) -> None:
        self.received = self.published = self.dropped = self.calls = 0

    def text(self, node: str, domain: int) -> str:
        return (f"ROS 2 (node {node}, domain {domain}): {_plural(self.received, 'message')} received, "
                f"{self.published} published, {_plural(self.calls, 'service call')}; "
                f"{_plural(self.dropped, 'malformed input')} dropped")


class Publisher:
    """One topic publisher: its key expression, token and GID, and its sequence numbers (from 1)."""

    def __init__(self, node: "Node", topic: str, ros_type: str, qos: QoS) -> None:
        import zenoh

        self.node, self.topic, self.ros_type, self.qos = node, topic, ros_type, qos
        type_hash = node.types.type_hash(ros_type)
        self.key = topic_key(node.domain, topic, ros_type, type_hash)
        self.token = entity_token(node.token, node.next_id(), PUBLISHER, topic, ros_type, type_hash, qos)
        self.gid = gid(self.token.key())
        self._lock = threading.Lock()
        self._sequence = 0
        session = node.session
        options = dict(congestion_control=zenoh.CongestionControl.DROP, reliability=zenoh.Reliability.RELIABLE)
        if qos.durability == TRANSIENT_LOCAL:
            self._zenoh = _cached_publisher(topic, session, self.key, qos.depth, **options)
        else:
            self._zenoh = session.declare_publisher(self.key, **options)
        self._liveliness = session.liveliness().declare_token(self.token.key())

    def put(self, payload: bytes) -> int:
        """Publish a CDR payload; its sequence number."""
        with self._lock:
            self._sequence += 1
            sequence = self._sequence
            self._zenoh.put(payload, attachment=Attachment(sequence, time.time_ns(), self.gid).pack())
        self.node.stats.published += 1
        return sequence

    def publish(self, message: Any) -> int:
        """Publish a message made from ``message``'s fields (a :class:`MessageError` when it is
        not one of the publisher's type)."""
        return self.put(self.node.types.encode(message, self.ros_type))

    def close(self) -> None:
        for thing in (self._liveliness, self._zenoh):
            _undeclare(thing)


def _cached_publisher(topic: str, session, key: str, depth: int, **options: Any) -> Any:
    """zenoh's advanced publisher of a TRANSIENT_LOCAL topic, caching its last ``depth``
    samples for late subscribers; a :class:`RosError` when zenoh refuses it (a session whose
    ``--zenoh-config`` turns timestamping off: an advanced subscriber needs no timestamps)."""
    import zenoh
    import zenoh.ext

    try:
        return zenoh.ext.declare_advanced_publisher(
            session, key, cache=zenoh.ext.CacheConfig(max_samples=depth), publisher_detection=True, **options)
    except zenoh.ZError as exc:
        raise RosError(f"{topic}: a transient_local topic needs a zenoh session that timestamps its "
                       f"samples (timestamping/enabled in the --zenoh-config file): {zenoh_reason(exc)}") from None


class Subscriber:
    """One topic subscription: each valid message is decoded and handed to ``received``."""

    def __init__(self, node: "Node", topic: str, ros_type: str, qos: QoS, received: Received) -> None:
        self.node, self.topic, self.ros_type, self.received = node, topic, ros_type, received
        type_hash = node.types.type_hash(ros_type)
        self.key = topic_key(node.domain, topic, ros_type, type_hash)
        self.token = entity_token(node.token, node.next_id(), SUBSCRIPTION, topic, ros_type, type_hash, qos)
        session = node.session
        if qos.durability == TRANSIENT_LOCAL:
            import zenoh.ext

            history = zenoh.ext.HistoryConfig(detect_late_publishers=True, max_samples=qos.depth)
            self._zenoh = zenoh.ext.declare_advanced_subscriber(session, self.key, self._on_sample, history=history)
        else:
            self._zenoh = session.declare_subscriber(self.key, self._on_sample)
        self._liveliness = session.liveliness().declare_token(self.token.key())

    def _on_sample(self, sample) -> None:
        node = self.node
        attachment_bytes = sample.attachment.to_bytes() if sample.attachment is not None else None
        payload = sample.payload
        size = len(payload)
        try:
            if size > MAX_MESSAGE_BYTES:
                raise WireError(f"oversized ({size} bytes, more than {MAX_MESSAGE_BYTES})")
            attachment = parse_attachment(attachment_bytes)
            if attachment.gid in node.own_gids:
                return  # our own publication on the same topic
            message = node.types.decode(payload.to_bytes(), self.ros_type)
        except (WireError, MessageError) as exc:
            node.drop(self.topic, str(exc))
            return
        node.stats.received += 1
        try:
            self.received(message, attachment)
        except Exception as exc:  # noqa: BLE001 - never let one message stop the subscription
            node.drop(self.topic, f"{type(exc).__name__}: {exc}")

    def close(self) -> None:
        for thing in (self._liveliness, self._zenoh):
            _undeclare(thing)


class Node:
    """A ROS 2 node named ``name`` in ``namespace`` of ``domain``, over ``session``."""

    def __init__(self, session, types: Types, *, name: str = "playful", namespace: str = "", domain: int = 0,
                 stderr: IO[str] | None = None) -> None:
        self.session, self.types, self.domain, self.namespace = session, types, domain, namespace
        self.stderr = stderr
        self.stats = Stats()
        self.token = node_token(domain, str(session.zid()), 0, namespace, name)
        self.name = self.token.node_name
        self._ids = 0
        self._lock = threading.Lock()
        self._warned: set[str] = set()
        self._publishers: dict[tuple[str, str], Publisher] = {}
        self._clients: dict[tuple[str, str], "Client"] = {}
        self._entities: list[Any] = []
        self.own_gids: set[bytes] = set()
        self._closed = False
        self._liveliness = session.liveliness().declare_token(self.token.key())

    def next_id(self) -> int:
        with self._lock:
            self._ids += 1
            return self._ids

    # -- entities

    def publisher(self, topic: str, ros_type: str, qos: QoS = QoS()) -> Publisher:
        """The node's publisher of ``ros_type`` on ``topic`` (declared on first use)."""
        name, ros_type = self._names(topic, ros_type)
        with self._lock:
            known = self._publishers.get((name, ros_type))
        if known is not None:
            return known
        publisher = Publisher(self, name, ros_type, qos)
        with self._lock:
            known = self._publishers.setdefault((name, ros_type), publisher)
            if known is publisher:
                self._entities.append(publisher)
                self.own_gids.add(publisher.gid)
        if known is not publisher:
            publisher.close()
        return known

    def subscribe(self, topic: str, ros_type: str, received: Received, qos: QoS = QoS()) -> Subscriber:
        """Subscribe to ``topic``: ``received(scheme, attachment)`` for each valid message."""
        name, ros_type = self._names(topic, ros_type)
        subscriber = Subscriber(self, name, ros_type, qos, received)
        with self._lock:
            self._entities.append(subscriber)
        return subscriber

    def client(self, service: str, ros_type: str) -> "Client":
        name = self._qualified(service)
        try:
            self.types.service(ros_type)
        except MessageError as exc:
            raise RosError(str(exc)) from None
        with self._lock:
            known = self._clients.get((name, ros_type))
        if known is not None:
            return known
        client = Client(self, name, ros_type)
        with self._lock:
            known = self._clients.setdefault((name, ros_type), client)
            if known is client:
                self._entities.append(client)
        if known is not client:
            client.close()
        return known

    def _qualified(self, name: str) -> str:
        try:
            return qualified_name(name, self.namespace)
        except WireError as exc:
            raise RosError(str(exc)) from None

    def _names(self, topic: str, ros_type: str) -> tuple[str, str]:
        name = self._qualified(topic)
        try:
            self.types.check(ros_type)
        except MessageError as exc:
            raise RosError(str(exc)) from None
        if "/srv/" in ros_type:
            raise RosError(f"{ros_type} is a service type, not a message type")
        return name, ros_type

    # -- bad input

    def drop(self, topic: str, reason: str) -> None:
        """Count a dropped input; the first of each topic is one warning."""
        with self._lock:
            self.stats.dropped += 1
            first = topic not in self._warned
            self._warned.add(topic)
        if first:
            self.say(f"warning: dropped malformed ROS input on {topic}: {reason}")

    def say(self, message: str) -> None:
        try:
            print(message, file=self.stderr or sys.stderr, flush=True)
        except (OSError, ValueError):
            pass

    def close(self) -> None:
        """Undeclare every entity and the node's token (the session stays open)."""
        if self._closed:
            return
        self._closed = True
        for entity in reversed(self._entities):
            entity.close()
        _undeclare(self._liveliness)


class Client:
    """A service client: requests are zenoh queries with an attachment (sequence number from 1,
    time, the client's GID); the reply carries the response."""

    def __init__(self, node: Node, service: str, ros_type: str) -> None:
        self.node, self.service = node, service
        self.types = node.types.service(ros_type)
        type_hash = node.types.type_hash(ros_type)
        self.key = topic_key(node.domain, service, ros_type, type_hash)
        self.token = entity_token(node.token, node.next_id(), CLIENT, service, ros_type, type_hash, QoS())
        self.gid = gid(self.token.key())
        self._lock = threading.Lock()
        self._sequence = 0
        self._liveliness = node.session.liveliness().declare_token(self.token.key())

    def call(self, request: Any, timeout: float) -> Any:
        """The response to ``request`` (a :class:`RosError` when none comes within ``timeout``
        seconds or it is not a valid response)."""
        import zenoh

        node = self.node
        try:
            payload = node.types.encode(request, self.types.request)
        except MessageError as exc:
            raise RosError(f"{self.service}: {exc}") from None
        with self._lock:
            self._sequence += 1
            sequence = self._sequence
        attachment = Attachment(sequence, time.time_ns(), self.gid).pack()
        answered = threading.Event()
        responses: list[bytes] = []

        def on_reply(reply) -> None:  # on zenoh's thread: the caller waits without holding anything
            sample = reply.ok
            if sample is not None and not responses:
                responses.append(sample.payload.to_bytes())
                answered.set()

        node.session.get(self.key, on_reply, payload=payload, attachment=attachment, timeout=timeout,
                         target=zenoh.QueryTarget.ALL_COMPLETE)
        node.stats.calls += 1
        if not answered.wait(timeout):
            raise RosError(f"{self.service}: no response within {timeout:g} s (is a {self.types.name} server running?)")
        try:
            return node.types.decode(responses[0], self.types.response)
        except MessageError as exc:
            raise RosError(f"{self.service}: the response is {exc}") from None

    def close(self) -> None:
        _undeclare(self._liveliness)


def _undeclare(thing) -> None:
    try:
        thing.undeclare()
    except Exception:  # noqa: BLE001 - closing is best effort
        pass


def _plural(n: int, word: str) -> str:
    return f"{n} {word}{'' if n == 1 else 's'}"


__all__ = ["Node", "Publisher", "Subscriber", "Client", "RosError", "Stats", "VOLATILE", "TRANSIENT_LOCAL"]

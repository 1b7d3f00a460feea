"""A run's ROS 2 settings: ``--ros-*`` options over ``ROS_DOMAIN_ID`` over ``[tool.playful.ros]``
(keys ``node``, ``namespace``, ``domain``, ``zenoh-connect``, ``distro``, ``msg-paths``,
``subscribe`` and ``publish``; docs/ros.md)."""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .wire import TRANSIENT_LOCAL, VOLATILE, WireError, check_name, check_type_name, normalize_namespace

DEFAULT_CONNECT = ("tcp/localhost:7447",)  # where rmw_zenohd listens
DURABILITIES = {"volatile": VOLATILE, "transient_local": TRANSIENT_LOCAL}


class RosSettingsError(Exception):
    """Settings that cannot be used; ``usage`` for a bad option (exit 2), else exit 1."""

    def __init__(self, message: str, usage: bool = False) -> None:
        super().__init__(message)
        self.usage = usage


@dataclass(frozen=True)
class Subscription:
    """Topic into memory: each message on ``topic`` is pushed as ``scheme`` with the id read at
    the dotted path ``id_field`` (the topic's name without one)."""

    topic: str
    ros_type: str
    scheme: str
    id_field: str | None = None
    durability: int = VOLATILE
    depth: int = 10


@dataclass(frozen=True)
class Publication:
    """Memory onto a topic: each push of ``scheme`` is published on ``topic`` as ``ros_type``."""

    scheme: str
    topic: str
    ros_type: str
    durability: int = VOLATILE
    depth: int = 10


@dataclass(frozen=True)
class RosSettings:
    node: str = "playful"
    namespace: str = ""
    domain: int = 0
    connect: tuple[str, ...] = DEFAULT_CONNECT
    distro: str = "jazzy"
    msg_paths: tuple[Path, ...] = ()
    subscribe: tuple[Subscription, ...] = ()
    publish: tuple[Publication, ...] = ()


def parse_subscribe(text: str, where: str = "--ros-subscribe") -> Subscription:
    """``TOPIC:TYPE:SCHEME[:IDFIELD]``."""
    parts = text.split(":")
    if len(parts) not in (3, 4) or not all(parts):
        raise RosSettingsError(f"{where} {text!r} is not TOPIC:TYPE:SCHEME[:IDFIELD] "
                               "(e.g. /target:geometry_msgs/msg/PointStamped:target:header.frame_id)", usage=True)
    return _subscription({"topic": parts[0], "type": parts[1], "scheme": parts[2],
                          "id": parts[3] if len(parts) == 4 else None}, where)


def parse_publish(text: str, where: str = "--ros-publish") -> Publication:
    """``SCHEME:TOPIC:TYPE``."""
    parts = text.split(":")
    if len(parts) != 3 or not all(parts):
        raise RosSettingsError(f"{where} {text!r} is not SCHEME:TOPIC:TYPE "
                               "(e.g. cmd:/cmd_vel:geometry_msgs/msg/Twist)", usage=True)
    return _publication({"scheme": parts[0], "topic": parts[1], "type": parts[2]}, where)


def _checked(entry: dict, where: str, usage: bool) -> dict:
    try:
        check_type_name(entry["type"])
        durability = DURABILITIES[entry.get("durability", "volatile")]
    except WireError as exc:
        raise RosSettingsError(f"{where}: {exc}", usage) from None
    except KeyError:
        raise RosSettingsError(f"{where}: durability is \"volatile\" or \"transient_local\"", usage) from None
    depth = entry.get("depth", 10)
    if not isinstance(depth, int) or isinstance(depth, bool) or depth < 1:
        raise RosSettingsError(f"{where}: depth is a positive integer", usage)
    return {"durability": durability, "depth": depth}


def _subscription(entry: dict, where: str, usage: bool = True) -> Subscription:
    qos = _checked(entry, where, usage)
    return Subscription(entry["topic"], entry["type"], entry["scheme"], entry.get("id") or None, **qos)


def _publication(entry: dict, where: str, usage: bool = True) -> Publication:
    qos = _checked(entry, where, usage)
    return Publication(entry["scheme"], entry["topic"], entry["type"], **qos)


def _entries(table: dict, key: str, fields: tuple[str, ...], where: str) -> list[dict]:
    value = table.get(key, [])
    if not isinstance(value, list):
        raise RosSettingsError(f"{where} {key} must be a list of tables")
    entries = []
    for i, item in enumerate(value):
        missing = [f for f in fields if not isinstance(item, dict) or not isinstance(item.get(f), str)]
        if missing:
            raise RosSettingsError(f"{where} {key}[{i}] needs {', '.join(repr(f) for f in missing)} (strings)")
        unknown = sorted(set(item) - {*fields, "id", "durability", "depth"})
        if unknown:
            raise RosSettingsError(f"{where} {key}[{i}]: unknown key {unknown[0]!r}")
        entries.append(item)
    return entries


def resolve(script_dir: Path, options: dict[str, Any], zenoh_connect: tuple[str, ...] = ()) -> RosSettings:
    """The ROS settings of a run of a script in ``script_dir``: ``options`` (keys ``node``,
    ``namespace``, ``domain``, ``distro``, ``subscribe``, ``publish``: None or () when not
    given) over ``ROS_DOMAIN_ID`` over ``[tool.playful.ros]``; ``zenoh_connect`` the
    ``--zenoh-connect`` endpoints given (else the table's, else ``tcp/localhost:7447``)."""
    from ..config import tool_table

    pyproject, playful_table = tool_table(script_dir.resolve())
    table = playful_table.get("ros", {}) if playful_table else {}
    where = f"{pyproject}: [tool.playful.ros]"
    if not isinstance(table, dict):
        raise RosSettingsError(f"{pyproject}: [tool.playful] ros must be a table")
    base = pyproject.parent if pyproject is not None else script_dir

    def text(key: str) -> str | None:
        if options.get(key) is not None:
            return options[key]
        value = table.get(key)
        if value is not None and not isinstance(value, str):
            raise RosSettingsError(f"{where} {key} must be a string")
        return value

    node = text("node") or "playful"
    namespace = text("namespace") or ""
    distro = text("distro") or "jazzy"
    try:
        check_name(node)
        namespace = normalize_namespace(namespace)
    except WireError as exc:
        raise RosSettingsError(str(exc), usage=options.get("node") is not None or options.get("namespace") is not None) from None
    domain = domain_of(options.get("domain"), table.get("domain"), where)
    connect = tuple(zenoh_connect) or _endpoints(table.get("zenoh-connect"), where) or \
        _endpoints(playful_table.get("zenoh-connect") if playful_table else None, f"{pyproject}: [tool.playful]") or \
        DEFAULT_CONNECT
    paths = table.get("msg-paths", [])
    if isinstance(paths, str):
        paths = [paths]
    if not isinstance(paths, list) or not all(isinstance(p, str) for p in paths):
        raise RosSettingsError(f"{where} msg-paths must be a list of folders")
    given_paths = tuple(Path(p) for p in options.get("msg-paths") or ())
    subscribe = [_subscription(e, f"{where} subscribe", usage=False)
                 for e in _entries(table, "subscribe", ("topic", "type", "scheme"), where)]
    subscribe += [parse_subscribe(t) for t in options.get("subscribe") or ()]
    publish = [_publication(e, f"{where} publish", usage=False)
               for e in _entries(table, "publish", ("scheme", "topic", "type"), where)]
    publish += [parse_publish(t) for t in options.get("publish") or ()]
    return RosSettings(node=node, namespace=namespace, domain=domain, connect=connect, distro=distro,
                       msg_paths=tuple(base / p for p in paths) + given_paths, subscribe=tuple(subscribe), publish=tuple(publish))


def domain_of(option: Any, table_value: Any = None, where: str = "") -> int:
    """The ROS domain: ``option`` (``--ros-domain``), else ``ROS_DOMAIN_ID``, else the
    ``[tool.playful.ros]`` table's ``domain`` (``where`` names it), else 0; a
    :class:`RosSettingsError` for a value that is not 0 to 232."""
    if option is not None:
        return _domain_number(option, "--ros-domain", usage=True)
    env = os.environ.get("ROS_DOMAIN_ID", "").strip()
    if env:
        return _domain_number(env, "ROS_DOMAIN_ID", usage=True)
    if table_value is not None:
        return _domain_number(table_value, f"{where} domain", usage=False)
    return 0


def _domain_number(value: Any, what: str, usage: bool) -> int:
    try:
        number = int(value)
    except (TypeError, ValueError):
        number = -1
    if isinstance(value, bool) or not 0 <= number <= 232:
        raise RosSettingsError(f"{what} {value!r} is not a ROS domain (0 to 232)", usage)
    return number


def _endpoints(value: Any, where: str) -> tuple[str, ...]:
    if value is None:
        return ()
    if isinstance(value, str):
        value = [value]
    if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
        raise RosSettingsError(f"{where} zenoh-connect must be a list of endpoints")
    return tuple(value)

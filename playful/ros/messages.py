"""ROS 2 message types for a run (docs/ros.md): a distribution's definitions and custom ``.msg``
and ``.srv`` folders, CDR both ways, RIHS01 type hashes, and messages as schemes.

A received message is a :class:`~playful.api.Scheme` of its ``.msg`` fields (nested messages as
Schemes, a ``uint8``/``byte``/``char`` array as ``bytes``, other arrays as lists); a scheme is
published from its fields, missing fields taking the type's defaults (a default the ``.msg``
writes, as ``float64 w 1`` of ``geometry_msgs/msg/Quaternion``; else zeros, empty strings,
empty sequences). Message types and CDR come from ``rosbags``.
"""

from __future__ import annotations

import ast
import math
import re
import threading
from importlib import resources
from pathlib import Path
from typing import Any, Mapping

from ..api import Scheme

DISTRIBUTIONS = ("humble", "iron", "jazzy", "kilted")
MAX_MESSAGE_BYTES = 16 * 1024 * 1024  # a larger payload is dropped, not decoded
_BYTE_TYPES = ("uint8", "byte", "char", "octet")
_INT_RANGES = {"int8": (-2**7, 2**7 - 1), "uint8": (0, 255), "byte": (0, 255), "char": (0, 255),
               "octet": (0, 255), "int16": (-2**15, 2**15 - 1), "uint16": (0, 2**16 - 1),
               "int32": (-2**31, 2**31 - 1), "uint32": (0, 2**32 - 1), "int64": (-2**63, 2**63 - 1),
               "uint64": (0, 2**64 - 1)}
_FLOATS = ("float32", "float64")
_DTYPES = {"bool": "bool", "int8": "int8", "uint8": "uint8", "byte": "uint8", "char": "uint8", "octet": "uint8",
           "int16": "int16", "uint16": "uint16", "int32": "int32", "uint32": "uint32", "int64": "int64",
           "uint64": "uint64", "float32": "float32", "float64": "float64"}
# The field defaults other than zero that the distributions' .msg files write (rosbags' definitions
# do not keep defaults): rcl_interfaces and common_interfaces, as of Jazzy.
_WRITTEN_DEFAULTS = {"geometry_msgs/msg/Quaternion": {"w": 1.0}}
_WRITTEN_DEFAULTS_SINCE_JAZZY = {"sensor_msgs/msg/NavSatStatus": {"status": -2}}  # STATUS_UNKNOWN
_FIELD_LINE = re.compile(r"\s*(\S+)\s+([A-Za-z][A-Za-z0-9_]*)\s+(\S.*?)\s*\Z")
_STRING_KIND = re.compile(r"w?string(<=\d+)?")
_BOOL_WORD = re.compile(r"\b(true|false)\b", re.IGNORECASE)


class MessageError(ValueError):
    """A type that is not known, a definition that does not parse, or a scheme that is not a
    message of its type (the message names the field)."""


class ServiceType:
    """A service's two message types (``pkg/srv/Name_Request`` and ``_Response``)."""

    def __init__(self, name: str) -> None:
        self.name = name
        self.request = f"{name}_Request"
        self.response = f"{name}_Response"


class Types:
    """The message types of one run: a distribution's (``jazzy`` by default) and those of the
    ``msg_paths`` folders (``<pkg>/msg/<Name>.msg`` and ``<pkg>/srv/<Name>.srv`` below each),
    with a few common services (std_srvs, example_interfaces) shipped with Playful."""

    def __init__(self, distro: str = "jazzy", msg_paths=()) -> None:
        from rosbags.typesys import Stores, get_typestore

        if distro not in DISTRIBUTIONS:
            raise MessageError(f"unknown ROS 2 distribution {distro!r} (known: {', '.join(DISTRIBUTIONS)})")
        self.distro = distro
        self.store = get_typestore(getattr(Stores, f"ROS2_{distro.upper()}"))
        self._hashes: dict[str, str] = {}
        self._lock = threading.Lock()
        self.defaults: dict[str, dict[str, Any]] = {name: dict(values) for name, values in _WRITTEN_DEFAULTS.items()}
        if distro not in ("humble", "iron"):
            self.defaults.update(_WRITTEN_DEFAULTS_SINCE_JAZZY)
        self.services: dict[str, ServiceType] = {}
        folders = [Path(str(resources.files("playful.ros") / "interfaces"))]
        folders += [Path(p) for p in msg_paths]
        for folder in folders:
            self._load_folder(folder)

    # -- definitions

    def _load_folder(self, folder: Path) -> None:
        from rosbags.typesys import get_types_from_msg

        if not folder.is_dir():
            raise MessageError(f"msg-paths: {folder} is not a folder")
        found: dict = {}
        for path in sorted(folder.rglob("*.msg")):
            name = _type_of(path, "msg")
            if name is None or name in self.store.fielddefs:
                continue
            text = path.read_text(encoding="utf-8")
            try:
                found.update(get_types_from_msg(text, name))
            except Exception as exc:  # noqa: BLE001 - rosbags' parse errors have no common base
                raise MessageError(f"{path}: {exc}") from None
            self.defaults[name] = _written_defaults(text)
        for path in sorted(folder.rglob("*.srv")):
            name = _type_of(path, "srv")
            if name is None or name in self.services:
                continue
            found.update(self._service_types(path, name))
        if found:
            try:
                self.store.register(found)
            except Exception as exc:  # noqa: BLE001
                raise MessageError(f"{folder}: {exc}") from None

    def _service_types(self, path: Path, name: str) -> dict:
        """A ``.srv`` file's request, response and event types and the service's description
        (what its RIHS01 hash is taken of)."""
        from rosbags.interfaces import Nodetype
        from rosbags.typesys import get_types_from_msg

        text = path.read_text(encoding="utf-8")
        request, sep, response = ("\n" + text).partition("\n---")
        if not sep:
            raise MessageError(f"{path}: a service definition has a request, '---' and a response")
        package = name.split("/")[0]
        parsed = {}
        for part, body in (("Request", request), ("Response", response.lstrip("-"))):
            placeholder = f"{package}/msg/{name.split('/')[-1]}_{part}"
            try:
                parsed[f"{name}_{part}"] = get_types_from_msg(body, placeholder)[placeholder]
            except Exception as exc:  # noqa: BLE001
                raise MessageError(f"{path}: {exc}") from None
            self.defaults[f"{name}_{part}"] = _written_defaults(body)
        parsed[f"{name}_Event"] = ([], [
            ("info", (Nodetype.NAME, "service_msgs/msg/ServiceEventInfo")),
            ("request", (Nodetype.SEQUENCE, ((Nodetype.NAME, f"{name}_Request"), 1))),
            ("response", (Nodetype.SEQUENCE, ((Nodetype.NAME, f"{name}_Response"), 1)))])
        parsed[name] = ([], [("request_message", (Nodetype.NAME, f"{name}_Request")),
                             ("response_message", (Nodetype.NAME, f"{name}_Response")),
                             ("event_message", (Nodetype.NAME, f"{name}_Event"))])
        self.services[name] = ServiceType(name)
        return parsed

    def check(self, ros_type: str) -> str:
        """``ros_type`` if it is a known message type (or service type, ``pkg/srv/Name``)."""
        if ros_type in self.services or (ros_type in self.store.fielddefs and "/srv/" not in ros_type):
            return ros_type
        hint = " (add its .msg folder to msg-paths)" if "/msg/" in ros_type else \
            " (add its .srv folder to msg-paths)" if "/srv/" in ros_type else ""
        raise MessageError(f"unknown ROS type {ros_type!r} for {self.distro}{hint}")

    def service(self, ros_type: str) -> ServiceType:
        if ros_type not in self.services:
            raise MessageError(f"unknown ROS service type {ros_type!r} (add its .srv folder to msg-paths)")
        return self.services[ros_type]

    def type_hash(self, ros_type: str) -> str:
        """The REP-2016 type hash ``RIHS01_<64 hex>`` of a message or service type. The hash is
        taken of the type's description, where a ``.msg`` ``char`` is ``uint8`` (as rosidl
        reads it)."""
        with self._lock:
            known = self._hashes.get(ros_type)
            if known is None:
                known = self._hashes[ros_type] = self._hash_store().hash_rihs01(ros_type)
            return known

    def _hash_store(self):
        from rosbags.interfaces import Nodetype
        from rosbags.typesys import Stores, get_typestore

        store = getattr(self, "_hashing", None)
        if store is None:
            def plain(desc):
                kind, rest = desc
                if kind == Nodetype.BASE and rest[0] == "char":
                    return (kind, ("uint8", rest[1]))
                if kind in (Nodetype.ARRAY, Nodetype.SEQUENCE):
                    return (kind, (plain(rest[0]), rest[1]))
                return desc

            store = get_typestore(Stores.EMPTY)
            store.fielddefs.update({name: (consts, [(f, plain(d)) for f, d in fields])
                                    for name, (consts, fields) in self.store.fielddefs.items()})
            self._hashing = store
        return store

    # -- CDR

    def decode(self, payload: bytes, ros_type: str) -> Scheme:
        """The message a CDR payload holds, as a scheme (a :class:`MessageError` when it is not
        a valid message of the type)."""
        if len(payload) < 4 or payload[:2] not in (b"\x00\x01", b"\x00\x00"):
            raise MessageError("not CDR (no encapsulation header)")
        try:
            message = self.store.deserialize_cdr(payload, ros_type)
        except Exception as exc:  # noqa: BLE001 - rosbags raises what struct and numpy raise
            raise MessageError(f"not a valid {ros_type} in CDR ({type(exc).__name__})") from None
        return self._scheme(message, ros_type)

    def _scheme(self, message: Any, ros_type: str) -> Scheme:
        return Scheme({name: self._value(getattr(message, name), desc)
                       for name, desc in self.store.fielddefs[ros_type][1]})

    def _value(self, value: Any, desc) -> Any:
        from rosbags.interfaces import Nodetype

        kind, rest = desc
        if kind == Nodetype.NAME:
            return self._scheme(value, rest)
        if kind == Nodetype.BASE:
            return value
        (inner_kind, inner), _count = rest
        if inner_kind == Nodetype.BASE and inner[0] in _DTYPES:
            return value.tobytes() if inner[0] in _BYTE_TYPES else value.tolist()
        return [self._value(item, (inner_kind, inner)) for item in value]

    def encode(self, fields: Any, ros_type: str) -> bytes:
        """The CDR payload of a message of ``ros_type`` made from ``fields`` (a mapping, e.g. a
        Scheme; nested mappings for nested messages). Missing fields take the type's defaults; an
        unknown field or a value of the wrong type is a :class:`MessageError` naming the field."""
        message = self._message(fields, ros_type, "")
        return bytes(self.store.serialize_cdr(message, ros_type))

    def default(self, ros_type: str) -> Scheme:
        """A message of ``ros_type`` with every field at its default, as a scheme."""
        return self.decode(self.encode({}, ros_type), ros_type)

    def _message(self, fields: Any, ros_type: str, where: str) -> Any:
        if not isinstance(fields, Mapping):
            fields = _fields_of(fields, where, ros_type)
        defs = self.store.fielddefs[ros_type][1]
        names = {name for name, _ in defs}
        unknown = sorted(str(k) for k in fields if k not in names)
        if unknown:
            raise MessageError(f"{where + ': ' if where else ''}{ros_type} has no field {unknown[0]!r} "
                               f"(its fields: {', '.join(repr(n) for n, _ in defs) or 'none'})")
        values = {}
        for name, desc in defs:
            path = f"{where}.{name}" if where else name
            if name in fields:
                values[name] = self._field(fields[name], desc, path)
            elif name in self.defaults.get(ros_type, {}):
                values[name] = self._field(self.defaults[ros_type][name], desc, path)
            else:
                values[name] = self._default(desc)
        return self.store.types[ros_type](**values)

    def _field(self, value: Any, desc, path: str) -> Any:
        from rosbags.interfaces import Nodetype

        kind, rest = desc
        if kind == Nodetype.NAME:
            return self._message(value, rest, path)
        if kind == Nodetype.BASE:
            return _base(value, rest[0], rest[1], path)
        (inner_kind, inner), count = rest
        items = _sequence(value, path)
        if kind == Nodetype.ARRAY and len(items) != count:
            raise MessageError(f"field {path}: {count} items wanted, {len(items)} given")
        if kind == Nodetype.SEQUENCE and count and len(items) > count:
            raise MessageError(f"field {path}: at most {count} items, {len(items)} given")
        if inner_kind == Nodetype.BASE and inner[0] in _DTYPES:
            import numpy

            dtype = _DTYPES[inner[0]]
            if isinstance(value, (bytes, bytearray, memoryview)) and dtype in ("uint8", "int8"):
                return numpy.frombuffer(value, dtype=dtype)
            if isinstance(value, numpy.ndarray) and value.dtype.kind in "biuf" and (
                    value.dtype.kind != "f" or dtype.startswith("float")):
                return value.astype(dtype, copy=False)  # an image's data: no check per item
            return numpy.array([_base(item, inner[0], 0, f"{path}[{i}]") for i, item in enumerate(items)],
                               dtype=dtype)
        return [self._field(item, (inner_kind, inner), f"{path}[{i}]") for i, item in enumerate(items)]

    def _default(self, desc) -> Any:
        from rosbags.interfaces import Nodetype

        kind, rest = desc
        if kind == Nodetype.NAME:
            return self._message({}, rest, "")
        if kind == Nodetype.BASE:
            return _zero(rest[0])
        (inner_kind, inner), count = rest
        if inner_kind == Nodetype.BASE and inner[0] in _DTYPES:
            import numpy

            return numpy.zeros(count if kind == Nodetype.ARRAY else 0, dtype=_DTYPES[inner[0]])
        return [self._default((inner_kind, inner)) for _ in range(count if kind == Nodetype.ARRAY else 0)]


def _written_defaults(text: str) -> dict[str, Any]:
    """The field defaults a ``.msg`` definition writes (``float64 w 1``, ``string name "x"``,
    ``int32[] ids [1, 2]``); constants (``NAME=value``) are not fields."""
    defaults = {}
    for line in text.splitlines():
        match = _FIELD_LINE.match(_without_comment(line))
        if match is None or match.group(3).startswith("="):
            continue
        kind, name, written = match.groups()
        if _STRING_KIND.fullmatch(kind):  # one string (bounded or not); a string array reads as a list below
            defaults[name] = written[1:-1] if len(written) > 1 and written[0] in "'\"" and written[-1] == written[0] else written
            continue
        try:
            value = ast.literal_eval(_BOOL_WORD.sub(lambda m: m.group(0).capitalize(), written))
        except (ValueError, SyntaxError):
            continue  # rosbags has read the definition; a default it accepts and we cannot read stays zero
        if kind == "bool" and value in (0, 1):
            value = bool(value)
        defaults[name] = list(value) if isinstance(value, (tuple, list)) else value
    return defaults


def _without_comment(line: str) -> str:
    """A ``.msg`` line without its comment (a ``#`` inside a quoted default stays)."""
    quote = None
    for i, char in enumerate(line):
        if quote is not None:
            quote = None if char == quote else quote
        elif char in "'\"":
            quote = char
        elif char == "#":
            return line[:i]
    return line


def _type_of(path: Path, kind: str) -> str | None:
    """``pkg/msg/Name`` of ``.../pkg/msg/Name.msg`` (None for a file not in such a folder)."""
    if path.parent.name != kind or not path.parent.parent.name:
        return None
    return f"{path.parent.parent.name}/{kind}/{path.stem}"


def _fields_of(value: Any, where: str, ros_type: str) -> Mapping:
    fields = getattr(value, "__dict__", None)
    if fields is None and hasattr(value, "_asdict"):
        fields = value._asdict()
    if not isinstance(fields, Mapping):
        raise MessageError(f"{'field ' + where if where else 'the scheme'}: a {ros_type} is made from fields "
                           f"(a dict or a scheme), not {type(value).__name__}")
    return fields


def _zero(base: str) -> Any:
    return False if base == "bool" else "" if base in ("string", "wstring") else 0.0 if base in _FLOATS else 0


def _base(value: Any, base: str, bound: int, path: str) -> Any:
    """``value`` as a field of the base type (a :class:`MessageError` when it is not one)."""
    if base == "bool":
        if isinstance(value, bool) or type(value).__name__ == "bool_":
            return bool(value)
    elif base in ("string", "wstring"):
        if isinstance(value, str):
            if bound and len(value) > bound:
                raise MessageError(f"field {path}: a string of at most {bound} characters, not {len(value)}")
            return value
    elif base in _FLOATS:
        if _is_number(value):
            number = float(value)
            if base == "float32" and math.isfinite(number) and abs(number) > 3.4028234663852886e38:
                raise MessageError(f"field {path}: {value!r} does not fit a float32")
            return number
    elif base in _INT_RANGES:
        if _is_integer(value):
            low, high = _INT_RANGES[base]
            if not low <= int(value) <= high:
                raise MessageError(f"field {path}: {value!r} does not fit a {base}")
            return int(value)
    wanted = {"bool": "a bool", "string": "a string", "wstring": "a string"}.get(
        base, "a number" if base in _FLOATS else "an integer")
    raise MessageError(f"field {path}: {wanted} ({base}), not {type(value).__name__} {value!r}")


def _is_number(value: Any) -> bool:
    return (isinstance(value, (int, float)) and not isinstance(value, bool)) or \
        type(value).__name__.startswith(("float", "int", "uint"))


def _is_integer(value: Any) -> bool:
    if isinstance(value, bool):
        return False
    if isinstance(value, int) or type(value).__name__.startswith(("int", "uint")):
        return True
    return isinstance(value, float) and value.is_integer()


def _sequence(value: Any, path: str):
    if isinstance(value, (list, tuple, bytes, bytearray, memoryview)) or type(value).__name__ == "ndarray":
        return value
    raise MessageError(f"field {path}: a list, not {type(value).__name__} {value!r}")

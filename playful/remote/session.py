"""Opening a zenoh session from endpoints and/or a zenoh configuration file, with clear errors."""

from __future__ import annotations

import json
import re
from pathlib import Path

from ..extras import require

#: How long connecting to a ``connect`` endpoint may take before it is unreachable.
CONNECT_TIMEOUT_MS = 5000

_ENDPOINT = re.compile(r"[a-z][a-z0-9+-]*/\S+\Z")


class RemoteError(Exception):
    """A shared memory that cannot be set up: the message says why; ``usage`` for bad options."""

    def __init__(self, message: str, usage: bool = False) -> None:
        super().__init__(message)
        self.usage = usage


def zenoh_reason(exc: BaseException) -> str:
    """A zenoh error's message without its Rust source location."""
    text = str(exc).strip()
    text = re.sub(r"\s+at /\S+?\.rs:\d+\.?", "", text)
    return " ".join(text.split()) or type(exc).__name__


def check_endpoint(endpoint: str, option: str = "endpoint") -> str:
    """``endpoint`` if it has the form ``<protocol>/<address>`` (e.g. ``tcp/127.0.0.1:7447``)."""
    if not _ENDPOINT.match(endpoint):
        raise RemoteError(f"{option} {endpoint!r} is not an endpoint like tcp/127.0.0.1:7447", usage=True)
    return endpoint


def make_config(listen=(), connect=(), config_file: str | Path | None = None):
    """A zenoh ``Config``: the file's (zenoh's defaults without one), then the endpoints given.
    Naming endpoints turns multicast scouting off: the topology is the one given, in which a
    process that listens is a zenoh router and one that only connects is a client (unless the
    file names a mode), so everything reaches everyone through the listeners from the first
    message on (peers would each need a direct link to every other first). Connecting must
    succeed within :data:`CONNECT_TIMEOUT_MS` (a ``connect`` endpoint nobody listens on is an
    error, not a silent wait). Samples are timestamped unless the file says otherwise, whatever
    the mode, as rmw_zenoh's sessions are: a ROS 2 TRANSIENT_LOCAL publisher (zenoh's advanced
    publisher with a cache) cannot be declared without it."""
    require("zenoh", "memory over zenoh")
    import zenoh

    for e in listen:
        check_endpoint(e, "listen endpoint")
    for e in connect:
        check_endpoint(e, "connect endpoint")
    if config_file is not None:
        path = Path(config_file)
        try:
            exists, regular = path.exists(), path.is_file()
        except OSError as exc:  # a name too long for the OS, a folder that cannot be read
            raise RemoteError(f"zenoh configuration {config_file}: {exc.strerror or exc}") from None
        if not regular:
            raise RemoteError(f"zenoh configuration {config_file}: "
                              + ("not a regular file" if exists else "no such file"))
        try:
            config = zenoh.Config.from_file(str(path))
        except Exception as exc:  # noqa: BLE001 - zenoh raises ZError (or a panic) for any bad file
            raise RemoteError(f"zenoh configuration {config_file}: {zenoh_reason(exc)}") from None
    else:
        config = zenoh.Config()
    try:
        if config.get_json("timestamping/enabled") in (None, "null"):
            config.insert_json5("timestamping/enabled", "true")
        if listen or connect:
            config.insert_json5("scouting/multicast/enabled", "false")
            if config.get_json("mode") in (None, "null"):
                config.insert_json5("mode", '"router"' if listen else '"client"')
        if listen:
            config.insert_json5("listen/endpoints", json.dumps(list(listen)))
        if connect:
            config.insert_json5("connect/endpoints", json.dumps(list(connect)))
            config.insert_json5("connect/timeout_ms", str(CONNECT_TIMEOUT_MS))
            config.insert_json5("connect/exit_on_failure", "true")
    except Exception as exc:  # noqa: BLE001
        raise RemoteError(f"bad zenoh endpoint: {zenoh_reason(exc)}", usage=True) from None
    return config


def open_session(listen=(), connect=(), config_file: str | Path | None = None):
    """An open zenoh session (:class:`RemoteError` when it cannot be: an address that cannot be
    listened on, an endpoint that cannot be reached, a bad configuration)."""
    config = make_config(listen, connect, config_file)  # which says so when zenoh is not installed
    import zenoh

    try:
        return zenoh.open(config)
    except Exception as exc:  # noqa: BLE001
        reason = zenoh_reason(exc)
        if "Unable to connect" in reason:
            raise RemoteError(f"cannot reach {', '.join(connect) or 'the configured endpoints'} "
                              f"(nothing answered within {CONNECT_TIMEOUT_MS / 1000:g} s)") from None
        raise RemoteError(f"cannot open a zenoh session: {reason}") from None

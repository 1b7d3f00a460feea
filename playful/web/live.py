"""A live run and the page: its events, the commands from the page, the head camera.

Commands (docs/web.md) go through the engine's ``gate``, called before each tick: each is
traced as a ``command`` event at the tick it applies (``command``: ``pause``, ``step``,
``resume``, ``push`` with ``key`` and ``scheme``, ``delete`` with ``key``, ``break`` and
``unbreak`` with ``path`` or ``key`` and ``on``, ``force`` with ``path``, ``evaluation`` or
``clause`` and ``value`` or ``fault``, ``release`` with ``path`` and ``evaluation`` or
``clause``), so
``playful run --commands TRACE`` (:class:`CommandReplay`) re-applies them at the same
ticks and a lock-step run reproduces its trace. While paused, engine time stands still: the
gate waits, and the wall-clock pacing resumes from where it stopped. Without a command the
gate changes nothing, so a ``--fast`` run traces the same bytes with or without the page.
"""

from __future__ import annotations

import io
import sys
import threading
import time
from collections import deque
from typing import Any

from ..api import Key, Scheme
from ..engine.breaks import DEFAULT_ON, ON_KEY, Breakpoint, BreakError, checked
from ..engine.forcing import Force, ForceError, checked_force
from ..engine.instances import key_text
from ..extras import install_hint
from ..robots.pictures import PictureError, robot_picture
from ..untrusted import InputError, check_depth, memory_id

COMMANDS = ("pause", "step", "resume", "push", "delete", "break", "unbreak", "force", "release")
CAMERA_EVERY = 0.5        # wall seconds between head-camera pictures
CAMERA_SIZE = (320, 240)


class CommandError(ValueError):
    """A command from the page that cannot be applied (the message says why)."""


def scheme_of(attributes: dict[str, Any]) -> Scheme:
    """A page's JSON attributes as the scheme pushed: a :class:`~playful.api.Scheme`, read as
    ``s["x"]`` or ``s.x``, as a local push of a ``dict`` is."""
    return Scheme(attributes)


def parse_key(text: str) -> Key:
    """``type:id`` (as traces write keys) to a key; an id of digits is an int."""
    if not isinstance(text, str) or ":" not in text:
        raise CommandError(f"a key is written type:id, not {text!r}")
    type_name, ident = text.split(":", 1)
    if not type_name:
        raise CommandError(f"a key needs a scheme type: {text[:80]!r}")
    try:
        return Key(type_name, memory_id(ident))
    except InputError as exc:
        raise CommandError(str(exc)) from None


def command_event(message: dict[str, Any]) -> dict[str, Any]:
    """A page's command, checked, as the fields of its ``command`` event."""
    command = message.get("command")
    if command not in COMMANDS:
        raise CommandError(f"unknown command {command!r}; one of {', '.join(COMMANDS)}")
    if command == "push":
        type_name = message.get("scheme_type") or message.get("type_name")
        if not isinstance(type_name, str) or not type_name.strip() or ":" in type_name:
            raise CommandError("push needs a scheme type (a name without ':')")
        attributes = message.get("attributes", {})
        if not isinstance(attributes, dict):
            raise CommandError("push: the attributes are a JSON object")
        try:
            ident = memory_id(message.get("id"))
            check_depth(attributes, "push: the attributes")  # here, not in the engine's gate
        except InputError as exc:
            raise CommandError(str(exc)) from None
        key = Key(type_name.strip(), ident)
        return {"command": "push", "key": key_text(key), "scheme": attributes}
    if command == "delete":
        return {"command": "delete", "key": key_text(parse_key(message.get("key")))}
    if command in ("break", "unbreak"):
        return {"command": command, **breakpoint_of(message).as_fields()}
    if command in ("force", "release"):
        return {"command": command, **force_fields(message, command == "release")}
    return {"command": command}


def breakpoint_of(message: dict[str, Any]) -> Breakpoint:
    """The breakpoint a ``break``/``unbreak`` names: ``on`` (default ``start``) and ``path``
    (``key`` for ``push``/``delete``)."""
    on = message.get("on", DEFAULT_ON)
    pattern = message.get("key") if on in ON_KEY else message.get("path")
    try:
        return checked(pattern, on, shown=f"{pattern}:{on}" if isinstance(pattern, str) else None)
    except BreakError as exc:
        raise CommandError(f"{message.get('command')}: {exc}") from None


def force_fields(message: dict[str, Any], release: bool) -> dict[str, Any]:
    """A ``force``/``release`` command's fields in their traced order: ``path`` (default
    ``**``), ``evaluation`` or ``clause``, and for a force ``value`` or ``fault``."""
    fields: dict[str, Any] = {"path": message.get("path", "**")}
    for name in ("evaluation", "clause"):
        if message.get(name) is not None:
            fields[name] = message[name]
    if not release:
        if message.get("fault") is not None:
            fields["fault"] = message["fault"]
        elif "value" in message:
            fields["value"] = message["value"]
        else:
            raise CommandError("force: give a value (or a fault, its message)")
    try:
        check_depth(fields, "force")
    except InputError as exc:
        raise CommandError(str(exc)) from None
    return fields


def force_of(engine, fields: dict[str, Any]) -> Force:
    """The force a ``force``/``release`` command's fields describe, checked against the
    engine's program."""
    release = fields["command"] == "release"
    try:
        return checked_force(engine.root.body, engine.bindings, path=fields.get("path", "**"),
                             evaluation=fields.get("evaluation"), clause=fields.get("clause"),
                             value=fields.get("value"), fault=fields.get("fault"), release=release)
    except ForceError as exc:
        raise CommandError(str(exc)) from None


class Commands:
    """Applies commands at tick boundaries: traced, then done (memory, breakpoints, forces) or
    obeyed (pause); a breakpoint a command's push or delete meets is traced right after it."""

    def __init__(self) -> None:
        self.paused = False
        self.stepping = False
        self.reason: dict[str, Any] | None = None  # the break the run is paused at

    def apply(self, engine, fields: dict[str, Any]) -> None:
        engine.trace.event("command", **fields)
        command = fields["command"]
        if command == "pause":
            self.paused = True
        elif command == "resume":
            self.paused = self.stepping = False
            self.reason = None
        elif command == "step":
            self.paused, self.stepping = True, True
            self.reason = None
        elif command == "push":
            key = parse_key(fields["key"])
            engine.memory.push(key.type, scheme_of(fields["scheme"]), id=key.id)
        elif command == "delete":
            engine.memory.delete(parse_key(fields["key"]))
        elif command == "break":
            engine.breakpoints.add(breakpoint_of(fields))
        elif command == "unbreak":
            engine.breakpoints.remove(breakpoint_of(fields))
        elif command == "force":
            engine.forcing.set(force_of(engine, fields))
        elif command == "release":
            engine.forcing.release(force_of(engine, fields).target)
        engine.breakpoints.flush()

    @staticmethod
    def at_tick(engine, k: int) -> None:
        """Commands before tick k are traced, and memory stamped, at its time."""
        engine.clock.now = engine.trace.now = k / engine.frequency


class LiveControl(Commands):
    """The page's commands for a running engine (``engine.gate``); thread-safe ``submit``."""

    def __init__(self, engine) -> None:
        super().__init__()
        self.engine = engine
        self.queue: deque[dict[str, Any]] = deque()
        self.wakeup = threading.Condition()
        self.ticks = 0
        engine.gate = self.gate
        engine.breakpoints.on_break.append(self.broke)

    def broke(self, hits) -> None:
        """A breakpoint met (in the engine's thread): paused before the next tick, saying why."""
        point, where = hits[0]
        reason = {"key" if point.keyed else "path": where, "on": point.on, "pattern": point.pattern,
                  "t": self.engine.clock.now, "where": self.engine.breakpoints.location(hits[0])}
        if len(hits) > 1:
            reason["more"] = len(hits) - 1
        self.reason = reason
        self.paused = True

    def debug_state(self) -> dict[str, Any]:
        """What the page shows of breakpoints and forces: the break paused at (None if the
        run is not paused at one), the breakpoints and the forced values."""
        engine = self.engine
        return {"break": self.reason if self.paused else None,
                "breakpoints": [p.as_fields() for p in engine.breakpoints.points],
                "forced": [f.as_fields() for f in engine.forcing.forces]}

    def submit(self, message: dict[str, Any]) -> dict[str, Any]:
        fields = command_event(message)
        if fields["command"] in ("force", "release"):
            force_of(self.engine, fields)  # refused now, with a reason, not at the tick
        with self.wakeup:
            self.queue.append(fields)
            self.wakeup.notify_all()
        return fields

    def gate(self, engine, k: int) -> float:
        self.ticks = k
        if self.stepping:  # the step ran its one tick: paused again
            self.stepping = False
        if not self.queue and not self.paused:
            return 0.0
        began = time.perf_counter()
        while True:
            while self.queue:
                fields = self.queue.popleft()
                self.at_tick(engine, k)
                self.apply(engine, fields)
            if not self.paused or self.stepping or engine.stop_requested:
                break
            with self.wakeup:
                if not self.queue:
                    self.wakeup.wait(0.05)
        return time.perf_counter() - began


class CommandReplay(Commands):
    """``playful run --commands TRACE``: the trace's ``command`` events, at their ticks.

    ``commands``: (line number, event) pairs of the trace; each command is checked as the page's
    are (:func:`replayed`) before the run, and a command the run would never reach (after its
    ``--duration``) is refused too: a :class:`CommandError` naming ``where`` and the line."""

    def __init__(self, engine, commands, where: str = "the trace") -> None:
        super().__init__()
        frequency, duration = engine.frequency, engine.options.duration
        self.by_tick: dict[int, list[dict[str, Any]]] = {}
        for number, event in commands:
            if event.get("ev") != "command":
                continue
            try:
                fields = replayed(event)
                if fields["command"] in ("force", "release"):
                    force_of(engine, fields)  # checked against this program
                tick = _tick_of(event["t"], frequency, duration)
            except CommandError as exc:
                raise CommandError(f"{where}:{number}: a command that cannot be applied: {exc}") from None
            self.by_tick.setdefault(tick, []).append(fields)
        engine.gate = self.gate

    def gate(self, engine, k: int) -> float:
        for fields in self.by_tick.pop(k, ()):
            self.at_tick(engine, k)
            self.apply(engine, fields)
        return 0.0


def _tick_of(t: float, frequency: float, duration: float | None) -> int:
    """The tick a command traced at ``t`` applies before; a time the run never reaches is refused."""
    if duration is not None and t > duration + 1e-9:
        raise CommandError(f"the command at {t:g} s comes after the run's end ({duration:g} s): "
                           "it would never be applied")
    return int(round(t * frequency))


def _replay_plain(event: dict[str, Any]) -> dict[str, Any]:
    return {"command": event["command"]}


def _replay_push(event: dict[str, Any]) -> dict[str, Any]:
    key = parse_key(event.get("key"))
    return command_event({"command": "push", "scheme_type": key.type, "id": key.id,
                          "attributes": event.get("scheme", {})})


def _replay_delete(event: dict[str, Any]) -> dict[str, Any]:
    return command_event({"command": "delete", "key": event.get("key")})


def _replay_as_sent(event: dict[str, Any]) -> dict[str, Any]:
    """A command whose traced fields are the page's own (break, unbreak, force, release)."""
    return command_event({k: v for k, v in event.items() if k not in ("t", "ev")})


# A traced command's kind -> its fields to apply, checked as the page's command is (CommandError).
# A new kind of command joins this table (and Commands.apply).
REPLAYED = {"pause": _replay_plain, "step": _replay_plain, "resume": _replay_plain,
            "push": _replay_push, "delete": _replay_delete, "break": _replay_as_sent,
            "unbreak": _replay_as_sent, "force": _replay_as_sent, "release": _replay_as_sent}


def replayed(event: dict[str, Any]) -> dict[str, Any]:
    """The fields of a traced ``command`` event to apply again; :class:`CommandError` says why not."""
    replay = REPLAYED.get(event.get("command"))
    if replay is None:
        raise CommandError(f"unknown command {event.get('command')!r}; one of {', '.join(REPLAYED)}")
    return replay(event)


class Camera:
    """The head camera's picture (JPEG bytes) at a low rate, from the engine's thread.

    A ``head_camera()`` that gives None has no picture this time (one not ready yet): the page
    shows none and the camera is asked again. One that raises or gives something that is not a
    picture leaves the page without one from then on (the picture it had is dropped, so none
    stays on the page looking live), said once on ``stderr``; the run goes on."""

    def __init__(self, engine, backend, stderr=None) -> None:
        self.backend = backend
        self.stderr = stderr or sys.stderr
        self.jpeg: bytes | None = None
        self.name: str | None = None   # the camera the picture is from (a robot with several)
        self.version = 0               # changes with each picture, and when the picture goes
        self._next = 0.0
        self.failed = False
        engine.after_tick.append(self.after_tick)

    def after_tick(self, engine) -> None:
        now = time.perf_counter()
        if self.failed or now < self._next:
            return
        self._next = now + CAMERA_EVERY
        try:
            image = robot_picture(self.backend.head_camera, "head_camera()", *CAMERA_SIZE)
        except PictureError as exc:
            self._stop(str(exc))
            return
        if image is None:
            self._show(None)
            return
        try:
            from PIL import Image
        except ImportError:
            self._stop(f"it needs Pillow ({install_hint('web')})")
            return
        out = io.BytesIO()
        Image.fromarray(image).save(out, format="JPEG", quality=80)
        self._show(out.getvalue())

    def _show(self, jpeg: bytes | None) -> None:
        """The page's picture from now on (None: none)."""
        if jpeg is None and self.jpeg is None:
            return
        self.jpeg = jpeg
        self.name = self._camera_name() if jpeg is not None else None
        self.version += 1

    def _stop(self, why: str) -> None:
        """No picture from now on, said once."""
        self.failed = True
        self._show(None)
        print(f"playful: the web view shows no head camera: {why}", file=self.stderr)

    def _camera_name(self) -> str | None:
        """Which camera the picture is from, as the robot says (its own code: text, or nothing)."""
        named = getattr(self.backend, "head_camera_name", None)
        try:
            name = named() if named is not None else None
        except KeyboardInterrupt:  # Ctrl-C stops the run, wherever it lands
            raise
        except BaseException:  # noqa: B036 - the robot is user code; the picture goes unnamed
            return None
        return name if isinstance(name, str) else None

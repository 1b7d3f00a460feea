"""``--robot naoqi``: the ``nao`` vocabulary on a real Nao (NAOqi 2.8), through the ``qi`` library.

    playful run examples/algorithm2.play --robot naoqi --robot-option url=tcp://nao.local:9559

The calls it makes (docs/naoqi.md): ``ALMotion`` ``wakeUp``, ``moveToward`` (normalised),
``stopMove``, ``setAngles``, ``getAngles``, ``getRobotPosition(True)`` (odometry), ``rest``;
``ALRobotPosture`` ``goToPosture("StandInit"|"Sit", speed)``; ``ALBattery``
``getBatteryCharge``; ``ALVideoDevice`` ``subscribeCamera``, ``getImageRemote``,
``unsubscribe``.

A run with it:

- at the start (when the run is assembled) connects, wakes the robot and stands it up
  (``StandInit``), subscribes the head cameras;
- each engine period (:meth:`NaoqiBackend.step`) sends what the leaves asked for when it
  changed and collects the odometry and head angles asked for the period before (so a tick
  waits for the network only when the robot is slower than one period);
- at the end — the duration, Ctrl-C, SIGTERM, a fault with ``--on-fault stop``, or the robot
  lost — every leaf has been stopped by the engine; :meth:`NaoqiBackend.safe_posture` then
  tells the robot ``stopMove``, ``goToPosture("Sit")`` and ``rest`` (reconnecting once if the
  connection had dropped);
- a :class:`Watchdog` thread tells the robot ``stopMove`` when no period has been stepped for
  more than half a second while it walks: a hung process never leaves the robot walking;
- a call that fails or does not answer in time, or a connection that drops, ends the run
  (``robot-lost``: exit 1, the message in :attr:`NaoqiBackend.lost`, a ``robot_lost`` trace
  event); the camera and the battery are not worth a run: their failures are noted.
"""

from __future__ import annotations

import math
import threading
import time
from typing import Any, Callable

from ..launch import ROBOT_LOST  # why the run ended when the robot was lost (exit 1)
from ..robots import Backend
from ..sim.options import Option, bounded, choice, parse_options, parse_size
from . import kinematics
from .link import Call, Link, NaoqiError, missing_qi, qi_available
from .robot import NaoqiRobot

STALL_SECONDS = 0.5       # the watchdog stops the walk after this long without a step
BATTERY_EVERY = 2.0       # s between battery readings
POSTURE_SECONDS = 30.0    # the longest a posture change may take
END_SECONDS = 20.0        # the longest each of stopMove, sitting and rest may take at the end
COLORS = ("red", "green", "blue", "yellow")
POSTURES = {"stand": "StandInit", "sit": "Sit"}


def posture_refused(answer: Any) -> bool:
    """Whether goToPosture's answer says the posture was not reached: NAOqi's ``False`` only (a
    robot that answers nothing, ``None``, is taken at its word that it went there)."""
    return answer is False


def _url(text: str) -> str:
    text = text.strip()
    scheme, sep, rest = text.partition("://")
    host, colon, port = rest.rpartition(":")
    if not sep or scheme not in ("tcp", "tcps") or not colon or not host or not port.isdigit():
        raise ValueError("expected tcp://HOST:PORT, e.g. tcp://nao.local:9559")
    return text


def _camera_size(text: str) -> tuple[int, int]:
    size = parse_size(text)
    if size not in kinematics.RESOLUTIONS:
        raise ValueError("expected 160x120, 320x240 or 640x480")
    return size


OPTIONS = (
    Option("url", _url, "tcp://127.0.0.1:9559", "where NAOqi listens: the robot (tcp://HOST:9559) or "
           "`playful sim naoqi`", "tcp://HOST:PORT"),
    Option("timeout", bounded(float, 0.05, 60.0), 2.0, "seconds a call may take; a robot slower than this is "
           "lost (the run ends, exit 1)", "float"),
    Option("cameras", choice("both", "top"), "both", "the head cameras read: both (CameraTop, then "
           "CameraBottom for the balls it missed) or top", "both|top"),
    Option("camera_size", _camera_size, (160, 120), "the cameras' resolution (160x120, 320x240, 640x480)", "WxH"),
    Option("camera_fps", bounded(float, 1.0, 30.0), 15.0, "images asked for per second, per camera", "float"),
    Option("camera_timeout", bounded(float, 0.2, 60.0), 2.0, "seconds without a new image before the trace says "
           "the camera stalled", "float"),
    Option("posture_speed", bounded(float, 0.05, 1.0), 0.6, "goToPosture's speed (fraction of the maximum)",
           "float"),
)


class Watchdog:
    """Calls ``stop_walk()`` (from a thread of its own) when :meth:`beat` has not been called for
    ``stall`` seconds while ``walking()``; once per stall."""

    def __init__(self, walking: Callable[[], bool], stop_walk: Callable[[], None], stall: float = STALL_SECONDS,
                 every: float = 0.05) -> None:
        self.walking = walking
        self.stop_walk = stop_walk
        self.stall = stall
        self.every = every
        self.last = time.monotonic()
        self.stops = 0          # walks stopped so far (the engine's side counts those it has seen)
        self._stopped = False   # the walk was stopped in the current stall
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name="playful-naoqi-watchdog", daemon=True)

    def start(self) -> "Watchdog":
        self.last = time.monotonic()
        self._thread.start()
        return self

    def beat(self) -> float:
        """An engine period was stepped; how long since the previous one (s)."""
        now = time.monotonic()
        since, self.last = now - self.last, now
        return since

    def stop(self) -> None:
        self._stop.set()
        if self._thread.is_alive() and self._thread is not threading.current_thread():
            self._thread.join(2.0)

    def _run(self) -> None:
        while not self._stop.wait(self.every):
            stalled = time.monotonic() - self.last > self.stall
            if not stalled:
                self._stopped = False
            elif not self._stopped and self.walking():
                self._stopped = True
                self.stops += 1
                try:
                    self.stop_walk()
                except Exception:  # noqa: BLE001 - the next step reports a robot that does not answer
                    pass


class NaoqiBackend(Backend):
    """A real Nao through NAOqi 2.8 (--robot-option url=tcp://HOST:9559; needs the qi package, Python 3.11)."""

    name = "naoqi"
    vocabulary = "nao"
    realtime = True

    def __init__(self, seed: int = 0, options: dict[str, str] | None = None) -> None:
        self.settings = parse_options(OPTIONS, dict(options or {}), "naoqi")
        if not qi_available():
            raise NaoqiError(missing_qi())
        self.url = self.settings["url"]
        self.timeout = float(self.settings["timeout"])
        self.robot = NaoqiRobot()
        self.lost: str | None = None     # why the robot was lost (the run ended, exit 1)
        self.notes: list[str] = []       # what the user should hear at the end
        self.link: Link | None = None
        self.reader = None
        self.watchdog: Watchdog | None = None
        self.handles: dict[str, str] = {}
        self._engine = None
        self._origin: tuple[float, float, float] | None = None
        self._reads: tuple[Call, Call] | None = None
        self._sent: list[tuple[Call, float, float]] = []  # (call, sent at, time limit)
        self._sent_walk = (0.0, 0.0, 0.0)
        self._sent_head: tuple[float, float, float] | None = None
        self._posture_call: tuple[Call, str] | None = None
        self._posture_failed: str | None = None
        self._battery_call: Call | None = None
        self._battery_at = 0.0
        self._camera_stalled = False
        self._watchdog_stops = 0
        self._awake = False
        self._ended = False
        self._unsafe_at_end = False  # the robot could not be told to sit: close() asks it nothing more
        self._noted: set[str] = set()

    # ------------------------------------------------------------------ the start

    def attach(self, engine) -> None:
        """Connect, wake the robot and stand it up, subscribe the cameras (a NaoqiError, with a
        ``robot_lost`` trace event, when the robot cannot)."""
        self._engine = engine
        try:
            self._start()
        except NaoqiError as exc:
            self.lost = str(exc)
            self.emit("robot_lost", error=self.lost)
            engine.trace.flush()  # the run will not start: its trace is complete as it is
            raise

    def _start(self) -> None:
        link = self.link = Link(self.url, self.timeout)
        link.connect()
        link.call("ALMotion", "wakeUp", timeout=POSTURE_SECONDS)
        self._awake = True
        speed = float(self.settings["posture_speed"])
        if posture_refused(link.call("ALRobotPosture", "goToPosture", "StandInit", speed, timeout=POSTURE_SECONDS)):
            raise NaoqiError("ALRobotPosture.goToPosture('StandInit') answered False: the robot cannot stand up "
                             "here (is it lying down, or held?)")
        self._origin = tuple(float(v) for v in link.call("ALMotion", "getRobotPosition", True))
        head = link.call("ALMotion", "getAngles", ["HeadYaw", "HeadPitch"], True)
        self.robot.state = ((0.0, 0.0, 0.0), (float(head[0]), float(head[1])), "stand")
        self._read_battery(link.send("ALBattery", "getBatteryCharge"))
        self._subscribe(link)
        self.watchdog = Watchdog(self._walking, self._stop_walk).start()

    def _subscribe(self, link: Link) -> None:
        from .camera import CameraReader

        size = self.settings["camera_size"]
        names = ("top", "bottom") if self.settings["cameras"] == "both" else ("top",)
        fps = float(self.settings["camera_fps"])
        for name in names:
            handle = link.call("ALVideoDevice", "subscribeCamera", f"playful_{name}",
                               kinematics.CAMERAS[name].index, kinematics.RESOLUTIONS[size], kinematics.RGB,
                               max(1, round(fps)))
            self.handles[name] = str(handle)
        self.reader = CameraReader(link, self.handles, fps, COLORS, lambda: self.robot.state).start()
        self.robot.sightings_source = self.reader.take

    # ------------------------------------------------------------------ each period

    def step(self, seconds: float) -> None:
        watchdog = self.watchdog
        stalled = watchdog.beat() if watchdog is not None else 0.0
        if self.lost is not None or self.link is None:
            return
        self.robot.tick += 1
        try:
            if self.link.dropped.is_set():
                raise NaoqiError(f"the connection to NAOqi at {self.url} was lost")
            if watchdog is not None and watchdog.stops != self._watchdog_stops:
                self._watchdog_stops = watchdog.stops
                self.emit("watchdog", stalled=round(stalled, 3))
                self._sent_walk = (0.0, 0.0, 0.0)  # stopped: asked again below if still wanted
            self._measure()
            self._check_sent()
            self._postures()
            self._command()
            self._battery()
            self._cameras()
            self._reads = (self.link.send("ALMotion", "getAngles", ["HeadYaw", "HeadPitch"], True),
                           self.link.send("ALMotion", "getRobotPosition", True))
        except NaoqiError as exc:
            self._lose(str(exc))
        finally:
            if watchdog is not None:
                watchdog.beat()

    def _lose(self, message: str) -> None:
        self.lost = message
        self.emit("robot_lost", error=message)
        if self._engine is not None:
            self._engine.request_stop(ROBOT_LOST)

    def _measure(self) -> None:
        """The head angles and the odometry asked for the period before."""
        if self._reads is None:
            return
        angles, position = (call.value() for call in self._reads)
        self._reads = None
        x0, y0, yaw0 = self._origin
        x, y, yaw = (float(v) for v in position[:3])
        c, s = math.cos(yaw0), math.sin(yaw0)
        dx, dy = x - x0, y - y0
        dyaw = math.remainder(yaw - yaw0, math.tau)
        self.robot.state = ((c * dx + s * dy, -s * dx + c * dy, dyaw), (float(angles[0]), float(angles[1])),
                            self.robot.state[2])

    def _check_sent(self) -> None:
        """Commands sent earlier: a failure, or one that did not answer in time, loses the robot."""
        now = time.monotonic()
        waiting = []
        for call, sent, limit in self._sent:
            if call.done:
                call.value(0.0)
            elif now - sent > limit:
                call.value(0.0)  # raises: no answer in time
            else:
                waiting.append((call, sent, limit))
        self._sent = waiting

    def _send(self, service: str, method: str, *args: Any, limit: float | None = None) -> Call:
        call = self.link.send(service, method, *args)
        self._sent.append((call, time.monotonic(), self.timeout if limit is None else limit))
        return call

    def _postures(self) -> None:
        robot = self.robot
        pose, head, posture = robot.state
        if self._posture_call is not None:
            call, target = self._posture_call
            if not call.done:
                return
            self._posture_call = None
            if not posture_refused(call.value(0.0)):
                robot.state = (pose, head, target)
                self.emit("posture", posture=target)
                return
            self._posture_failed = target
            self._note(f"ALRobotPosture.goToPosture('{POSTURES[target]}') answered False: the robot did not "
                       f"{'sit down' if target == 'sit' else 'stand up'}")
            robot.state = (pose, head, "sit" if target == "stand" else "stand")
            return
        goal = robot.posture_goal
        if goal == posture or goal == self._posture_failed:
            return
        self._posture_failed = None
        if self._sent_walk != (0.0, 0.0, 0.0):
            self._send("ALMotion", "stopMove")
            self._sent_walk = (0.0, 0.0, 0.0)
        call = self.link.send("ALRobotPosture", "goToPosture", POSTURES[goal], float(self.settings["posture_speed"]))
        self._posture_call = (call, goal)
        robot.state = (pose, head, f"to_{goal}")

    def _command(self) -> None:
        robot = self.robot
        walk = robot.walk if robot.posture == "stand" else (0.0, 0.0, 0.0)
        if walk != self._sent_walk:
            if walk == (0.0, 0.0, 0.0):
                self._send("ALMotion", "stopMove")
            else:
                self._send("ALMotion", "moveToward", *kinematics.normalised_walk(*walk))
            self._sent_walk = walk
        goal = robot.head_goal
        if goal is not None and goal != self._sent_head:
            yaw, pitch, speed = goal
            self._send("ALMotion", "setAngles", ["HeadYaw", "HeadPitch"], [yaw, pitch], speed)
            self._sent_head = goal

    def _battery(self) -> None:
        call = self._battery_call
        now = time.monotonic()
        if call is not None:
            if call.done or now - self._battery_at > self.timeout:
                self._battery_call = None
                self._read_battery(call)
            return
        if now - self._battery_at >= BATTERY_EVERY:
            self._battery_at = now
            self._battery_call = self.link.send("ALBattery", "getBatteryCharge")

    def _read_battery(self, call: Call) -> None:
        """The battery from a getBatteryCharge call (0..100); a failure is noted, the level kept."""
        try:
            charge = float(call.value(0.0 if call.done else None))
        except (NaoqiError, TypeError, ValueError) as exc:
            self._note(f"the battery could not be read: {exc}")
            return
        self.robot.battery = min(max(charge / 100.0, 0.0), 1.0)

    def _cameras(self) -> None:
        reader = self.reader
        if reader is None:
            return
        silent = time.monotonic() - reader.last_image
        limit = float(self.settings["camera_timeout"])
        if not self._camera_stalled and silent > limit:
            self._camera_stalled = True
            why = reader.problem or "the same image again and again"
            self.emit("camera", state="stalled", error=why)
            self._note(f"no new camera image for {limit:g} s ({why}); no ball could be seen meanwhile")
        elif self._camera_stalled and silent <= limit:
            self._camera_stalled = False
            self.emit("camera", state="back")

    def _note(self, message: str) -> None:
        if message not in self._noted:
            self._noted.add(message)
            self.notes.append(message)

    # ------------------------------------------------------------------ the watchdog's side

    def _walking(self) -> bool:
        return self._sent_walk != (0.0, 0.0, 0.0)

    def _stop_walk(self) -> None:
        if self.link is not None:
            self.link.call("ALMotion", "stopMove")

    # ------------------------------------------------------------------ what a run reads

    def sample(self) -> dict[str, Any]:
        r = self.robot
        (x, y, yaw), (head_yaw, head_pitch), _ = r.state
        return {"robot": {"x": round(x, 4), "y": round(y, 4), "yaw": round(yaw, 4),
                          "head_yaw": round(head_yaw, 4), "head_pitch": round(head_pitch, 4),
                          "battery": round(r.battery, 4), "sitting": r.sitting},
                "balls": []}

    def summary_hints(self):
        from ..sim.summary import NaoSummary

        return NaoSummary()

    # ------------------------------------------------------------------ the end

    def safe_posture(self, max_seconds: float = 2.0, on_step=None) -> None:
        """Stop walking, sit and rest (each waited for, at most ``END_SECONDS``), whatever ended
        the run; once. A connection that dropped is made again once to say it."""
        if self._ended or self.link is None:
            return
        self._ended = True
        self._stop_threads()
        if self.link.dropped.is_set() and not self._reconnect():
            return
        try:
            self._end_sequence()
            if self.lost is not None:
                self._note("the robot was told to stop walking, sit and rest")
        except NaoqiError as exc:
            if self.link.dropped.is_set() and self._reconnect():
                try:
                    self._end_sequence()
                    self._note("the robot was told to stop walking, sit and rest (on a new connection)")
                    return
                except NaoqiError as again:
                    exc = again
            self._unsafe(f"the robot could not be made safe at the end: {exc}")

    def _end_sequence(self) -> None:
        link = self.link
        link.call("ALMotion", "stopMove")
        self._sent_walk = (0.0, 0.0, 0.0)
        if posture_refused(link.call("ALRobotPosture", "goToPosture", "Sit", float(self.settings["posture_speed"]),
                                     timeout=END_SECONDS)):
            self._note("ALRobotPosture.goToPosture('Sit') answered False at the end: the robot did not sit")
        link.call("ALMotion", "rest", timeout=END_SECONDS)
        self._awake = False

    def _unsafe(self, message: str) -> None:
        """The robot could not be told to stop, sit and rest: that loses it (exit 1), at least."""
        self._unsafe_at_end = True
        if self.lost is None:
            self.lost = message
        else:
            self._note(message)

    def _reconnect(self) -> bool:
        """A new session to the robot in place of one that dropped (False: it cannot be had)."""
        link = Link(self.url, self.timeout)
        try:
            link.connect()
        except NaoqiError as exc:
            link.close()
            self._unsafe(f"the robot could not be told to stop, sit and rest: {exc}")
            return False
        self.link.close()
        self.link = link
        return True

    def _stop_threads(self) -> None:
        if self.watchdog is not None:
            self.watchdog.stop()
        if self.reader is not None:
            self.reader.stop()
        for call in self._sent:
            call[0].cancel()
        self._sent.clear()

    def close(self) -> None:
        """Unsubscribe the cameras, rest a robot left awake (a run that could not start), close
        the session; a robot that did not answer at the end is asked nothing more."""
        self._stop_threads()
        link = self.link
        if link is None:
            return
        self.link = None
        if not link.dropped.is_set() and not self._unsafe_at_end:
            for handle in self.handles.values():
                try:
                    link.call("ALVideoDevice", "unsubscribe", handle)
                except NaoqiError:
                    pass
            if self._awake and not self._ended:
                try:
                    link.call("ALMotion", "stopMove")
                    link.call("ALMotion", "rest", timeout=END_SECONDS)
                except NaoqiError:
                    pass
        link.close()

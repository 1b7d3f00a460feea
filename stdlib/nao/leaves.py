"""Leaves of the ``nao`` vocabulary. Each drives the robot only through ``self.robot``
(the interface in :mod:`playful.stdlib.nao.robot`)."""

from __future__ import annotations

import math

from playful import Key, Leaf, SchemeType

from .kalman import ConstantVelocityKalman
from .robot import Ball

#: Above this HeadPitch (rad, + = down) a point cannot be centred in the top camera any more;
#: look_at then centres it in the bottom camera (the top camera's near blind zone).
_TOP_PITCH_LIMIT = 0.42


def _wrap(angle: float) -> float:
    return math.atan2(math.sin(angle), math.cos(angle))


def _bearing(robot, point) -> tuple[float, float]:
    """(distance, bearing relative to the body's heading) of a world point."""
    x, y, yaw = robot.pose()
    dx, dy = point[0] - x, point[1] - y
    return math.hypot(dx, dy), _wrap(math.atan2(dy, dx) - yaw)


def _clip(value: float, limit: float) -> float:
    return max(-limit, min(limit, value))


class BallDetection(Leaf):
    """Push one scheme per ball the head cameras see, id = its colour (attributes ``color``,
    ``position``, ``time_stamp``; also ``camera``, ``ang_x``, ``ang_y``)."""

    frequency = 15.0
    out: SchemeType = "ball"

    def tick(self) -> None:
        now = self.now()
        for s in self.robot.sightings():
            self.memory.push(self.out, Ball(s.color, s.position, now, getattr(s, "camera", None),
                                            getattr(s, "ang_x", None), getattr(s, "ang_y", None)), id=s.color)


class LookAt(Leaf):
    """Centre the target in the head camera: a P controller on the target's image angles
    (computed for the current head pose from its last known position), ``gain`` per tick,
    at ``speed`` (fraction of max head speed). A target too close for the top camera is
    centred in the bottom one."""

    resources = ("head",)
    frequency = 30.0
    gain: float = 0.6
    speed: float = 0.3
    target: Key

    def start(self) -> None:
        self._camera = "top"

    def tick(self) -> None:
        scheme = self.memory.pull(self.target)
        if scheme is None:
            return
        robot = self.robot
        yaw, pitch = robot.head_angles()
        ax, ay = robot.camera_angles(scheme.position, "top")
        needed = pitch - ay  # the pitch that centres it in the top camera
        if self._camera == "top" and needed > _TOP_PITCH_LIMIT:
            self._camera = "bottom"
        elif self._camera == "bottom" and needed < _TOP_PITCH_LIMIT - 0.1:
            self._camera = "top"
        if self._camera == "bottom":
            ax, ay = robot.camera_angles(scheme.position, "bottom")
        # Feed-forward of the body's turn (over one period and the servo's lag), so a turning
        # walk does not leave the head behind.
        turn = robot.walk_velocity()[2] * (1.0 / self.frequency + 0.05)
        robot.set_head(yaw - self.gain * ax - turn, pitch - self.gain * ay, self.speed)


class HeadSearch(Leaf):
    """Sweep the head; with a target, around the target's last known bearing."""

    resources = ("head",)
    frequency = 30.0
    amplitude: float = 1.6    # rad of yaw either side
    period: float = 4.0       # s for a full sweep
    pitch: float = 0.35       # rad, looking down at the floor
    speed: float = 0.4        # fraction of max head speed
    target: Key | None = None

    def start(self) -> None:
        self._t0 = self.now()

    def tick(self) -> None:
        centre = 0.0
        amplitude = self.amplitude
        pitch = self.pitch
        if self.target is not None:
            scheme = self.memory.pull(self.target)
            if scheme is not None:
                dist, centre = _bearing(self.robot, scheme.position)
                centre = _clip(centre, 2.0)
                amplitude = self.amplitude / 2
                if dist < 0.6:
                    pitch = 0.45
        # The sweep looks right first: ``turning`` turns left by default, so what is on the
        # right would otherwise be swept out of reach by the body's turn.
        phase = 2 * math.pi * (self.now() - self._t0) / self.period
        self.robot.set_head(centre - amplitude * math.sin(phase), pitch, self.speed)


class WalkTo(Leaf):
    """Walk to the target: turn towards it (``turn_gain`` x bearing) while walking forward
    at up to ``speed``, slowing down over the last metres; stop within ``stop_distance``."""

    aliases = ("walking_to",)
    resources = ("legs",)
    frequency = 20.0
    speed: float = 0.1           # m/s
    stop_distance: float = 0.25  # m, centre to centre
    turn_gain: float = 1.2
    target: Key

    def tick(self) -> None:
        scheme = self.memory.pull(self.target)
        if scheme is None:
            self.robot.set_walk(0.0, 0.0, 0.0)
            return
        dist, bearing = _bearing(self.robot, scheme.position)
        if dist <= self.stop_distance:
            self.robot.set_walk(0.0, 0.0, 0.0)
            return
        c = math.cos(bearing)
        forward = min(self.speed, 0.8 * (dist - self.stop_distance)) * (c * c if c > 0 else 0.0)
        self.robot.set_walk(forward, 0.0, _clip(self.turn_gain * bearing, 0.5))

    def stop(self) -> None:
        self.robot.set_walk(0.0, 0.0, 0.0)


class Turning(Leaf):
    """Turn in place."""

    resources = ("legs",)
    frequency = 20.0
    speed: float = 0.4  # rad/s, positive turns left

    def tick(self) -> None:
        self.robot.set_walk(0.0, 0.0, self.speed)

    def stop(self) -> None:
        self.robot.set_walk(0.0, 0.0, 0.0)


class Sit(Leaf):
    """Sit down (the safe posture); the battery charges while sitting."""

    resources = ("legs", "left_arm", "right_arm")

    def start(self) -> None:
        self.robot.set_walk(0.0, 0.0, 0.0)
        self.robot.sit()

    def stop(self) -> None:
        self.robot.stand()


class Filter(Leaf):
    """Kalman filter (constant velocity) of the target's position; pushes the estimate
    as a scheme of type ``out`` with the target's id (``time_stamp``: the detection's)."""

    frequency = 30.0
    out: SchemeType = "filtered_ball"
    process_noise: float = 0.05      # m/s^2
    measurement_noise: float = 0.03  # m
    target: Key

    def start(self) -> None:
        self._kalman = ConstantVelocityKalman(self.process_noise, self.measurement_noise)
        self._last_stamp = None

    def tick(self) -> None:
        scheme = self.memory.pull(self.target)
        if scheme is None:
            return
        now = self.now()
        self._kalman.predict(now)
        if scheme.time_stamp != self._last_stamp:
            self._kalman.update(scheme.position[:2])
            self._last_stamp = scheme.time_stamp
        x, y = self._kalman.position
        z = scheme.position[2]
        self.memory.push(self.out, Ball(scheme.color, (x, y, z), scheme.time_stamp), id=self.target.id)


class Kick(Leaf):
    """Kick the target ball: walk behind it, line up so that it lies at ``foot``'s kick spot
    with the body facing the kick direction, then kick it for a roll of ``roll`` metres.

    ``towards`` names another ball (its id, e.g. ``green``, or a key ``ball:green``): the
    kick then aims at it, ``gap`` metres short of it, and — up to ``kicks`` times — kicks
    again while the ball rests farther than ``tolerance`` from it. Without ``towards`` the
    kick goes along the line from the robot to the ball (``roll`` default 1 m)."""

    resources = ("legs",)
    frequency = 20.0
    towards: str = ""
    roll: float = 0.0
    gap: float = 0.12
    foot: str = "left"
    kicks: int = 4
    tolerance: float = 0.3
    max_roll: float = 1.5
    target: Key

    def start(self) -> None:
        self._phase = "approach"
        self._done = getattr(self, "_done", 0)
        self._since = self.now()
        self._direction = None
        self._last = None

    def _goal(self):
        """The position kicked at: the ``towards`` ball's sightings, averaged while it rests."""
        if not self.towards:
            return None
        type_name, sep, ident = self.towards.partition(":")
        key = Key(type_name, ident) if sep else Key(self.target.type, self.towards)
        scheme = self.memory.pull(key)
        if scheme is None:
            return None
        p = scheme.position
        stamp = getattr(scheme, "time_stamp", None)
        avg = getattr(self, "_goal_avg", None)
        if avg is None or math.dist(avg[:2], p[:2]) > 0.4:
            self._goal_avg, self._goal_n, self._goal_stamp = tuple(p), 1, stamp
        elif stamp != self._goal_stamp:
            self._goal_n = min(self._goal_n + 1, 30)
            w = 1.0 / self._goal_n
            self._goal_avg = tuple(a + w * (b - a) for a, b in zip(avg, p))
            self._goal_stamp = stamp
        return self._goal_avg

    def tick(self) -> None:
        robot = self.robot
        scheme = self.memory.pull(self.target)
        if scheme is None:
            robot.set_walk(0.0, 0.0, 0.0)
            return
        ball = scheme.position
        now = self.now()
        goal = self._goal()
        if self._phase == "kicking":
            if not robot.kicking:
                self._phase, self._since = "settling", now
            return
        if self._phase == "settling":
            # At rest: 1.5 s within 0.15 m of an anchor (sightings far away are noisy).
            if self._last is None or math.dist(self._last, ball[:2]) > 0.15:
                self._last = tuple(ball[:2])
                self._since = now
            if now - self._since < 1.5:
                return
            if goal is None or self._done >= self.kicks or math.dist(ball[:2], goal[:2]) <= self.tolerance:
                self._phase = "done"
                return
            self._phase, self._direction = "approach", None
        if self._phase == "done":
            robot.set_walk(0.0, 0.0, 0.0)
            return
        x, y, yaw = robot.pose()
        if goal is not None:
            gx, gy = goal[0] - ball[0], goal[1] - ball[1]
        else:
            if self._direction is None:
                self._direction = (ball[0] - x, ball[1] - y)
            gx, gy = self._direction
        norm = math.hypot(gx, gy) or 1.0
        gx, gy = gx / norm, gy / norm
        heading = math.atan2(gy, gx)
        sx, sy = robot.kick_spot(self.foot)
        c, s = math.cos(heading), math.sin(heading)
        # The pose that puts the ball on the kick spot, facing the kick direction.
        px, py = ball[0] - (c * sx - s * sy), ball[1] - (s * sx + c * sy)
        behind = (x - ball[0]) * gx + (y - ball[1]) * gy  # < 0: the robot is behind the ball
        side = -(x - ball[0]) * gy + (y - ball[1]) * gx
        if behind > -0.12:
            # In front of or beside the ball: go round it, passing 0.45 m to its side.
            wx = ball[0] - 0.3 * gx + (-gy) * 0.45 * (1 if side >= 0 else -1)
            wy = ball[1] - 0.3 * gy + gx * 0.45 * (1 if side >= 0 else -1)
            self._walk_to(wx, wy, None)
            return
        dist_pose = math.hypot(px - x, py - y)
        if dist_pose > 0.35:
            # Walk to a point behind the kick pose, on the kick line.
            self._walk_to(px - 0.15 * gx, py - 0.15 * gy, None)
            return
        err_yaw = _wrap(heading - yaw)
        ex = c * (px - x) + s * (py - y)      # kick-pose error in the kick frame
        ey = -s * (px - x) + c * (py - y)
        byaw = _wrap(yaw)
        bx = math.cos(byaw) * (px - x) + math.sin(byaw) * (py - y)   # ... and in the body frame
        by = -math.sin(byaw) * (px - x) + math.cos(byaw) * (py - y)
        if abs(ex) < 0.015 and abs(ey) < 0.012 and abs(err_yaw) < 0.04:
            vx, vy, wz = robot.walk_velocity()
            if abs(vx) < 0.01 and abs(vy) < 0.01 and abs(wz) < 0.05:
                roll = self.roll or (max(0.1, math.dist(ball[:2], goal[:2]) - self.gap) if goal else 1.0)
                roll = min(roll, self.max_roll)
                if robot.kick(self.foot, roll):
                    self._done += 1
                    self._phase = "kicking"
                    self._last = None
                return
            robot.set_walk(0.0, 0.0, 0.0)
            return
        robot.set_walk(_clip(1.2 * bx, 0.06), _clip(1.2 * by, 0.05), _clip(1.5 * err_yaw, 0.4))

    def _walk_to(self, wx: float, wy: float, heading) -> None:
        x, y, yaw = self.robot.pose()
        dist = math.hypot(wx - x, wy - y)
        bearing = _wrap(math.atan2(wy - y, wx - x) - yaw)
        c = math.cos(bearing)
        forward = min(0.1, 0.8 * dist) * (c * c if c > 0 else 0.0)
        self.robot.set_walk(forward, 0.0, _clip(1.2 * bearing, 0.5))

    def stop(self) -> None:
        self.robot.set_walk(0.0, 0.0, 0.0)

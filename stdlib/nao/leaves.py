"""Leaves of the ``nao`` vocabulary. Each drives the robot only through ``self.robot``."""

from __future__ import annotations

import math

from playful import Key, Leaf, SchemeType

from .kalman import ConstantVelocityKalman
from .robot import Ball


def _bearing(robot, point) -> tuple[float, float]:
    """(distance, bearing relative to the body's heading) of a world point."""
    x, y, yaw = robot.pose()
    dx, dy = point[0] - x, point[1] - y
    bearing = math.atan2(dy, dx) - yaw
    return math.hypot(dx, dy), math.atan2(math.sin(bearing), math.cos(bearing))


class BallDetection(Leaf):
    """Push one scheme per ball the head camera sees, id = its colour (attributes
    ``color``, ``position``, ``time_stamp``)."""

    frequency = 15.0
    out: SchemeType = "ball"

    def tick(self) -> None:
        now = self.now()
        for sighting in self.robot.sightings():
            self.memory.push(self.out, Ball(sighting.color, sighting.position, now), id=sighting.color)


class LookAt(Leaf):
    """Centre the target in the head camera."""

    resources = ("head",)
    frequency = 30.0
    target: Key

    def tick(self) -> None:
        scheme = self.memory.pull(self.target)
        if scheme is not None:
            self.robot.look_towards(scheme.position)


class HeadSearch(Leaf):
    """Sweep the head; with a target, around the target's last known bearing."""

    resources = ("head",)
    frequency = 30.0
    amplitude: float = 1.2    # rad of yaw either side
    period: float = 4.0       # s for a full sweep
    pitch: float = 0.35       # rad, looking down at the floor
    target: Key | None = None

    def start(self) -> None:
        self._t0 = self.now()

    def tick(self) -> None:
        centre = 0.0
        if self.target is not None:
            scheme = self.memory.pull(self.target)
            if scheme is not None:
                centre = _bearing(self.robot, scheme.position)[1]
        phase = 2 * math.pi * (self.now() - self._t0) / self.period
        amplitude = self.amplitude / 2 if self.target is not None else self.amplitude
        self.robot.set_head(centre + amplitude * math.sin(phase), self.pitch)


class WalkTo(Leaf):
    """Walk to the target; stop within ``stop_distance`` of it."""

    aliases = ("walking_to",)
    resources = ("legs",)
    frequency = 20.0
    speed: float = 0.1          # m/s
    stop_distance: float = 0.25  # m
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
        forward = self.speed * max(0.0, math.cos(bearing))
        self.robot.set_walk(forward, 0.0, max(-0.5, min(0.5, 1.5 * bearing)))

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
    as a scheme of type ``out`` with the target's id."""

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
    """Walk up to the target ball and kick it straight ahead."""

    resources = ("legs",)
    frequency = 10.0
    reach: float = 0.3  # m: kick when the ball is this close
    target: Key

    def tick(self) -> None:
        scheme = self.memory.pull(self.target)
        if scheme is None:
            return
        dist, bearing = _bearing(self.robot, scheme.position)
        if dist <= self.reach and abs(bearing) < 0.3:
            x, y, yaw = self.robot.pose()
            self.robot.kick((scheme.position[0] + math.cos(yaw), scheme.position[1] + math.sin(yaw)))
        else:
            self.robot.set_walk(0.08 * max(0.0, math.cos(bearing)), 0.0, max(-0.5, min(0.5, 1.5 * bearing)))

"""Evaluations of the ``nao`` vocabulary."""

from __future__ import annotations

import math

from playful import Key, evaluation


def _distance(robot, memory, target) -> float:
    scheme = memory.pull(target)
    if scheme is None:
        return math.inf
    x, y, _ = robot.pose()
    return float(math.hypot(scheme.position[0] - x, scheme.position[1] - y))


@evaluation
def battery_low(robot, threshold: float = 0.2) -> bool:
    """The battery is below ``threshold`` (default 0.2)."""
    return bool(robot.battery < threshold)


@evaluation
def battery_high(robot, threshold: float = 0.9) -> bool:
    """The battery is above ``threshold`` (default 0.9)."""
    return bool(robot.battery > threshold)


@evaluation
def far(target: Key, memory, robot, threshold: float = 0.3) -> bool:
    """The target is farther than ``threshold`` metres (centre to centre; ``walk_to`` stops at 0.25)."""
    return bool(_distance(robot, memory, target) > threshold)


@evaluation
def time_ago(target: Key, memory, now: float) -> float:
    """Seconds since the target was last seen: its scheme's ``time_stamp`` (a filtered
    scheme keeps the time of the detection it came from), else its last push."""
    scheme = memory.pull(target)
    stamp = getattr(scheme, "time_stamp", None)
    if stamp is None:
        stamp = memory.stamp(target)
    return math.inf if stamp is None else float(now - stamp)


@evaluation
def distance(target: Key, memory, robot) -> float:
    """Metres from the robot to the target."""
    return _distance(robot, memory, target)


@evaluation
def time_not_seen(target: Key, memory, robot, now: float) -> float:
    """Seconds since the target was last in the camera's field of view."""
    scheme = memory.pull(target)
    if scheme is None:
        return math.inf
    if robot.in_view(scheme.position):
        return 0.0
    return float(now - scheme.time_stamp)

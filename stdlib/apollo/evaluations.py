"""Evaluations of the ``apollo`` vocabulary."""

from __future__ import annotations

import math
import weakref

from playful import Key, evaluation


PRESENTED_REACH = 0.70  # m from the right shoulder
SEEN_ANGLE = 0.05       # rad from the optical axis

_gazes: "weakref.WeakKeyDictionary" = weakref.WeakKeyDictionary()
_last_gazes: list = [None, None]  # (weak reference to the memory, its table): the one a run asks for


def _gaze_table(memory) -> dict:
    """When each (target, part) was last looked at, per memory."""
    ref, table = _last_gazes
    if ref is not None and ref() is memory:
        return table
    try:
        table = _gazes.setdefault(memory, {})
        _last_gazes[:] = [weakref.ref(memory), table]
    except TypeError:  # a memory that cannot be weakly referenced keeps its own table
        table = memory.__dict__.setdefault("_apollo_gazes", {})
    return table


def point_of(scheme, part: str = ""):
    """The point of a scheme ``look_at`` and ``time_not_seen`` use: the attribute ``part``, else a
    cup's or a place's ``position``, a person's ``head``."""
    if scheme is None:
        return None
    if part:
        return getattr(scheme, part, None)
    return getattr(scheme, "position", None) or getattr(scheme, "head", None)


@evaluation
def closest(target: Key, memory) -> bool:
    """This person is the closest one (of the live keys of its type)."""
    mine = memory.pull(target)
    if mine is None:
        return False
    for key in memory.keys(target.type):
        other = memory.pull(key)
        if other is not None and key != target and other.distance < mine.distance:
            return False
    return True


@evaluation
def distance(target: Key, memory) -> float:
    """Metres from the robot's base (the origin) to the target, horizontally."""
    scheme = memory.pull(target)
    point = point_of(scheme)
    if point is None:
        return math.inf
    return float(math.hypot(point[0], point[1]))


@evaluation
def time_not_seen(target: Key, memory, robot, now: float, part: str = "") -> float:
    """Seconds since the target's point was last within 0.05 rad of the camera's optical axis
    (0 while it is; before it was first looked at, seconds since this evaluation first met it)."""
    seen = _gaze_table(memory)
    key = (target, part)
    point = point_of(memory.pull(target), part)
    if key not in seen:
        seen[key] = now
    if point is not None and robot.off_axis(point) <= SEEN_ANGLE:
        seen[key] = now
        return 0.0
    return float(now - seen[key])


@evaluation
def presented(target: Key, memory, robot) -> bool:
    """This cup is held by a person (not by the robot's grasp), at most 0.70 m from the robot's
    right shoulder."""
    cup = memory.pull(target)
    if cup is None or getattr(cup, "held", None) != "person" or robot.held_cup == getattr(cup, "color", None):
        return False  # (a detection older than the grasp still says "person")
    return math.dist(cup.position, robot.shoulder("right")) <= PRESENTED_REACH


@evaluation
def holding(robot) -> bool:
    """The right hand holds a cup."""
    return bool(robot.holding)

"""Leaves of the ``apollo`` vocabulary. Each drives the robot only through ``self.robot`` (the
interface in :mod:`playful.stdlib.apollo.robot`)."""

from __future__ import annotations

import math

from playful import Key, Leaf, SchemeType

from .evaluations import point_of
from .geometry import add, keep_clear, mirror_offset, norm, sub, within_reach
from .robot import Cup, Person, Place as PlaceScheme

DOWN = (0.0, 0.0, -1.0)  # the hand's approach axis for a grasp from above


def _near(a, b, within: float) -> bool:
    return norm(sub(a, b)) <= within


class PersonDetection(Leaf):
    """Push one scheme per person the skeleton tracker sees, id = the person's name."""

    frequency = 30.0
    out: SchemeType = "person"

    def tick(self) -> None:
        now = self.now()
        for p in self.robot.people():
            self.memory.push(self.out, Person(p.name, p.head, p.shoulder, p.elbow, p.hand, p.right_hand,
                                              p.distance, now), id=p.name)


class CupDetection(Leaf):
    """Push one scheme per cup the camera sees, id = its colour."""

    frequency = 15.0
    out: SchemeType = "cup"

    def tick(self) -> None:
        now = self.now()
        for c in self.robot.cups():
            self.memory.push(self.out, Cup(c.color, c.position, c.held, now), id=c.color)


class PointingDetection(Leaf):
    """Push the spot a person points at on the table (id = the person's name); delete the key
    when that person, seen, no longer points."""

    frequency = 15.0
    out: SchemeType = "place"

    def tick(self) -> None:
        now = self.now()
        for name, spot in self.robot.pointings().items():
            if spot is not None:
                self.memory.push(self.out, PlaceScheme(name, spot, now), id=name)
            elif self.memory.pull(Key(self.out, name)) is not None:
                self.memory.delete(Key(self.out, name))


class LookAt(Leaf):
    """Keep the target's point (attribute ``part``; a cup's or place's position, a person's head)
    centred: a P controller on its image angles."""

    resources = ("head",)
    frequency = 30.0
    part: str = ""
    gain: float = 0.8
    speed: float = 2.5
    target: Key

    def tick(self) -> None:
        point = point_of(self.memory.pull(self.target), self.part)
        if point is None:
            return
        pan, tilt = self.robot.head_angles()
        ax, ay = self.robot.camera_angles(point)
        self.robot.set_head(pan - self.gain * ax, tilt - self.gain * ay, self.speed)


class HeadSearch(Leaf):
    """Sweep the head left and right over the table and the people."""

    resources = ("head",)
    frequency = 30.0
    amplitude: float = 0.9
    period: float = 6.0
    tilt: float = 0.2

    def start(self) -> None:
        self._t0 = self.now()

    def tick(self) -> None:
        phase = 2 * math.pi * (self.now() - self._t0) / self.period
        self.robot.set_head(self.amplitude * math.sin(phase), self.tilt, 1.5)


class Mirror(Leaf):
    """Move the right arm as the mirror image of the target person's left arm, kept clear of the
    table and of people."""

    resources = ("right_arm",)
    frequency = 50.0
    target: Key

    def start(self) -> None:
        self._seen, self._goal = None, None

    def tick(self) -> None:
        person = self.memory.pull(self.target)
        if person is None:
            return
        robot = self.robot
        people = [p for p in (self.memory.pull(k) for k in self.memory.keys(self.target.type)) if p is not None]
        seen = (person, people) if not robot.holding else None  # (a held cup's offset moves)
        if seen is None or seen != self._seen:  # new detections: a new goal
            shoulder = robot.shoulder("right")
            goal = add(shoulder, mirror_offset(person.shoulder, person.elbow, person.hand, shoulder))
            self._seen, self._goal = seen, within_reach(clear_with_cup(robot, goal, people), shoulder)
        robot.reach("right", self._goal, DOWN, 0.03)


def clear_with_cup(robot, goal, people):
    """``goal`` for the hand kept clear of the table and people, a held cup's bottom too."""
    clear = keep_clear(goal, people, robot.table_top)
    if not robot.holding:
        return clear
    offset = robot.held_offset()
    bottom = keep_clear(add(clear, (offset[0], offset[1], offset[2] - robot.cup_half_height)), (),
                        robot.table_top)
    return (clear[0], clear[1], max(clear[2], bottom[2] - offset[2] + robot.cup_half_height))


class Grasp(Leaf):
    """Reach for the target cup from above (re-planned at every tick from its latest position),
    descend onto it and close the hand; a hand that closed on nothing reopens and tries again."""

    resources = ("right_arm", "right_hand")
    frequency = 50.0
    above: float = 0.10     # m, pre-grasp height over the cup
    target: Key

    def start(self) -> None:
        self._phase = "approach"
        if not self.robot.holding:
            self.robot.open_hand()

    def tick(self) -> None:
        robot = self.robot
        cup = self.memory.pull(self.target)
        if cup is None or robot.holding:
            return
        hand = robot.hand_position("right")
        if self._phase == "approach":
            goal = add(cup.position, (0.0, 0.0, self.above))
            robot.reach("right", goal, DOWN)
            if _near(hand, goal, 0.025):
                self._phase = "descend"
        elif self._phase == "descend":
            robot.reach("right", cup.position, DOWN)
            if _near(hand, cup.position, 0.015):
                robot.close_hand()
                self._phase = "close"
        else:
            robot.reach("right", cup.position, DOWN)
            if robot.closed_on_nothing():
                robot.open_hand()
                self._phase = "approach"


class Place(Leaf):
    """Carry the held cup over the target place, set it upright on the table, open the hand
    (``released``), then lift the open hand ``lift`` metres straight up."""

    resources = ("right_arm", "right_hand")
    frequency = 50.0
    lift: float = 0.15
    carry_height: float = 0.12
    smoothing: int = 6      # detections of the place averaged
    target: Key

    def start(self) -> None:
        self._phase = "carry"
        self._top = None
        self._recent, self._stamp = [], None

    def _average(self, place):
        """The mean of the last detections of the place (a pointing gesture is noisy)."""
        if place.time_stamp != self._stamp:
            self._stamp = place.time_stamp
            self._recent = (self._recent + [place.position])[-self.smoothing:]
        n = len(self._recent)
        return tuple(sum(p[i] for p in self._recent) / n for i in range(3))

    def tick(self) -> None:
        robot = self.robot
        if self._phase == "lift":
            robot.reach("right", self._top, DOWN)
            return
        place = self.memory.pull(self.target)
        if place is None or not robot.holding:
            return
        offset = robot.held_offset()
        x, y, z = self._average(place)
        standing = sub((x, y, z + robot.cup_half_height + 0.004), offset)
        hand = robot.hand_position("right")
        if self._phase == "carry":
            goal = add(standing, (0.0, 0.0, self.carry_height))
            robot.reach("right", goal, DOWN)
            if _near(hand, goal, 0.02):
                self._phase = "lower"
        else:
            robot.reach("right", standing, DOWN)
            if _near(hand, standing, 0.006):
                robot.release(withdraw=True)
                self._top = add(hand, (0.0, 0.0, self.lift))
                self._phase = "lift"


class Drop(Leaf):
    """Open the right hand: a held cup falls."""

    resources = ("right_hand",)

    def start(self) -> None:
        self.robot.release()


class Rest(Leaf):
    """Both arms to the home posture (the hands over the table, clear of it)."""

    resources = ("left_arm", "right_arm")

    def tick(self) -> None:
        self.robot.set_arm("right", self.robot.home("right"))
        self.robot.set_arm("left", self.robot.home("left"))

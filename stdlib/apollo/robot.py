"""The robot interface the ``apollo`` vocabulary drives (``self.robot`` in its leaves), and the
schemes its detection leaves push.

The MuJoCo Apollo (:class:`playful.sim.apollo.robot.MujocoApollo`, ``--sim apollo``) is one
implementation; a bridge to the real robot (ROS topics for the skeleton tracker and the cups,
desired joint states to the SL controller) is another: implement these members and the
vocabulary runs unchanged.

Conventions: world frame with x from the robot towards the table, y left, z up; metres,
radians, seconds of engine time. Head: pan + = left, tilt + = down. Image angles are from the
optical axis, + = right / + = up. Arm commands set the desired joint state an inverse-dynamics
controller tracks (non-blocking, rate-limited by the robot); an arm nobody commands holds its
last desired state.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

Point = tuple[float, float, float]


@dataclass
class Person:
    """The scheme ``person_detection`` pushes (id = the person's name): the left arm's
    ``shoulder``, ``elbow`` and ``hand``, the ``head``, the ``right_hand``, ``distance`` (m from
    the robot's base) and ``time_stamp`` (engine time of the detection)."""

    name: str
    head: Point
    shoulder: Point
    elbow: Point
    hand: Point
    right_hand: Point
    distance: float
    time_stamp: float


@dataclass
class Cup:
    """The scheme ``cup_detection`` pushes (id = its colour): ``position`` (its centre), ``held``
    (``"person"``, ``"robot"`` or None) and ``time_stamp``."""

    color: str
    position: Point
    held: str | None
    time_stamp: float


@dataclass
class Place:
    """The scheme ``pointing_detection`` pushes (id = the pointing person's name): the spot on the
    table top."""

    person: str
    position: Point
    time_stamp: float


class Robot(Protocol):
    """What the ``apollo`` vocabulary needs of a robot."""

    table_top: float          # height of the table top (m)
    cup_half_height: float    # half the height of a cup (m)
    hand_closed: bool         # the right hand's fingers are closed
    holding: bool             # the right hand holds a cup (see ``release``)
    held_cup: str | None      # the colour of the cup the grasp holds

    def now(self) -> float:
        """Engine time (s)."""

    def people(self) -> list:
        """The people the skeleton tracker sees now: ``name``, ``head``, ``shoulder``, ``elbow``,
        ``hand`` (left arm), ``right_hand``, ``distance``."""

    def cups(self) -> list:
        """The cups the camera sees now: ``color``, ``position``, ``held``."""

    def pointings(self) -> dict:
        """Per person seen now: the spot on the table they point at, or None."""

    def head_angles(self) -> tuple[float, float]:
        """Measured (pan, tilt)."""

    def set_head(self, pan: float, tilt: float, speed: float = 2.5) -> None:
        """Command the head (clipped to its limits), reached at ``speed`` rad/s."""

    def camera_angles(self, point: Point) -> tuple[float, float]:
        """Image angles (+ right, + up) at which a world point appears now."""

    def off_axis(self, point: Point) -> float:
        """Angle (rad) between the camera's optical axis and the direction to a world point."""

    def shoulder(self, side: str = "right") -> Point:
        """The shoulder point (where the first two arm axes meet)."""

    def hand_position(self, side: str = "right") -> Point:
        """The grasp point between the fingers, now."""

    def home(self, side: str = "right") -> tuple[float, ...]:
        """The arm's home posture (7 joint angles)."""

    def set_arm(self, side: str, joints) -> None:
        """Set the arm's desired joint state (7 angles, clipped to the limits)."""

    def reach(self, side: str, position: Point, approach: Point | None = None, weight: float = 1.0) -> float:
        """Set the desired joint state that puts the hand at ``position`` (approach axis along the
        unit vector ``approach`` if given, that wish weighted ``weight``: 1 firm, 0.1 a preference)
        by inverse kinematics; returns the remaining error (m)."""

    def close_hand(self) -> None:
        """Close the right hand; a cup enclosed when it is closed is grasped (``grasped`` event)."""

    def open_hand(self) -> None:
        """Open the right hand (a grasp it holds stays; see ``release``)."""

    def closed_on_nothing(self) -> bool:
        """The right hand closed and no cup was between its fingers."""

    def held_offset(self) -> Point:
        """The held cup's centre minus the grasp point (zeros without a cup)."""

    def release(self, withdraw: bool = False) -> str | None:
        """Open the right hand and let the held cup go (``released`` event); with ``withdraw`` it
        still counts as ``holding`` until the open hand rose 0.14 m. The cup's colour, or None."""

"""The robot interface the ``nao`` vocabulary drives (``self.robot`` in its leaves).

The MuJoCo Nao is one implementation; a real robot's SDK can be another. World
frame: x forward at start, y left, z up, metres and radians.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol


@dataclass(frozen=True)
class BallSighting:
    """One ball seen by the head camera at one instant."""

    color: str
    position: tuple[float, float, float]  # world frame


@dataclass
class Ball:
    """The scheme ``ball_detection`` and ``filter`` push: SPEC §9's attributes."""

    color: str
    position: tuple[float, float, float]
    time_stamp: float


class Robot(Protocol):
    """What the ``nao`` vocabulary needs of a robot."""

    battery: float  # 0..1

    def pose(self) -> tuple[float, float, float]:
        """(x, y, yaw) of the base in the world."""

    def head_angles(self) -> tuple[float, float]:
        """(yaw, pitch) of the head relative to the body."""

    def set_head(self, yaw: float, pitch: float) -> None:
        """Command head angles (clipped to the joint limits, speed-limited)."""

    def look_towards(self, point: tuple[float, float, float]) -> None:
        """Command the head to centre a world point in the camera."""

    def set_walk(self, forward: float, left: float, turn: float) -> None:
        """Command the walking base: m/s forward and left, rad/s turn (limits apply)."""

    def sit(self) -> None:
        """Go to the sitting posture (safe; charges the battery)."""

    def stand(self) -> None:
        """Go to the standing posture."""

    def kick(self, towards: tuple[float, float]) -> None:
        """Kick the ball in front of the feet towards a world (x, y) point."""

    def sightings(self) -> list[BallSighting]:
        """The balls the head camera sees now."""

    def in_view(self, point: tuple[float, float, float]) -> bool:
        """Whether a world point is inside the camera's field of view now."""

"""The walking base (the planar base's velocity, within NAOqi-like speed and acceleration limits)
and the cosmetic gait (the legs swing in phase with the walk; the base carries the robot)."""

from __future__ import annotations

import math

import numpy as np

from .binding import NaoBinding
from .joints import clamp, limited

# Walk limits (values chosen for the simulator).
VX_RANGE = (-0.06, 0.10)   # m/s, forward
VY_MAX = 0.07              # m/s, sideways
WZ_MAX = 0.5               # rad/s
ACCEL = 0.3                # m/s^2
ACCEL_YAW = 1.5            # rad/s^2

Velocity = tuple[float, float, float]  # (vx, vy, wz): body frame, m/s and rad/s


class WalkCommand:
    """The velocity a base is asked to walk at, ``command``: clipped to Nao's limits."""

    command: Velocity = (0.0, 0.0, 0.0)

    def set(self, vx: float, vy: float, wz: float) -> None:
        """Walk at (vx, vy, wz), each clipped to its limits (NaN: 0)."""
        self.command = (clamp(vx, *VX_RANGE, 0.0), clamp(vy, -VY_MAX, VY_MAX, 0.0), clamp(wz, -WZ_MAX, WZ_MAX, 0.0))

    def stop(self) -> None:
        self.command = (0.0, 0.0, 0.0)

    def ramp(self, period: float, allowed: bool) -> Velocity:
        """Step path: ``velocity`` one period on toward the command (toward rest when walking
        is not ``allowed``), within the acceleration limits; the velocity now."""
        wx, wy, wz_ = self.command if allowed else (0.0, 0.0, 0.0)
        lim, lim_yaw = ACCEL * period, ACCEL_YAW * period
        vx, vy, wz = self.velocity
        self.velocity = velocity = (vx + limited(wx - vx, lim), vy + limited(wy - vy, lim),
                                    wz + limited(wz_ - wz, lim_yaw))
        return velocity


class WalkingBase(WalkCommand):
    """The planar base's walk: ``command``, the velocity asked for (clipped to the limits), and
    ``velocity``, the one it moves at (the command reached within the acceleration limits)."""

    def __init__(self, binding: NaoBinding) -> None:
        self.command: Velocity = (0.0, 0.0, 0.0)
        self.velocity: Velocity = (0.0, 0.0, 0.0)
        base = binding.base
        self._qpos, self._ctrl = binding.data.qpos, binding.data.ctrl  # views, fixed for MjData's life
        self._x, self._y, self._yaw = base.x, base.y, base.yaw
        self._walk = (base.walk_x, base.walk_y, base.walk_yaw)

    @property
    def moving(self) -> bool:
        return bool(np.any(np.abs(self.velocity) > 1e-6))

    def pose(self) -> tuple[float, float, float]:
        """(x, y, yaw) of the base, world frame, yaw in (-pi, pi]."""
        q = self._qpos
        yaw = float(q[self._yaw])
        return float(q[self._x]), float(q[self._y]), math.atan2(math.sin(yaw), math.cos(yaw))

    def step(self, period: float, allowed: bool) -> Velocity:
        """Step path: the velocity one period on toward the command (toward rest when walking is
        not ``allowed``), rotated body -> world into the ``walk_*`` actuators; the velocity now."""
        vx, vy, wz = self.ramp(period, allowed)
        yaw = float(self._qpos[self._yaw])
        c, s = math.cos(yaw), math.sin(yaw)
        ctrl, (ix, iy, iyaw) = self._ctrl, self._walk
        ctrl[ix] = c * vx - s * vy
        ctrl[iy] = s * vx + c * vy
        ctrl[iyaw] = wz
        return vx, vy, wz


_GAIT_RATE = 2 * math.pi * 1.8  # rad/s of the gait's phase (1.8 Hz)
_TAU = 2 * math.pi


class Gait:
    """Leg swing in phase with the walk speed, added to the legs' and shoulders' actuators: its
    ``phase`` (rad) and ``amplitude`` (0..1, following the walk speed at 4 per second)."""

    def __init__(self, joints: dict[str, int], motor_ctrl: np.ndarray) -> None:
        self.phase = 0.0
        self.amplitude = 0.0
        self._ctrl = motor_ctrl  # the motors' slice of ctrl
        self._joints = tuple(tuple(joints[side + n] for n in ("HipPitch", "KneePitch", "AnklePitch", "ShoulderPitch"))
                             for side in ("L", "R"))

    def step(self, period: float, velocity: Velocity, command: list[float]) -> None:
        """Step path: the swing one period on, added to ``command`` (the motors' commands) in the
        motors' actuators. Plain comparisons in place of ``min``/``max`` (nothing here is NaN;
        the same values, 0.07 us against 0.32 us a call) and plain floats: this runs every
        period of a walk."""
        vx, vy, wz = velocity
        amp_goal = abs(vx) / 0.1
        other = abs(vy) / VY_MAX
        if other > amp_goal:
            amp_goal = other
        other = abs(wz) / WZ_MAX
        if other > amp_goal:
            amp_goal = other
        if amp_goal > 1.0:
            amp_goal = 1.0
        step, amp = 4 * period, self.amplitude
        change = amp_goal - amp
        amp += step if change > step else -step if change < -step else change
        self.amplitude = amp
        if amp <= 1e-3:
            return
        self.phase = phase = (self.phase + _GAIT_RATE * period) % _TAU
        swing = 0.10 * amp * math.cos(phase) * (1.0 if vx >= -1e-3 else -1.0)
        ctrl = self._ctrl
        sin = math.sin(phase)
        (lh, lk, la, ls), (rh, rk, ra, rs) = self._joints
        lift = (sin if sin > 0.0 else 0.0) * amp
        ctrl[lh] = command[lh] + (-0.25 * lift - swing)
        ctrl[lk] = command[lk] + 0.50 * lift
        ctrl[la] = command[la] + (-0.25 * lift + swing)
        ctrl[ls] = command[ls] + 2.0 * swing
        lift = (-sin if sin < 0.0 else 0.0) * amp
        swing = -swing
        ctrl[rh] = command[rh] + (-0.25 * lift - swing)
        ctrl[rk] = command[rk] + 0.50 * lift
        ctrl[ra] = command[ra] + (-0.25 * lift + swing)
        ctrl[rs] = command[rs] + 2.0 * swing

"""The Nao on its legs: a walking controller that follows the walk velocity the leaves command,
within the Nao's limits, by stepping.

Each control period (the engine's period, split into pieces of at most 20 ms: ALMotion's cycle):

1. the velocity moves toward the command within the acceleration limits (as on the planar base);
2. the **footstep planner** turns it into the next footstep: the body's centre moved by
   ``velocity x step period`` (sideways and turning by the leading foot, so the legs never
   cross), clipped to NAOqi's step limits (MaxStepX 0.08 m, MaxStepY, MaxStepTheta 0.5 rad);
3. the **ZMP reference** is piecewise: on the support foot while the other swings, moving from
   one foot to the other in double support, between the feet while standing; the
   **preview controller** (:mod:`.preview`) gives the centre of mass's path that keeps the ZMP
   on it, looking a second ahead (the same velocity assumed meanwhile);
4. the torso is put so that the CoM is there (its offset from the torso measured once), upright,
   facing the mean of the feet's yaws, bobbing a few millimetres with each step; the swing foot
   follows a raised cosine (height) and a smooth blend (place and yaw) to its footstep;
5. **leg inverse kinematics** (:mod:`.leg_ik`) turns the feet's poses in the torso's frame into
   the twelve joint angles (HipYawPitch shared by both legs: the mean of the two solutions), and
   a small **balance feedback** adds the torso's measured tilt to the stance ankles and hips;
   the angles are the legs' position actuators' targets.

Sitting down and standing up lower and raise the torso the same way (the CoM kept over the feet);
the kick shifts the CoM over the support foot, swings the other through the ball and steps
back. Falls are detected from the torso's tilt and height.

Step path (this runs every control period): plain floats and tuples, no arrays.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import mujoco

from .binding import NaoBinding
from .joints import clamp, limited
from .leg_ik import FOOT_HEIGHT, leg_angles
from .preview import PreviewAxis, preview_gains
from .scene import STAND_HEIGHT
from .walking import Velocity, WalkCommand

# The gait (values chosen for the simulator, NAOqi-like).
SINGLE_SUPPORT = 0.30      # s a foot swings
DOUBLE_SUPPORT = 0.10      # s both feet down between steps
START_SHIFT = 0.30         # s the CoM takes to move over the first support foot
STOP_SHIFT = 0.30          # s the CoM takes to come back between the feet
STEP_PERIOD = SINGLE_SUPPORT + DOUBLE_SUPPORT
FEET_APART = 0.10          # m between the soles' centres standing (NAOqi: at least 0.088)
STEP_HEIGHT = 0.022        # m the swing foot lifts
BOB = 0.004                # m the torso rises at mid-swing
MAX_STEP_X = (-0.04, 0.08)  # m, NAOqi's MaxStepX forward (backwards: half)
MAX_STEP_Y = 0.16 - FEET_APART  # m a leading foot steps out beyond the stance
MAX_STEP_THETA = 0.5       # rad
ZMP_INWARD = 0.022         # m the ZMP on a support foot sits inside its centre (less sway)
PREVIEW = 1.0              # s the CoM's planner looks ahead
SOLE_X, SOLE_Y = 0.022, 0.006  # the sole's centre from the ankle (m; y outward)

# Heights of the torso's origin above the floor.
STAND_Z = STAND_HEIGHT      # the planar base's StandInit height: the head cameras where NAOqi puts them
SIT_Z = 0.235              # the crouch: knees near their limit, the feet flat
SETTLED_IN = 0.0005         # m the soles start into the floor (in contact from the first step)
HEIGHT_SPEED = 0.2         # m/s the torso goes down or up

# Balance feedback: the torso's measured pitch and roll (rad), added to the stance ankles and hips.
ANKLE_GAIN = 0.4
HIP_GAIN = 0.6

# A fall: the torso tilted more than this from upright, or its origin lower than this.
FALL_TILT = math.radians(50)
FALL_Z = 0.17

Pose = tuple[float, float, float]  # a sole's centre on the floor, or the body's: x, y, yaw (world)


def compose(pose: Pose, dx: float, dy: float, dyaw: float) -> Pose:
    """``pose`` moved by (dx, dy) in its own frame and turned by ``dyaw``."""
    x, y, yaw = pose
    c, s = math.cos(yaw), math.sin(yaw)
    return x + c * dx - s * dy, y + s * dx + c * dy, yaw + dyaw


def footstep(support: Pose, swing_side: int, velocity: Velocity) -> Pose:
    """Where the ``swing_side`` foot (1 left, -1 right) lands, the other standing at ``support``,
    for a walk at ``velocity``: the body's centre (between the feet) moved by one step period of
    it, the leading foot taking the sideways and turning parts of two steps."""
    vx, vy, wz = velocity
    dx = clamp(vx * STEP_PERIOD, *MAX_STEP_X, 0.0)
    leads_y = vy * swing_side > 0.0
    dy = clamp(2 * vy * STEP_PERIOD, -MAX_STEP_Y, MAX_STEP_Y, 0.0) if leads_y else 0.0
    leads_turn = wz * swing_side > 0.0
    dyaw = clamp(2 * wz * STEP_PERIOD, -MAX_STEP_THETA, MAX_STEP_THETA, 0.0) if leads_turn else 0.0
    centre = compose(support, 0.0, swing_side * FEET_APART / 2, 0.0)
    moved = compose(centre, dx, dy, dyaw)
    return compose(moved, 0.0, swing_side * FEET_APART / 2, 0.0)


def _near(a: Pose, b: Pose) -> bool:
    return abs(a[0] - b[0]) < 0.004 and abs(a[1] - b[1]) < 0.004 and abs(_wrap(a[2] - b[2])) < 0.02


def _wrap(angle: float) -> float:
    return math.atan2(math.sin(angle), math.cos(angle))


def _centre(pose: Pose, side: int) -> tuple[float, float]:
    """The ZMP's place on a support foot: its centre, a little inward."""
    x, y, _ = compose(pose, 0.0, -side * ZMP_INWARD, 0.0)
    return x, y


def _between(a: Pose, b: Pose) -> tuple[float, float]:
    return (a[0] + b[0]) / 2, (a[1] + b[1]) / 2


@dataclass(frozen=True)
class Segment:
    """A piece of the gait's timeline: ``kind`` "stand" (both feet down, the ZMP between them,
    open-ended), "shift" (both feet down, the ZMP moving from ``zmp_from`` to ``zmp_to``), "swing"
    (the ``support`` foot down, the other going to ``landing``) or "kick" (a swing through the
    ball and back to where the foot was); ``then``: the segment's plan after it, for a shift."""

    kind: str
    duration: float
    zmp_from: tuple[float, float]
    zmp_to: tuple[float, float]
    support: int = 0
    landing: Pose | None = None
    swing_speed: float = 0.0   # kick: the foot's speed through the ball (m/s)


_STAND_FOREVER = 1e9

# The kick, in the kicking foot's frame where it stood: wind up (back and up), swing through the
# ball at the kick's speed, hold, come back, put the foot down.
KICK_LIFT = 0.035          # m
KICK_BACK = -0.05          # m behind where the foot stood
KICK_REACH = 0.11          # m ahead of it at the end of the swing
KICK_TIMES = (0.35, 0.12, 0.35, 0.2)  # s: wind up, hold at the end, come back, put down
KICK_SPEED = 1.2           # m/s of the swing at full strength (a kick's fraction scales it)


def kick_duration(speed: float) -> float:
    """Seconds on one foot for a kick whose swing goes at ``speed`` m/s."""
    wind, hold, back, down = KICK_TIMES
    return wind + (KICK_REACH - KICK_BACK) / speed + hold + back + down


def kick_foot(t: float, speed: float) -> tuple[float, float]:
    """(forward, up) of the kicking foot ``t`` seconds into the kick (m, from where it stood)."""
    wind, hold, back, down = KICK_TIMES
    swing = (KICK_REACH - KICK_BACK) / speed
    if t < wind:
        b = _blend(t / wind)
        return KICK_BACK * b, KICK_LIFT * b
    t -= wind
    if t < swing:
        return KICK_BACK + (KICK_REACH - KICK_BACK) * t / swing, KICK_LIFT
    t -= swing
    if t < hold:
        return KICK_REACH, KICK_LIFT
    t -= hold
    if t < back:
        return KICK_REACH * (1.0 - _blend(t / back)), KICK_LIFT
    t -= back
    return 0.0, KICK_LIFT * (1.0 - _blend(min(1.0, t / down)))


def _blend(s: float) -> float:
    """0 to 1 smoothly (a half cosine) as ``s`` goes from 0 to 1."""
    return 0.5 - 0.5 * math.cos(math.pi * s)


class Gait:
    """The footsteps and the timeline: ``feet`` (where each sole stands, or stood before it
    lifted), the ``segment`` under way and the seconds ``t`` into it. Transitions are pure:
    the same function predicts the timeline ahead for the preview."""

    def __init__(self, x: float, y: float, yaw: float) -> None:
        self.reset(x, y, yaw)

    def reset(self, x: float, y: float, yaw: float) -> None:
        body = (x, y, yaw)
        self.feet = {1: compose(body, 0.0, FEET_APART / 2, 0.0), -1: compose(body, 0.0, -FEET_APART / 2, 0.0)}
        self.segment = self._stand(self.feet)
        self.t = 0.0
        self.kick_request: tuple[int, float] | None = None

    @staticmethod
    def _stand(feet) -> Segment:
        mid = _between(feet[1], feet[-1])
        return Segment("stand", _STAND_FOREVER, mid, mid)

    def next_segment(self, segment: Segment, feet: dict, velocity: Velocity, kick=None,
                     halt: bool = False) -> tuple[Segment, dict]:
        """The segment after ``segment`` (ended) for a walk at ``velocity`` (and a kick asked
        for), and the feet then; ``halt``: stop at once, the feet as they land (a posture or
        a kick waits)."""
        moving = velocity != (0.0, 0.0, 0.0)
        kind = segment.kind
        if kind == "swing" or kind == "kick":
            feet = dict(feet)
            swing = -segment.support
            if kind == "swing":
                feet[swing] = segment.landing
            support_pose = feet[segment.support]
            if kind == "kick" or (not moving and (halt or _near(feet[swing], footstep(support_pose, swing,
                                                                                     (0.0, 0.0, 0.0))))):
                return Segment("shift", STOP_SHIFT, _centre(support_pose, segment.support),
                               _between(feet[1], feet[-1]), support=0), feet
            return Segment("shift", DOUBLE_SUPPORT, _centre(support_pose, segment.support),
                           _centre(feet[swing], swing), support=swing), feet
        if kind == "shift":
            support = segment.support
            if support == 0:
                return self._stand(feet), feet
            if kick is not None and kick[0] == -support:
                return Segment("kick", kick_duration(kick[1]), segment.zmp_to, segment.zmp_to, support=support,
                               landing=feet[-support], swing_speed=kick[1]), feet
            landing = footstep(feet[support], -support, velocity)
            if not moving and _near(feet[-support], footstep(feet[support], -support, (0.0, 0.0, 0.0))):
                return Segment("shift", STOP_SHIFT, segment.zmp_to, _between(feet[1], feet[-1]), support=0), feet
            return Segment("swing", SINGLE_SUPPORT, segment.zmp_to, segment.zmp_to, support=support,
                           landing=landing), feet
        # standing
        if kick is not None:
            support = -kick[0]
        elif moving:
            vx, vy, wz = velocity
            support = -1 if (vy > 0.0 or (vy == 0.0 and wz >= 0.0)) else 1  # the leading foot swings first
        else:
            return segment, feet
        return Segment("shift", START_SHIFT, segment.zmp_to, _centre(feet[support], support), support=support), feet

    def advance(self, dt: float, velocity: Velocity, halt: bool = False) -> None:
        """``dt`` seconds on: at a segment's end, the next one (a swing's foot lands). A swing's
        landing follows the velocity until 60% of the swing (a walk slowing down stops sooner)."""
        self.t += dt
        segment = self.segment
        if segment.kind == "stand":
            self.t = 0.0
            self.segment, self.feet = self.next_segment(segment, self.feet, velocity, self.kick_request)
            return
        if segment.kind == "swing" and self.t < 0.6 * segment.duration:
            landing = footstep(self.feet[segment.support], -segment.support, velocity)
            if landing != segment.landing:
                self.segment = segment = replace(segment, landing=landing)
        while self.t >= self.segment.duration - 1e-9:
            self.t -= self.segment.duration
            if self.segment.kind == "kick":
                self.kick_request = None
            self.segment, self.feet = self.next_segment(self.segment, self.feet, velocity, self.kick_request, halt)
            if self.segment.kind == "stand":
                self.t = 0.0
                return

    def zmp_window(self, dt: float, count: int, velocity: Velocity) -> list[float]:
        """The ZMP reference now and each ``dt`` ahead (``count`` values), as (xs, ys): the
        timeline under way, then as predicted at this velocity."""
        xs, ys = [], []
        segment, feet, start = self.segment, self.feet, -self.t
        kick = self.kick_request
        tau = 0.0
        for _ in range(count):
            while segment.kind != "stand" and tau - start >= segment.duration:
                start += segment.duration
                if segment.kind == "kick":
                    kick = None
                segment, feet = self.next_segment(segment, feet, velocity, kick)
            if segment.kind == "shift":
                f = (tau - start) / segment.duration
                (x0, y0), (x1, y1) = segment.zmp_from, segment.zmp_to
                xs.append(x0 + (x1 - x0) * f)
                ys.append(y0 + (y1 - y0) * f)
            else:
                xs.append(segment.zmp_to[0])
                ys.append(segment.zmp_to[1])
            tau += dt
        return xs, ys


#: The legs' motors in the motors' slice of ``ctrl`` (:data:`scene.MOTORS` order): the left
#: leg's six (HipYawPitch first: the right one follows it), then the right leg's five.
LEFT_LEG = slice(14, 20)
RIGHT_LEG = slice(20, 25)


class LeggedBase(WalkCommand):
    """The robot's walk on its legs, with the planar base's interface (``command``, ``velocity``,
    ``set``, ``stop``, ``moving``, ``pose``) and the gait under it: footsteps (:class:`Gait`),
    the CoM's preview control, leg inverse kinematics and balance feedback, one control period
    at a time (:meth:`control`). ``height``: the torso's height it holds (standing or sitting);
    ``fallen``: the torso tilted or dropped past recovery."""

    def __init__(self, binding: NaoBinding, motor_ctrl, on_fall=None) -> None:
        self.command: Velocity = (0.0, 0.0, 0.0)
        self.velocity: Velocity = (0.0, 0.0, 0.0)
        self.gait = Gait(0.0, 0.0, 0.0)
        self.height = self.height_goal = STAND_Z
        self.fallen = False
        self.legs_angles: tuple[float, ...] = ()
        self._binding = binding
        self._qpos, self._qvel = binding.data.qpos, binding.data.qvel
        self._root = binding.base.x
        self._ctrl = motor_ctrl
        self._on_fall = on_fall
        self._axes: tuple[PreviewAxis, PreviewAxis] | None = None
        self._period = 0.0
        self._com_offset, self._com_height = (0.0, 0.0), 0.25
        self._stance_angles()

    # ------------------------------------------------------------------ the planar base's interface

    @property
    def moving(self) -> bool:
        return self.velocity != (0.0, 0.0, 0.0) or self.gait.segment.kind != "stand"

    @property
    def stance(self) -> tuple[float, ...]:
        """The eleven leg motors' angles standing (LEFT_LEG then RIGHT_LEG)."""
        return self._stance

    @property
    def stepping(self) -> bool:
        """A foot is off the floor, or the CoM is moving between the feet."""
        return self.gait.segment.kind != "stand"

    @property
    def kicking(self) -> bool:
        return self.gait.kick_request is not None

    def pose(self) -> tuple[float, float, float]:
        """(x, y, yaw) of the torso, world frame, yaw in (-pi, pi]."""
        q, a = self._qpos, self._root
        w, x, y, z = q[a + 3:a + 7].tolist()
        return float(q[a]), float(q[a + 1]), math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))

    def torso_height(self) -> float:
        return float(self._qpos[self._root + 2])

    def tilt(self) -> tuple[float, float]:
        """(pitch, roll) of the torso (rad; + leaning forward, + leaning right), about its heading."""
        w, x, y, z = self._qpos[self._root + 3:self._root + 7].tolist()
        ux, uy, uz = 2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)
        yaw = math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
        c, s = math.cos(yaw), math.sin(yaw)
        forward, left = c * ux + s * uy, -s * ux + c * uy
        return math.atan2(forward, uz), math.atan2(-left, uz)

    # ------------------------------------------------------------------ motions

    def sit(self, down: bool) -> None:
        """Lower the torso to the crouch (``down``) or raise it to standing, the CoM over the feet."""
        self.height_goal = SIT_Z if down else STAND_Z

    @property
    def height_settled(self) -> bool:
        return self.height == self.height_goal

    def kick(self, side: int, speed: float) -> None:
        """Kick with the ``side`` foot (1 left, -1 right), its swing at ``speed`` m/s."""
        self.gait.kick_request = (side, speed)

    # ------------------------------------------------------------------ placing

    def place(self, x: float, y: float, yaw: float) -> None:
        """Stand the robot at (x, y) facing ``yaw``: torso and legs in the stance, the feet on the floor."""
        q, a = self._qpos, self._root
        q[a:a + 3] = (x, y, self.height - SETTLED_IN)
        q[a + 3:a + 7] = (math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2))
        self._qvel[:] = 0.0
        q[self._binding.motor_qpos[14:]] = self._stance
        q[self._binding.right_hip_yaw_pitch] = self._stance[0]
        self.gait.reset(x, y, yaw)
        self._ctrl[LEFT_LEG] = self._stance[:6]
        self._ctrl[RIGHT_LEG] = self._stance[6:]
        com = self._com_world(x, y, yaw)
        if self._axes is not None:
            self._axes[0].reset(com[0])
            self._axes[1].reset(com[1])

    def _stance_angles(self) -> None:
        """The legs' angles standing (feet apart, torso upright, CoM between the feet), and the
        CoM's offset from the torso and height then, measured on the model."""
        m, d = self._binding.model, self._binding.data
        self._stance = self._solve((0.0, 0.0), {1: (0.0, FEET_APART / 2, 0.0), -1: (0.0, -FEET_APART / 2, 0.0)},
                                   (0.0, 0.0), STAND_Z)
        saved = d.qpos.copy()
        q, a = d.qpos, self._root
        q[a:a + 7] = (0.0, 0.0, STAND_Z, 1.0, 0.0, 0.0, 0.0)
        q[self._binding.motor_qpos[14:]] = self._stance
        q[self._binding.right_hip_yaw_pitch] = self._stance[0]
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)
        cx, cy, cz = d.subtree_com[self._binding.torso].tolist()
        self._com_offset, self._com_height = (cx, cy), cz
        d.qpos[:] = saved
        # Solved again with the CoM between the feet.
        self._stance = self._solve((0.0, 0.0), {1: (0.0, FEET_APART / 2, 0.0), -1: (0.0, -FEET_APART / 2, 0.0)},
                                   (0.0, 0.0), STAND_Z)

    def _com_world(self, x: float, y: float, yaw: float) -> tuple[float, float]:
        ox, oy = self._com_offset
        c, s = math.cos(yaw), math.sin(yaw)
        return x + c * ox - s * oy, y + s * ox + c * oy

    # ------------------------------------------------------------------ control

    def _gains(self, dt: float) -> tuple[PreviewAxis, PreviewAxis]:
        if self._axes is None or self._period != dt:
            gains = preview_gains(round(dt, 6), round(self._com_height, 4), PREVIEW)
            mid = _between(self.gait.feet[1], self.gait.feet[-1])
            self._axes = (PreviewAxis(gains, mid[0]), PreviewAxis(gains, mid[1]))
            self._period = dt
            self._window = len(gains.gd) + 1
        return self._axes

    def control(self, dt: float, allowed: bool) -> None:
        """Step path: one control period of ``dt`` seconds: the velocity, the gait, the CoM,
        the feet, the legs' targets."""
        if self.fallen:
            return
        pitch, roll = self.tilt()
        if abs(pitch) > FALL_TILT or abs(roll) > FALL_TILT or self.torso_height() < FALL_Z:
            self.fallen = True
            self.velocity = self.command = (0.0, 0.0, 0.0)
            if self._on_fall is not None:
                self._on_fall()
            return
        self.ramp(dt, allowed)
        ax, ay = self._gains(dt)
        gait = self.gait
        gait.advance(dt, self.velocity, not allowed)
        xs, ys = gait.zmp_window(dt, self._window, self.velocity)
        ax.step(xs)
        ay.step(ys)
        height = self.height
        if height != self.height_goal and gait.segment.support == 0:  # both feet down, the CoM between them
            self.height = height + limited(self.height_goal - height, HEIGHT_SPEED * dt)
        feet, lift, bob = self._feet_now()
        angles = self._solve((ax.position, ay.position), feet, lift, self.height + bob)
        angles = self._balance(angles, pitch, roll)
        self.legs_angles = angles
        ctrl = self._ctrl
        ctrl[LEFT_LEG] = angles[:6]
        ctrl[RIGHT_LEG] = angles[6:]

    def _feet_now(self):
        """The soles' poses now ({side: pose}), their lifts ((left, right), m) and the torso's bob."""
        gait = self.gait
        segment, feet = gait.segment, gait.feet
        if segment.kind == "swing":
            side = -segment.support
            s = gait.t / segment.duration
            b = _blend(min(1.0, max(0.0, (s - 0.1) / 0.8)))
            x0, y0, t0 = feet[side]
            x1, y1, t1 = segment.landing
            pose = (x0 + (x1 - x0) * b, y0 + (y1 - y0) * b, t0 + _wrap(t1 - t0) * b)
            up = STEP_HEIGHT * (0.5 - 0.5 * math.cos(2 * math.pi * s))
            bob = BOB * math.sin(math.pi * s) ** 2
            return {side: pose, -side: feet[-side]}, (up, 0.0) if side == 1 else (0.0, up), bob
        if segment.kind == "kick":
            side = -segment.support
            forward, up = kick_foot(gait.t, segment.swing_speed)
            pose = compose(feet[side], forward, 0.0, 0.0)
            return {side: pose, -side: feet[-side]}, (up, 0.0) if side == 1 else (0.0, up), 0.0
        return feet, (0.0, 0.0), 0.0

    def _solve(self, com: tuple[float, float], feet, lift, height: float):
        """The eleven leg motors' angles (LEFT_LEG then RIGHT_LEG) that put the soles at ``feet``
        (lifted by ``lift``) with the CoM over ``com``, the torso ``height`` up, upright."""
        lyaw, ryaw = feet[1][2], feet[-1][2]
        yaw = lyaw + _wrap(ryaw - lyaw) / 2
        c, s = math.cos(yaw), math.sin(yaw)
        ox, oy = self._com_offset
        tx, ty = com[0] - (c * ox - s * oy), com[1] - (s * ox + c * oy)
        out = []
        for side, (fx, fy, fyaw), up in ((1, feet[1], lift[0]), (-1, feet[-1], lift[1])):
            fc, fs = math.cos(fyaw), math.sin(fyaw)
            ankle_x = fx - fc * SOLE_X + fs * side * SOLE_Y - tx
            ankle_y = fy - fs * SOLE_X - fc * side * SOLE_Y - ty
            local_x, local_y = c * ankle_x + s * ankle_y, -s * ankle_x + c * ankle_y
            out.append(leg_angles(side, local_x, local_y, FOOT_HEIGHT + up - height, _wrap(fyaw - yaw)))
        (l0, l1, l2, l3, l4, l5), (r0, r1, r2, r3, r4, r5) = out
        hip_yaw_pitch = (l0 + r0) / 2
        return (hip_yaw_pitch, l1, l2, l3, l4, l5, r1, r2, r3, r4, r5)

    def _balance(self, angles, pitch: float, roll: float):
        """The torso's tilt fed back to the stance legs' ankles and hips."""
        segment = self.gait.segment
        support = segment.support if segment.kind in ("swing", "kick") else 0
        a = list(angles)
        dp_a, dr_a = ANKLE_GAIN * pitch, ANKLE_GAIN * roll
        dp_h, dr_h = HIP_GAIN * pitch, HIP_GAIN * roll
        if support != -1:  # the left leg stands
            a[1] += dr_h
            a[2] += dp_h
            a[4] += dp_a
            a[5] += dr_a
        if support != 1:
            a[6] += dr_h
            a[7] += dp_h
            a[9] += dp_a
            a[10] += dr_a
        return tuple(a)

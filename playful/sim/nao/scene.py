"""The Nao scene, built with MuJoCo's model-editing API (``mujoco.MjSpec``): a Nao-sized humanoid
from primitive geoms, a floor, walls, a few obstacles and coloured balls.

:func:`build` returns the spec (``build(...).compile()`` is the model the driver runs);
:func:`xml` gives its MJCF text, for MuJoCo's own tools. Dimensions, masses and joint limits
are the Nao V5/V6 values; joint names are the NAOqi names, the binding surface of the driver
(``docs/nao.md``). Left and right are built by one function each, so they stay symmetric.

Design (``gait="legs"``, the default of ``--sim nao``):

- a **floating base**: the torso's free joint ``root``, no actuator on it; the robot stands
  and walks on its feet, the soles (``LSole``, ``RSole``: flat boxes, ``condim=3``) the only
  geoms that touch the floor; the legs' position actuators are stiff (``kp`` 120), the
  Nao's torques their force limits; no gravity compensation anywhere;

``gait="planar"`` (the sliding base, for speed):

- the torso carries ``base_x``, ``base_y`` (world slides), ``base_z``
  (a slide servoed to the height the legs give) and ``base_yaw`` -- slides before the
  hinge, so the slides stay world-aligned. Walking is the velocity actuators
  ``walk_x/walk_y/walk_yaw`` (the driver rotates body-frame commands by the yaw);
- every robot body has ``gravcomp=1``;

Both:

- torso and leg geoms are ``contype=2 conaffinity=0``:
  they touch balls and obstacles (``conaffinity=3``) but neither the floor nor each other;
  head and arm geoms collide with nothing (they cannot reach a ball; 10% of a physics step);
- 26 hinges, ``RHipYawPitch`` coupled to ``LHipYawPitch`` by an equality: 25 motors;
- ``CameraTop``/``CameraBottom`` on the head at the V4+ poses, ``fovy`` 43.7 deg (V6).
"""

from __future__ import annotations

import math

import mujoco

from .. import mjcf
from ..mjcf import as_written

_GEOM = mujoco.mjtGeom
_BOX, _SPHERE = _GEOM.mjGEOM_BOX, _GEOM.mjGEOM_SPHERE
_CYLINDER, _ELLIPSOID = _GEOM.mjGEOM_CYLINDER, _GEOM.mjGEOM_ELLIPSOID
_SLIDE = mujoco.mjtJoint.mjJNT_SLIDE
_JOINT = mujoco.mjtTrn.mjTRN_JOINT

#: Ball colours, in the order balls are added (``balls=N`` keeps the first N).
BALL_COLORS = ("red", "green", "blue", "yellow")
BALL_RGBA = {
    "red": (0.85, 0.08, 0.08, 1.0),
    "green": (0.08, 0.70, 0.12, 1.0),
    "blue": (0.10, 0.22, 0.90, 1.0),
    "yellow": (0.90, 0.80, 0.08, 1.0),
}
BALL_RADIUS = 0.04
BALL_MASS = 0.05

STAND_HEIGHT = 0.3199    # torso origin above the floor in StandInit
GAITS = ("legs", "planar")
ARENA_HALF = 3.0         # walls at +-3 m (6 x 6 m inside)

#: Obstacles: (name, kind, x, y, size...) -- kept more than 2.3 m from the start pose, so
#: straight paths from the start to balls placed 0.8-2.0 m away never cross them.
OBSTACLES = (
    ("crate_a", "box", 2.45, 1.35, (0.16, 0.16, 0.14), 0.0),
    ("crate_b", "box", -1.55, -2.15, (0.20, 0.14, 0.12), 0.5),
    ("pillar", "cylinder", -2.0, 1.75, (0.08, 0.30), 0.0),
)

#: Joint limits (rad), NAOqi names (Nao V5/V6).
LIMITS = {
    "HeadYaw": (-2.0857, 2.0857), "HeadPitch": (-0.6720, 0.5149),
    "LShoulderPitch": (-2.0857, 2.0857), "LShoulderRoll": (-0.3142, 1.3265),
    "LElbowYaw": (-2.0857, 2.0857), "LElbowRoll": (-1.5446, -0.0349),
    "LWristYaw": (-1.8238, 1.8238), "LHand": (0.0, 1.0),
    "RShoulderPitch": (-2.0857, 2.0857), "RShoulderRoll": (-1.3265, 0.3142),
    "RElbowYaw": (-2.0857, 2.0857), "RElbowRoll": (0.0349, 1.5446),
    "RWristYaw": (-1.8238, 1.8238), "RHand": (0.0, 1.0),
    "LHipYawPitch": (-1.1453, 0.7407), "LHipRoll": (-0.3794, 0.7905), "LHipPitch": (-1.5359, 0.4840),
    "LKneePitch": (-0.0923, 2.1125), "LAnklePitch": (-1.1894, 0.9226), "LAnkleRoll": (-0.3978, 0.7690),
    "RHipYawPitch": (-1.1453, 0.7407), "RHipRoll": (-0.7905, 0.3794), "RHipPitch": (-1.5359, 0.4840),
    "RKneePitch": (-0.1030, 2.1201), "RAnklePitch": (-1.1863, 0.9320), "RAnkleRoll": (-0.7690, 0.3979),
}

#: Max torques (N m, Webots model) per joint group.
TORQUE = {
    "HeadYaw": 2.15, "HeadPitch": 2.48, "ShoulderPitch": 3.37, "ShoulderRoll": 2.48,
    "ElbowYaw": 2.15, "ElbowRoll": 2.48, "WristYaw": 0.48, "Hand": 0.34,
    "HipYawPitch": 13.08, "HipRoll": 13.08, "AnkleRoll": 13.08,
    "HipPitch": 8.51, "KneePitch": 8.51, "AnklePitch": 8.51,
}

#: Actuated joints in actuator order (25 Nao motors; RHipYawPitch follows LHipYawPitch).
MOTORS = (
    "HeadYaw", "HeadPitch",
    "LShoulderPitch", "LShoulderRoll", "LElbowYaw", "LElbowRoll", "LWristYaw", "LHand",
    "RShoulderPitch", "RShoulderRoll", "RElbowYaw", "RElbowRoll", "RWristYaw", "RHand",
    "LHipYawPitch", "LHipRoll", "LHipPitch", "LKneePitch", "LAnklePitch", "LAnkleRoll",
    "RHipRoll", "RHipPitch", "RKneePitch", "RAnklePitch", "RAnkleRoll",
)


#: The legs' joint groups, and their servo stiffness (N m/rad) when the robot stands on them.
LEG_GROUPS = ("HipYawPitch", "HipRoll", "HipPitch", "KneePitch", "AnklePitch", "AnkleRoll")
LEGS_KP = 120.0


def _group(joint: str) -> str:
    return joint[1:] if joint[0] in "LR" and joint not in ("HeadYaw", "HeadPitch") else joint


def _kp(joint: str) -> float:
    group = _group(joint)
    if joint.startswith("Head"):
        return 8.0
    if group == "WristYaw":
        return 2.0
    if group == "Hand":
        return 0.5
    if group in ("ShoulderPitch", "ShoulderRoll", "ElbowYaw", "ElbowRoll"):
        return 10.0
    return 40.0


SHELL_RGBA = (0.93, 0.93, 0.92, 1.0)
JOINT_RGBA = (0.42, 0.43, 0.46, 1.0)


class _Classes:
    """The scene's default classes: robot geoms that collide (``shell``, ``joint``: the two
    colours of the Nao) or only show (``shell_visual``, ``joint_visual``), balls, obstacles."""

    def __init__(self, spec: mujoco.MjSpec) -> None:
        spec.default.geom.solref = [0.005, 1.0]
        touching, showing = {"contype": 2, "conaffinity": 0, "group": 1}, {"contype": 0, "conaffinity": 0, "group": 1}
        self.shell = mjcf.add_class(spec, "shell", geom={**touching, "rgba": SHELL_RGBA})
        self.joint = mjcf.add_class(spec, "joint", geom={**touching, "rgba": JOINT_RGBA})
        self.shell_visual = mjcf.add_class(spec, "shell_visual", geom={**showing, "rgba": SHELL_RGBA})
        self.joint_visual = mjcf.add_class(spec, "joint_visual", geom={**showing, "rgba": JOINT_RGBA})
        self.ball = mjcf.add_class(spec, "ball", geom={
            "type": _SPHERE, "size": [BALL_RADIUS, 0.0, 0.0], "mass": BALL_MASS, "condim": 6,
            "friction": [0.8, 0.005, 0.002], "solref": [0.01, 0.5], "contype": 1, "conaffinity": 3})
        self.obstacle = mjcf.add_class(spec, "obstacle", geom={"contype": 1, "conaffinity": 3})


def _hinge(body: mujoco.MjsBody, name: str, axis) -> None:
    """One of the Nao's 26 joints, with its limits."""
    body.add_joint(name=name, axis=list(axis), range=list(LIMITS[name]), damping=0.05, armature=0.005)


def _inertial(body: mujoco.MjsBody, mass: float, diagonal: float) -> None:
    """An explicit inertia at the body's origin (a body without geoms of its own)."""
    body.explicitinertial = True
    body.mass = mass
    body.ipos = [0.0, 0.0, 0.0]
    body.inertia = [diagonal] * 3


def _child(parent: mujoco.MjsBody, name: str, pos=(0.0, 0.0, 0.0)) -> mujoco.MjsBody:
    return parent.add_body(name=name, pos=list(pos), gravcomp=1.0)


def _camera(head: mujoco.MjsBody, name: str, pos, pitch_deg: float) -> None:
    """A head camera looking along the head's x, pitched down by ``pitch_deg``."""
    p = math.radians(pitch_deg)
    # xyaxes to 6 decimals, as the scene's MJCF always gave them (the model stays the same)
    head.add_camera(name=name, pos=list(pos), fovy=43.7,
                    xyaxes=[0, -1, 0, round(math.sin(p), 6), 0, round(math.cos(p), 6)])


def _head(torso: mujoco.MjsBody, cls: _Classes) -> None:
    neck = _child(torso, "Neck", (0, 0, 0.1265))
    _hinge(neck, "HeadYaw", (0, 0, 1))
    neck.add_geom(default=cls.joint_visual, type=_CYLINDER, size=[0.018, 0.012, 0], pos=[0, 0, -0.006], mass=0.078)
    head = _child(neck, "Head")
    _hinge(head, "HeadPitch", (0, 1, 0))
    head.add_geom(name="head", default=cls.shell_visual, type=_ELLIPSOID, size=[0.055, 0.064, 0.06], pos=[0, 0, 0.058],
                  mass=0.58)
    for side, y in (("l", 0.028), ("r", -0.028)):
        head.add_geom(name=f"eye_{side}", default=cls.joint_visual, type=_CYLINDER, size=[0.012, 0.003, 0],
                      pos=[0.05, y, 0.05], quat=[0.7071, 0, 0.7071, 0], rgba=[0.15, 0.15, 0.18, 1], mass=0.005)
    for side, y in (("l", 0.062), ("r", -0.062)):
        head.add_geom(name=f"ear_{side}", default=cls.joint_visual, type=_CYLINDER, size=[0.022, 0.006, 0],
                      pos=[0, y, 0.05], quat=[0.7071, 0.7071, 0, 0], mass=0.0075)
    _camera(head, "CameraTop", (0.05871, 0, 0.06364), 1.2)
    _camera(head, "CameraBottom", (0.05071, 0, 0.01774), 39.7)


def _arm(torso: mujoco.MjsBody, side: str, cls: _Classes) -> None:
    s = 1.0 if side == "L" else -1.0
    shoulder = _child(torso, side + "Shoulder", (0, 0.098 * s, 0.100))
    _hinge(shoulder, side + "ShoulderPitch", (0, 1, 0))
    shoulder.add_geom(default=cls.shell_visual, type=_SPHERE, size=[0.032, 0, 0], mass=0.093)
    bicep = _child(shoulder, side + "Bicep")
    _hinge(bicep, side + "ShoulderRoll", (0, 0, 1))
    mjcf.add_capsule(bicep, (0.01, 0, 0, 0.095, 0.015 * s, 0), 0.026, default=cls.shell_visual, mass=0.158)
    elbow = _child(bicep, side + "Elbow", (0.105, 0.015 * s, 0))
    _hinge(elbow, side + "ElbowYaw", (1, 0, 0))
    _inertial(elbow, 0.065, 2e-5)
    forearm = _child(elbow, side + "ForeArm")
    _hinge(forearm, side + "ElbowRoll", (0, 0, 1))
    forearm.add_geom(default=cls.joint_visual, type=_SPHERE, size=[0.024, 0, 0], mass=0.01)
    mjcf.add_capsule(forearm, (0.01, 0, 0, 0.056, 0, 0), 0.022, default=cls.shell_visual, mass=0.068)
    wrist = _child(forearm, side + "Wrist", (0.05595, 0, 0))
    _hinge(wrist, side + "WristYaw", (1, 0, 0))
    mjcf.add_capsule(wrist, (0.005, 0, 0, 0.045, 0, -0.009), 0.019, default=cls.joint_visual, mass=0.185)
    finger = _child(wrist, side + "Finger", (0.05, 0, -0.01))
    _hinge(finger, side + "Hand", (0, 0, 1))
    mjcf.add_capsule(finger, (0, 0, 0, 0.02, 0, -0.004), 0.008, default=cls.joint_visual, mass=0.01)


def _leg(torso: mujoco.MjsBody, side: str, cls: _Classes) -> None:
    s = 1.0 if side == "L" else -1.0
    pelvis = _child(torso, side + "Pelvis", (0, 0.05 * s, -0.085))
    _hinge(pelvis, side + "HipYawPitch", (0, 0.7071, -0.7071 * s))
    _inertial(pelvis, 0.0698, 3e-5)
    hip = _child(pelvis, side + "Hip")
    _hinge(hip, side + "HipRoll", (1, 0, 0))
    _inertial(hip, 0.1405, 5e-5)
    thigh = _child(hip, side + "Thigh")
    _hinge(thigh, side + "HipPitch", (0, 1, 0))
    thigh.add_geom(default=cls.joint, type=_SPHERE, size=[0.036, 0, 0], mass=0.02)
    mjcf.add_capsule(thigh, (0, 0, -0.01, 0, 0, -0.085), 0.034, default=cls.shell, mass=0.37)
    tibia = _child(thigh, side + "Tibia", (0, 0, -0.1))
    _hinge(tibia, side + "KneePitch", (0, 1, 0))
    tibia.add_geom(default=cls.joint, type=_SPHERE, size=[0.032, 0, 0], mass=0.02)
    mjcf.add_capsule(tibia, (0, 0, -0.012, 0, 0, -0.088), 0.03, default=cls.shell, mass=0.28)
    ankle = _child(tibia, side + "Ankle", (0, 0, -0.1029))
    _hinge(ankle, side + "AnklePitch", (0, 1, 0))
    _inertial(ankle, 0.1342, 4e-5)
    foot = _child(ankle, side + "Foot")
    _hinge(foot, side + "AnkleRoll", (1, 0, 0))
    foot.add_geom(default=cls.joint, type=_BOX, size=[0.03, 0.028, 0.012], pos=[0, 0, -0.012], mass=0.03)
    sole = [0.022, 0.006 * s, -0.03319]
    foot.add_geom(name=side + "Sole", default=cls.shell, type=_BOX, size=[0.0785, 0.044, 0.012], pos=sole, mass=0.142)
    foot.add_site(name=side + "SoleSite", type=_BOX, size=[0.08, 0.045, 0.014], pos=sole, rgba=[0, 0, 0, 0])


def _torso(spec: mujoco.MjSpec, cls: _Classes, gait: str) -> mujoco.MjsBody:
    if gait == "legs":
        torso = spec.worldbody.add_body(name="torso", pos=[0, 0, STAND_HEIGHT])  # the walking controller's stance too
        torso.add_freejoint(name="root")
    else:
        torso = spec.worldbody.add_body(name="torso", pos=[0, 0, STAND_HEIGHT], gravcomp=1.0)
        torso.add_joint(name="base_x", type=_SLIDE, axis=[1, 0, 0])
        torso.add_joint(name="base_y", type=_SLIDE, axis=[0, 1, 0])
        torso.add_joint(name="base_z", type=_SLIDE, axis=[0, 0, 1], range=[-0.12, 0.03])
        torso.add_joint(name="base_yaw", axis=[0, 0, 1], armature=0.01)
    torso.add_geom(name="chest", default=cls.shell, type=_BOX, size=[0.048, 0.068, 0.072], pos=[-0.005, 0, 0.038],
                   mass=0.85)
    torso.add_geom(name="chest_plate", default=cls.joint, type=_BOX, size=[0.006, 0.045, 0.04], pos=[0.044, 0, 0.05],
                   mass=0.01)
    torso.add_geom(name="pelvis", default=cls.joint, type=_BOX, size=[0.04, 0.062, 0.026], pos=[-0.005, 0, -0.055],
                   mass=0.19)
    torso.add_site(name="imu", pos=[-0.008, 0.006, 0.027], size=[0.005, 0.005, 0.005])
    torso.add_light(name="spot", mode=mujoco.mjtCamLight.mjCAMLIGHT_TRACKCOM, pos=[0.6, 0.9, 2.6],
                    dir=[-0.22, -0.33, -1], cutoff=35, exponent=2, castshadow=True, diffuse=[0.45] * 3,
                    specular=[0.05] * 3, attenuation=[1, 0, 0])
    _head(torso, cls)
    for side in "LR":
        _arm(torso, side, cls)
    for side in "LR":
        _leg(torso, side, cls)
    if gait == "legs":
        _on_legs(torso)
    return torso


def _on_legs(torso: mujoco.MjsBody) -> None:
    """The robot on its own feet: no gravity compensation, the soles on the floor (flat boxes,
    sliding and twisting friction of a carpet), the rest of the body off it."""
    for body in torso.find_all(mujoco.mjtObj.mjOBJ_BODY):
        body.gravcomp = 0.0
    for geom in torso.find_all(mujoco.mjtObj.mjOBJ_GEOM):
        if geom.name in ("LSole", "RSole"):
            geom.contype = 3      # the floor's conaffinity 1, the balls' and obstacles' 2
            geom.condim = 3
            geom.friction = [1.0, 0.005, 0.0001]
            geom.solref = [0.008, 1.0]


def _obstacles(spec: mujoco.MjSpec, cls: _Classes, obstacles: bool) -> None:
    world = spec.worldbody
    for name, kind, x, y, size, yaw in OBSTACLES if obstacles else ():
        if kind == "box":
            world.add_geom(name=name, default=cls.obstacle, type=_BOX, size=list(size), pos=[x, y, size[2]],
                           quat=as_written(math.cos(yaw / 2), 0, 0, math.sin(yaw / 2)), rgba=[0.55, 0.45, 0.36, 1])
        else:
            world.add_geom(name=name, default=cls.obstacle, type=_CYLINDER, size=[*size, 0], pos=[x, y, size[1]],
                           rgba=[0.52, 0.52, 0.56, 1])
    wall = ARENA_HALF + 0.05
    for name, pos, size in (("wall_n", (wall, 0, 0.15), (0.05, wall + 0.05, 0.15)),
                            ("wall_s", (-wall, 0, 0.15), (0.05, wall + 0.05, 0.15)),
                            ("wall_e", (0, wall, 0.15), (wall + 0.05, 0.05, 0.15)),
                            ("wall_w", (0, -wall, 0.15), (wall + 0.05, 0.05, 0.15))):
        world.add_geom(name=name, default=cls.obstacle, type=_BOX, size=as_written(*size), pos=as_written(*pos),
                       rgba=[0.78, 0.76, 0.72, 1])


def _balls(spec: mujoco.MjSpec, cls: _Classes, balls) -> None:
    """The balls of these colours, each parked at its colour's start (the backend places them)."""
    for i, color in enumerate(BALL_COLORS):
        if color in balls:
            start = as_written(1.0 + 0.2 * i, 1.2 + 0.2 * i, BALL_RADIUS)
            body = spec.worldbody.add_body(name=f"ball_{color}", pos=start)
            body.add_freejoint(name=f"ball_{color}")
            body.add_geom(name=f"ball_{color}", default=cls.ball, rgba=list(BALL_RGBA[color]))


def _actuators(spec: mujoco.MjSpec, gait: str) -> None:
    if gait == "planar":
        for name, joint, kv, force in (("walk_x", "base_x", 400, 60), ("walk_y", "base_y", 400, 60),
                                       ("walk_yaw", "base_yaw", 40, 25)):
            spec.add_actuator(name=name, trntype=_JOINT, target=joint,
                              forcerange=[-force, force]).set_to_velocity(kv=kv)
        spec.add_actuator(name="torso_z", trntype=_JOINT, target="base_z", ctrlrange=[-0.12, 0.03]).set_to_position(
            kp=4000, dampratio=1)
    for joint in MOTORS:
        torque = TORQUE[_group(joint)]
        kp = LEGS_KP if gait == "legs" and _group(joint) in LEG_GROUPS else _kp(joint)
        spec.add_actuator(name=joint, trntype=_JOINT, target=joint, ctrlrange=list(LIMITS[joint]),
                          forcerange=[-torque, torque]).set_to_position(kp=kp, dampratio=1)


def _sensors(spec: mujoco.MjSpec) -> None:
    """Odometry, IMU, foot bumpers and the head's angles (computed only with ``sensors=True``)."""
    sensor, obj = mujoco.mjtSensor, mujoco.mjtObj
    for name, kind, objtype, objname in (
            ("torso_pos", sensor.mjSENS_FRAMEPOS, obj.mjOBJ_BODY, "torso"),
            ("torso_quat", sensor.mjSENS_FRAMEQUAT, obj.mjOBJ_BODY, "torso"),
            ("gyro", sensor.mjSENS_GYRO, obj.mjOBJ_SITE, "imu"),
            ("accelerometer", sensor.mjSENS_ACCELEROMETER, obj.mjOBJ_SITE, "imu"),
            ("LFsr", sensor.mjSENS_TOUCH, obj.mjOBJ_SITE, "LSoleSite"),
            ("RFsr", sensor.mjSENS_TOUCH, obj.mjOBJ_SITE, "RSoleSite"),
            ("HeadYaw_pos", sensor.mjSENS_JOINTPOS, obj.mjOBJ_JOINT, "HeadYaw"),
            ("HeadPitch_pos", sensor.mjSENS_JOINTPOS, obj.mjOBJ_JOINT, "HeadPitch")):
        spec.add_sensor(name=name, type=kind, objtype=objtype, objname=objname)


def build(balls=BALL_COLORS, *, timestep: float = 0.002, obstacles: bool = True,
          sensors: bool = False, gait: str = "legs") -> mujoco.MjSpec:
    """The scene with the balls of these colours (of :data:`BALL_COLORS`), the crates and the
    pillar or not, this physics step, the MJCF sensors computed each step or not, and the
    robot on its legs (``gait="legs"``: a free root joint) or on the planar base."""
    if gait not in GAITS:
        raise ValueError(f"gait must be one of {', '.join(GAITS)}, not {gait!r}")
    spec = mjcf.new_scene("playful_nao", timestep=timestep, center=(0, 0, 0.3), extent=2.0)
    if not sensors:  # in the model all the same, for their names; computed only on request
        spec.option.disableflags |= mujoco.mjtDisableBit.mjDSBL_SENSOR
    mjcf.set_view(spec, azimuth=150, elevation=-25, znear=0.01, zfar=50, headlight=(0.35, 0.45, 0.05))
    cls = _Classes(spec)
    spec.worldbody.add_light(name="sun", type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL, pos=[0, 0, 4],
                             dir=[0.2, 0.3, -1], castshadow=False, diffuse=[0.35] * 3, ambient=[0.1] * 3,
                             specular=[0.05] * 3)
    mjcf.add_floor(spec, half_size=4.0, texrepeat=8, rgb=((0.56, 0.56, 0.54), (0.46, 0.46, 0.45)),
                   contype=1, conaffinity=1)
    mjcf.add_sky(spec)
    spec.worldbody.add_camera(name="overview", pos=[-2.6, -2.6, 2.4], xyaxes=[0.7071, -0.7071, 0, 0.42, 0.42, 0.8])
    _obstacles(spec, cls, obstacles)
    _torso(spec, cls, gait)
    _balls(spec, cls, balls)
    coupling = spec.add_equality(name="hip_yaw_pitch", type=mujoco.mjtEq.mjEQ_JOINT, name1="RHipYawPitch",
                                 name2="LHipYawPitch")
    coupling.data[:5] = [0, 1, 0, 0, 0]  # RHipYawPitch = LHipYawPitch
    _actuators(spec, gait)
    _sensors(spec)
    return spec


def xml(balls=BALL_COLORS, **options) -> str:
    """The MJCF text of :func:`build`'s scene (``options``: build's)."""
    return mjcf.to_xml(build(balls, **options))

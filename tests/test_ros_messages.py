"""ROS 2 messages as schemes and back (playful.ros.messages), checked with rosbags' own encoder."""

from __future__ import annotations

import pytest

from ros_peer import TYPES, cdr, message

from playful.api import Scheme
from playful.ros.messages import MessageError, Types


@pytest.fixture(scope="module")
def types():
    return Types("jazzy")


def test_a_received_message_is_a_scheme_with_the_msg_field_names(types):
    payload = bytes(TYPES.serialize_cdr(message("geometry_msgs/msg/PointStamped", {
        "header": {"stamp": {"sec": 3, "nanosec": 5}, "frame_id": "ball"},
        "point": {"x": 1.5, "y": -2.0, "z": 0.25}}), "geometry_msgs/msg/PointStamped"))
    goal = types.decode(payload, "geometry_msgs/msg/PointStamped")
    assert isinstance(goal, Scheme) and isinstance(goal.point, Scheme)
    assert goal.header.frame_id == "ball" and goal["point"]["x"] == 1.5 and goal.header.stamp.sec == 3
    assert goal == {"header": {"stamp": {"sec": 3, "nanosec": 5}, "frame_id": "ball"},
                    "point": {"x": 1.5, "y": -2.0, "z": 0.25}}
    with pytest.raises(AttributeError):
        goal.point.x = 2.0


def test_arrays_read_as_lists_and_byte_arrays_as_bytes(types):
    import numpy

    state = types.decode(bytes(TYPES.serialize_cdr(message("sensor_msgs/msg/JointState", {
        "header": {"stamp": {"sec": 0, "nanosec": 0}, "frame_id": ""}, "name": ["a", "b"],
        "position": numpy.array([1.0, 2.0]), "velocity": numpy.array([], dtype=float),
        "effort": numpy.array([], dtype=float)}), "sensor_msgs/msg/JointState")), "sensor_msgs/msg/JointState")
    assert state.name == ["a", "b"] and state.position == [1.0, 2.0] and state.velocity == []
    image = types.decode(types.encode({"height": 1, "width": 2, "encoding": "rgb8", "step": 6,
                                       "data": bytes(range(6))}, "sensor_msgs/msg/Image"), "sensor_msgs/msg/Image")
    assert image.data == bytes(range(6)) and image.encoding == "rgb8"


def test_what_playful_encodes_rosbags_decodes_with_defaults_for_missing_fields(types):
    payload = types.encode({"linear": {"x": 0.5}, "angular": {"z": -1}}, "geometry_msgs/msg/Twist")
    assert payload[:4] == b"\x00\x01\x00\x00"
    twist = TYPES.deserialize_cdr(payload, "geometry_msgs/msg/Twist")
    assert (twist.linear.x, twist.linear.y, twist.linear.z) == (0.5, 0.0, 0.0)
    assert (twist.angular.x, twist.angular.y, twist.angular.z) == (0.0, 0.0, -1.0)
    assert types.encode({"data": "hello"}, "std_msgs/msg/String") == cdr("std_msgs/msg/String", data="hello")
    assert types.default("std_msgs/msg/Header") == {"stamp": {"sec": 0, "nanosec": 0}, "frame_id": ""}


@pytest.mark.parametrize("fields, problem", [
    ({"linear": {"x": "fast"}}, "field linear.x: a number (float64), not str"),
    ({"linear": {"w": 1.0}}, "has no field 'w'"),
    ({"speed": 1.0}, "has no field 'speed'"),
    ({"linear": 3}, "field linear"),
])
def test_a_scheme_that_is_not_a_message_names_its_field(types, fields, problem):
    with pytest.raises(MessageError, match=problem.replace("(", r"\(").replace(")", r"\)")):
        types.encode(fields, "geometry_msgs/msg/Twist")


def test_integers_are_range_checked(types):
    with pytest.raises(MessageError, match="does not fit a uint32"):
        types.encode({"height": -1}, "sensor_msgs/msg/Image")
    with pytest.raises(MessageError, match="an integer"):
        types.encode({"height": 1.5}, "sensor_msgs/msg/Image")


@pytest.mark.parametrize("payload", [b"", b"\x00\x01\x00\x00", b"junk", cdr("std_msgs/msg/String", data="hi")[:7]])
def test_invalid_cdr_is_refused(types, payload):
    with pytest.raises(MessageError):
        types.decode(payload, "std_msgs/msg/String")


def test_custom_msg_and_srv_folders(tmp_path):
    (tmp_path / "my_robot" / "msg").mkdir(parents=True)
    (tmp_path / "my_robot" / "msg" / "Target.msg").write_text("string name\ngeometry_msgs/Point where\nuint8 seen\n")
    (tmp_path / "my_robot" / "srv").mkdir(parents=True)
    (tmp_path / "my_robot" / "srv" / "Look.srv").write_text("string at\n---\nbool ok\n")
    types = Types("jazzy", [tmp_path])
    target = types.decode(types.encode({"name": "ball", "where": {"x": 1.0}}, "my_robot/msg/Target"), "my_robot/msg/Target")
    assert target == {"name": "ball", "where": {"x": 1.0, "y": 0.0, "z": 0.0}, "seen": 0}
    assert types.type_hash("my_robot/msg/Target").startswith("RIHS01_")
    assert types.service("my_robot/srv/Look").request == "my_robot/srv/Look_Request"
    with pytest.raises(MessageError, match="unknown ROS type 'my_robot/msg/Other'"):
        types.check("my_robot/msg/Other")


def test_missing_fields_take_the_defaults_the_msg_writes(tmp_path, types):
    pose = TYPES.deserialize_cdr(types.encode({"position": {"x": 2.0}}, "geometry_msgs/msg/Pose"), "geometry_msgs/msg/Pose")
    assert (pose.orientation.x, pose.orientation.y, pose.orientation.z, pose.orientation.w) == (0.0, 0.0, 0.0, 1.0)
    assert types.default("sensor_msgs/msg/NavSatStatus").status == -2   # STATUS_UNKNOWN since Jazzy
    assert Types("humble").default("sensor_msgs/msg/NavSatStatus").status == 0
    (tmp_path / "my_robot" / "msg").mkdir(parents=True)
    (tmp_path / "my_robot" / "msg" / "Limits.msg").write_text(
        "int32 MAX=9  # a constant, not a field\nfloat64 speed 0.5\nbool on true\nstring label \"a # b\"  # doc\n"
        "int32[] ids [1, 2]\nuint8 plain\nstring<=5[] names [\"a\", \"b\"]\nstring[2] pair [\"x\", \"y\"]\n"
        "string<=5[<=3] few [\"p\"]\nbool[] flags [true, false]\nstring<=5 short \"hi\"\n")
    (tmp_path / "my_robot" / "srv").mkdir(parents=True)
    (tmp_path / "my_robot" / "srv" / "Go.srv").write_text("float64 speed 1.5\n---\nbool ok\n")
    custom = Types("jazzy", [tmp_path])
    limits = custom.default("my_robot/msg/Limits")
    assert {name: list(value) if hasattr(value, "tolist") else value for name, value in limits.items()} == {
        "speed": 0.5, "on": True, "label": "a # b", "ids": [1, 2], "plain": 0, "names": ["a", "b"],
        "pair": ["x", "y"], "few": ["p"], "flags": [True, False], "short": "hi"}
    encoded = custom.encode({}, "my_robot/msg/Limits")  # a push without the string arrays is a message
    assert custom.decode(encoded, "my_robot/msg/Limits")["names"] == ["a", "b"]
    assert custom.default("my_robot/srv/Go_Request") == {"speed": 1.5}


def test_the_distribution_is_chosen():
    assert Types("humble").distro == "humble"
    with pytest.raises(MessageError, match="unknown ROS 2 distribution 'noetic'"):
        Types("noetic")

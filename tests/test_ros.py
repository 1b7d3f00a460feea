"""`playful run --ros` against a ROS 2 peer written from rmw_zenoh's documented format
(tests/ros_peer.py: zenoh, struct, xxhash and rosbags, none of playful.ros). Real zenoh sessions
on 127.0.0.1 with multicast scouting off; every wait polls with a deadline."""

from __future__ import annotations

import sys
import threading
import time
from pathlib import Path

import pytest
from click.testing import CliRunner

import ros_peer as P
from helpers import free_endpoint
from test_remote_memory import Run, has, poll, runs  # noqa: F401 - runs is the fixture

pytestmark = pytest.mark.slow

HERE = Path(__file__).parent / "data" / "ros"
ANSWER = HERE / "answer.play"
GOAL_OPTIONS = ("--ros-subscribe", "/goal:geometry_msgs/msg/PointStamped:goal:header.frame_id",
                "--ros-publish", "cmd:/cmd_vel:geometry_msgs/msg/Twist",
                "--ros-publish", "bad:/bad:std_msgs/msg/String")
PEER_TOKEN = "@ros2_lv/0/{zid}/0/1/MP/%/%/peer/{topic}/{dds}/{hash}/::,10:,:,:,,"


class Publisher:
    """A peer publisher: its token, its GID, its sequence numbers."""

    def __init__(self, session, topic: str, ros_type: str) -> None:
        self.token = PEER_TOKEN.format(zid=session.zid(), topic=topic.replace("/", "%"), dds=P.dds(ros_type),
                                       hash=P.type_hash(ros_type))
        self.gid = P.gid_of(self.token)
        self.liveliness = session.liveliness().declare_token(self.token)
        self.pub = session.declare_publisher(P.key(topic, ros_type))
        self.ros_type = ros_type
        self.sequence = 0

    def send(self, fields: dict) -> None:
        self.sequence += 1
        payload = bytes(P.TYPES.serialize_cdr(P.message(self.ros_type, fields), self.ros_type))
        self.pub.put(payload, attachment=P.attachment(self.sequence, self.gid))


def goal(frame: str, x: float, y: float) -> dict:
    return {"header": {"stamp": {"sec": 1, "nanosec": 2}, "frame_id": frame}, "point": {"x": x, "y": y, "z": 0.0}}


@pytest.fixture
def peer():
    here = free_endpoint()
    session = P.open_peer(here)
    yield here, session
    session.close()


def ros_run(tmp_path, here, *args):
    return Run(tmp_path, ANSWER, "--zenoh-connect", here, *args, options=("--ros",))


def subscribed(tokens: list[str]) -> bool:
    """The node's two subscriptions are declared (it declares its entities one by one)."""
    return all(any(f"/MS/%/%/probe/%{name}/" in x for x in tokens) for name in ("goal", "chatter"))


def test_the_node_joins_with_its_tokens(tmp_path, peer, runs):
    here, session = peer
    runs.append(engine := ros_run(tmp_path, here, *GOAL_OPTIONS))
    # the node declares its publishers and subscriptions one by one: wait for the last of them
    seen = P.wait_tokens(session, lambda t: sum("/MP/" in x for x in t) >= 3 and subscribed(t),
                         "the node's publishers and subscriptions")
    node = [t for t in seen if "/NN/" in t]
    assert len(node) == 1 and node[0].endswith("/NN/%/%/probe")   # [tool.playful.ros] node = "probe"
    zid = node[0].split("/")[2]
    string, point = P.type_hash("std_msgs/msg/String"), P.type_hash("geometry_msgs/msg/PointStamped")
    assert any(t.startswith(f"@ros2_lv/0/{zid}/0/") and
               t.endswith(f"/MS/%/%/probe/%chatter/std_msgs::msg::dds_::String_/{string}/::,10:,:,:,,") for t in seen)
    assert any(t.endswith(f"/MS/%/%/probe/%goal/geometry_msgs::msg::dds_::PointStamped_/{point}/::,10:,:,:,,")
               for t in seen)
    assert any(f"/MP/%/%/probe/%cmd_vel/geometry_msgs::msg::dds_::Twist_/{P.type_hash('geometry_msgs/msg/Twist')}/"
               in t for t in seen)
    ids = [t.split("/")[4] for t in seen if t.split("/")[2] == zid and "/NN/" not in t]
    assert len(set(ids)) == len(ids)   # one entity id each
    assert engine.stop() == 0
    P.wait_tokens(session, lambda t: not any(zid in x for x in t), "the node's tokens gone")


def test_a_topic_spawns_targeted_branches_and_what_they_push_is_published(tmp_path, peer, runs):
    here, session = peer
    cmd_vel = P.Topic(session, P.key("/cmd_vel", "geometry_msgs/msg/Twist"))
    bad = P.Topic(session, P.key("/bad", "std_msgs/msg/String"))
    replies = P.Topic(session, P.key("/replies", "std_msgs/msg/String"))
    runs.append(engine := ros_run(tmp_path, here, *GOAL_OPTIONS))
    seen = P.wait_tokens(session, lambda t: subscribed(t) and any("/MP/%/%/probe/%cmd_vel/" in x for x in t),
                         "the node's subscriptions and its cmd_vel publisher")
    goals = Publisher(session, "/goal", "geometry_msgs/msg/PointStamped")
    goals.send(goal("red", 0.5, -0.25))
    goals.send(goal("blue", 1.5, 0.75))
    engine.wait(has("start", path="chase[goal:red]"), "chase of red")
    engine.wait(has("start", path="chase[goal:blue]"), "chase of blue")
    chatter = Publisher(session, "/chatter", "std_msgs/msg/String")
    chatter.send({"data": "hello"})
    engine.wait(has("start", path="answer[said:%2Fchatter]"), "answer of /chatter")  # the id is the topic

    twists = cmd_vel.wait(2)
    token = next(t for t in seen if "/MP/%/%/probe/%cmd_vel/" in t)
    decoded = [P.TYPES.deserialize_cdr(payload, "geometry_msgs/msg/Twist") for payload, _ in twists]
    assert [(t.linear.x, t.angular.z) for t in decoded] == [(0.5, -0.25), (1.5, 0.75)]
    assert all((t.linear.y, t.linear.z, t.angular.x, t.angular.y) == (0, 0, 0, 0) for t in decoded)  # defaults
    before = time.time_ns()
    for n, (payload, attachment) in enumerate(twists, start=1):
        assert payload[:4] == b"\x00\x01\x00\x00" and len(attachment) == 33
        sequence, stamp, length, gid = P.read_attachment(attachment)
        assert (sequence, length, gid) == (n, 16, P.gid_of(token))
        assert before - 60e9 < stamp <= before
    reply, attachment = replies.wait(1)[0]
    assert P.TYPES.deserialize_cdr(reply, "std_msgs/msg/String").data == "/chatter:hello"
    assert P.read_attachment(attachment)[0] == 1   # its own publisher's sequence
    # a push with a field of the wrong type: one warning per key, nothing published
    err = engine.wait_stderr("warning: memory key bad:blue is not published on /bad")
    assert err.count("is not published on /bad") == 2 and "field data: a string" in err
    assert bad.samples == []
    assert engine.stop() == 0
    assert "ROS 2 (node /probe, domain 0): 3 messages received, 3 published" in engine.stderr()


def test_malformed_input_is_dropped_with_one_warning_per_topic(tmp_path, peer, runs):
    here, session = peer
    runs.append(engine := ros_run(tmp_path, here, *GOAL_OPTIONS))
    P.wait_tokens(session, subscribed, "the goal and chatter subscriptions")
    Publisher(session, "/goal", "geometry_msgs/msg/PointStamped").send(goal("first", 1.0, 0.0))
    engine.wait(has("start", path="chase[goal:first]"), "chase of first")
    gid = P.gid_of("a publisher of the peer")
    chatter, goals = P.key("/chatter", "std_msgs/msg/String"), P.key("/goal", "geometry_msgs/msg/PointStamped")
    good = P.cdr("std_msgs/msg/String", data="fine")
    session.put(chatter, b"\x00\x01\x00\x00\x05\x00", attachment=P.attachment(1, gid))   # not CDR of a String
    session.put(chatter, good)                                                   # no attachment
    session.put(chatter, good, attachment=P.attachment(3, gid)[:20])             # a short one
    session.put(goals, b"garbage", attachment=P.attachment(2, gid))              # no CDR header
    err = engine.wait_stderr("dropped malformed ROS input on /goal")
    assert err.count("dropped malformed ROS input on /chatter") == 1
    assert err.count("dropped malformed ROS input on /goal") == 1
    Publisher(session, "/goal", "geometry_msgs/msg/PointStamped").send(goal("green", 1.0, 0.0))  # it goes on
    engine.wait(has("start", path="chase[goal:green]"), "chase of green")
    assert engine.stop() == 0
    assert "4 malformed inputs dropped" in engine.stderr()


def test_ros_list_reads_the_nodes_topics_and_types(tmp_path, peer, runs):
    here, session = peer
    runs.append(ros_run(tmp_path, here, *GOAL_OPTIONS))
    P.wait_tokens(session, lambda t: any("/MP/%/%/probe/%cmd_vel/" in x for x in t), "the node's tokens")
    # a newer distribution's token with an extra part, read leniently
    extra = session.liveliness().declare_token(
        PEER_TOKEN.format(zid=session.zid(), topic="%chatter", dds=P.dds("std_msgs/msg/String"),
                          hash=P.type_hash("std_msgs/msg/String")) + "/future")
    from playful.cli.playful import main

    result = CliRunner().invoke(main, ["ros", "list", "--connect", here])
    assert result.exit_code == 0, result.output
    lines = result.output.splitlines()
    assert lines[:3] == ["nodes:", "/peer", "/probe"]
    assert "/cmd_vel [geometry_msgs/msg/Twist]" in lines
    assert "/chatter [std_msgs/msg/String]" in lines
    assert "/goal [geometry_msgs/msg/PointStamped]" in lines
    as_json = CliRunner().invoke(main, ["ros", "list", "--connect", here, "--json"])
    assert {"name": "/replies", "types": ["std_msgs/msg/String"]} in __import__("json").loads(as_json.output)["topics"]
    extra.undeclare()


def test_a_message_is_applied_at_the_next_tick_of_a_lock_step_run(tmp_path, peer, monkeypatch, capsys):
    """In-process and lock-step: the engine does not tick until the test steps it."""
    from playful.assembly import Run as Assembled, prepare
    from playful.engine import RunOptions
    from playful.remote.session import open_session
    from playful.ros.bridge import RosLink
    from playful.ros.settings import resolve

    here, session = peer
    settings = resolve(HERE, {"subscribe": ("/goal:geometry_msgs/msg/PointStamped:goal:header.frame_id",),
                              "publish": ("cmd:/cmd_vel:geometry_msgs/msg/Twist",)}, (here,))
    link = RosLink(settings, open_session(connect=[here]), owns_session=True)
    cmd_vel = P.Topic(session, P.key("/cmd_vel", "geometry_msgs/msg/Twist"))
    options = RunOptions(fast=True, keep_trace=True, memory=link.memory_factory(None))
    run = Assembled(prepare(ANSWER), options)
    engine = run.engine
    try:
        P.wait_tokens(session, lambda t: any("/MS/%/%/probe/%goal/" in x for x in t), "the goal subscription")
        for k in range(3):
            engine.step(k)
        goals = Publisher(session, "/goal", "geometry_msgs/msg/PointStamped")
        goals.send(goal("red", 0.5, 0.0))
        poll(lambda: engine.memory.keys("goal"), "the goal in memory")
        assert not [e for e in engine.trace.events if e["ev"] == "spawn"]
        engine.step(3)
        spawned = [e for e in engine.trace.events if e["ev"] == "start" and e["path"] == "chase[goal:red]"]
        assert [e["t"] for e in spawned] == [3 / 50]
        assert engine.memory.pull(engine.memory.keys("goal")[0]).point.x == 0.5
        payload, attachment = cmd_vel.wait(1)[0]
        assert P.TYPES.deserialize_cdr(payload, "geometry_msgs/msg/Twist").linear.x == 0.5
        # an oversized message is dropped before it is decoded (the limit lowered for the test)
        monkeypatch.setattr("playful.ros.node.MAX_MESSAGE_BYTES", 1000)
        big = goal("big", 1.0, 0.0)
        big["header"]["frame_id"] = "x" * 2000
        goals.send(big)
        poll(lambda: link.node.stats.dropped == 1, "the oversized message dropped")
        assert "dropped malformed ROS input on /goal: oversized" in capsys.readouterr().err
        assert len(engine.memory.keys("goal")) == 1
    finally:
        run.finish()
        link.close()


def test_publish_and_call_from_python_in_any_thread(tmp_path, peer):
    from playful import ros
    from playful.remote.session import open_session
    from playful.ros.bridge import RosLink
    from playful.ros.settings import resolve
    from playful.engine.memory import Memory

    here, session = peer
    with pytest.raises(ros.RosError, match="needs a run with --ros"):
        ros.publish("/x", "std_msgs/msg/String", {})
    service = "example_interfaces/srv/AddTwoInts"
    hash_ = "RIHS01_e118de6bf5eeb66a2491b5bda11202e7b68f198d6f67922cf30364858239c81a"
    requests = []

    def answer(query):
        request = P.TYPES.deserialize_cdr(query.payload.to_bytes(), "std_msgs/msg/Int64MultiArray") \
            if False else query.payload.to_bytes()
        a, b = int.from_bytes(request[4:12], "little", signed=True), int.from_bytes(request[12:20], "little", signed=True)
        attached = query.attachment.to_bytes()
        requests.append((a, b, P.read_attachment(attached)))
        query.reply(query.key_expr, b"\x00\x01\x00\x00" + (a + b).to_bytes(8, "little", signed=True),
                    attachment=attached)

    server = session.declare_queryable(f"0/add_two_ints/example_interfaces::srv::dds_::AddTwoInts_/{hash_}",
                                       answer, complete=True)
    said = P.Topic(session, P.key("/said", "std_msgs/msg/String"))
    link = RosLink(resolve(HERE, {}, (here,)), open_session(connect=[here]), owns_session=True)
    link.attach(Memory(lambda: 0.0))
    try:
        results = []
        thread = threading.Thread(target=lambda: results.append(
            (ros.publish("/said", "std_msgs/msg/String", {"data": "from a thread"}),
             ros.call("/add_two_ints", service, {"a": 2, "b": 40}, timeout=10.0).sum)))
        thread.start()
        thread.join(30)
        assert results == [(1, 42)]
        assert ros.call("add_two_ints", service, {"a": -5, "b": 1}, timeout=10.0) == {"sum": -4}
        assert [(a, b, seq, length) for a, b, (seq, _, length, _) in requests] == [(2, 40, 1, 16), (-5, 1, 2, 16)]
        payload, _ = said.wait(1)[0]
        assert P.TYPES.deserialize_cdr(payload, "std_msgs/msg/String").data == "from a thread"
        seen = P.tokens(session)
        assert any("/SC/%/%/probe/%add_two_ints/example_interfaces::srv::dds_::AddTwoInts_/" in t for t in seen)
        with pytest.raises(ros.RosError, match="no field 'c'"):
            ros.publish("/said", "std_msgs/msg/String", {"c": 1})
        with pytest.raises(ros.RosError, match="no response within"):
            ros.call("/nobody", service, {"a": 1, "b": 1}, timeout=0.5)
    finally:
        link.close()
        server.undeclare()


def test_subscriptions_are_declared_with_the_link_and_what_comes_before_the_memory_waits_for_it(peer):
    from playful.api import Key
    from playful.engine.memory import Memory
    from playful.remote.session import open_session
    from playful.ros.bridge import RosLink
    from playful.ros.settings import resolve

    here, session = peer
    settings = resolve(HERE, {"subscribe": ("/goal:geometry_msgs/msg/PointStamped:goal:header.frame_id",)}, (here,))
    link = RosLink(settings, open_session(connect=[here]), owns_session=True)
    try:
        P.wait_tokens(session, lambda t: any("/MS/%/%/probe/%goal/" in x for x in t), "the goal subscription")
        goals = Publisher(session, "/goal", "geometry_msgs/msg/PointStamped")
        for frame, x in (("red", 0.5), ("blue", 1.0), ("red", 0.7)):
            goals.send(goal(frame, x, 0.0))
        poll(lambda: link.node.stats.received == 3, "the three goals received")
        memory = Memory(lambda: 0.0)
        link.attach(memory)
        assert memory.keys("goal") == [Key("goal", "red"), Key("goal", "blue")]  # the latest of each key
        assert memory.pull(Key("goal", "red")).point.x == 0.7
        goals.send(goal("green", 2.0, 0.0))
        poll(lambda: len(memory.keys("goal")) == 3, "the goal received once the memory is joined")
    finally:
        link.close()


def test_a_transient_local_subscription_needs_no_timestamps_its_publication_does(tmp_path, peer):
    from playful.remote.session import open_session
    from playful.ros.bridge import RosLink
    from playful.ros.node import RosError
    from playful.ros.settings import resolve

    here, _ = peer
    (tmp_path / "zenoh.json5").write_text("{ timestamping: { enabled: false } }")
    subscribing, publishing = tmp_path / "subscribing", tmp_path / "publishing"
    for folder, entry in ((subscribing, 'subscribe = [{ topic = "/pose", type = "geometry_msgs/msg/PoseStamped", '
                                        'scheme = "pose", durability = "transient_local" }]'),
                          (publishing, 'publish = [{ scheme = "status", topic = "/status", type = "std_msgs/msg/String", '
                                       'durability = "transient_local" }]')):
        folder.mkdir()
        (folder / "pyproject.toml").write_text(f"[tool.playful.ros]\n{entry}\n")
    session = open_session(connect=[here], config_file=tmp_path / "zenoh.json5")
    try:
        RosLink(resolve(subscribing, {}, (here,)), session, owns_session=False).close()
        with pytest.raises(RosError) as refused:
            RosLink(resolve(publishing, {}, (here,)), session, owns_session=False)
        message = str(refused.value)
        assert message.startswith("/status: a transient_local topic needs a zenoh session that timestamps"), message
        assert "/root/.cargo" not in message and ".rs:" not in message, message
    finally:
        session.close()


def test_bad_ros_options_are_usage_errors(tmp_path):
    from playful.cli.playful import main

    runner = CliRunner()
    for args, text in ((["--ros", "--ros-subscribe", "/a:std_msgs/msg/String"], "is not TOPIC:TYPE:SCHEME"),
                       (["--ros-node", "x"], "the --ros-* options need --ros"),
                       (["--ros", "--ros-domain", "x"], "is not a ROS domain"),
                       (["--ros", "--ros-publish", "s:/t:NotAType"], "is not a ROS type name")):
        result = runner.invoke(main, ["run", str(ANSWER), "--fast", "--duration", "1", *args])
        assert result.exit_code == 2, (args, result.output)
        assert text in result.output, (args, result.output)


def test_ros_without_its_extra_says_what_to_install(monkeypatch):
    from playful.cli.playful import main

    monkeypatch.setitem(sys.modules, "rosbags", None)
    result = CliRunner().invoke(main, ["run", str(ANSWER), "--ros", "--fast", "--duration", "1"])
    assert result.exit_code == 1
    assert "--ros needs the 'ros' extra: pip install 'playful-toolchain[ros]'" in result.output


def test_the_example_follows_the_target_of_a_stand_in_robot(tmp_path):
    import subprocess

    here = free_endpoint()
    root = Path(__file__).parent.parent / "examples" / "ros2"
    robot = subprocess.Popen([sys.executable, str(root / "robot.py"), "--listen", here, "--seconds", "20"],
                             stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        run = subprocess.run([sys.executable, "-m", "playful.cli.playful", "run", str(root / "follow.play"), "--ros",
                              "--zenoh-connect", here, "--duration", "19"], capture_output=True, text=True, timeout=120)
        assert run.returncode == 0, run.stderr
        out, _ = robot.communicate(timeout=60)
    finally:
        robot.kill()
    assert robot.returncode == 0, out
    assert "m from the target" in out and "0 malformed inputs dropped" in run.stderr

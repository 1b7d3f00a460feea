"""`playful run --ros` seen by an independent ROS 2 peer, as an outside test author would write it:
the peer knows only rmw_zenoh's documented format (key expressions, liveliness tokens, QoS text,
the 33-byte attachment, GIDs), and uses zenoh, rosbags, struct and xxhash — never playful.ros
and not tests/ros_peer.py. Unlike tests/test_ros.py it is a plain zenoh *peer* (not a router)
listening on an endpoint it hands to `--zenoh-connect`, reads tokens with a liveliness
subscriber, and drives a namespaced node in another domain (ROS_DOMAIN_ID), nested messages,
a service the node calls from a leaf, TRANSIENT_LOCAL both ways and real oversized input.
Every wait polls with a deadline."""

from __future__ import annotations

import json
import os
import struct
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest
import xxhash
import zenoh
from rosbags.typesys import Stores, get_typestore

from helpers import free_endpoint, kill_process, stop_process

pytestmark = pytest.mark.slow

TYPES = get_typestore(Stores.ROS2_JAZZY)
DEFAULT_QOS = "::,10:,:,:,,"          # reliable, volatile, keep last 10 (rmw_zenoh's compact form)
TRANSIENT_QOS = ":1:,10:,:,:,,"       # the same, transient local
ADD_TWO_INTS = "example_interfaces/srv/AddTwoInts"
ADD_TWO_INTS_HASH = "RIHS01_e118de6bf5eeb66a2491b5bda11202e7b68f198d6f67922cf30364858239c81a"  # rmw_zenoh's design document

VOCAB = '''
from playful import Key, Leaf, ros


class Track(Leaf):
    """Targeted on a `pose` (a geometry_msgs/msg/PoseStamped): pushes `cmd` (linear.x and
    angular.z only) and `mark` (a PoseStamped with only its frame and position.x)."""

    target: Key

    def start(self):
        pose = self.memory.pull(self.target)
        self.memory.push("cmd", {"linear": {"x": pose.pose.position.x}, "angular": {"z": pose["pose"]["orientation"]["z"]}},
                         id=self.target.id)
        self.memory.push("mark", {"header": {"frame_id": pose.header.frame_id + "!"},
                                  "pose": {"position": {"x": pose.pose.position.x * 2}}}, id=self.target.id)


class Ask(Leaf):
    """Targeted on a `question` (a std_msgs/msg/Int64): calls add_two_ints(a=data, b=100) once, from
    its worker thread, and publishes the sum on `sums` (relative to the node's namespace)."""

    target: Key
    threaded = True
    asked = False

    def tick(self):
        if self.asked:
            return
        self.asked = True
        question = self.memory.pull(self.target)
        answer = ros.call("add_two_ints", "example_interfaces/srv/AddTwoInts", {"a": question.data, "b": 100},
                          timeout=20.0)
        ros.publish("sums", "std_msgs/msg/Int64", {"data": answer.sum})


class Announce(Leaf):
    """Pushes one `status` when it starts."""

    def start(self):
        self.memory.push("status", {"data": "ready"}, id="node")
'''

PLAY = """# (the schemes are pushed by ROS topics, which the checker cannot see: noqa PF501)
import "vocab.py"

targeting pose: track  # noqa: PF501
targeting question: ask  # noqa: PF501
announce
"""


# ---------------------------------------------------------------------- the documented format


def dds(ros_type: str) -> str:
    package, kind, name = ros_type.split("/")
    return f"{package}::{kind}::dds_::{name}_"


def type_hash(ros_type: str) -> str:
    return ADD_TWO_INTS_HASH if ros_type == ADD_TWO_INTS else TYPES.hash_rihs01(ros_type)


def data_key(domain: int, topic: str, ros_type: str) -> str:
    return f"{domain}/{topic.strip('/')}/{dds(ros_type)}/{type_hash(ros_type)}"


def mangle(name: str) -> str:
    return name.replace("/", "%") if name else "%"


def gid_of(token: str) -> bytes:
    digest = xxhash.xxh3_128_intdigest(token.encode())
    return struct.pack("<QQ", digest & (2**64 - 1), digest >> 64)


def attachment(sequence: int, gid: bytes, stamp: int | None = None, gid_length: int = 16) -> bytes:
    return struct.pack("<qqB", sequence, time.time_ns() if stamp is None else stamp, gid_length) + gid


def read_attachment(data: bytes) -> tuple[int, int, int, bytes]:
    sequence, stamp, length = struct.unpack("<qqB", data[:17])
    return sequence, stamp, length, data[17:]


def build(ros_type: str, fields: dict):
    """A rosbags message of ``ros_type`` from nested dicts (every field given)."""
    values = {}
    for name, (kind, rest) in TYPES.fielddefs[ros_type][1]:
        values[name] = build(rest, fields[name]) if kind.name == "NAME" else fields[name]
    return TYPES.types[ros_type](**values)


def cdr(ros_type: str, fields: dict) -> bytes:
    return bytes(TYPES.serialize_cdr(build(ros_type, fields), ros_type))


def pose(frame: str, x: float, z: float) -> dict:
    return {"header": {"stamp": {"sec": 5, "nanosec": 6}, "frame_id": frame},
            "pose": {"position": {"x": x, "y": 0.0, "z": 0.0}, "orientation": {"x": 0.0, "y": 0.0, "z": z, "w": 1.0}}}


class Peer:
    """A plain zenoh peer listening on a free endpoint, with a node of its own (`/peer`)."""

    def __init__(self, domain: int = 0) -> None:
        self.endpoint, self.domain = free_endpoint(), domain
        config = zenoh.Config()
        config.insert_json5("mode", '"peer"')
        config.insert_json5("timestamping/enabled", "true")   # as rmw_zenoh's session config (advanced publishers)
        config.insert_json5("scouting/multicast/enabled", "false")
        config.insert_json5("listen/endpoints", json.dumps([self.endpoint]))
        self.session = zenoh.open(config)
        self.zid = str(self.session.zid())
        self.node = f"@ros2_lv/{domain}/{self.zid}/0/0/NN/%/%/peer"
        self._ids = 0
        self._held = [self.session.liveliness().declare_token(self.node)]
        self.tokens: set[str] = set()
        self._lock = threading.Lock()
        self._held.append(self.session.liveliness().declare_subscriber(
            f"@ros2_lv/{domain}/**", self._on_token, history=True))

    def _on_token(self, sample) -> None:
        with self._lock:
            if sample.kind == zenoh.SampleKind.PUT:
                self.tokens.add(str(sample.key_expr))
            else:
                self.tokens.discard(str(sample.key_expr))

    def entity(self, kind: str, topic: str, ros_type: str, qos: str = DEFAULT_QOS) -> str:
        """Declare a liveliness token of one of the peer's entities; its key expression."""
        self._ids += 1
        token = (f"@ros2_lv/{self.domain}/{self.zid}/0/{self._ids}/{kind}/%/%/peer/{mangle(topic)}/"
                 f"{dds(ros_type)}/{type_hash(ros_type)}/{qos}")
        self._held.append(self.session.liveliness().declare_token(token))
        return token

    def wait_tokens(self, found, what: str, within: float = 60.0) -> list[str]:
        deadline = time.monotonic() + within
        while True:
            with self._lock:
                seen = sorted(self.tokens)
            if found(seen):
                return seen
            assert time.monotonic() < deadline, f"no {what} after {within} s: {seen}"
            time.sleep(0.05)

    def close(self) -> None:
        for held in reversed(self._held):
            held.undeclare()
        self.session.close()


class Publisher:
    """One of the peer's publishers: its MP token, its GID, its sequence numbers from 1."""

    def __init__(self, peer: Peer, topic: str, ros_type: str) -> None:
        self.peer, self.topic, self.ros_type = peer, topic, ros_type
        self.token = peer.entity("MP", topic, ros_type)
        self.gid = gid_of(self.token)
        self.key = data_key(peer.domain, topic, ros_type)
        self.publisher = peer.session.declare_publisher(self.key)
        self.sequence = 0

    def send(self, fields: dict) -> None:
        self.sequence += 1
        self.publisher.put(cdr(self.ros_type, fields), attachment=attachment(self.sequence, self.gid))


class Samples:
    """What arrives on one key expression: (payload, attachment, arrival time in ns)."""

    def __init__(self, session, key: str, advanced: bool = False) -> None:
        self.samples: list[tuple[bytes, bytes | None, int]] = []
        self._lock = threading.Lock()
        if advanced:
            import zenoh.ext

            self._sub = zenoh.ext.declare_advanced_subscriber(
                session, key, self._on, history=zenoh.ext.HistoryConfig(detect_late_publishers=True))
        else:
            self._sub = session.declare_subscriber(key, self._on)

    def _on(self, sample) -> None:
        with self._lock:
            self.samples.append((sample.payload.to_bytes(),
                                 sample.attachment.to_bytes() if sample.attachment is not None else None,
                                 time.time_ns()))

    def wait(self, count: int, within: float = 60.0):
        deadline = time.monotonic() + within
        while True:
            with self._lock:
                if len(self.samples) >= count:
                    return list(self.samples)
            assert time.monotonic() < deadline, f"{len(self.samples)} samples on the key after {within} s, not {count}"
            time.sleep(0.02)


# ---------------------------------------------------------------------- the node under test


class Node:
    """`playful run PLAY --ros ...` in a subprocess, with its live trace and its stderr."""

    def __init__(self, folder: Path, peer: Peer, *args: str, env: dict | None = None,
                 pyproject: str | None = None) -> None:
        (folder / "vocab.py").write_text(VOCAB)
        (folder / "node.play").write_text(PLAY)
        if pyproject is not None:
            (folder / "pyproject.toml").write_text(pyproject)
        self.trace, self.err = folder / "trace.jsonl", folder / "node.err"
        with open(folder / "node.out", "w") as out, open(self.err, "w") as err:
            self.proc = subprocess.Popen(
                [sys.executable, "-m", "playful.cli.playful", "run", str(folder / "node.play"), "--ros",
                 "--zenoh-connect", peer.endpoint, "--trace", str(self.trace), "--duration", "120", *args],
                stdout=out, stderr=err, cwd=folder, env={**os.environ, **(env or {})})

    def events(self) -> list[dict]:
        text = self.trace.read_text("utf-8") if self.trace.exists() else ""
        return [json.loads(line) for line in text.splitlines() if line.endswith("}")]

    def started(self, path: str) -> bool:
        return any(e["ev"] == "start" and e.get("path") == path for e in self.events())

    def wait(self, found, what: str, within: float = 60.0) -> None:
        deadline = time.monotonic() + within
        while not found():
            assert self.proc.poll() is None, f"the node ended early ({self.proc.returncode}): {self.stderr()}"
            assert time.monotonic() < deadline, f"no {what} after {within} s: {self.stderr()}"
            time.sleep(0.05)

    def stderr(self) -> str:
        return self.err.read_text("utf-8")

    def stop(self) -> int:
        return stop_process(self.proc)

    def kill(self) -> None:
        kill_process(self.proc)


@pytest.fixture
def peers():
    opened: list[Peer] = []
    yield lambda domain=0: opened.append(Peer(domain)) or opened[-1]
    for peer in opened:
        peer.close()


@pytest.fixture
def nodes():
    started: list[Node] = []
    yield lambda *args, **kwargs: started.append(Node(*args, **kwargs)) or started[-1]
    for node in started:
        node.kill()


def node_tokens(seen: list[str], name: str) -> list[str]:
    """The tokens of the node named ``name`` (its NN token's zid and node id)."""
    heads = ["/".join(t.split("/")[:4]) + "/" for t in seen if t.split("/")[5] == "NN" and t.endswith("/" + name)]
    return [t for t in seen if any(t.startswith(h) for h in heads)]


def one(tokens: list[str], kind: str, topic: str) -> str:
    found = [t for t in tokens if t.split("/")[5] == kind and t.split("/")[9] == mangle(topic)]
    assert len(found) == 1, (kind, topic, tokens)
    return found[0]


# ---------------------------------------------------------------------- the tests


def test_a_namespaced_node_in_its_domain_spawns_branches_and_publishes_the_documented_format(tmp_path, peers, nodes):
    peer = peers(7)
    node = nodes(tmp_path, peer, "--ros-node", "follower", "--ros-namespace", "/robot1",
                 "--ros-subscribe", "pose:geometry_msgs/msg/PoseStamped:pose:header.frame_id",
                 "--ros-publish", "cmd:/cmd_vel:geometry_msgs/msg/Twist",
                 "--ros-publish", "mark:marks:geometry_msgs/msg/PoseStamped", env={"ROS_DOMAIN_ID": "7"})
    seen = peer.wait_tokens(lambda t: len([x for x in node_tokens(t, "follower") if "/NN/" not in x]) >= 3,
                            "the follower's node, subscription and publishers")
    mine = node_tokens(seen, "follower")
    [nn] = [t for t in mine if "/NN/" in t]
    parts = nn.split("/")
    assert parts[:2] == ["@ros2_lv", "7"] and parts[3] == parts[4] and parts[5:] == ["NN", "%", "%robot1", "follower"]
    assert len(parts[2]) >= 1 and all(c in "0123456789abcdef" for c in parts[2])
    sub = one(mine, "MS", "/robot1/pose")   # a relative name below the namespace
    assert sub.endswith(f"/MS/%/%robot1/follower/%robot1%pose/geometry_msgs::msg::dds_::PoseStamped_/"
                        f"{type_hash('geometry_msgs/msg/PoseStamped')}/{DEFAULT_QOS}")
    cmd_token, mark_token = one(mine, "MP", "/cmd_vel"), one(mine, "MP", "/robot1/marks")
    assert cmd_token.endswith(f"/geometry_msgs::msg::dds_::Twist_/{type_hash('geometry_msgs/msg/Twist')}/{DEFAULT_QOS}")
    ids = [t.split("/")[4] for t in mine if "/NN/" not in t]
    assert len(set(ids)) == len(ids) and parts[3] not in ids

    cmd_vel = Samples(peer.session, data_key(7, "/cmd_vel", "geometry_msgs/msg/Twist"))
    marks = Samples(peer.session, data_key(7, "/robot1/marks", "geometry_msgs/msg/PoseStamped"))
    poses = Publisher(peer, "/robot1/pose", "geometry_msgs/msg/PoseStamped")
    # the same topic in domain 0, and without the namespace: not the node's
    peer.session.put(data_key(0, "/robot1/pose", "geometry_msgs/msg/PoseStamped"), cdr(
        "geometry_msgs/msg/PoseStamped", pose("ghost", 9.0, 9.0)), attachment=attachment(1, gid_of("other")))
    peer.session.put(data_key(7, "/pose", "geometry_msgs/msg/PoseStamped"), cdr(
        "geometry_msgs/msg/PoseStamped", pose("outside", 9.0, 9.0)), attachment=attachment(1, gid_of("other")))
    before = time.time_ns()
    poses.send(pose("left", 0.25, 0.5))
    poses.send(pose("right", 1.5, -0.75))
    node.wait(lambda: node.started("track[pose:left]") and node.started("track[pose:right]"), "both tracks")

    twists, stamped = cmd_vel.wait(2), marks.wait(2)
    after = time.time_ns()
    decoded = [TYPES.deserialize_cdr(p, "geometry_msgs/msg/Twist") for p, _, _ in twists]
    assert [(t.linear.x, t.angular.z) for t in decoded] == [(0.25, 0.5), (1.5, -0.75)]
    assert all((t.linear.y, t.linear.z, t.angular.x, t.angular.y) == (0.0,) * 4 for t in decoded)
    decoded_marks = [TYPES.deserialize_cdr(p, "geometry_msgs/msg/PoseStamped") for p, _, _ in stamped]
    assert [(m.header.frame_id, m.pose.position.x) for m in decoded_marks] == [("left!", 0.5), ("right!", 3.0)]
    for mark in decoded_marks:   # every field not given at the .msg's default
        assert (mark.header.stamp.sec, mark.header.stamp.nanosec, mark.pose.position.y, mark.pose.position.z) == (0,) * 4
        assert (mark.pose.orientation.x, mark.pose.orientation.y, mark.pose.orientation.z,
                mark.pose.orientation.w) == (0.0, 0.0, 0.0, 1.0)   # geometry_msgs/msg/Quaternion: float64 w 1
    for token, samples in ((cmd_token, twists), (mark_token, stamped)):
        for n, (payload, attached, arrived) in enumerate(samples, start=1):
            assert payload[:4] == b"\x00\x01\x00\x00"
            assert attached is not None and len(attached) == 33
            sequence, stamp, length, gid = read_attachment(attached)
            assert (sequence, length, gid) == (n, 16, gid_of(token))   # per publisher, from 1
            assert before <= stamp <= arrived <= after                  # ns since the epoch
    assert gid_of(cmd_token) != gid_of(mark_token)
    assert not node.started("track[pose:ghost]") and not node.started("track[pose:outside]")
    assert node.stop() == 0
    err = node.stderr()
    assert "ROS 2 (node /robot1/follower, domain 7): 2 messages received, 4 published" in err
    assert "0 malformed inputs dropped" in err
    peer.wait_tokens(lambda t: not node_tokens(t, "follower"), "the follower's tokens gone")


def test_a_leaf_calls_a_service_of_the_peer_and_publishes_its_answer(tmp_path, peers, nodes):
    peer = peers()
    requests = []
    server_token = peer.entity("SS", "/robot1/add_two_ints", ADD_TWO_INTS)

    def serve(query) -> None:
        request = TYPES.deserialize_cdr(query.payload.to_bytes(), "example_interfaces/srv/AddTwoInts_Request") \
            if "example_interfaces/srv/AddTwoInts_Request" in TYPES.types else None
        body = query.payload.to_bytes()
        a, b = struct.unpack_from("<qq", body, 4) if request is None else (request.a, request.b)
        attached = query.attachment.to_bytes() if query.attachment is not None else None
        requests.append((body[:4], a, b, attached))
        sequence, _, _, gid = read_attachment(attached)
        query.reply(query.key_expr, b"\x00\x01\x00\x00" + struct.pack("<q", a + b),
                    attachment=attachment(sequence, gid))

    queryable = peer.session.declare_queryable(data_key(0, "/robot1/add_two_ints", ADD_TWO_INTS), serve,
                                               complete=True)
    sums = Samples(peer.session, data_key(0, "/robot1/sums", "std_msgs/msg/Int64"))
    node = nodes(tmp_path, peer, "--ros-namespace", "robot1",
                 "--ros-subscribe", "/question:std_msgs/msg/Int64:question")
    peer.wait_tokens(lambda t: any("/MS/%/%robot1/playful/%question/" in x for x in t), "the question subscription")
    Publisher(peer, "/question", "std_msgs/msg/Int64").send({"data": 23})
    payload, attached, _ = sums.wait(1)[0]
    assert TYPES.deserialize_cdr(payload, "std_msgs/msg/Int64").data == 123
    node.wait(lambda: node.started("ask[question:%2Fquestion]"), "the ask of /question")  # no IDFIELD: the id is the topic's name
    [(header, a, b, request_attachment)] = requests
    assert (header, a, b) == (b"\x00\x01\x00\x00", 23, 100)
    seen = peer.wait_tokens(lambda t: any("/MP/%/%robot1/playful/%robot1%sums/" in x for x in t), "the sums publisher")
    client = one(node_tokens(seen, "playful"), "SC", "/robot1/add_two_ints")
    assert client.endswith(f"/example_interfaces::srv::dds_::AddTwoInts_/{ADD_TWO_INTS_HASH}/{DEFAULT_QOS}")
    sequence, _, length, gid = read_attachment(request_attachment)
    assert (sequence, length, gid) == (1, 16, gid_of(client))
    publisher = one(node_tokens(seen, "playful"), "MP", "/robot1/sums")
    assert read_attachment(attached)[0::2] == (1, 16) and read_attachment(attached)[3] == gid_of(publisher)
    assert server_token in seen
    queryable.undeclare()
    assert node.stop() == 0
    assert "1 service call" in node.stderr()


def test_malformed_input_is_dropped_once_per_topic_and_the_node_goes_on(tmp_path, peers, nodes):
    peer = peers()
    node = nodes(tmp_path, peer, "--ros-subscribe", "/pose:geometry_msgs/msg/PoseStamped:pose:header.frame_id",
                 "--ros-subscribe", "/question:std_msgs/msg/Int64:question")
    peer.wait_tokens(lambda t: sum("/MS/%/%/playful/" in x for x in t) == 2, "both subscriptions")
    poses = data_key(0, "/pose", "geometry_msgs/msg/PoseStamped")
    questions = data_key(0, "/question", "std_msgs/msg/Int64")
    gid = gid_of("a peer publisher")
    good = cdr("geometry_msgs/msg/PoseStamped", pose("good", 1.0, 0.0))
    session = peer.session
    session.put(poses, cdr("std_msgs/msg/String", {"data": "x"}), attachment=attachment(1, gid))  # another type
    session.put(poses, good, attachment=attachment(2, gid)[:32])                    # one byte short
    session.put(poses, good, attachment=attachment(3, gid[:8], gid_length=8))       # an 8-byte GID
    session.put(poses, b"", attachment=attachment(4, gid))                           # empty
    session.put(questions, good[:6], attachment=attachment(1, gid))                  # truncated
    session.put(questions, b"\x00\x01\x00\x00" + b"\x07" * 8)                        # no attachment
    session.put(questions, b"\x00\x01\x00\x00" + b"\x00" * (17 * 1024 * 1024), attachment=attachment(2, gid),
                congestion_control=zenoh.CongestionControl.BLOCK)                # > 16 MiB, not dropped on the way
    node.wait(lambda: node.stderr().count("dropped malformed ROS input") >= 2, "the two warnings")
    Publisher(peer, "/pose", "geometry_msgs/msg/PoseStamped").send(pose("after", 1.0, 0.0))
    node.wait(lambda: node.started("track[pose:after]"), "the track of a good pose after the bad ones")
    assert not node.started("track[pose:good]")
    assert not any(e["ev"] == "start" and e.get("path", "").startswith("ask[") for e in node.events())
    assert node.stop() == 0
    err = node.stderr()
    assert err.count("warning: dropped malformed ROS input on /pose: ") == 1
    assert err.count("warning: dropped malformed ROS input on /question: ") == 1
    assert "Traceback" not in err
    assert "ROS 2 (node /playful, domain 0): 1 message received" in err and "7 malformed inputs dropped" in err


def test_ros_list_from_a_plain_peer_reads_nodes_topics_and_services_of_one_domain(tmp_path, peers, nodes):
    peer = peers(3)
    peer.entity("SS", "/add_two_ints", ADD_TWO_INTS)
    peer.entity("MS", "/cmd_vel", "geometry_msgs/msg/Twist")
    other = peers(4)   # another domain on the same zenoh network: not listed
    other.entity("MP", "/elsewhere", "std_msgs/msg/String")
    node = nodes(tmp_path, peer, "--ros-domain", "3", "--ros-node", "lister", "--ros-namespace", "/team/a",
                 "--ros-subscribe", "/pose:geometry_msgs/msg/PoseStamped:pose",
                 "--ros-publish", "cmd:/cmd_vel:geometry_msgs/msg/Twist")
    peer.wait_tokens(lambda t: len(node_tokens(t, "lister")) == 3, "the lister's tokens")
    listing = subprocess.run([sys.executable, "-m", "playful.cli.playful", "ros", "list", "--connect", peer.endpoint],
                             capture_output=True, text=True, timeout=60, env={**os.environ, "ROS_DOMAIN_ID": "3"})
    assert listing.returncode == 0, listing.stderr
    assert listing.stdout.splitlines() == [
        "nodes:", "/peer", "/team/a/lister",
        "topics:", "/cmd_vel [geometry_msgs/msg/Twist]", "/pose [geometry_msgs/msg/PoseStamped]",
        "services:", "/add_two_ints [example_interfaces/srv/AddTwoInts]"]
    # the names playful run takes for the same settings work too
    as_json = subprocess.run([sys.executable, "-m", "playful.cli.playful", "ros", "list", "--zenoh-connect",
                              other.endpoint, "--ros-domain", "4", "--json"], capture_output=True, text=True, timeout=60)
    assert as_json.returncode == 0, as_json.stderr
    assert json.loads(as_json.stdout) == {"nodes": ["/peer"], "topics": [{"name": "/elsewhere",
                                                                          "types": ["std_msgs/msg/String"]}],
                                          "services": []}
    assert node.stop() == 0


def test_transient_local_serves_a_late_peer_and_reads_a_peer_published_before(tmp_path, peers, nodes):
    import zenoh.ext

    peer = peers()
    # the peer publishes a latched pose before the node exists (rmw_zenoh: an advanced publisher with a cache)
    latched_token = peer.entity("MP", "/pose", "geometry_msgs/msg/PoseStamped", TRANSIENT_QOS)
    latched = zenoh.ext.declare_advanced_publisher(
        peer.session, data_key(0, "/pose", "geometry_msgs/msg/PoseStamped"),
        cache=zenoh.ext.CacheConfig(max_samples=10), publisher_detection=True)
    latched.put(cdr("geometry_msgs/msg/PoseStamped", pose("latched", 2.0, 0.0)),
                attachment=attachment(1, gid_of(latched_token)))
    # a plain subscriber there from the start sees the status published as the node begins
    published = Samples(peer.session, data_key(0, "/status", "std_msgs/msg/String"))
    node = nodes(tmp_path, peer, pyproject="""
[tool.playful.ros]
subscribe = [{ topic = "/pose", type = "geometry_msgs/msg/PoseStamped", scheme = "pose", id = "header.frame_id", durability = "transient_local" }]
publish = [{ scheme = "status", topic = "/status", type = "std_msgs/msg/String", durability = "transient_local", depth = 5 }]
""")
    node.wait(lambda: node.started("track[pose:latched]"), "the track of the pose published before the node")
    seen = peer.wait_tokens(lambda t: any("/MP/%/%/playful/%status/" in x for x in t), "the status publisher")
    status = one(node_tokens(seen, "playful"), "MP", "/status")
    assert status.endswith(f"/std_msgs::msg::dds_::String_/{type_hash('std_msgs/msg/String')}/:1:,5:,:,:,,")
    assert one(node_tokens(seen, "playful"), "MS", "/pose").endswith(f"/{TRANSIENT_QOS}")
    [(payload, _, _)] = published.wait(1)
    assert TYPES.deserialize_cdr(payload, "std_msgs/msg/String").data == "ready"
    # the status was published before this subscriber existed: the publisher's cache serves it
    late = Samples(peer.session, data_key(0, "/status", "std_msgs/msg/String"), advanced=True)
    payload, attached, _ = late.wait(1)[0]
    assert TYPES.deserialize_cdr(payload, "std_msgs/msg/String").data == "ready"
    assert read_attachment(attached)[0] == 1 and read_attachment(attached)[3] == gid_of(status)
    latched.undeclare()
    assert node.stop() == 0


def test_transient_local_without_timestamping_is_a_clear_refusal(tmp_path, peers, nodes):
    peer = peers()
    (tmp_path / "zenoh.json5").write_text('{ timestamping: { enabled: false } }')
    node = nodes(tmp_path, peer, "--zenoh-config", str(tmp_path / "zenoh.json5"), pyproject="""
[tool.playful.ros]
publish = [{ scheme = "status", topic = "/status", type = "std_msgs/msg/String", durability = "transient_local" }]
""")
    assert node.proc.wait(timeout=60) == 1, node.stderr()
    err = node.stderr()
    assert "/status: a transient_local topic needs a zenoh session that timestamps its samples" in err, err
    assert "Traceback" not in err and "internal error" not in err
    assert "/root/.cargo" not in err and ".rs:" not in err, err  # zenoh's build paths are not the user's

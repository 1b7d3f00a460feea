"""Ball perception in a process of its own: the nao sim's head camera images in, ball schemes out.

The engine runs the paper's Algorithm 2 unchanged, with the sim's own perception off
(``perception=remote``: the sim publishes its camera images instead of detecting balls) and
its memory shared over zenoh; this program segments each image, finds the balls, and pushes
them into the shared memory as ``ball_detection`` would (id = colour; ``color``, ``position``,
``time_stamp`` = the engine time of the image):

    playful run examples/algorithm2.play --sim nao --sim-option perception=remote \\
        --memory zenoh --zenoh-listen tcp/127.0.0.1:7447
    python examples/remote_perception/perception.py --connect tcp/127.0.0.1:7447

Any program that speaks zenoh can take this one's place (a ROS 2 node through rmw_zenoh, a
detector on a GPU machine): it only has to put JSON on ``playful/<system>/memory/ball/<id>``.
"""

from __future__ import annotations

import argparse
import sys
import threading

from playful import remote
from playful.sim.nao.camera_stream import decode_frame, detect


class Frames:
    """The latest image of each camera (older ones are dropped: perception keeps up or skips)."""

    def __init__(self) -> None:
        self.latest: dict[str, bytes] = {}
        self.ready = threading.Condition()

    def arrived(self, sample) -> None:
        camera = str(sample.key_expr).rsplit("/", 1)[-1]
        with self.ready:
            self.latest[camera] = sample.payload.to_bytes()
            self.ready.notify()

    def take(self, timeout: float) -> list[bytes]:
        with self.ready:
            if not self.latest:
                self.ready.wait(timeout)
            frames = [self.latest.pop(c) for c in ("top", "bottom") if c in self.latest]
        return frames


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--connect", action="append", default=[], metavar="ENDPOINT",
                        help="the engine's (or a router's) endpoint, e.g. tcp/127.0.0.1:7447")
    parser.add_argument("--system", default="default", help="the shared memory's name")
    parser.add_argument("--out", default="ball", help="the scheme type pushed (ball_detection's out)")
    args = parser.parse_args(argv)
    try:
        memory = remote.connect(connect=args.connect, system=args.system)
    except remote.RemoteError as exc:
        print(f"perception: {exc}", file=sys.stderr)
        return 1
    frames = Frames()
    subscriber = memory.session.declare_subscriber(f"playful/{args.system}/sensors/nao/camera/*",
                                                   frames.arrived)
    print("perception: waiting for camera images", flush=True)
    seen: set[str] = set()
    try:
        while True:
            found_at: dict[float, set[str]] = {}
            for payload in frames.take(timeout=1.0):
                frame, image = decode_frame(payload)
                found = found_at.setdefault(frame["t"], set())
                for s in detect(frame, image):
                    if s.color in found:  # the top camera saw it already at this instant
                        continue
                    found.add(s.color)
                    memory.push(args.out, {"color": s.color, "position": list(s.position),
                                           "time_stamp": frame["t"], "camera": s.camera,
                                           "ang_x": s.ang_x, "ang_y": s.ang_y}, id=s.color)
                    if s.color not in seen:
                        seen.add(s.color)
                        print(f"perception: {s.color} ball at ({s.position[0]:.2f}, {s.position[1]:.2f}) "
                              f"seen by the {s.camera} camera at t={frame['t']:.2f}", flush=True)
    except KeyboardInterrupt:
        pass
    finally:
        subscriber.undeclare()
        memory.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())

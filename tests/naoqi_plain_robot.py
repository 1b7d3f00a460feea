"""A plain NAOqi robot, served with the real ``qi`` library by ``qi.Application``, for
tests/test_acceptance_naoqi.py: written from what docs/naoqi.md says a Nao must answer (never
from the bridge's code), as a hurried author would write it.

    python tests/naoqi_plain_robot.py --listen tcp://127.0.0.1:PORT --log CALLS.jsonl
        [--images signed|unsigned] [--postures none|true] [--without SERVICE]...

Plain Python classes with no signatures (every answer dynamic: lists, an ``int`` battery,
``None`` from the motions), a posture service that answers nothing (or ``True``), images with
or without a signature, services left out on demand. It logs every call with its arguments,
one JSON object a line, prints ``listening`` on stdout once it listens, and serves until
SIGTERM or SIGINT (or two minutes), then exits 0.
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import sys
import threading

WIDTH, HEIGHT = 160, 120


def serve(argv: list[str]) -> None:
    """Serve the robot until SIGTERM or SIGINT (or two minutes), then exit 0."""
    parser = argparse.ArgumentParser()
    parser.add_argument("--listen", required=True)
    parser.add_argument("--log", required=True)
    parser.add_argument("--images", choices=("signed", "unsigned"), default="signed")
    parser.add_argument("--postures", choices=("none", "true"), default="none")
    parser.add_argument("--without", action="append", default=[])
    args = parser.parse_args(argv)

    import qi

    log = open(args.log, "a", buffering=1)
    lock = threading.Lock()

    def said(service: str, method: str, *values) -> None:
        with lock:
            log.write(json.dumps({"call": f"{service}.{method}", "args": list(values)}) + "\n")

    class ALMotion:
        def __init__(self):
            self.head = [0.0, 0.0]
            self.x = 0.0

        def wakeUp(self):
            said("ALMotion", "wakeUp")

        def rest(self):
            said("ALMotion", "rest")

        def moveToward(self, x, y, theta):
            said("ALMotion", "moveToward", x, y, theta)
            self.x += 0.01 * x

        def stopMove(self):
            said("ALMotion", "stopMove")

        def setAngles(self, names, angles, speed):
            said("ALMotion", "setAngles", names, angles, speed)
            if isinstance(names, str):
                names, angles = [names], [angles]
            for name, angle in zip(names, angles):
                if name in ("HeadYaw", "HeadPitch"):
                    self.head[("HeadYaw", "HeadPitch").index(name)] = angle

        def getAngles(self, names, sensors):
            said("ALMotion", "getAngles", names, sensors)
            return list(self.head)

        def getRobotPosition(self, sensors):
            said("ALMotion", "getRobotPosition", sensors)
            return [self.x, 0.0, 0.0]

    class ALRobotPosture:
        def goToPosture(self, name, speed):
            said("ALRobotPosture", "goToPosture", name, speed)
            return True if args.postures == "true" else None

    class ALBattery:
        def getBatteryCharge(self):
            said("ALBattery", "getBatteryCharge")
            return 64

    class ALVideoDevice:
        pixels = bytes([70, 70, 70]) * (WIDTH * HEIGHT)

        def __init__(self):
            self.stamp = 0

        def subscribeCamera(self, name, camera, resolution, colorspace, fps):
            said("ALVideoDevice", "subscribeCamera", name, camera, resolution, colorspace, fps)
            return f"{name}_{camera}"

        def _image(self, handle):
            said("ALVideoDevice", "getImageRemote", handle)
            self.stamp += 1
            return [WIDTH, HEIGHT, 3, 11, self.stamp, 0, self.pixels, 0, -0.5, 0.4, 0.5, -0.4]

        if args.images == "signed":
            @qi.bind(returnType="(iiiiiiriffff)", paramsType=["s"])
            def getImageRemote(self, handle):
                return self._image(handle)
        else:  # bytes in a dynamic answer: the client gets them as the text "b'...'"
            def getImageRemote(self, handle):
                return self._image(handle)

        def unsubscribe(self, handle):
            said("ALVideoDevice", "unsubscribe", handle)
            return True

    qi.logging.setLevel(qi.logging.ERROR)
    app = qi.Application(["fake-nao", "--qi-standalone", "--qi-listen-url", args.listen])
    app.start()
    for service in (ALMotion(), ALRobotPosture(), ALBattery(), ALVideoDevice()):
        name = type(service).__name__
        if name not in args.without:
            app.session.registerService(name, service)
    stop = threading.Event()
    for signum in (signal.SIGTERM, signal.SIGINT):
        signal.signal(signum, lambda *_: stop.set())
    print("listening", flush=True)
    stop.wait(120.0)
    app.session.close()
    os._exit(0)  # libqi's threads must not hold the process


if __name__ == "__main__":
    serve(sys.argv[1:])
    sys.exit(0)

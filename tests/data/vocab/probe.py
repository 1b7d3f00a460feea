"""A vocabulary for scenario tests: leaves that report what they observe to ``self.robot``.

The test passes a :class:`Recorder` as the robot; every hook call lands in its log
as ``(t, hook, path-ish label, details)``.
"""

from __future__ import annotations

from playful import Key, Leaf, SchemeType, evaluation


class Recorder:
    """Collects observations; ``calls(hook, label)`` filters them."""

    def __init__(self) -> None:
        self.log: list[tuple] = []

    def record(self, *entry) -> None:
        self.log.append(entry)

    def calls(self, hook: str, label: str | None = None) -> list[tuple]:
        return [e for e in self.log if e[1] == hook and (label is None or e[2] == label)]


class _Probe(Leaf):
    label: str = ""
    speed: float = 1.0
    target: Key | None = None

    def _record(self, hook: str) -> None:
        if self.robot is not None:
            self.robot.record(self.now(), hook, self.label or type(self).__name__,
                              {"speed": self.speed, "target": self.target})

    def start(self) -> None:
        self._record("start")

    def tick(self) -> None:
        self._record("tick")

    def stop(self) -> None:
        self._record("stop")


class Probe(_Probe):
    """No resources."""


class Legs(_Probe):
    """Claims ``legs``."""

    resources = ("legs",)


class Head(_Probe):
    """Claims ``head``."""

    resources = ("head",)


class Slow(_Probe):
    """Ticks at 10 Hz."""

    frequency = 10.0


class Tracker(_Probe):
    """Needs a target; claims ``head``."""

    resources = ("head",)
    target: Key


class Producer(Leaf):
    """Pushes one scheme of type ``out`` per id in ``ids`` (comma separated) when started."""

    out: SchemeType = "ball"
    ids: str = "a"
    value: float = 1.0

    def start(self) -> None:
        for ident in self.ids.split(","):
            self.memory.push(self.out, {"value": self.value, "id": ident}, id=ident)


class Broken(_Probe):
    """Raises in tick() from ``after`` seconds on."""

    after: float = 0.5

    def tick(self) -> None:
        super().tick()
        if self.now() >= self.after:
            raise RuntimeError("broken leaf")


class Sleeper(_Probe):
    """A threaded leaf whose tick() sleeps a little (blocking I/O)."""

    threaded = True

    def tick(self) -> None:
        import time

        time.sleep(0.001)
        super().tick()


@evaluation
def after(now: float, seconds: float = 1.0) -> bool:
    return now >= seconds


@evaluation
def before(now: float, seconds: float = 1.0) -> bool:
    return now < seconds


@evaluation
def ramp(now: float, rate: float = 1.0, offset: float = 0.0) -> float:
    return offset + rate * now


@evaluation
def value(target: Key, memory) -> float:
    scheme = memory.pull(target)
    return scheme["value"] if scheme else 0.0


@evaluation
def has_value(target: Key, memory, above: float = 0.0) -> bool:
    scheme = memory.pull(target)
    return bool(scheme) and scheme["value"] > above


@evaluation
def explode(now: float, at: float = 1.0) -> bool:
    if now >= at:
        raise ValueError("evaluation exploded")
    return True


@evaluation
def wrong_type(now: float) -> bool:
    return 3  # not a Boolean


@evaluation
def counter(memory) -> float:
    counter.calls = getattr(counter, "calls", 0) + 1
    return 1.0


class Dawdler(_Probe):
    """A tick() that takes ``seconds`` of wall time (not threaded: it blocks the engine)."""

    seconds: float = 0.05

    def tick(self) -> None:
        import time

        time.sleep(self.seconds)

"""The ``console`` vocabulary: leaves and evaluations that need no robot.

``import console``; see ``examples/hello.play``. Output goes to stdout, each
line stamped with the engine time.
"""

from __future__ import annotations

from playful import Leaf, evaluation


def _say(leaf: Leaf, text: str) -> None:
    print(f"[{leaf.now():7.2f}] {text}", flush=True)


class Say(Leaf):
    """Print ``text`` when started, then every ``every`` seconds while running (0: once)."""

    text: str = "hello"
    every: float = 0.0

    def start(self) -> None:
        self._next = self.now()

    def tick(self) -> None:
        if self._next is not None and self.now() >= self._next - 1e-9:
            _say(self, self.text)
            self._next = self._next + self.every if self.every > 0 else None


class Count(Leaf):
    """Count its ticks at ``frequency`` Hz, printing every ``report``-th count."""

    frequency = 10.0
    report: int = 10
    label: str = "count"

    def start(self) -> None:
        self.value = 0

    def tick(self) -> None:
        self.value += 1
        if self.report > 0 and self.value % self.report == 0:
            _say(self, f"{self.label}: {self.value}")

    def stop(self) -> None:
        _say(self, f"{self.label} stopped at {self.value}")


class Shout(Leaf):
    """Print ``text`` in capitals when started; claims the ``voice`` resource."""

    resources = ("voice",)
    text: str = "hey"

    def start(self) -> None:
        _say(self, self.text.upper())


class Whisper(Leaf):
    """Print ``text`` in lower case when started; claims the ``voice`` resource."""

    resources = ("voice",)
    text: str = "psst"

    def start(self) -> None:
        _say(self, self.text.lower())


@evaluation
def elapsed(now: float) -> float:
    """Seconds of engine time since the run began."""
    return now


@evaluation
def after(now: float, seconds: float = 1.0) -> bool:
    """True from ``seconds`` of engine time on."""
    return now >= seconds


@evaluation
def between(now: float, start: float = 0.0, end: float = 1.0) -> bool:
    """True while ``start <= now < end`` (engine time)."""
    return start <= now < end


@evaluation
def every(now: float, period: float = 2.0, duty: float = 0.5) -> bool:
    """True for the first ``duty`` fraction of every ``period`` seconds."""
    return (now % period) < period * duty

"""A vocabulary for trace-value tests: schemes of several kinds pushed and deleted on a schedule."""

from __future__ import annotations

from collections import namedtuple
from dataclasses import dataclass
from types import SimpleNamespace

import numpy

from playful import Key, Leaf, SchemeType, evaluation

Point = namedtuple("Point", "x y")


@dataclass
class Ball:
    color: str
    position: object


class Writer(Leaf):
    """Pushes ``ball:red`` (a dataclass with a numpy position) at start, a named tuple and a
    namespace next, updates the ball at ``update`` s and deletes it at ``gone`` s."""

    out: SchemeType = "ball"
    update: float = 0.5
    gone: float = 1.0

    def start(self) -> None:
        self.memory.push(self.out, Ball("red", numpy.array([1.0, 2.5])), id="red")
        self.memory.push("point", Point(1, numpy.float64(2.0)), id=1)
        self.memory.push("thing", SimpleNamespace(a=[1, 2], b={"c": float("inf")}), id="t")
        self.done = set()

    def tick(self) -> None:
        now = self.now()
        if now >= self.update and "update" not in self.done:
            self.done.add("update")
            self.memory.push(self.out, Ball("red", numpy.array([3.0, 4.0])), id="red")
        if now >= self.gone and "gone" not in self.done:
            self.done.add("gone")
            self.memory.delete(Key(self.out, "red"))


class Watcher(Leaf):
    """Needs a target; claims ``head``."""

    resources = ("head",)
    target: Key

    def tick(self) -> None:
        pass


class Idle(Leaf):
    """Claims ``head``."""

    resources = ("head",)


@evaluation
def later(now: float, seconds: float = 1.0) -> bool:
    return now >= seconds


@evaluation
def level(now: float, low: float = -1.0, high: float = 2.0, at: float = 0.5) -> float:
    return low if now < at else high

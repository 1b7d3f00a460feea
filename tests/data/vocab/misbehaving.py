"""A vocabulary whose leaves and evaluations misbehave in every way user code can.

``how`` names the misbehaviour (see :func:`misbehave`); a leaf's ``hook`` names the hook
that misbehaves (``start``, ``tick`` or ``stop``; the others behave). ``pause``: the wall
seconds a ``block`` takes.
"""

from __future__ import annotations

import sys
import time

from playful import Leaf, evaluation


class Custom(BaseException):
    """A user's own BaseException subclass."""


class BadStr(Exception):
    """An exception whose message cannot even be read."""

    def __str__(self) -> str:
        raise SystemExit(5)


def misbehave(how: str, pause: float) -> None:
    if how == "exit0":
        raise SystemExit(0)
    if how == "exit7":
        sys.exit(7)
    if how == "exit":
        sys.exit()
    if how == "interrupt":
        raise KeyboardInterrupt
    if how == "generator-exit":
        raise GeneratorExit("closed")
    if how == "custom":
        raise Custom("mine")
    if how == "error":
        raise RuntimeError("plain error")
    if how == "bad-str":
        raise BadStr()
    if how == "block":
        time.sleep(pause)
    if how == "slow-exit":  # blocks, then exits
        time.sleep(pause)
        sys.exit(7)


class Misbehave(Leaf):
    """Misbehaves (``how``) in one hook (``hook``)."""

    hook: str = "tick"
    how: str = "exit7"
    pause: float = 0.3

    def start(self) -> None:
        if self.hook == "start":
            misbehave(self.how, self.pause)

    def tick(self) -> None:
        if self.hook == "tick":
            misbehave(self.how, self.pause)

    def stop(self) -> None:
        if self.hook == "stop":
            misbehave(self.how, self.pause)


class ThreadedMisbehave(Misbehave):
    """The same, with ``tick()`` in a worker thread."""

    threaded = True


class ExitOnInit(Leaf):
    """Cannot even be made: its constructor calls ``sys.exit(3)``."""

    def __init__(self) -> None:
        super().__init__()
        sys.exit(3)


class Steady(Leaf):
    """Behaves."""

    def tick(self) -> None:
        pass


@evaluation
def misbehaving(how: str = "exit7", pause: float = 0.3) -> bool:
    misbehave(how, pause)
    return True


@evaluation
def misbehaving_number(how: str = "exit7", pause: float = 0.3) -> float:
    misbehave(how, pause)
    return 1.0


@evaluation
def sleepy(pause: float = 0.3) -> bool:
    time.sleep(pause)
    return True

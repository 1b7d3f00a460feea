"""A vocabulary for shared-memory tests: a targeted leaf that answers each key it is given,
and a producer."""

from __future__ import annotations

from playful import Key, Leaf, SchemeType


class Greet(Leaf):
    """Targeted: pushes ``out`` (``greeted``) with the target's id and the target's ``name``."""

    out: SchemeType = "greeted"
    target: Key

    def start(self) -> None:
        scheme = self.memory.pull(self.target)
        name = getattr(scheme, "name", None)
        self.memory.push(self.out, {"by": "greet", "name": name}, id=self.target.id)


class Announce(Leaf):
    """Pushes one ``person`` scheme when started (id ``who``), and deletes it when stopped."""

    out: SchemeType = "person"
    who: str = "bob"

    def start(self) -> None:
        self.memory.push(self.out, {"name": self.who}, id=self.who)


class Noticed(Leaf):
    """Targeted: does nothing (its start in the trace is the observation)."""

    target: Key

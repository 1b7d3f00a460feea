"""Evaluations for the ball-grouping example: a vocabulary of one's own, next to the script
(``import "grouping.py"``), used together with the ``nao`` vocabulary."""

from playful import Key, evaluation


@evaluation
def is_ball(target: Key, ball: str = "red") -> bool:
    """The targeted key is the ball of colour ``ball``."""
    return str(target.id) == ball


@evaluation
def known(memory, other: str = "green") -> bool:
    """The ball of colour ``other`` has been seen (its position is in memory)."""
    return memory.pull(Key("ball", other)) is not None

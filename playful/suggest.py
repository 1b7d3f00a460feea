"""Did-you-mean: the known name a misspelt one most likely means.

:func:`closest` answers for one name. A check asks for many, through one
:class:`Suggester`: the answer is exactly ``closest``'s (difflib's
``get_close_matches``), found faster and within a bound. Only candidates whose
length could reach the cutoff are compared (difflib's first test,
``real_quick_ratio``, depends on the two lengths alone), and one check compares at
most :data:`BUDGET` pairs in all: past that, in a program with thousands of
misspelt names among thousands of known ones, a name gets no suggestion instead of
the check taking time that grows with their product.
"""

from __future__ import annotations

from collections.abc import Iterable


def closest(name: str, candidates: Iterable[str], cutoff: float = 0.7) -> str | None:
    """The candidate ``name`` most likely means, if one is close enough (else None)."""
    import difflib

    close = difflib.get_close_matches(name, sorted(set(candidates)), n=1, cutoff=cutoff)
    return close[0] if close else None


CUTOFF = 0.7
BUDGET = 100_000  # name comparisons per check


class Pool:
    """Candidate names, by length."""

    def __init__(self, names: Iterable[str]) -> None:
        self.by_length: dict[int, list[str]] = {}
        for name in names:
            self.by_length.setdefault(len(name), []).append(name)

    def near(self, length: int) -> list[list[str]]:
        """The names whose length lets them reach the cutoff against a name of ``length``,
        in groups of one length."""
        return [names for other, names in self.by_length.items() if _length_ratio(length, other) >= CUTOFF]


def _length_ratio(a: int, b: int) -> float:
    """difflib's ``real_quick_ratio`` of two strings of these lengths, computed as it does."""
    return 2.0 * min(a, b) / (a + b) if a + b else 1.0


class Suggester:
    """Suggestions for one check, sharing one budget of comparisons."""

    def __init__(self, budget: int = BUDGET) -> None:
        self.left = budget

    def closest(self, name: str, *pools: Pool) -> str | None:
        """The candidate of ``pools`` that ``name`` most likely means, if one is close enough."""
        groups = [group for pool in pools for group in pool.near(len(name))]
        count = sum(map(len, groups))
        if not count:
            return None
        if count > self.left:
            self.left = 0
            return None
        self.left -= count
        candidates = [c for group in groups for c in group]
        return closest(name, candidates, CUTOFF)

"""Did-you-mean: the known name a misspelt one most likely means."""

from __future__ import annotations

from typing import Iterable


def closest(name: str, candidates: Iterable[str], cutoff: float = 0.7) -> str | None:
    """The candidate ``name`` most likely means, if one is close enough (else None)."""
    import difflib

    close = difflib.get_close_matches(name, sorted(set(candidates)), n=1, cutoff=cutoff)
    return close[0] if close else None

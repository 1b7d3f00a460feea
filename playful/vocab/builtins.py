"""The built-in vocabulary, always visible: the evaluations ``always`` and ``never``."""

from __future__ import annotations

from .model import RETURNS_BOOL, EvaluationInfo, Location, Vocabulary

MODULE = "playful.vocab.builtins"


def always() -> bool:
    """Always True."""
    return True


def never() -> bool:
    """Always False."""
    return False


def builtin_vocabulary() -> Vocabulary:
    """The static view of this module (written out: it is part of the toolchain)."""
    vocabulary = Vocabulary("builtins", "builtin", MODULE)
    for fn in (always, never):
        vocabulary.evaluations[fn.__name__] = EvaluationInfo(
            name=fn.__name__, qualname=fn.__name__, module=MODULE,
            location=Location(__file__, fn.__code__.co_firstlineno, 1),
            returns=RETURNS_BOOL, doc=fn.__doc__)
    return vocabulary

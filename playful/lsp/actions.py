"""Code actions: the did-you-mean fixes, and ``# noqa`` for a diagnostic's line.

Nothing here speaks LSP: a :class:`Fix` is a title, the diagnostic it answers, and
(start, end, new text) edits in code points of the buffer.
"""

from __future__ import annotations

import difflib
from dataclasses import dataclass

from ..check import noqa
from ..diagnostics.model import Diagnostic
from .analysis import Analysis


@dataclass(frozen=True, slots=True)
class Fix:
    title: str
    diagnostic: Diagnostic
    edits: tuple[tuple[int, int, str], ...]
    preferred: bool = False
    kind: str = "quickfix"


def fixes(analysis: Analysis, start: int, end: int) -> list[Fix]:
    """The fixes for the buffer's diagnostics that touch ``[start, end]``."""
    out: list[Fix] = []
    text = analysis.text
    for d in analysis.result.diagnostics:
        if d.span.file != analysis.display or d.span.start > end or max(d.span.end, d.span.start + 1) < start:
            continue
        replacement = _did_you_mean(d, text)
        if replacement is not None:
            out.append(Fix(f"Replace with '{d.suggestion}'", d, (replacement,), preferred=True))
        noqa = _noqa(analysis, d)
        if noqa is not None:
            out.append(Fix(f"Suppress {d.code} on this line (# noqa: {d.code})", d, (noqa,)))
    return out


def _did_you_mean(d: Diagnostic, text: str) -> tuple[int, int, str] | None:
    """Replace the culprit by the suggestion, when the culprit is the misspelt name itself
    (a string keeps its quotes); a diagnostic at line 1, column 1 for a name given on the
    command line has nothing in the buffer to replace."""
    if not d.suggestion:
        return None
    written = text[d.span.start:d.span.end]
    quote = written[:1] if written[:1] in ("'", '"') and written[-1:] == written[:1] else ""
    name = written[1:-1] if quote else written
    if not name or difflib.SequenceMatcher(None, name, d.suggestion).ratio() < 0.5:
        return None
    return d.span.start, d.span.end, f"{quote}{d.suggestion}{quote}"


def _noqa(analysis: Analysis, d: Diagnostic) -> tuple[int, int, str] | None:
    """Add the code to the ``# noqa`` of the diagnostic's first line, or a new one there."""
    source = analysis.root.source
    if not source.is_script:
        return None
    line, _ = source.line_col(d.span.start)
    existing = noqa.suppressions(analysis.root.module, analysis.result.sources).get(line)
    if existing is not None:
        if existing.codes is None:
            return None  # a bare noqa suppresses every code already
        at = max(span.end for span in [*existing.codes.values(), *(s for _, s in existing.unknown)])
        return at, at, f", {d.code}"
    line_start = source.offset_of(line, 1)
    line_end = line_start + len(source.line_text(line))
    content_end = line_start + len(source.line_text(line).rstrip())
    return content_end, line_end, f"  # noqa: {d.code}"

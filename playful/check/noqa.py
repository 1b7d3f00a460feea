"""``# noqa`` and ``# noqa: CODE[,CODE]`` line suppressions (SPEC §7)."""

from __future__ import annotations

import re
from typing import Iterable

from ..diagnostics.model import Diagnostic
from ..source import SourceMap
from ..syntax import ast

_NOQA = re.compile(r"#\s*noqa(?::\s*(?P<codes>[A-Za-z]+[0-9]+(?:\s*,\s*[A-Za-z]+[0-9]+)*))?\s*$",
                   re.IGNORECASE)

ALL = None  # a bare `# noqa`


def suppressions(module: ast.Module, sources: SourceMap) -> dict[int, frozenset[str] | None]:
    """Line number -> suppressed codes (None: all) for one file."""
    source = sources.get(module.path)
    out: dict[int, frozenset[str] | None] = {}
    if source is None:
        return out
    for comment in module.comments:
        match = _NOQA.search(comment.text)
        if not match:
            continue
        line, _ = source.line_col(comment.span.start)
        codes = match.group("codes")
        out[line] = ALL if codes is None else frozenset(
            c.strip().upper() for c in codes.split(","))
    return out


def is_suppressed(d: Diagnostic, table: dict[str, dict[int, frozenset[str] | None]],
                  sources: SourceMap, extra_spans: Iterable = ()) -> bool:
    """Whether a noqa comment on the diagnostic's line (or an extra span's line) covers it."""
    for span in (d.span, *extra_spans):
        lines = table.get(span.file)
        if not lines:
            continue
        line = sources.position(span).line
        if line in lines:
            codes = lines[line]
            if codes is ALL or d.code in codes:
                return True
    return False

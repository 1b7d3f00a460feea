"""``--format github``: GitHub Actions workflow commands, one per diagnostic."""

from __future__ import annotations

from typing import Sequence

from ...source import SourceMap
from ..model import Diagnostic


def _escape_data(text: str) -> str:
    return text.replace("%", "%25").replace("\r", "%0D").replace("\n", "%0A")


def _escape_property(text: str) -> str:
    return _escape_data(text).replace(":", "%3A").replace(",", "%2C")


def render_github(diagnostics: Sequence[Diagnostic], sources: SourceMap, **_) -> str:
    lines = []
    for d in diagnostics:
        pos = sources.position(d.span)
        message = d.message + (f" ({d.hint})" if d.hint else "")
        lines.append(
            f"::{d.severity.value} file={_escape_property(d.span.file)},line={pos.line},"
            f"col={pos.column},title={d.code}::{_escape_data(message)}")
    return "".join(line + "\n" for line in lines)

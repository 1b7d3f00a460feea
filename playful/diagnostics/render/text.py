"""``--format text``: for people. ``file:line:col: severity[CODE]: message``, the source
line, a caret run under the culprit, labels and a hint. Colour through rich when the
output is a terminal (or ``color=True``)."""

from __future__ import annotations

import io
from typing import Sequence

from rich.cells import cell_len
from rich.console import Console
from rich.text import Text

from ...source import SourceMap, Span
from ..model import Diagnostic

TAB = "    "
_SEVERITY_STYLE = {"error": "bold red", "warning": "bold yellow"}


def _excerpt(span: Span, sources: SourceMap, caret_style: str) -> list[Text]:
    source = sources.get(span.file)
    if source is None:
        return []
    pos = source.position(span)
    line_text = source.line_text(pos.line)
    gutter = f"{pos.line:>4} │ "
    blank = " " * (len(gutter) - 2) + "│ "
    shown = line_text.replace("\t", TAB)
    before = line_text[: pos.column - 1].replace("\t", TAB)
    end_col = pos.end_column if pos.end_line == pos.line else len(line_text) + 1
    culprit = line_text[pos.column - 1: max(end_col, pos.column) - 1].replace("\t", TAB)
    width = max(1, cell_len(culprit))
    caret = Text(blank, style="blue")
    caret.append(" " * cell_len(before) + "^" * width, style=caret_style)
    return [Text(gutter, style="blue") + Text(shown), caret]


def _head(path: str, sources: SourceMap, span: Span) -> str:
    pos = sources.position(span)
    return f"{path}:{pos.line}:{pos.column}"


def diagnostic_lines(d: Diagnostic, sources: SourceMap) -> list[Text]:
    severity = d.severity.value
    style = _SEVERITY_STYLE[severity]
    head = Text(_head(d.span.file, sources, d.span) + ": ", style="bold")
    head.append(f"{severity}[{d.code}]", style=style)
    head.append(": " + d.message, style="bold")
    lines = [head, *_excerpt(d.span, sources, style)]
    for label in d.labels:
        note = Text(_head(label.span.file, sources, label.span) + ": ", style="bold")
        note.append("note", style="bold cyan")
        note.append(": " + label.message)
        lines += [note, *_excerpt(label.span, sources, "cyan")]
    if d.hint:
        lines.append(Text("     = ", style="blue") + Text("hint: ", style="bold") + Text(d.hint))
    return lines


def render_text(diagnostics: Sequence[Diagnostic], sources: SourceMap, *,
                color: bool | None = False, **_) -> str:
    buffer = io.StringIO()
    console = Console(file=buffer, force_terminal=bool(color), no_color=not color,
                      color_system="standard" if color else None,
                      highlight=False, soft_wrap=True, emoji=False, markup=False)
    for d in diagnostics:
        for line in diagnostic_lines(d, sources):
            console.print(line)
    return buffer.getvalue()

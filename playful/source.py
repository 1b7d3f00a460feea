"""Source files and spans.

A :class:`Span` is a pair of code-point offsets into the decoded text of one
:class:`SourceFile`; offsets are the truth, lines and columns are computed from
them (1-based, columns in code points, a tab counts one) only when something is
displayed or serialised.
"""

from __future__ import annotations

import bisect
from pathlib import Path
from typing import NamedTuple

from . import fs


SCRIPT_SUFFIX = ".play"


def is_script_name(path: str | Path) -> bool:
    """Whether ``path`` names a Playful script (``.play``, docs/trust.md): the only files
    ``include`` reads and the only files whose lines diagnostics show."""
    return Path(path).suffix == SCRIPT_SUFFIX


class Span(NamedTuple):
    """A half-open range ``[start, end)`` of code points in the file named ``file``.

    ``file`` is the display path of the source (see :func:`display_path`), which is
    also the key under which the :class:`SourceFile` is registered. A named tuple
    rather than a dataclass: the parser makes one per token, and tuples are built
    three times faster.
    """

    file: str
    start: int
    end: int

    def cover(self, other: "Span") -> "Span":
        """The smallest span holding both ``self`` and ``other`` (same file)."""
        return Span(self.file, min(self.start, other.start), max(self.end, other.end))


class Position(NamedTuple):
    """A resolved location: 1-based line and column, exclusive end column."""

    line: int
    column: int
    end_line: int
    end_column: int


class SourceFile:
    """The decoded text of one ``.play`` (or vocabulary) file and its line index."""

    def __init__(self, path: str, text: str, real_path: Path | None = None) -> None:
        self.path = path
        self.text = text
        self.real_path = real_path
        starts = [0]
        find = text.find
        i = find("\n")
        while i != -1:
            starts.append(i + 1)
            i = find("\n", i + 1)
        self._line_starts = starts

    def __repr__(self) -> str:
        return f"SourceFile(path={self.path!r}, real_path={self.real_path!r})"

    @property
    def is_script(self) -> bool:
        """A ``.play`` file, by the name it is shown under and its real path's (when known)."""
        return is_script_name(self.path) and (self.real_path is None or is_script_name(self.real_path))

    @property
    def line_count(self) -> int:
        return len(self._line_starts)

    def line_col(self, offset: int) -> tuple[int, int]:
        """1-based (line, column) of a code-point offset."""
        offset = max(0, min(offset, len(self.text)))
        line = bisect.bisect_right(self._line_starts, offset) - 1
        return line + 1, offset - self._line_starts[line] + 1

    def position(self, span: Span) -> Position:
        line, col = self.line_col(span.start)
        end_line, end_col = self.line_col(max(span.end, span.start))
        return Position(line, col, end_line, end_col)

    def line_bounds(self, line: int) -> tuple[int, int]:
        """The code-point offsets where a 1-based line starts and ends (its line break and
        a CR before it excluded); ``(0, 0)`` for a line the file does not have."""
        if not 1 <= line <= len(self._line_starts):
            return 0, 0
        start = self._line_starts[line - 1]
        end = self._line_starts[line] - 1 if line < len(self._line_starts) else len(self.text)
        while end > start and self.text[end - 1] == "\r":
            end -= 1
        return start, end

    def line_text(self, line: int) -> str:
        """The text of a 1-based line, without its line break."""
        start, end = self.line_bounds(line)
        return self.text[start:end]

    def offset_of(self, line: int, column: int) -> int:
        """Code-point offset of a 1-based (line, column)."""
        line = max(1, min(line, len(self._line_starts)))
        return self._line_starts[line - 1] + column - 1

    def span(self, start: int, end: int) -> Span:
        return Span(self.path, start, end)


def display_path(path: Path, cwd: Path | None = None) -> str:
    """How a file reached through an include is named in diagnostics.

    Relative to the current directory when below it, else absolute.
    """
    cwd = (cwd or Path.cwd()).resolve()
    resolved = fs.resolve(path)
    try:
        return str(resolved.relative_to(cwd))
    except ValueError:
        return str(resolved)


class SourceMap:
    """All source files of one check, by display path."""

    def __init__(self) -> None:
        self._files: dict[str, SourceFile] = {}

    def add(self, source: SourceFile) -> SourceFile:
        self._files[source.path] = source
        return source

    def get(self, path: str) -> SourceFile | None:
        return self._files.get(path)

    def __iter__(self):
        return iter(self._files.values())

    def position(self, span: Span) -> Position:
        source = self._files.get(span.file)
        if source is None:
            return Position(1, 1, 1, 1)
        return source.position(span)

"""Diagnostics rendered while a program runs: a line format as each one comes, a document
format once, at the end.

``text`` and ``github`` are line formats: each diagnostic is written when it is
reported, so a long run shows its faults as they happen. ``json`` and ``sarif``
are documents: the diagnostics are kept and written as one document by
:meth:`DiagnosticStream.close` (also when nothing was reported, so a tool always
has a document to read).
"""

from __future__ import annotations

import threading
from typing import IO, TYPE_CHECKING, Callable, Iterable

if TYPE_CHECKING:  # loaded once there is something to render: a clean run never imports them
    from ...source import SourceMap
    from ..model import Diagnostic

LINE_FORMATS = ("text", "github")


class DiagnosticStream:
    """Renders diagnostics of one run to ``stream`` in ``fmt``; callable as a ``report``."""

    def __init__(self, fmt: str, stream: IO[str], *, color: bool = False, tool: str = "playc") -> None:
        self.fmt = fmt
        self.stream = stream
        self.options = {"color": color, "tool": tool}
        self.sources: SourceMap | None = None
        self._later: list[Callable[[], SourceMap]] = []
        self.kept: list[Diagnostic] = []
        self._lock = threading.Lock()  # the engine's watchdog reports from its own thread
        self._closed = False

    def include(self, sources: SourceMap | None) -> None:
        """Files the diagnostics may point into (a file known already is kept)."""
        if self.sources is None:
            from ...source import SourceMap

            self.sources = SourceMap()
        for source in sources or ():
            if self.sources.get(source.path) is None:
                self.sources.add(source)

    def renew(self, sources: SourceMap | None) -> None:
        """Files read again since (a reload): their new text replaces the one known."""
        self.include(None)
        with self._lock:
            for source in sources or ():
                self.sources.add(source)

    def include_later(self, sources: Callable[[], SourceMap]) -> None:
        """Files to include once there is something to render (``sources()`` is called then)."""
        self._later.append(sources)

    def _resolve(self) -> None:
        later, self._later = self._later, []
        for sources in later:
            self.include(sources())

    def extend(self, diagnostics: Iterable[Diagnostic], sources: SourceMap | None = None) -> None:
        self.include(sources)
        diagnostics = list(diagnostics)
        with self._lock:
            if self.fmt in LINE_FORMATS:
                if diagnostics:
                    from . import render

                    self._resolve()
                    self.stream.write(render(diagnostics, self.sources, self.fmt, **self.options))
                    self.stream.flush()
            else:
                self.kept += diagnostics

    def __call__(self, diagnostic: Diagnostic) -> None:
        self.extend((diagnostic,))

    def close(self) -> None:
        """A document format: write the document (once)."""
        with self._lock:
            if self._closed or self.fmt in LINE_FORMATS:
                return
            self._closed = True
            from . import render

            self.include(None)
            self._resolve()
            self.stream.write(render(self.kept, self.sources, self.fmt, **self.options))
            self.stream.flush()

"""Writing a graph: ``.dot`` always; ``.svg .png .pdf`` through a Graphviz layout engine."""

from __future__ import annotations

import shutil
from pathlib import Path

FORMATS = (".svg", ".png", ".pdf", ".dot")
INSTALL_HINT = ("Graphviz's `dot` program is needed to draw .svg/.png/.pdf: install it with "
                "`apt-get install graphviz` (Debian/Ubuntu), `brew install graphviz` (macOS), or "
                "see https://graphviz.org/download/; `-o FILE.dot` works without it")


class RenderError(Exception):
    """Output that cannot be produced; ``usage`` marks a missing layout engine or bad suffix."""

    def __init__(self, message: str, usage: bool = True) -> None:
        super().__init__(message)
        self.usage = usage


def check_output(path: Path) -> str:
    suffix = path.suffix.lower()
    if suffix not in FORMATS:
        raise RenderError(f"{path}: unknown output format {suffix or '(none)'}; use one of "
                          + " ".join(FORMATS))
    if suffix != ".dot" and shutil.which("dot") is None:
        raise RenderError(INSTALL_HINT)
    return suffix


def write(dot_source: str, path: Path) -> None:
    """Write DOT text, or its layout in the format the suffix names, as ``playc compile -o``
    writes (:mod:`playful.output`: through links, modes kept, never over a device or FIFO)."""
    from ..output import OutputError, output_target, write_output

    suffix = check_output(path)
    try:
        output_target(path)  # refuse a device, FIFO or folder before any layout work
    except OutputError as exc:
        raise RenderError(f"cannot write {path}: {exc}") from exc
    data = dot_source.encode("utf-8") if suffix == ".dot" else _layout(dot_source, suffix)
    try:
        write_output(path, data, durable=False)  # a picture: no fsync per frame
    except OutputError as exc:
        raise RenderError(f"cannot write {path}: {exc}") from exc


def _layout(dot_source: str, suffix: str) -> bytes:
    import graphviz

    try:
        return graphviz.Source(dot_source).pipe(format=suffix[1:], engine="dot")
    except graphviz.ExecutableNotFound as exc:
        raise RenderError(INSTALL_HINT) from exc
    except graphviz.CalledProcessError as exc:
        raise RenderError(f"Graphviz failed to lay out the graph: {exc}", usage=False) from exc

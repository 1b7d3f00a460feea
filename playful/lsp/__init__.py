"""The Playful language server (``playc lsp``): diagnostics, hover, go to definition,
completion, document symbols, references, rename, code actions, semantic tokens and
formatting for ``.play`` files, over stdio.

Importing this package is cheap; pygls is imported only by :func:`serve` (so
``playc check`` never loads it).
"""

from __future__ import annotations


def serve(imports: tuple[str, ...] = (), debounce: float = 0.0) -> None:
    """Run the language server on stdin/stdout until the client says exit."""
    from .server import serve as _serve

    _serve(imports, debounce)


__all__ = ["serve"]

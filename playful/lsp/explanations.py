"""The pages a diagnostic's ``codeDescription`` links to: each code's explanation (what
``playc explain`` prints), written once per version into the cache as Markdown files."""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

from .. import __version__, fs
from ..diagnostics.codes import REGISTRY, Code


def page(entry: Code) -> str:
    """The explanation of one code, as Markdown."""
    text = f"# {entry.code} `{entry.name}` ({entry.severity.value})\n\n{entry.explanation}\n"
    if entry.example:
        text += f"\n## Example\n\n```playful\n{entry.example}\n```\n"
    return text + f"\n`playc explain {entry.code}` prints this page; `man 5 playful` lists every code.\n"


@lru_cache(maxsize=1)
def _pages() -> dict[str, str]:
    """Code -> file URI of its page (empty when the cache cannot be written)."""
    folder = fs.cache_root() / f"explain-{__version__}"
    out = {}
    for code, entry in REGISTRY.items():
        path = folder / f"{code}.md"
        data = page(entry).encode("utf-8")
        if fs.read_cache_file(path) == data or fs.write_cache_file(path, data):
            out[code] = Path(path).as_uri()
    return out


def explanation_uri(code: str) -> str | None:
    """The file URI of ``code``'s explanation page, or None."""
    return _pages().get(code)

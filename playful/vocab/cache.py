"""Content-hash cache of file summaries, in the user's cache directory.

Never beside the vocabulary. A failed read or write is ignored: the cache only
ever saves time.
"""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path

from .static import FileSummary, summarize

# Bump when the summary's shape or meaning changes.
READER_VERSION = 5
_memory: dict[str, FileSummary] = {}


def cache_dir() -> Path:
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "playful" / "vocab"


def digest(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def summary_for(data: bytes) -> tuple[str, FileSummary]:
    """(sha256, summary) of a Python file's bytes. Raises what :func:`summarize` raises."""
    sha = digest(data)
    key = f"{READER_VERSION}-{sha}"
    cached = _memory.get(key)
    if cached is not None:
        return sha, cached
    path = cache_dir() / f"{key}.json"
    try:
        summary = FileSummary.from_json(json.loads(path.read_text("utf-8")))
    except (OSError, ValueError, TypeError, KeyError):
        summary = summarize(data)
        _store(path, summary)
    _memory[key] = summary
    return sha, summary


def _store(path: Path, summary: FileSummary) -> None:
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(f".{os.getpid()}.tmp")
        tmp.write_text(json.dumps(summary.to_json()), "utf-8")
        os.replace(tmp, path)
    except OSError:
        pass

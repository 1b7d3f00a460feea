"""The filesystem questions the front end asks, answerable again later.

A compiled program is a function of the command's arguments and of the answers
to a few questions about files: is this a file, a folder? what is its real
path? what are its bytes? The front end asks them through this module. Inside
:func:`recording`, every answer is kept; :func:`unchanged` asks the same
questions again, so a compiled IR can be reused exactly while every answer
still holds (:mod:`playful.compiled`).
"""

from __future__ import annotations

from contextlib import contextmanager
from contextvars import ContextVar
from pathlib import Path
from typing import Iterator

# (question, path) -> answer; a question is "file", "dir", "real" or "bytes" (a sha256 or None).
Observations = dict[tuple[str, str], "str | bool | None"]


class Recording:
    """The answers given so far; ``consistent`` turns false when a question asked
    twice was answered differently (a file saved during the compile)."""

    def __init__(self) -> None:
        self.answers: Observations = {}
        self.consistent = True

    def note(self, question: str, path: Path, answer: str | bool | None) -> None:
        if self.answers.setdefault((question, str(path)), answer) != answer:
            self.consistent = False


_observed: ContextVar[Recording | None] = ContextVar("playful_fs_observed", default=None)


def _note(question: str, path: Path, answer: str | bool | None) -> None:
    recording = _observed.get()
    if recording is not None:
        recording.note(question, path, answer)


def is_file(path: Path) -> bool:
    answer = path.is_file()
    _note("file", path, answer)
    return answer


def is_dir(path: Path) -> bool:
    answer = path.is_dir()
    _note("dir", path, answer)
    return answer


def resolve(path: Path) -> Path:
    answer = path.resolve()
    _note("real", path, str(answer))
    return answer


def read_bytes(path: Path) -> bytes:
    """The file's bytes; an OSError is recorded as "unreadable" and raised."""
    try:
        data = path.read_bytes()
    except OSError:
        _note("bytes", path, None)
        raise
    if _observed.get() is not None:
        _note("bytes", path, _digest(data))
    return data


def _digest(data: bytes) -> str:
    import hashlib

    return hashlib.sha256(data).hexdigest()


def read_text(path: Path, encoding: str = "utf-8") -> str:
    return read_bytes(path).decode(encoding)


@contextmanager
def recording() -> Iterator[Recording]:
    """Keep every answer given inside the block (per thread and task)."""
    recording = Recording()
    token = _observed.set(recording)
    try:
        yield recording
    finally:
        _observed.reset(token)


def _answer(question: str, path: Path) -> str | bool | None:
    if question == "file":
        return path.is_file()
    if question == "dir":
        return path.is_dir()
    if question == "real":
        return str(path.resolve())
    try:
        return _digest(path.read_bytes())
    except OSError:
        return None


def unchanged(observations: Observations) -> bool:
    """Whether every recorded question still has the recorded answer."""
    try:
        return all(_answer(question, Path(path)) == answer
                   for (question, path), answer in observations.items())
    except (OSError, ValueError, RuntimeError):  # e.g. a symlink loop now
        return False

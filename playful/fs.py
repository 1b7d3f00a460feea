"""The toolchain's own file access: recorded questions, atomic writes.

A compiled program is a function of the command's arguments and of the answers
to a few questions about files: is this a file, a folder? what is its real
path? what are its bytes? The front end asks them through this module. Inside
:func:`recording`, every answer is kept; :func:`unchanged` asks the same
questions again, so a compiled IR can be reused exactly while every answer
still holds (:mod:`playful.compiled`).

:func:`write_atomically` replaces a file in one rename (:mod:`playful.output`).
"""

from __future__ import annotations

import hashlib
import os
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


# -- atomic writes

_NOFOLLOW, _CLOEXEC = getattr(os, "O_NOFOLLOW", 0), getattr(os, "O_CLOEXEC", 0)
_CREATE = os.O_WRONLY | os.O_CREAT | os.O_EXCL | _NOFOLLOW | _CLOEXEC


def write_atomically(path: Path, data: bytes, *, mode: int | None = None,
                     owner: tuple[int, int] | None = None, create_mode: int = 0o600,
                     durable: bool = False) -> None:
    """Replace ``path`` with ``data`` in one rename: readers see the old bytes or the new.

    The temporary file is made in ``path``'s folder (the same filesystem) with
    ``create_mode`` less the umask, or exactly ``mode`` when given; ``owner``
    (uid, gid) is given to it where the user may; ``durable`` flushes it to the
    disk before the rename. The rename replaces a link, FIFO or device at
    ``path`` without ever writing into it. Raises OSError.
    """
    fd, temporary = _create_beside(path, create_mode)
    try:
        with os.fdopen(fd, "wb") as out:
            if owner is not None:
                try:
                    os.fchown(out.fileno(), *owner)  # before the mode: a chown clears set-id bits
                except OSError:
                    pass
            if mode is not None:
                os.fchmod(out.fileno(), mode)
            out.write(data)
            if durable:
                out.flush()
                os.fsync(out.fileno())
        os.replace(temporary, path)
    except BaseException:
        try:
            os.unlink(temporary)
        except OSError:
            pass
        raise


def _create_beside(path: Path, create_mode: int) -> tuple[int, str]:
    folder, name = os.path.split(path)
    for _ in range(100):
        temporary = os.path.join(folder or ".", f".{name}.{os.urandom(6).hex()}.tmp")
        try:
            return os.open(temporary, _CREATE, create_mode), temporary
        except FileExistsError:
            continue
    raise FileExistsError(f"no free temporary name beside {path}")

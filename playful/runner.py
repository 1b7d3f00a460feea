"""From a file to a running engine: compile a ``.play`` in-process or load a ``.json`` IR.

The glue between ``check`` (which the engine never imports) and ``engine``;
used by ``playful run``, ``playful graph`` and :mod:`playful.testing`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any


class LoadError(Exception):
    """A file that cannot become an IR: unreadable (``usage``) or invalid."""

    def __init__(self, message: str, usage: bool = False) -> None:
        super().__init__(message)
        self.usage = usage


@dataclass
class Loaded:
    """An IR ready to run, or the check result that refused it."""

    ir: dict[str, Any] | None
    result: Any = None  # the CheckResult for a .play compiled now
    diagnostics: list = field(default_factory=list)
    sources: Any = None  # the SourceMap the diagnostics point into
    cached: bool = False  # reused from :mod:`playful.compiled`


def load(path: Path, display: str | None = None, imports: tuple[str, ...] = (), text: str | None = None) -> Loaded:
    """A ``.play`` is checked and compiled (or its unchanged compile reused, see
    :mod:`.compiled`); a ``.json`` is read and validated as an IR. ``text`` replaces
    the file's content and is never cached."""
    if path.suffix == ".json":
        return Loaded(load_ir_file(path))
    from . import compiled, fs

    display = display or str(path)
    entry = compiled.entry_path(path, display, imports) if text is None and compiled.enabled() else None
    if entry is not None:
        hit = compiled.lookup(entry)
        if hit is not None:
            return hit
    from .check import SourceReadError, compile_file

    with fs.recording() as recording:
        try:
            result = compile_file(path, display=display, imports=imports, text=text)
        except SourceReadError as exc:
            raise LoadError(str(exc), usage=True) from exc
    loaded = Loaded(result.ir, result, result.diagnostics, result.sources)
    if entry is not None and result.ir is not None and recording.consistent:
        compiled.store(entry, recording.answers, loaded)
    return loaded


def load_ir_file(path: Path) -> dict[str, Any]:
    from .ir.serialize import IRError, load as load_ir

    try:
        text = path.read_text("utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise LoadError(f"{path}: cannot read: {getattr(exc, 'strerror', None) or exc}", usage=True) from exc
    try:
        ir = load_ir(text)
    except IRError as exc:
        raise LoadError(f"{path}: {exc}") from exc
    validate(ir, str(path))
    return ir


def validate(ir: dict[str, Any], where: str) -> None:
    """Check an IR against the shipped schema; the first problem becomes a clear message."""
    import jsonschema

    from .ir.serialize import schema

    validator = jsonschema.Draft202012Validator(schema())
    error = next(iter(sorted(validator.iter_errors(ir), key=lambda e: list(e.absolute_path))), None)
    if error is not None:
        location = "/".join(str(p) for p in error.absolute_path) or "(top level)"
        raise LoadError(f"{where}: not a valid Playful IR at {location}: {error.message}")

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
    result: Any = None  # the CheckResult for a .play
    diagnostics: list = field(default_factory=list)


def load(path: Path, display: str | None = None, imports: tuple[str, ...] = (), text: str | None = None) -> Loaded:
    """A ``.play`` is checked and compiled; a ``.json`` is read and validated as an IR."""
    if path.suffix == ".json":
        return Loaded(load_ir_file(path))
    from .check import SourceReadError, compile_file

    try:
        result = compile_file(path, display=display or str(path), imports=imports, text=text)
    except SourceReadError as exc:
        raise LoadError(str(exc), usage=True) from exc
    return Loaded(result.ir, result, result.diagnostics)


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

"""The checker: load a program, run the passes, collect diagnostics (SPEC §3, §7).

``check_file`` is the entry point of ``playc check``; ``compile_file`` adds the
lowering to the JSON IR. The library never prints: it returns a
:class:`CheckResult` that the CLI renders.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..diagnostics.model import Diagnostic
from ..source import SourceFile, SourceMap
from . import noqa
from .load import Program, SourceReadError, load_program
from .names import BUILTIN, Symbol, collect_names

__all__ = ["CheckResult", "SourceReadError", "check_file", "compile_file", "BUILTIN_SYMBOLS"]

# Built-in evaluations, always visible (SPEC §4).
BUILTIN_SYMBOLS = (
    Symbol("always", BUILTIN, None, None, "built-in evaluation, always True"),
    Symbol("never", BUILTIN, None, None, "built-in evaluation, always False"),
)


@dataclass
class CheckResult:
    """Diagnostics of one program, sorted and with ``# noqa`` applied."""

    program: Program
    names: dict[str, Symbol]
    diagnostics: list[Diagnostic]
    ir: dict[str, Any] | None = None
    suppressed: int = 0
    symbols: dict[str, Any] = field(default_factory=dict)

    @property
    def sources(self) -> SourceMap:
        return self.program.sources

    def errors(self) -> list[Diagnostic]:
        return [d for d in self.diagnostics if d.is_error]

    def warnings(self) -> list[Diagnostic]:
        return [d for d in self.diagnostics if not d.is_error]

    def failed(self, warnings_as_errors: bool = False) -> bool:
        return bool(self.diagnostics) if warnings_as_errors else bool(self.errors())


def _sort_key(d: Diagnostic, sources: SourceMap):
    pos = sources.position(d.span)
    return (d.span.file, pos.line, pos.column, d.code, d.message)


def finish(program: Program, diagnostics: list[Diagnostic]) -> tuple[list[Diagnostic], int]:
    """Drop duplicates and suppressed diagnostics; sort by (file, line, column, code)."""
    sources = program.sources
    table = {f.path: noqa.suppressions(f.module, sources) for f in program.files}
    unique = list(dict.fromkeys(diagnostics))
    kept = [d for d in unique if not noqa.is_suppressed(d, table, sources)]
    kept.sort(key=lambda d: _sort_key(d, sources))
    return kept, len(unique) - len(kept)


def check_file(path: Path | str, *, display: str | None = None, imports: tuple[str, ...] = (),
               cwd: Path | None = None, text: str | None = None) -> CheckResult:
    """Check the program rooted at ``path``.

    ``text`` replaces the file's content (an editor's unsaved buffer). Raises
    :class:`SourceReadError` only when the file itself cannot be read.
    """
    path = Path(path)
    display = display or str(path)
    source = SourceFile(display, text, path.resolve()) if text is not None else None
    program, diagnostics = load_program(path, display, cwd=cwd, source=source)
    names, name_diagnostics = collect_names(program, BUILTIN_SYMBOLS)
    diagnostics += name_diagnostics
    kept, suppressed = finish(program, diagnostics)
    return CheckResult(program, names, kept, suppressed=suppressed)


def compile_file(path: Path | str, **options) -> CheckResult:
    """Check, then lower to the IR when there are no errors (``result.ir``)."""
    result = check_file(path, **options)
    if not result.errors():
        from ..ir.lower import lower

        result.ir = lower(result.program, result.names, result.symbols)
    return result

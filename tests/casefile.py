"""Case files: many small scripts per file, expected diagnostics written inline.

Format (``tests/cases/*.cases``)::

    --- a case's name
    ball_chase, switch sit if battery_low   #! PF001:20
    --- another case, with two files
    include "lib.play"
    === lib.play
    x:                                       #! PF001

``--- NAME`` starts a case; ``=== PATH`` starts another file of that case (the
first file is ``main.play``, the one checked). ``#! CODE[:COLUMN] ...`` at the
end of a line expects those diagnostics with their span starting on that line
(and column, if given). The ``#!`` part is removed before the file is written,
so the checked text is exactly the rest. ``%% imports: a b`` inside a case
passes vocabularies as ``-I`` would. Lines before the first case are comments,
except ``%% codes: PF001 PF002`` which limits the whole file to those codes
(for files that test one stage, e.g. syntax, on scripts with unknown names).
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

_EXPECT = re.compile(r"\s*#!\s*(?P<items>(?:PF\d{3}(?::\d+)?\s*)+)$")


@dataclass
class Case:
    name: str
    source: str  # case file and line, for messages
    files: dict[str, str] = field(default_factory=dict)
    expected: list[tuple[str, int, str, int | None]] = field(default_factory=list)
    imports: tuple[str, ...] = ()
    codes: frozenset[str] | None = None  # only these codes are compared (None: all)


def parse_cases(path: Path) -> list[Case]:
    cases: list[Case] = []
    current: Case | None = None
    file_name = "main.play"
    lines: list[str] = []
    only: frozenset[str] | None = None

    def flush_file() -> None:
        if current is not None:
            current.files[file_name] = "".join(lines)

    for number, raw in enumerate(path.read_text("utf-8").splitlines(keepends=True), 1):
        if raw.startswith("--- "):
            flush_file()
            current = Case(raw[4:].strip(), f"{path.name}:{number}", codes=only)
            cases.append(current)
            file_name, lines = "main.play", []
            continue
        if current is None:
            if raw.startswith("%% codes:"):
                only = frozenset(raw.split(":", 1)[1].split())
            continue
        if raw.startswith("=== "):
            flush_file()
            file_name, lines = raw[4:].strip(), []
            continue
        if raw.startswith("%% imports:"):
            current.imports = tuple(raw.split(":", 1)[1].split())
            continue
        text = raw.rstrip("\n")
        match = _EXPECT.search(text)
        if match:
            line_no = len(lines) + 1
            for item in match.group("items").split():
                code, _, col = item.partition(":")
                current.expected.append((file_name, line_no, code, int(col) if col else None))
            text = text[: match.start()]
        lines.append(text + "\n")
    flush_file()
    return cases


def write_case(case: Case, folder: Path) -> Path:
    for name, text in case.files.items():
        target = folder / name
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_text(text, "utf-8")
    return folder / "main.play"


def compare(case: Case, actual: list[tuple[str, int, str, int]]) -> list[str]:
    """Differences between expected and actual (file, line, code, column) diagnostics."""
    problems = []
    remaining = [a for a in actual if case.codes is None or a[2] in case.codes]
    for file, line, code, col in case.expected:
        match = next((a for a in remaining if a[:3] == (file, line, code)
                      and (col is None or a[3] == col)), None)
        if match is None:
            where = f"{file}:{line}" + (f":{col}" if col else "")
            problems.append(f"missing {code} at {where}")
        else:
            remaining.remove(match)
    problems += [f"unexpected {code} at {file}:{line}:{col}" for file, line, code, col in remaining]
    return problems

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
(and column, if given); ``CODE[:COLUMN] "words"`` also expects ``words`` in its message,
hint or notes (the words hold no double quote). The ``#!`` part is removed before the file is written,
so the checked text is exactly the rest. ``%% imports: a b`` inside a case
passes vocabularies as ``-I`` would; ``%% line-endings: cr`` writes the case's files with
CR-only line breaks; ``%% unescape: FILE`` writes that file with backslash escapes
(``\\x00``) decoded, for bytes a case file cannot hold. Lines before the first case are comments,
except ``%% codes: PF001 PF002`` which limits the whole file to those codes
(for files that test one stage, e.g. syntax, on scripts with unknown names).
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

_ITEM = r'PF\d{3}(?::\d+)?(?:\s+"[^"]*")?'
_EXPECT = re.compile(rf"\s*#!\s*(?P<items>(?:{_ITEM}\s*)+)$")
_ITEMS = re.compile(r'(?P<code>PF\d{3})(?::(?P<col>\d+))?(?:\s+"(?P<words>[^"]*)")?')


@dataclass
class Case:
    name: str
    source: str  # case file and line, for messages
    files: dict[str, str] = field(default_factory=dict)
    expected: list[tuple[str, int, str, int | None]] = field(default_factory=list)
    words: dict[int, str] = field(default_factory=dict)  # index in ``expected`` -> words expected
    imports: tuple[str, ...] = ()
    codes: frozenset[str] | None = None  # only these codes are compared (None: all)
    line_ending: str = "\n"
    unescape: tuple[str, ...] = ()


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
        if raw.startswith("%% line-endings: cr"):
            current.line_ending = "\r"
            continue
        if raw.startswith("%% unescape:"):
            current.unescape += tuple(raw.split(":", 1)[1].split())
            continue
        text = raw.rstrip("\n")
        match = _EXPECT.search(text)
        if match:
            line_no = len(lines) + 1
            for item in _ITEMS.finditer(match.group("items")):
                col = item.group("col")
                if item.group("words") is not None:
                    current.words[len(current.expected)] = item.group("words")
                current.expected.append((file_name, line_no, item.group("code"),
                                         int(col) if col else None))
            text = text[: match.start()]
        lines.append(text + "\n")
    flush_file()
    return cases


def write_case(case: Case, folder: Path) -> Path:
    for name, text in case.files.items():
        target = folder / name
        target.parent.mkdir(parents=True, exist_ok=True)
        text = text.replace("\n", case.line_ending)
        if name in case.unescape:
            target.write_bytes(text.encode("latin-1", "backslashreplace").decode("unicode_escape")
                               .encode("latin-1"))
            continue
        target.write_bytes(text.encode("utf-8"))
    return folder / "main.play"


def compare(case: Case, actual: list[tuple]) -> list[str]:
    """Differences between expected and actual (file, line, code, column[, text]) diagnostics;
    ``text`` (a diagnostic's message, hint and notes) is matched against expected words."""
    problems = []
    remaining = [a for a in actual if case.codes is None or a[2] in case.codes]
    for index, (file, line, code, col) in enumerate(case.expected):
        words = case.words.get(index)
        match = next((a for a in remaining if tuple(a[:3]) == (file, line, code)
                      and (col is None or a[3] == col)
                      and (words is None or words in (a[4] if len(a) > 4 else ""))), None)
        if match is None:
            where = f"{file}:{line}" + (f":{col}" if col else "")
            said = [a[4] for a in remaining if tuple(a[:3]) == (file, line, code) and len(a) > 4]
            problems.append(f"missing {code} at {where}" + (f' saying "{words}"' if words else "")
                            + (f" (it says: {said[0]!r})" if said and words else ""))
        else:
            remaining.remove(match)
    problems += [f"unexpected {a[2]} at {a[0]}:{a[1]}:{a[3]}" + (f": {a[4]}" if len(a) > 4 else "")
                 for a in remaining]
    return problems

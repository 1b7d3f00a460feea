"""The parser's own scanner and LALR driver against lark's, on every script we have.

``playful/syntax/parser.py`` does not call lark at parse time: it scans a file with one
regular expression of lark's terminals and runs each logical line through its own loop
over a flattened copy of lark's LALR table. Here a reference ``lark.Lark`` is built
afresh from the same ``grammar.lark`` (no cache) and its own lexer and ``Lark.parse``
must agree with them on every paper script, every example and stdlib script, and every
file of ``tests/cases``: the same tokens, and for every logical line the same AST
(spans included), or the same syntax error (token and expected terminals).
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

import lark
import pytest

from playful.syntax.build import AstBuilder
from playful.syntax.layout import logical_lines
from playful.syntax.parser import KEYWORDS, LineSyntaxError, get_parser

from casefile import parse_cases
from helpers import PAPER

REPO = Path(__file__).parent.parent


class _Reference:
    """lark's lexer and LALR parser, from the same grammar, with the keyword re-typing the
    project's scanner does (keywords are NAME tokens re-typed before they reach LALR)."""

    always_accept = ("COMMENT", "BAD")

    def __init__(self) -> None:
        grammar = resources.files("playful.syntax").joinpath("grammar.lark").read_text("utf-8")
        self.builder = AstBuilder()
        self.drop_comments = False
        self.offset = 0
        self.lark = lark.Lark(grammar, parser="lalr", lexer="basic", postlex=self,
                              transformer=self.builder, maybe_placeholders=True)

    # lark's post-lexer protocol
    def process(self, stream):
        for token in stream:
            if token.type == "COMMENT" and self.drop_comments:
                continue
            if token.type == "NAME" and token.value in KEYWORDS:
                token.type = KEYWORDS[token.value]
            token.start_pos += self.offset
            token.end_pos += self.offset
            yield token

    def tokens(self, text: str) -> list[tuple]:
        self.drop_comments, self.offset = False, 0
        return [(t.type, t.value, t.start_pos, t.end_pos, t.line) for t in self.lark.lex(text)]

    def parse_line(self, text: str, start: int, end: int, path: str):
        """``Lark.parse`` of one logical line, its positions those of the whole file."""
        self.drop_comments, self.offset = True, start
        self.builder.path = path
        return self.lark.parse(text[start:end])


@pytest.fixture(scope="module")
def reference() -> _Reference:
    return _Reference()


def _sources() -> list[tuple[str, str]]:
    files = [*sorted(PAPER.glob("*.play")), *sorted((REPO / "examples").rglob("*.play")),
             *sorted((REPO / "stdlib").rglob("*.play"))]
    out = [(path.relative_to(REPO).as_posix(), path.read_text("utf-8")) for path in files]
    for case_file in sorted((REPO / "tests" / "cases").glob("*.cases")):
        for case in parse_cases(case_file):
            for name, text in case.files.items():
                if name.endswith(".play"):
                    out.append((f"{case.source} {case.name} / {name}", text))
    return out


SOURCES = _sources()


def test_there_is_enough_to_compare():
    assert sum(1 for name, _ in SOURCES if name.startswith("tests/data/paper")) >= 15
    assert sum(1 for name, _ in SOURCES if name.startswith("examples")) >= 5
    assert sum(1 for name, _ in SOURCES if ".cases" in name) >= 100


def _ours(parser, tokens):
    try:
        return "ast", parser.parse_line(tokens)
    except LineSyntaxError as exc:
        return "error", exc.token.type, _position(exc.token), frozenset(exc.expected)


def _theirs(reference, text, tokens, path):
    try:
        return "ast", reference.parse_line(text, tokens[0].start_pos, tokens[-1].end_pos, path)
    except lark.exceptions.UnexpectedToken as exc:
        return "error", exc.token.type, _position(exc.token), frozenset(exc.expected)


def _position(token):
    # lark's $END borrows the last token's position, the project's is the line's end
    return None if token.type == "$END" else token.start_pos


def test_the_scanner_and_the_driver_agree_with_lark(reference):
    parser = get_parser()
    compared = {"files": 0, "lines": 0, "errors": 0}
    for name, text in SOURCES:
        ours = [tuple(t) for t in parser.tokens(text)]
        assert ours == reference.tokens(text), f"{name}: tokens differ"
        for line in logical_lines(parser.tokens(text)):
            if not line.tokens:
                continue
            parser._builder.path = name
            mine = _ours(parser, line.tokens)
            assert mine == _theirs(reference, text, line.tokens, name), (
                f"{name}, line {line.tokens[0].line}: {mine!r}")
            compared["lines"] += 1
            compared["errors"] += mine[0] == "error"
        compared["files"] += 1
    assert compared["lines"] >= 1000 and compared["errors"] >= 10, compared


def test_lark_is_pinned_below_2():
    """The driver reads lark's internal table format (``parse_conf.states``, ``Shift``):
    a major version may change it, so the dependency stops short of one."""
    import tomllib

    project = tomllib.loads((REPO / "pyproject.toml").read_text("utf-8"))["project"]
    (lark_requirement,) = [d.replace(" ", "") for d in project["dependencies"]
                           if d.startswith("lark") and not d[4:5].isalnum()]
    assert lark_requirement == "lark>=1.1.9,<2"
    assert lark.__version__.split(".")[0] == "1"

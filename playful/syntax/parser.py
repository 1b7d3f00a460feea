"""The Playful parser: the only module that touches lark, and only to build its tables.

One scan of the whole file with lark's terminals, then :mod:`.layout` groups the tokens
into logical lines and blocks, and each logical line is parsed on its own by
the LALR parser, building AST nodes directly (:class:`.build.AstBuilder`).
Parsing line by line is what makes error recovery exact: every broken line
gets its PF001, every good line still parses.

lark builds the scanner's terminals and the LALR tables from ``grammar.lark``; they
are kept as plain data in the user's cache directory, so a cold ``playc`` neither
rebuilds them nor imports lark. The entry is read and written through
:mod:`playful.fs` (a regular file in a private folder, sealed with a digest, keyed
by the grammar text, the installed lark's files and Python's version), never by
lark's own ``cache=``, which follows links and reads whatever the path names.
"""

from __future__ import annotations

import json
import math
import os
import re
import sys
import threading
from importlib.util import find_spec
from pathlib import Path
from typing import NamedTuple

from .. import fs
from ..diagnostics import codes
from ..diagnostics.model import Diagnostic, make
from ..limits import MAX_EXPRESSION_DEPTH, MAX_NESTING, MAX_STRING_LENGTH
from ..source import SourceFile, Span
from . import ast
from .build import AstBuilder, Header
from .layout import BlockTracker, indentation_of, logical_lines

KEYWORDS = {
    "whenever": "WHENEVER", "while": "WHILE", "priority": "PRIORITY", "of": "OF",
    "switch": "SWITCH", "to": "TO", "if": "IF", "targeting": "TARGETING", "not": "NOT",
    "and": "AND", "or": "OR", "include": "INCLUDE", "import": "IMPORT", "program": "PROGRAM",
    "True": "TRUE", "False": "FALSE", "true": "TRUE", "false": "FALSE",
}

# MAX_NESTING and MAX_EXPRESSION_DEPTH come from playful.limits (and stay importable from
# here): parentheses nested deeper than MAX_NESTING, or operators nested deeper than
# MAX_EXPRESSION_DEPTH (a chain `a or b or c ...` of n operands is n - 1 deep), are PF001;
# compiled expressions then evaluate well within Python's recursion limit.

_TOKEN_WORDS = {
    "NAME": "a name", "NUMBER": "a number", "STRING": "a string",
    "COMMA": "','", "VBAR": "'|'", "COLON": "':'", "SEMICOLON": "';'", "EQUAL": "'='",
    "DOT": "'.'", "COMPARE": "a comparison", "PLUS": "'+'", "MINUS": "'-'", "STAR": "'*'",
    "SLASH": "'/'", "LPAR": "'('", "RPAR": "')'", "$END": "the end of the line",
    "TRUE": "True", "FALSE": "False",
}
_EXPRESSION_STARTS = frozenset({"NAME", "NUMBER", "TRUE", "FALSE", "LPAR", "MINUS", "NOT"})
_CLAUSE_STARTS = frozenset({"WHENEVER", "WHILE", "PRIORITY", "SWITCH"})
# A line ending with one of these continues, so one left dangling is the culprit itself.
_SEPARATORS = frozenset({"SEMICOLON", "COMMA", "VBAR"})
_OPERATORS = frozenset({"COMPARE", "PLUS", "MINUS", "STAR", "SLASH", "AND", "OR"})


class Token(NamedTuple):
    """A token: its terminal type (a keyword's own type), text, code-point span and line."""

    type: str
    value: str
    start_pos: int
    end_pos: int
    line: int


class LineSyntaxError(Exception):
    """The LALR parser met ``token`` where only ``expected`` terminals fit."""

    def __init__(self, token: Token, expected: set[str]) -> None:
        super().__init__(token.type)
        self.token = token
        self.expected = expected


class _KeepLayoutTokens:
    """lark post-lexer protocol: keeps COMMENT and BAD terminals in the compiled lexer."""

    always_accept = ("COMMENT", "BAD")

    def process(self, stream):
        return stream


_LARK_OPTIONS = {"parser": "lalr", "lexer": "basic", "maybe_placeholders": True}
TABLES_FORMAT = 3  # of the kept tables below: a change makes every kept entry a miss


def _lark_stamp() -> str:
    """The installed lark, by its files' stamps (read without importing it): another lark
    builds the tables afresh."""
    spec = find_spec("lark")
    if spec is None or not spec.origin:
        return "no lark"
    info = os.stat(spec.origin)
    return f"{spec.origin}:{info.st_size}:{info.st_mtime_ns}"


def grammar_cache_file() -> Path:
    """The parser tables' cache entry: one per Python version and lark installation, so that
    environments side by side (each its own lark) do not replace each other's."""
    py = f"{sys.version_info[0]}{sys.version_info[1]}"
    spec = find_spec("lark")
    lark = fs.digest(str(spec.origin if spec else None).encode("utf-8"))[:12]  # where, not which
    return fs.cache_root() / f"grammar-tables{TABLES_FORMAT}-py{py}-{lark}.cache"


def _tables(grammar: str) -> dict:
    """The grammar as plain data (see :func:`_tables_from_lark`): kept in the cache (as JSON)
    for this grammar, lark and Python, else built with lark (and kept). Loading it needs no
    lark, and a kept entry is used only when :func:`_plain_tables` finds it whole."""
    key = fs.digest(repr((grammar, _LARK_OPTIONS, TABLES_FORMAT, _lark_stamp(), sys.version_info[:2]))
                    .encode("utf-8")).encode() + b"\n"
    path = grammar_cache_file()
    payload = fs.unsealed(fs.read_cache_file(path))
    if payload is not None and payload.startswith(key):
        try:
            return _plain_tables(json.loads(payload[len(key):]))
        except Exception:  # noqa: BLE001 - an entry that cannot be read is built afresh
            pass
    tables = _tables_from_lark(grammar)
    kept = {**tables, "states": [[state, actions] for state, actions in tables["states"].items()]}
    fs.write_cache_file(path, fs.sealed(key + json.dumps(kept, separators=(",", ":")).encode("utf-8")))
    return tables


def _plain_tables(data) -> dict:
    """The tables as :func:`_tables_from_lark` made them, from their JSON form (states as
    ``[state, actions]`` pairs, tuples as lists); raises ValueError unless every part has its
    shape: each action leads to a state or reduces by a rule of the table, and each rule's
    recipe is one :func:`_rule_callback` reads."""
    if not isinstance(data, dict) or data.get("format") != TABLES_FORMAT:
        raise ValueError("not this format's tables")
    rules = [_plain_rule(rule) for rule in data["rules"]]
    ids = {state for state, _ in data["states"]}
    _expect(all(type(state) is int for state in ids))
    states = {}
    for state, actions in data["states"]:
        plain = states[state] = {}
        for term, action in actions.items():
            if len(action) == 1:
                _expect(action[0] in ids)
            else:
                size, origin, rule = action
                _expect(type(size) is int and size >= 0 and type(origin) is str and type(rule) is int
                        and 0 <= rule < len(rules))
            plain[term] = tuple(action)
    tables = {"format": TABLES_FORMAT, "pattern": data["pattern"], "ignored": data["ignored"],
              "start": data["start"], "end": data["end"], "states": states, "rules": rules}
    _expect(isinstance(tables["pattern"], str) and tables["start"] in states and tables["end"] in states)
    _expect(isinstance(tables["ignored"], list) and all(isinstance(x, str) for x in tables["ignored"]))
    return tables


def _plain_rule(rule):
    """One rule's recipe (see :func:`_tables_from_lark`) from its JSON form, checked."""
    if rule is None:
        return None
    name, expand1, child_filter = rule
    _expect(isinstance(name, str) and name.isidentifier() and type(expand1) is bool
            and not (name.startswith("__") and name.endswith("__")))  # a rule's, never a dunder
    if child_filter is None:
        return name, expand1, None
    kind, include, *trailing = child_filter
    _expect(kind in ("placeholders", "plain") and len(trailing) == (kind == "placeholders"))
    include = [tuple(item) for item in include]
    width = 3 if kind == "placeholders" else 2
    _expect(all(len(item) == width and type(item[0]) is int and item[0] >= 0 and type(item[1]) is bool
                and all(type(n) is int and 0 <= n < 64 for n in item[2:]) for item in include))
    _expect(all(type(n) is int and 0 <= n < 64 for n in trailing))
    return name, expand1, (kind, include, *trailing)


def _expect(condition: bool) -> None:
    if not condition:
        raise ValueError("the kept tables are not whole")


def _tables_from_lark(grammar: str) -> dict:
    """lark's LALR parser for ``grammar``, as plain data the parser runs without lark:

    * ``pattern``: one regular expression of the terminals, in the order lark's lexer
      tries them (scanning a file with it is several times faster than lark's lexer
      loop), and ``ignored``, the names of the terminals it skips;
    * ``start``, ``end``, and ``states``: state -> terminal or rule name -> action, a
      shift ``(next_state,)`` or a reduction ``(size, rule name, rule index)``;
    * ``rules``: for each rule, how lark's parse-tree builder makes its value: the
      callback's name, whether a single child is passed up as it is (``?rule``), and
      lark's child filter (which children are kept, which ``_rule`` children inlined,
      where ``None`` placeholders go), or None when a reduction of one child keeps that
      child as its value.
    """
    import lark
    from lark.parse_tree_builder import (ChildFilterLALR, ChildFilterLALR_NoPlaceholders,
                                         ExpandSingleChild, ParseTreeBuilder)
    from lark.parsers.lalr_analysis import Shift

    parser = lark.Lark(grammar, postlex=_KeepLayoutTokens(), **_LARK_OPTIONS)
    conf = parser.parse_interactive().parser_state.parse_conf
    rules = list(conf.callbacks)
    index = {rule: i for i, rule in enumerate(rules)}
    builders = dict(ParseTreeBuilder(rules, lark.Tree, maybe_placeholders=True).rule_builders)
    specs = []
    for rule in rules:
        if rule.options.expand1 and len(rule.expansion) == 1 and not rule.alias:
            specs.append(None)  # its one child is its value
            continue
        expand1, child_filter = False, None
        for wrapper in builders[rule]:
            if wrapper is ExpandSingleChild:
                expand1 = True
            elif getattr(wrapper, "func", None) is ChildFilterLALR:
                child_filter = ("placeholders", *wrapper.args)
            elif getattr(wrapper, "func", None) is ChildFilterLALR_NoPlaceholders:
                child_filter = ("plain", *wrapper.args)
            else:  # pragma: no cover - a lark that shapes trees another way
                raise RuntimeError(f"unsupported parse-tree wrapper {wrapper!r}")
        name = rule.alias or rule.options.template_source or rule.origin.name
        specs.append((str(name), expand1, child_filter))
    # str(): lark's names can be its own Token, a str subclass
    states = {state: {str(term): (arg,) if action is Shift else (len(arg.expansion), str(arg.origin.name), index[arg])
                      for term, (action, arg) in actions.items()}
              for state, actions in conf.states.items()}
    terminals = sorted(parser.terminals, key=lambda t: (
        -t.priority, -t.pattern.max_width, -len(t.pattern.value), t.name))
    return {
        "format": TABLES_FORMAT,
        "pattern": "|".join(f"(?P<{t.name}>{t.pattern.to_regexp()})" for t in terminals),
        "ignored": [str(t.name) for t in terminals if t.name.startswith("__IGNORE")],
        "start": conf.start_state, "end": conf.end_state, "states": states, "rules": specs,
    }


class _Tree:
    """The value of a rule with no callback of its own (a ``_rule`` inlined into its
    parent), as lark's ``Tree``: its name and children."""

    __slots__ = ("data", "children")

    def __init__(self, data: str, children: list) -> None:
        self.data, self.children = data, children


def _rule_callback(builder: AstBuilder, spec) -> object:
    """The function that makes a rule's value from its children, as lark's parse-tree
    builder composes it (lark.parse_tree_builder: the callback, ``ExpandSingleChild``,
    ``ChildFilterLALR`` and ``ChildFilterLALR_NoPlaceholders``), or None."""
    if spec is None:
        return None
    name, expand1, child_filter = spec
    make = getattr(builder, name, None)
    if make is None:
        def make(children, _name=name):
            return _Tree(_name, children)
    if expand1:
        inner = make

        def make(children, _inner=inner):
            return children[0] if len(children) == 1 else _inner(children)
    if child_filter is None:
        return make
    if child_filter[0] == "plain":  # no placeholders: no Nones to insert
        include, trailing = [(i, inline, 0) for i, inline in child_filter[1]], 0
    else:
        _, include, trailing = child_filter

    def filtered(children, _make=make, _include=include, _trailing=trailing):
        kept: list = []
        for i, inline, nones in _include:
            if nones:
                kept += [None] * nones
            if inline:
                if kept:
                    kept += children[i].children
                else:
                    kept = children[i].children
            else:
                kept.append(children[i])
        if _trailing:
            kept += [None] * _trailing
        return _make(kept)
    return filtered


class Parser:
    """Parses ``.play`` source files into :class:`ast.Module` plus diagnostics.

    Thread-safe; one instance per process is enough (see :func:`parse`).
    """

    def __init__(self) -> None:
        grammar = (fs.package_dir(__package__) / "grammar.lark").read_text("utf-8")
        self._builder = AstBuilder()
        tables = _tables(grammar)
        self._lock = threading.Lock()
        self._scanner, self._ignored = re.compile(tables["pattern"]), frozenset(tables["ignored"])
        self._start_state, self._end_state = tables["start"], tables["end"]
        self._table = self._flatten(tables, self._builder)

    @staticmethod
    def _flatten(tables: dict, builder: AstBuilder) -> dict:
        """The parse table as state -> terminal -> action tuple, ready for the loop below.

        A shift is ``(next_state,)``; a reduction ``(size, nonterminal, callback)``,
        where callback is None for ``?rule`` reductions of one child, which keep
        that child as their value (most of an expression's reductions).
        """
        callbacks = [_rule_callback(builder, spec) for spec in tables["rules"]]
        return {state: {term: action if len(action) == 1 else (action[0], action[1], callbacks[action[2]])
                        for term, action in actions.items()}
                for state, actions in tables["states"].items()}

    # ------------------------------------------------------------------ API

    def parse(self, source: SourceFile) -> tuple[ast.Module, list[Diagnostic]]:
        """Parse one file; never raises for any input text."""
        with self._lock:
            self._builder.path = source.path
            return _FileParse(self, source).run()

    # --------------------------------------------------------------- pieces

    def tokens(self, text: str) -> list[Token]:
        """Every token of a file, comments and bad characters included, with line numbers."""
        out: list[Token] = []
        line, last = 1, 0
        for match in self._scanner.finditer(text):
            kind = match.lastgroup
            if kind in self._ignored:
                continue
            start = match.start()
            line += text.count("\n", last, start)
            last = start
            value = match.group()
            if kind == "NAME":
                kind = KEYWORDS.get(value, "NAME")
            out.append(Token(kind, value, start, match.end(), line))
        return out

    def parse_line(self, tokens: list[Token]):
        """Parse one logical line with lark's LALR tables; raises :class:`LineSyntaxError`.

        The same shift/reduce loop as lark's ``ParserState.feed_token``, without
        building a parser state per line (files have thousands of lines) and
        without a call for reductions that pass their one child through.
        """
        table = self._table
        end_state = self._end_state
        state_stack = [self._start_state]
        value_stack: list = []
        last = tokens[-1]
        end = Token("$END", "", last.end_pos, last.end_pos, last.line)
        for token in (*tokens, end):
            kind = token.type
            while True:
                actions = table[state_stack[-1]]
                action = actions.get(kind)
                if action is None:
                    raise LineSyntaxError(token, {t for t in actions if t.isupper()})
                if len(action) == 1:
                    state_stack.append(action[0])
                    value_stack.append(token)
                    break
                size, origin, callback = action
                if callback is None:
                    state_stack.pop()
                else:
                    if size:
                        children = value_stack[-size:]
                        del state_stack[-size:]
                        del value_stack[-size:]
                    else:
                        children = []
                    value_stack.append(callback(children))
                state_stack.append(table[state_stack[-1]][origin][0])
                if token is end and state_stack[-1] == end_state:
                    return value_stack[-1]
        raise LineSyntaxError(end, set())  # pragma: no cover - the loop returns at $END


class _FileParse:
    """The state of parsing one file: diagnostics so far, definitions, blocks."""

    def __init__(self, parser: Parser, source: SourceFile) -> None:
        self.parser = parser
        self.source = source
        self.path = source.path
        self.diagnostics: list[Diagnostic] = []
        self.includes: list[ast.Include] = []
        self.imports: list[ast.Import] = []
        self.definitions: list[ast.Definition] = []
        self.statements: list[ast.Statement] = []
        self.comments: list[ast.Comment] = []
        self.unparsed_names: set[str] = set()
        self.blocks = BlockTracker()
        self.header: Header | None = None
        self.body: list[ast.Statement] = []
        self.block_lines = 0  # lines seen in the open block, parsed or not
        self.orphan_block = False  # inside the block of a header that failed to parse
        self.bare_statement: ast.Statement | None = None  # the last line, if it could be a header

    def span(self, start: int, end: int) -> Span:
        return Span(self.path, start, end)

    def error(self, code: codes.Code, start: int, end: int, **fields) -> None:
        self.diagnostics.append(make(code, self.span(start, end), **fields))

    def run(self) -> tuple[ast.Module, list[Diagnostic]]:
        text = self.source.text
        for line in logical_lines(self.parser.tokens(text)):
            self.comments.extend(ast.Comment(c.value, self.span(c.start_pos, c.end_pos))
                                 for c in line.comments)
            if line.tokens:
                self.line(line)
        self.close_definition()
        module = ast.Module(
            path=self.path,
            includes=tuple(self.includes),
            imports=tuple(self.imports),
            definitions=tuple(self.definitions),
            statements=tuple(self.statements),
            comments=tuple(self.comments),
            span=self.span(0, len(text)),
            unparsed_names=frozenset(self.unparsed_names),
        )
        return module, self.diagnostics

    # ----------------------------------------------------------- per line

    def line(self, line) -> None:
        first = line.tokens[0]
        indent = indentation_of(self.source.text, first.start_pos)
        candidate, self.bare_statement = self.bare_statement, None
        if indent == "":
            self.close_definition()
        else:
            if candidate is not None and self.header is None and not self.orphan_block:
                self.missing_colon(candidate)
            problem = self.blocks.judge(indent)
            if problem is not None:
                self.error(codes.PF002, first.start_pos - len(indent), first.start_pos,
                           variant=problem.variant, line=problem.line, block=problem.block)
        in_block = indent != "" and (self.header is not None or self.orphan_block)
        if in_block:
            self.block_lines += 1
        item = self.parse_item(line)
        if item is None:
            self.unparsed_names.update(t.value for t in line.tokens if t.type == "NAME")
            if indent == "" and line.tokens[-1].type == "COLON":
                # A broken definition header: its block is still a block, not stray indentation.
                self.orphan_block = True
                self.blocks.open_block()
            return
        if in_block and self.orphan_block:
            return  # the body of a broken header: syntax-checked, then dropped
        if in_block:
            self.block_item(item)
        else:
            self.top_level_item(item)

    def parse_item(self, line):
        """The AST of one logical line, or None after reporting its PF001."""
        for tok in line.tokens:
            if tok.type == "BAD":
                instead = _OTHER_LANGUAGES.get(tok.value)
                self.error(codes.PF001, tok.start_pos, tok.end_pos,
                           variant="unexpected-character", character=tok.value,
                           hint="write-instead" if instead else None, instead=instead,
                           written=_written(line.tokens, tok))
                return None
            if tok.type == "STRING" and (len(tok.value) < 2 or tok.value[-1] != tok.value[0]):
                self.error(codes.PF001, tok.start_pos, tok.end_pos, variant="unterminated-string")
                return None
            if tok.type == "STRING" and len(tok.value) - 2 > MAX_STRING_LENGTH:
                self.error(codes.PF001, tok.start_pos, tok.end_pos, variant="string-too-long",
                           length=len(tok.value) - 2, limit=MAX_STRING_LENGTH)
                return None
            if tok.type == "NUMBER" and math.isinf(float(tok.value)):
                self.error(codes.PF001, tok.start_pos, tok.end_pos,
                           variant="number-too-large", number=tok.value)
                return None
        if line.max_paren_depth > MAX_NESTING:
            self.too_deep(line.tokens)
            return None
        tokens = line.tokens
        if tokens[0].type == "IMPORT":
            tokens = _import_keywords(tokens)
        try:
            item = self.parser.parse_line(tokens)
        except LineSyntaxError as exc:
            self.syntax_error(exc, line)
            return None
        if isinstance(item, ast.Statement) and _statement_depth(item) > MAX_EXPRESSION_DEPTH:
            self.error(codes.PF001, line.tokens[0].start_pos, line.tokens[-1].end_pos,
                       variant="expression-too-deep", limit=MAX_EXPRESSION_DEPTH)
            return None
        return item

    def too_deep(self, tokens) -> None:
        self.error(codes.PF001, tokens[0].start_pos, tokens[-1].end_pos,
                   variant="parentheses-too-deep", limit=MAX_NESTING)

    def top_level_item(self, item) -> None:
        if isinstance(item, ast.Include):
            self.includes.append(item)
        elif isinstance(item, ast.Import):
            self.imports.append(item)
        elif isinstance(item, Header):
            self.header = item
            self.body = []
            self.block_lines = 0
            self.blocks.open_block()
        else:
            self.statements.append(item)
            if item.targeting is None and not item.clauses:
                self.bare_statement = item

    def missing_colon(self, statement: ast.Statement) -> None:
        """``name [| params]`` followed by an indented block: a header without its ':'.
        Said once on the header line; the block is read as the definition's body, so its
        lines and the name's uses raise nothing more."""
        self.statements.remove(statement)
        end = statement.span.end
        self.error(codes.PF001, end, end, variant="missing-colon", name=statement.node.text)
        self.top_level_item(Header(statement.node, statement.config, statement.span))

    def block_item(self, item) -> None:
        if isinstance(item, ast.Statement):
            self.body.append(item)
            return
        if isinstance(item, Header):
            self.error(codes.PF001, item.span.start, item.span.end, variant="nested-definition")
            return
        keyword = "include" if isinstance(item, ast.Include) else "import"
        self.error(codes.PF001, item.span.start, item.span.end, variant="nested-directive",
                   keyword=keyword)

    def close_definition(self) -> None:
        if self.orphan_block:
            self.orphan_block = False
            self.blocks.close_block()
        header = self.header
        if header is None:
            return
        self.header = None
        self.blocks.close_block()
        if not self.body and self.block_lines:
            # Its lines were broken (reported already): keep the name defined, so uses
            # do not cascade into "unknown node".
            self.definitions.append(ast.Definition(header.name, header.params, (), header.span))
            return
        if not self.body:
            self.error(codes.PF001, header.span.start, header.span.end,
                       variant="empty-definition", name=header.name.text)
            return
        self.definitions.append(ast.Definition(
            header.name, header.params, tuple(self.body),
            header.span.cover(self.body[-1].span)))
        self.body = []

    # ------------------------------------------------------- error wording

    def syntax_error(self, exc: LineSyntaxError, line) -> None:
        tokens = line.tokens
        tok = exc.token
        if tok.type == "$END" and tokens[-1].type in _SEPARATORS:
            # `... radius=3.0 ;` and nothing after it: the culprit is the token left dangling.
            last = tokens[-1]
            self.error(codes.PF001, last.start_pos, last.end_pos, variant="dangling",
                       expected=_describe_expected(set(exc.expected)), token=last.value,
                       hint="dangling")
            return
        if tok.type == "$END":
            last = tokens[-1]
            start = end = last.end_pos
            found = "the end of the line"
        else:
            start, end = tok.start_pos, tok.end_pos
            found = _describe_token(tok)
        if tok.type == "COMPARE" and _chained(tokens, tok):
            self.error(codes.PF001, start, end, variant="chained-comparison", operator=tok.value)
            return
        expected = _describe_expected(set(exc.expected))
        hint = _operator_hint(tokens, tok, exc.expected)
        if hint is not None:
            self.error(codes.PF001, start, end, variant="unexpected", expected=expected, found=found,
                       hint="equals" if hint[0] == "=" else "write-instead", instead=hint[1],
                       written=hint[0])
            return
        unclosed = line.open_parens[0] if line.open_parens else None
        if unclosed is not None and tok.line > unclosed.line:
            column = self.source.line_col(unclosed.start_pos)[1]
            self.error(codes.PF001, start, end, variant="unexpected-unclosed", expected=expected,
                       found=found, line=unclosed.line, column=column)
        else:
            self.error(codes.PF001, start, end, variant="unexpected", expected=expected, found=found)


def _import_keywords(tokens: list[Token]) -> list[Token]:
    """An import line's tokens with ``as`` after its target re-typed as the keyword: ``as``
    is no reserved word, so it stays a name everywhere else."""
    return [tok._replace(type="AS") if i > 1 and tok.type == "NAME" and tok.value == "as" else tok
            for i, tok in enumerate(tokens)]


# Operators of other languages, by their first character, and what Playful writes.
_OTHER_LANGUAGES = {"&": "and", "!": "not"}


def _written(tokens: list[Token], tok: Token) -> str:
    """``&&`` for the first '&' of a pair, else the character."""
    index = tokens.index(tok)
    following = tokens[index + 1] if index + 1 < len(tokens) else None
    if following is not None and following.value == tok.value and following.start_pos == tok.end_pos:
        return tok.value * 2
    return tok.value


def _operator_hint(tokens: list[Token], tok: Token, expected: set[str]) -> tuple[str, str] | None:
    """(written, instead) for ``=`` where a comparison fits (``==``) and ``||`` (``or``)."""
    if tok.type == "EQUAL" and "COMPARE" in expected:
        return "=", "=="
    index = tokens.index(tok) if tok in tokens else -1
    if tok.type == "VBAR" and index > 0 and tokens[index - 1].type == "VBAR":
        return "||", "or"
    return None


_COMPARISON_BOUNDS = frozenset({"AND", "OR", "NOT", "COMMA", "IF", "OF", "WHENEVER", "WHILE",
                                "VBAR", "COLON"})


def _chained(tokens: list[Token], comparison: Token) -> bool:
    """Whether ``comparison`` follows another comparison of the same operand (``a < b < c``)."""
    depth = 0
    for tok in reversed(tokens[:tokens.index(comparison)]):
        if tok.type == "RPAR":
            depth += 1
        elif tok.type == "LPAR":
            if depth == 0:
                return False
            depth -= 1
        elif depth == 0 and tok.type in _COMPARISON_BOUNDS:
            return False
        elif depth == 0 and tok.type == "COMPARE":
            return True
    return False


def _statement_depth(statement: ast.Statement) -> int:
    """How deep operators nest in the statement's deepest expression: an atom is 0 levels,
    each unary or binary operator one more than its deepest operand."""
    deepest = 0
    for root in ast.statement_expressions(statement):
        stack = [(root, 0)]
        while stack:
            node, depth = stack.pop()
            if isinstance(node, ast.Binary):
                stack.append((node.left, depth + 1))
                stack.append((node.right, depth + 1))
            elif isinstance(node, ast.Unary):
                stack.append((node.operand, depth + 1))
            elif depth > deepest:
                deepest = depth
    return deepest


def _describe_token(tok) -> str:
    text = tok.value
    if tok.type in KEYWORDS.values() and tok.type not in ("TRUE", "FALSE"):
        return f"keyword '{text}'"
    if tok.type == "NAME":
        return f"name '{text}'"
    if tok.type == "NUMBER":
        return f"number {text}"
    if tok.type == "STRING":
        return f"string {text}"
    return f"'{text}'"


def _describe_expected(expected: set[str]) -> str:
    words: list[str] = []
    if len(expected) > 1:
        expected -= {"DOT"}  # after any name: `my.distance` is no help in saying what is missing
    if {"NAME", "NUMBER", "LPAR"} <= expected:
        expected -= _EXPRESSION_STARTS
        words.append("an expression")
    if _CLAUSE_STARTS <= expected:
        expected -= _CLAUSE_STARTS
        words.append("a clause ('whenever', 'priority of', 'switch to')")
    if _OPERATORS <= expected:
        expected -= _OPERATORS
        words.append("an operator")
    for name in sorted(expected, key=_expected_order):
        words.append(_TOKEN_WORDS.get(name) or f"'{name.lower()}'")
    if not words:
        return "something else"
    if len(words) == 1:
        return words[0]
    return ", ".join(words[:-1]) + " or " + words[-1]


def _expected_order(name: str) -> tuple[int, str]:
    return (1 if name == "$END" else 0, name)


_parser: Parser | None = None


def get_parser() -> Parser:
    """The process-wide parser (built, or loaded from cache, on first use)."""
    global _parser
    if _parser is None:
        _parser = Parser()
    return _parser

"""Semantic tokens: every token of the buffer, classified by what it means.

Keywords, numbers, strings, comments and operators come from the lexer; names from the
analysis: definitions (``class``), leaves (``function``), evaluations (``method``),
definition parameters (``parameter``), config keys (``property``), scheme types
(``type``), vocabularies (``namespace``), names the checker could not resolve
(``variable``). A definition's header carries the ``declaration`` modifier, a name of
the stdlib's vocabularies ``defaultLibrary``.

Nothing here speaks LSP: :func:`classify` gives (start, end, type, modifiers) in code
points, in order.
"""

from __future__ import annotations

from ..check.context import DefParam
from ..check.names import BUILTIN, DEFINITION, INCLUDED, LEAF, Symbol
from ..vocab.model import EvaluationInfo, LeafInfo
from .analysis import (EVAL, HEADER, HEADER_PARAM, IMPORT, INCLUDE, KEY, NODE, PARAM, SCHEME_TYPE, STATE,
                       VALUE, Analysis)

TYPES = ("namespace", "type", "class", "function", "method", "parameter", "property", "variable",
         "keyword", "number", "string", "comment", "operator")
MODIFIERS = ("declaration", "defaultLibrary")
_TYPE_INDEX = {name: i for i, name in enumerate(TYPES)}

_LEXICAL = {"NUMBER": "number", "STRING": "string", "COMMENT": "comment", "COMPARE": "operator",
            "PLUS": "operator", "MINUS": "operator", "STAR": "operator", "SLASH": "operator"}
_WORD_OPERATORS = frozenset({"NOT", "AND", "OR"})


def classify(analysis: Analysis) -> list[tuple[int, int, int, int]]:
    """(start, end, type index, modifier bits) of every classified token, in order."""
    from ..syntax.parser import KEYWORDS, get_parser

    by_start = {o.start: o for o in analysis.occurrences}
    keyword_types = set(KEYWORDS.values()) - {"TRUE", "FALSE"}
    out = []
    for tok in get_parser().tokens(analysis.text):
        kind = None
        modifiers = 0
        if tok.type == "NAME":
            occ = by_start.get(tok.start_pos)
            kind, modifiers = _name(occ) if occ is not None else ("variable", 0)
        elif tok.type in _WORD_OPERATORS:
            kind = "keyword"
        elif tok.type in ("TRUE", "FALSE"):
            kind = "number"
        elif tok.type in keyword_types:
            kind = "keyword"
        else:
            kind = _LEXICAL.get(tok.type)
            if tok.type == "STRING":
                occ = by_start.get(tok.start_pos)
                if occ is not None and occ.kind == IMPORT:
                    kind = "namespace"
        if kind is not None:
            out.append((tok.start_pos, tok.end_pos, _TYPE_INDEX[kind], modifiers))
    return out


def _name(occ) -> tuple[str, int]:
    kind, target = occ.kind, occ.target
    if kind == HEADER:
        return "class", 1
    if kind in (PARAM, HEADER_PARAM) or (kind == VALUE and isinstance(target, DefParam)):
        return "parameter", 1 if kind == HEADER_PARAM else 0
    if kind == KEY:
        return "property", 0
    if kind in (SCHEME_TYPE, VALUE):
        return "type", 0
    if kind in (IMPORT, INCLUDE):
        return "namespace", 0
    if kind == STATE and target is not None:
        return "class", 0
    if kind in (NODE, EVAL, STATE):
        symbol = target if isinstance(target, Symbol) else None
        meaning = symbol.target if symbol is not None else target
        module = getattr(meaning, "module", "")
        stdlib = 2 if module.startswith("playful.stdlib.") or module == "playful.vocab.builtins" else 0
        if symbol is not None and symbol.kind in (DEFINITION, INCLUDED):
            return "class", 0
        if isinstance(meaning, LeafInfo) or (symbol is not None and symbol.kind == LEAF):
            return "function", stdlib
        if isinstance(meaning, EvaluationInfo) or (symbol is not None and symbol.kind == BUILTIN):
            return "method", stdlib
    return "variable", 0


def encode(analysis: Analysis, position) -> list[int]:
    """LSP's relative encoding of :func:`classify`; ``position(offset)`` gives (line, char)."""
    data: list[int] = []
    last_line = last_char = 0
    for start, end, kind, modifiers in classify(analysis):
        line, char = position(start)
        end_line, end_char = position(end)
        if end_line != line:
            continue  # no token spans lines; a stray one is left out
        delta_line = line - last_line
        data += [delta_line, char - last_char if delta_line == 0 else char, end_char - char, kind, modifiers]
        last_line, last_char = line, char
    return data

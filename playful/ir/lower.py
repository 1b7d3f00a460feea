"""Lowering a checked program to the JSON IR (SPEC §6).

The IR is plain JSON data (dicts, lists, str, numbers, bools, None) shaped as
``schema.json`` describes. Spans are ``[source_index, line, column, end_line,
end_column]`` into ``sources``; everything the engine needs to report a
fault at its ``.play`` line travels with the IR.
"""

from __future__ import annotations

import hashlib
from typing import Any

from .. import __version__
from ..check.load import Program
from ..check.names import DEFINITION, INCLUDED, Symbol
from ..source import Span
from ..syntax import ast

IR_VERSION = 1

Json = dict[str, Any]


class _Lowering:
    def __init__(self, program: Program, names: dict[str, Symbol], symbols: Json | None) -> None:
        self.program = program
        self.names = names
        self.symbols = symbols or {}
        self.file_index = {f.path: i for i, f in enumerate(program.files)}
        self.params: frozenset[str] = frozenset()

    def span(self, span: Span) -> list[int]:
        source = self.program.sources.get(span.file)
        pos = source.position(span)
        return [self.file_index[span.file], pos.line, pos.column, pos.end_line, pos.end_column]

    # -------------------------------------------------------------- program
    def program_json(self) -> Json:
        root = self.program.root
        definitions = [self.definition(d) for d in self.program.all_definitions()
                       if self.names.get(d.name.text) and self.names[d.name.text].target is d]
        for included in self.program.included_roots.values():
            symbol = self.names.get(included.name)
            if symbol is not None and symbol.target is included:
                definitions.append(self.included_root(included))
        return {
            "playful_ir": IR_VERSION,
            "generator": f"playful {__version__}",
            "sources": [self.source(f) for f in self.program.files],
            "vocabularies": self.symbols.get("vocabularies", []),
            "leaves": self.symbols.get("leaves", {}),
            "evaluations": self.symbols.get("evaluations", {}),
            "root": {
                "statements": self.statements(root.root_statements, frozenset()),
                "span": self.span(root.module.span),
            },
            "definitions": definitions,
        }

    def source(self, f) -> Json:
        text = f.source.text
        return {
            "path": f.path,
            "real_path": str(f.real_path),
            "sha256": hashlib.sha256(text.encode("utf-8")).hexdigest(),
            "text": text,
        }

    def definition(self, definition: ast.Definition) -> Json:
        params = frozenset(p.key.text for p in definition.params)
        return {
            "name": definition.name.text,
            "origin": "definition",
            "source": self.file_index[definition.name.span.file],
            "params": [self.config_item(p, params) for p in definition.params],
            "statements": self.statements(definition.body, params),
            "span": self.span(definition.name.span),
        }

    def included_root(self, included) -> Json:
        return {
            "name": included.name,
            "origin": "include",
            "source": self.file_index[included.file.path],
            "params": [],
            "statements": self.statements(included.file.root_statements, frozenset()),
            "span": self.span(included.span),
        }

    # ------------------------------------------------------------ statements
    def statements(self, statements, params: frozenset[str]) -> list[Json]:
        self.params = params
        return [self.statement(s) for s in statements]

    def node_kind(self, name: str) -> str:
        symbol = self.names.get(name)
        if symbol is None:
            return "leaf"
        if symbol.kind in (DEFINITION, INCLUDED):
            return "definition"
        return "leaf"

    def statement(self, s: ast.Statement) -> Json:
        return {
            "node": s.node.text,
            "kind": self.node_kind(s.node.text),
            "targeting": s.targeting.text if s.targeting else None,
            "whenever": [self.expr(c.condition) for c in s.whenevers],
            "priority": [
                {"value": self.expr(c.value),
                 "if": self.expr(c.condition) if c.condition is not None else None,
                 "span": self.span(c.span)}
                for c in s.priorities
            ],
            "switch": [
                {"to": c.target.text, "if": self.expr(c.condition), "span": self.span(c.span)}
                for c in s.transitions
            ],
            "config": [self.config_item(c, self.params) for c in s.config],
            "span": self.span(s.node.span),
            "statement_span": self.span(s.span),
        }

    def config_item(self, item: ast.ConfigItem, params: frozenset[str]) -> Json:
        return {"key": item.key.text, "value": self.value(item.value, params),
                "span": self.span(item.span)}

    def value(self, value: ast.Value, params: frozenset[str]) -> Json:
        if isinstance(value, ast.NumberValue):
            return {"number": value.value}
        if isinstance(value, ast.StringValue):
            return {"string": value.value}
        if isinstance(value, ast.BoolValue):
            return {"bool": value.value}
        name = value.name.text
        return {"param": name} if name in params else {"name": name}

    # ----------------------------------------------------------- expressions
    def expr(self, root: ast.Expr) -> Json:
        """Lower an expression without recursion (depth is bounded by the parser anyway)."""
        results: dict[int, Json] = {}
        stack: list[tuple[ast.Expr, bool]] = [(root, False)]
        while stack:
            node, children_done = stack.pop()
            if isinstance(node, ast.Binary):
                if not children_done:
                    stack += [(node, True), (node.right, False), (node.left, False)]
                    continue
                args = [results.pop(id(node.left)), results.pop(id(node.right))]
                results[id(node)] = {"op": node.op, "args": args, "span": self.span(node.op_span)}
            elif isinstance(node, ast.Unary):
                if not children_done:
                    stack += [(node, True), (node.operand, False)]
                    continue
                op = "not" if node.op == "not" else "neg"
                results[id(node)] = {"op": op, "args": [results.pop(id(node.operand))],
                                     "span": self.span(node.op_span)}
            else:
                results[id(node)] = self.atom(node)
        return results[id(root)]

    def atom(self, node) -> Json:
        if isinstance(node, ast.Number):
            return {"number": node.value, "span": self.span(node.span)}
        if isinstance(node, ast.Bool):
            return {"bool": node.value, "span": self.span(node.span)}
        name = node.name.text
        kind = "param" if name in self.params else "evaluation"
        return {kind: name, "span": self.span(node.span)}


def lower(program: Program, names: dict[str, Symbol], symbols: Json | None = None) -> Json:
    """The IR document of a checked program.

    ``symbols`` carries the resolved vocabulary part (``vocabularies``,
    ``leaves``, ``evaluations``) when the checker has it.
    """
    return _Lowering(program, names, symbols).program_json()

"""Types: Boolean vs number through every expression (PF201, PF202, PF203), config values (PF204).

Expression types are ``bool``, ``number``, ``unknown`` (an untyped evaluation:
accepted anywhere, PF203 at the use) or ``other`` (a str or scheme-type
parameter, which is neither).
"""

from __future__ import annotations

from ..diagnostics import codes
from ..syntax import ast
from ..vocab.model import BOOL, FLOAT, INT, OPTIONAL_KEY, KEY, RETURNS_BOOL, RETURNS_NUMBER, SCHEME, STR
from .context import Context, DefParam
from .resolve import receivers

BOOLEAN, NUMBER, UNKNOWN, OTHER = "bool", "number", "unknown", "other"
_PARAM_TYPE = {"bool": BOOLEAN, "int": NUMBER, "float": NUMBER}


def check_types(ctx: Context) -> None:
    for scope in ctx.scopes:
        for statement in scope.statements:
            _statement_types(ctx, statement)
            _config_values(ctx, statement)


def _statement_types(ctx: Context, statement: ast.Statement) -> None:
    for clause in statement.clauses:
        if isinstance(clause, ast.Whenever):
            _expect(ctx, clause.condition, BOOLEAN, f"the '{clause.keyword}' condition")
        elif isinstance(clause, ast.Priority):
            if clause.condition is not None:
                _expect(ctx, clause.condition, BOOLEAN, "the 'if' condition")
            _expect(ctx, clause.value, NUMBER, "the priority")
        else:
            _expect(ctx, clause.condition, BOOLEAN, "the 'if' condition")


def _expect(ctx: Context, expr: ast.Expr, wanted: str, what: str) -> None:
    got = infer(ctx, expr)
    _judge(ctx, expr, got, wanted, what)


def _judge(ctx: Context, expr: ast.Expr, got: str, wanted: str, what: str) -> None:
    if got in (wanted, UNKNOWN) or got is None:
        return
    described = _describe(ctx, expr, what)
    got_words = {NUMBER: "a number", BOOLEAN: "a Boolean"}.get(got, "neither (a string or scheme name)")
    if wanted == BOOLEAN:
        ctx.report(codes.PF201, expr.span, what=described, got=got_words,
                   hint="compare it, e.g. `> 0`" if got == NUMBER else None)
    else:
        ctx.report(codes.PF202, expr.span, what=described, got=got_words)


def _describe(ctx: Context, expr: ast.Expr, what: str) -> str:
    if isinstance(expr, ast.Ref):
        if id(expr) in ctx.param_of:
            return f"parameter '{expr.name.text}'"
        return f"evaluation '{expr.name.text}'"
    if isinstance(expr, (ast.Number, ast.Bool)):
        return "this literal"
    return what


def infer(ctx: Context, root: ast.Expr) -> str | None:
    """The type of an expression, reporting type errors inside it (post-order, no recursion)."""
    types: dict[int, str | None] = {}
    stack: list[tuple[ast.Expr, bool]] = [(root, False)]
    while stack:
        node, ready = stack.pop()
        if isinstance(node, (ast.Binary, ast.Unary)) and not ready:
            stack.append((node, True))
            children = (node.left, node.right) if isinstance(node, ast.Binary) else (node.operand,)
            stack += [(c, False) for c in reversed(children)]
            continue
        types[id(node)] = _node_type(ctx, node, types)
    return types[id(root)]


def _node_type(ctx: Context, node: ast.Expr, types: dict[int, str | None]) -> str | None:
    if isinstance(node, ast.Number):
        return NUMBER
    if isinstance(node, ast.Bool):
        return BOOLEAN
    if isinstance(node, ast.Ref):
        return _ref_type(ctx, node)
    if isinstance(node, ast.Unary):
        operand = types[id(node.operand)]
        if node.op == "not":
            _judge(ctx, node.operand, operand, BOOLEAN, "the operand of 'not'")
            return BOOLEAN
        _judge(ctx, node.operand, operand, NUMBER, "the operand of '-'")
        return NUMBER
    left, right = types[id(node.left)], types[id(node.right)]
    if node.op in ast.BOOLEAN_OPS:
        for side, t in ((node.left, left), (node.right, right)):
            _judge(ctx, side, t, BOOLEAN, f"an operand of '{node.op}'")
        return BOOLEAN
    for side, t in ((node.left, left), (node.right, right)):
        _judge(ctx, side, t, NUMBER, f"an operand of '{node.op}'")
    return BOOLEAN if node.op in ast.COMPARISON_OPS else NUMBER


def _ref_type(ctx: Context, node: ast.Ref) -> str | None:
    param = ctx.param_of.get(id(node))
    if param is not None:
        return _PARAM_TYPE.get(param.type, OTHER)
    evaluation = ctx.evaluation_of.get(id(node))
    if evaluation is None:
        return None  # unresolved: PF102 already
    if evaluation.returns == RETURNS_BOOL:
        return BOOLEAN
    if evaluation.returns == RETURNS_NUMBER:
        return NUMBER
    ctx.report(codes.PF203, node.name.span, name=node.name.text,
               hint="annotate it `-> bool` or `-> float` in its vocabulary")
    return UNKNOWN


# ------------------------------------------------------------------ config values

_ACCEPTS = {
    INT: {"int"},
    FLOAT: {"int", "float"},
    STR: {"str"},
    BOOL: {"bool"},
    SCHEME: {"SchemeType", "str"},
}
_WORDS = {INT: "an int", FLOAT: "a number", STR: "a string", BOOL: "a Boolean",
          SCHEME: "a scheme type name", "SchemeType": "a scheme type name"}


def _value_kind(ctx: Context, value: ast.Value) -> tuple[str, str]:
    """(type, description) of a config value; a definition parameter gives its own type."""
    param: DefParam | None = ctx.param_of.get(id(value))
    if param is not None:
        return param.type, f"parameter '{param.name}' ({param.type})"
    if isinstance(value, ast.NumberValue):
        kind = "int" if isinstance(value.value, int) else "float"
        return kind, f"{kind} {value.value!r}"
    if isinstance(value, ast.StringValue):
        return "str", f"string {value.value!r}"
    if isinstance(value, ast.BoolValue):
        return "bool", str(value.value)
    return "SchemeType", f"name '{value.name.text}'"


def _config_values(ctx: Context, statement: ast.Statement) -> None:
    for item in statement.config:
        kind, described = _value_kind(ctx, item.value)
        for _, param in receivers(ctx, statement, item.key.text):
            expected = param.type
            if expected in (None, KEY, OPTIONAL_KEY):
                continue  # untyped: no PF204
            if kind not in _ACCEPTS[expected]:
                hint = None
                if expected == INT and kind == "float" and isinstance(param, DefParam):
                    hint = (f"the parameter's default {param.default!r} makes it an int; "
                            f"write {float(param.default)!r} to accept any number")
                ctx.report(codes.PF204, item.value.span, key=item.key.text,
                           expected=_WORDS[expected], got=described, hint=hint)
                break

"""IR expressions back to Playful text, with only the parentheses precedence needs."""

from __future__ import annotations

from typing import Any

# Binding strength, loosest first (SPEC §3).
_LEVEL = {"or": 1, "and": 2, "not": 3, "<": 4, "<=": 4, ">": 4, ">=": 4, "==": 4, "!=": 4,
          "+": 5, "-": 5, "*": 6, "/": 6, "neg": 7}


def _number(value: float | int) -> str:
    return repr(value) if isinstance(value, float) and not value.is_integer() else str(value).removesuffix(".0")


def expr_text(expr: dict[str, Any], outer: int = 0, right: bool = False) -> str:
    """``(time_ago < 2 and far)`` style text of an IR expression."""
    if "number" in expr:
        return _number(expr["number"])
    if "bool" in expr:
        return "True" if expr["bool"] else "False"
    if "evaluation" in expr:
        return expr["evaluation"]
    if "param" in expr:
        return expr["param"]
    op, args = expr["op"], expr["args"]
    level = _LEVEL[op]
    if op == "not":
        text = "not " + expr_text(args[0], level)
    elif op == "neg":
        text = "-" + expr_text(args[0], level)
    else:
        text = f"{expr_text(args[0], level)} {op} {expr_text(args[1], level, right=True)}"
    needs = level < outer or (right and level == outer and op not in ("and", "or"))
    return f"({text})" if needs else text


def clause_text(priority: dict[str, Any]) -> str:
    text = f"priority {expr_text(priority['value'])}"
    if priority["if"] is not None:
        text += f" if {expr_text(priority['if'])}"
    return text

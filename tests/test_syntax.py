"""Parser details: precedence, spans, values, encodings."""

from __future__ import annotations

import pytest

from playful.source import SourceFile
from playful.syntax import ast, decode, dump, parse_source, parse_text

from helpers import parse_ok


def only_expr(text: str) -> str:
    module = parse_ok(f"a, whenever {text}\n")
    return dump.expr(module.statements[0].clauses[0].condition)


@pytest.mark.parametrize("text, tree", [
    ("a or b and c", "(or a (and b c))"),
    ("a and b or c", "(or (and a b) c)"),
    ("not a and b", "(and (not a) b)"),
    ("not a < b", "(not (< a b))"),
    ("a + b * c < d", "(< (+ a (* b c)) d)"),
    ("a - b - c > 0", "(> (- (- a b) c) 0)"),
    ("a / b / c == 1", "(== (/ (/ a b) c) 1)"),
    ("-a * b >= -1", "(>= (* (neg a) b) (neg 1))"),
    ("(a or b) and c", "(and (or a b) c)"),
    ("x != 2.5e-3", "(!= x 0.0025)"),
    ("True and not false", "(and True (not False))"),
    ("a <= .5", "(<= a 0.5)"),
])
def test_precedence(text, tree):
    assert only_expr(text) == tree


def test_keywords_are_not_prefixes_of_names():
    module = parse_ok("whenever_far, whenever iffy and oracle or notable\n")
    assert module.statements[0].node.text == "whenever_far"
    assert dump.expr(module.statements[0].clauses[0].condition) == "(or (and iffy oracle) notable)"


def test_spans_point_at_tokens():
    text = "ball_chase:\n  targeting ball: following, whenever time_ago<2, priority of 2\n"
    module = parse_ok(text)
    statement = module.definitions[0].body[0]
    assert text[slice(statement.node.span.start, statement.node.span.end)] == "following"
    assert text[slice(statement.targeting.span.start, statement.targeting.span.end)] == "ball"
    whenever = statement.clauses[0]
    assert text[whenever.span.start:whenever.span.end] == "whenever time_ago<2"
    assert text[whenever.condition.op_span.start:whenever.condition.op_span.end] == "<"
    assert text[statement.span.start:statement.span.end] == \
        "targeting ball: following, whenever time_ago<2, priority of 2"


def test_config_values():
    module = parse_ok("greet | a=\"x\\\"y\"; b=2, c=-1.5, d=true, e=ball, f='z'\n")
    values = {c.key.text: c.value for c in module.statements[0].config}
    assert values["a"] == ast.StringValue('x"y', values["a"].span)
    assert isinstance(values["b"], ast.NumberValue) and values["b"].value == 2
    assert type(values["b"].value) is int
    assert values["c"].value == -1.5
    assert values["d"].value is True
    assert isinstance(values["e"], ast.NameValue) and values["e"].name.text == "ball"
    assert values["f"].value == "z"


def test_priority_list_order_is_kept():
    module = parse_ok("a, priority of 3 if x, priority of 2 if y, priority of -1\n")
    priorities = module.statements[0].priorities
    assert [dump.expr(p.value) for p in priorities] == ["3", "2", "(neg 1)"]
    assert [p.condition is not None for p in priorities] == [True, True, False]


def test_crlf_line_endings():
    module = parse_ok("following:\r\n  looking\r\n  walk_to, whenever far\r\n")
    assert [s.node.text for s in module.definitions[0].body] == ["looking", "walk_to"]


def test_columns_count_code_points_and_tabs_as_one():
    text = "following:\n\tgreet | text=\"zählen\", n=\n"
    _, diagnostics = parse_text(text, "t.play")
    source = SourceFile("t.play", text)
    (d,) = diagnostics
    pos = source.position(d.span)
    assert (d.code, pos.line, pos.column) == ("PF001", 2, 27)  # 'ä' and the tab are one column each


def test_non_utf8_is_pf001_at_first_bad_byte():
    source, diagnostics = decode("t.play", "walk_to\nturning, whenever ".encode() + b"\xff\xfe far\n")
    (d,) = diagnostics
    assert d.code == "PF001"
    assert source.position(d.span).line == 2
    assert source.position(d.span).column == 19


def test_empty_and_comment_only_files():
    for text in ("", "\n\n", "# nothing\n", "   \n\t\n"):
        module, diagnostics = parse_text(text)
        assert diagnostics == [] and module.statements == () and module.definitions == ()


def test_long_expression_is_refused_when_too_deep():
    deep = " + ".join(["x"] * 500)
    _, diagnostics = parse_text(f"a, priority of {deep}\n")
    assert [d.code for d in diagnostics] == ["PF001"]
    assert "nested too deeply" in diagnostics[0].message


def test_wide_but_shallow_lines_parse():
    conditions = ", ".join(f"priority of {i} if c{i}" for i in range(2000))
    module = parse_ok(f"a, {conditions}\n")
    assert len(module.statements[0].priorities) == 2000

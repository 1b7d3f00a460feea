"""The registry words every message: each shape formats with its fields, and every call site
passes fields (names, numbers, tokens) — read from the source with ``ast``, never sentences."""

from __future__ import annotations

import ast
import string
from dataclasses import dataclass
from pathlib import Path

import pytest

from playful.diagnostics.codes import LABELS, REGISTRY, TERMS, Code, field_names, field_terms

REPO = Path(__file__).parent.parent
SOURCES = sorted([*(REPO / "playful").rglob("*.py"), *(REPO / "cli").rglob("*.py")])
NOT_FIELDS = {"variant", "hint", "labels", "traceback"}

# Calls that defer a message to a later `make`: callee -> (code, index of the variant
# argument, fields the caller that makes the diagnostic adds).
DEFERRED = {
    "problem": ("PF108", 1, frozenset()),                  # vocab/static.py: _Reader.problem
    "VocabularyError": ("PF106", 0, frozenset({"name"})),  # vocab/loader.py
    "ConfigProblem.of": ("PF005", 0, frozenset()),         # config.py
    "IndentProblem": ("PF002", 0, frozenset()),            # syntax/layout.py
}
DIAGNOSTIC_CALLEES = {"make", "report", "error"}


# ---------------------------------------------------------------------- shapes


def sample_fields(template: str) -> list[dict[str, object]]:
    """Field values that fit a template: every key of each TERMS table it uses, dummies else."""
    base: dict[str, object] = {}
    for _, name, spec, _ in string.Formatter().parse(template):
        if not name or name in base:
            continue
        if spec in TERMS:
            base[name] = next(iter(TERMS[spec]))
        elif spec and spec[-1] in "xXdob":
            base[name] = 255
        elif spec:
            base[name] = 1.5
        else:
            base[name] = "x"
    samples = [base]
    for name, table in field_terms(template).items():
        samples += [{**base, name: key} for key in TERMS[table]]
    return samples


def all_shapes():
    for code in REGISTRY.values():
        for variant, template in code.shapes():
            yield f"{code.code}:{variant or '-'}", template
        for hint, template in code.hints.items():
            yield f"{code.code} hint {hint}", template
    for shape in LABELS.values():
        yield f"label {shape.name}", shape.template


SHAPES = dict(all_shapes())


@pytest.mark.parametrize("name", SHAPES)
def test_every_shape_formats_with_the_fields_it_declares(name):
    template = SHAPES[name]
    assert field_names(template) or "{" not in template
    for fields in sample_fields(template):
        if name.startswith("label "):
            text = LABELS[name.split()[1]].format(**fields)
        elif " hint " in name:
            code, _, hint = name.split()
            text = REGISTRY[code].hint(hint, **fields)
        else:
            code, _, variant = name.partition(":")
            text = REGISTRY[code].format(None if variant == "-" else variant, **fields)
        assert text and "{" not in text and "}" not in text, text


@pytest.mark.parametrize("name", SHAPES)
def test_no_shape_is_only_a_field(name):
    """A template like "{detail}" would leave the wording to the caller."""
    template = SHAPES[name]
    literal = "".join(text for text, *_ in string.Formatter().parse(template))
    assert len(literal.strip(" :,.'")) >= 3, f"{name}: {template!r} words nothing itself"


def test_no_shape_has_a_detail_field():
    assert not [name for name, template in SHAPES.items() if "detail" in field_names(template)]


def test_a_code_with_named_shapes_refuses_an_unknown_one():
    with pytest.raises(KeyError):
        REGISTRY["PF401"].format("no-such-shape")
    with pytest.raises(KeyError):
        REGISTRY["PF001"].format()  # PF001 has only named shapes


def test_terms_word_a_closed_vocabulary():
    assert REGISTRY["PF201"].format("literal", got="number") == "Boolean expected: this literal is a number"
    assert REGISTRY["PF101"].hint("not-a-node", name="far", kind="evaluation") == \
        "'far' is an evaluation, not a node"


# ------------------------------------------------------------------ call sites


@dataclass
class Site:
    """One call that words a message: where, the registry shape it names, its fields."""

    path: Path
    call: ast.Call
    function: ast.AST | None
    kind: str  # "diagnostic" | "deferred" | "label"
    code: Code | None
    labels: set | None  # possible label shape names; None: unknown
    variants: set | None  # possible variant names (None: the code's template); None: unknown
    hints: set | None
    fields: set[str]
    forwards: bool  # passes **fields on
    extra: frozenset[str] = frozenset()

    def __str__(self) -> str:
        return f"{self.path.relative_to(REPO)}:{self.call.lineno}"


def _callee(call: ast.Call) -> str | None:
    func = call.func
    if isinstance(func, ast.Name):
        return func.id
    if isinstance(func, ast.Attribute):
        if isinstance(func.value, ast.Name) and func.value.id == "ConfigProblem":
            return f"ConfigProblem.{func.attr}"
        return func.attr
    return None


def _code_of(node: ast.expr) -> str | None:
    if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) and node.value.id == "codes":
        return node.attr
    if isinstance(node, ast.Name) and node.id in REGISTRY:
        return node.id
    return None


def _assignments(function: ast.AST | None, name: str) -> list[ast.expr] | None:
    if function is None:
        return None
    found = [node.value for node in ast.walk(function)
             if isinstance(node, ast.Assign) and len(node.targets) == 1
             and isinstance(node.targets[0], ast.Name) and node.targets[0].id == name]
    return found or None


def literal_strings(node: ast.expr | None, function: ast.AST | None, depth: int = 0) -> set | None:
    """Every string (or None) an expression can be, when the source says so; else None."""
    if node is None:
        return {None}
    if isinstance(node, ast.Constant) and (node.value is None or isinstance(node.value, str)):
        return {node.value}
    if isinstance(node, ast.IfExp):
        a, b = literal_strings(node.body, function, depth), literal_strings(node.orelse, function, depth)
        return None if a is None or b is None else a | b
    if isinstance(node, ast.Subscript) and isinstance(node.value, ast.Dict):
        values = [literal_strings(v, function, depth) for v in node.value.values]
        return None if any(v is None for v in values) else set().union(*values)
    if isinstance(node, ast.Name) and depth < 3:
        values = [literal_strings(v, function, depth + 1) for v in _assignments(function, node.id) or [None]]
        if _assignments(function, node.id) is None or any(v is None for v in values):
            return None
        return set().union(*values)
    return None


def is_prose(node: ast.expr, function: ast.AST | None, depth: int = 0) -> bool:
    """A string built from pieces: an f-string, a concatenation, `%` or `.format()`."""
    if isinstance(node, ast.JoinedStr):
        return True
    if isinstance(node, ast.BinOp) and isinstance(node.op, (ast.Add, ast.Mod)):
        sides = (node.left, node.right)
        return any(isinstance(s, (ast.JoinedStr, ast.Constant)) and not isinstance(getattr(s, "value", ""),
                   (int, float)) or is_prose(s, function, depth) for s in sides)
    if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute) and node.func.attr == "format" \
            and isinstance(node.func.value, ast.Constant):
        return True
    if isinstance(node, ast.IfExp):
        return is_prose(node.body, function, depth) or is_prose(node.orelse, function, depth)
    if isinstance(node, ast.Name) and depth < 3:
        return any(is_prose(v, function, depth + 1) for v in _assignments(function, node.id) or ())
    return False


def sites_in(path: Path) -> list[Site]:
    tree = ast.parse(path.read_text("utf-8"))
    parents = {child: parent for parent in ast.walk(tree) for child in ast.iter_child_nodes(parent)}

    def function_of(node: ast.AST) -> ast.AST | None:
        while node in parents:
            node = parents[node]
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                return node
        return None

    out = []
    for call in (n for n in ast.walk(tree) if isinstance(n, ast.Call)):
        callee = _callee(call)
        keywords = {k.arg: k.value for k in call.keywords if k.arg is not None}
        fields = set(keywords) - NOT_FIELDS
        forwards = any(k.arg is None for k in call.keywords)
        function = function_of(call)
        if callee in DIAGNOSTIC_CALLEES and call.args and _code_of(call.args[0]):
            out.append(Site(path, call, function, "diagnostic", REGISTRY[_code_of(call.args[0])], None,
                            literal_strings(keywords.get("variant"), function),
                            literal_strings(keywords.get("hint"), function), fields, forwards))
        elif callee in DEFERRED and len(call.args) > DEFERRED[callee][1]:
            code, index, extra = DEFERRED[callee]
            out.append(Site(path, call, function, "deferred", REGISTRY[code], None,
                            literal_strings(call.args[index], function), {None}, fields, forwards,
                            extra))
        elif callee == "label" and call.args:
            out.append(Site(path, call, function, "label", None,
                            literal_strings(call.args[0], function), None, None, fields, forwards))
    return out


SITES = [site for path in SOURCES for site in sites_in(path)]


def test_the_call_sites_are_found():
    kinds = {kind: sum(s.kind == kind for s in SITES) for kind in ("diagnostic", "deferred", "label")}
    assert kinds["diagnostic"] >= 40 and kinds["deferred"] >= 15 and kinds["label"] >= 9, kinds


def _all_fields(code: Code) -> set[str]:
    names = set()
    for _, template in code.shapes():
        names |= field_names(template)
    for template in code.hints.values():
        names |= field_names(template)
    return names


def test_every_call_site_names_a_shape_of_the_registry():
    unknown = []
    for site in SITES:
        if site.kind == "label":
            unknown += [f"{site}: label {name!r}" for name in site.labels or () if name not in LABELS]
            continue
        for variant in site.variants or ():
            if variant is None and site.code.template is None or \
                    variant is not None and variant not in site.code.variants:
                unknown.append(f"{site}: {site.code.code} has no shape {variant!r}")
        for hint in site.hints or ():
            if hint is not None and hint not in site.code.hints:
                unknown.append(f"{site}: {site.code.code} has no hint {hint!r}")
    assert not unknown, "\n".join(unknown)


def test_every_call_site_passes_the_fields_its_shapes_need():
    wrong = []
    for site in SITES:
        if site.kind == "label":
            for name in site.labels or ():
                needed = field_names(LABELS[name].template)
                if not site.forwards and needed - site.fields:
                    wrong.append(f"{site}: label {name!r} needs {sorted(needed - site.fields)}")
            everything = set().union(*(field_names(LABELS[n].template) for n in site.labels or LABELS))
            if site.fields - everything:
                wrong.append(f"{site}: no label shape words {sorted(site.fields - everything)}")
            continue
        passed = site.fields | site.extra
        stray = site.fields - _all_fields(site.code)
        if stray:
            wrong.append(f"{site}: {site.code.code} words no field {sorted(stray)}")
        if site.forwards or site.variants is None:
            continue
        for variant in site.variants:
            needed = set(site.code.fields(variant))
            for hint in site.hints or ():
                if hint is not None:
                    needed |= field_names(site.code.hints[hint])
            if needed - passed:
                wrong.append(f"{site}: {site.code.code}:{variant} needs {sorted(needed - passed)}")
    assert not wrong, "\n".join(wrong)


def test_no_call_site_builds_a_message_field_from_pieces():
    """Fields are names, numbers and tokens: no f-string, concatenation or .format() — in
    particular no `detail=` sentence, which is how messages were once worded outside."""
    prose = [f"{site}: {k.arg}=" for site in SITES for k in site.call.keywords
             if k.arg != "labels" and is_prose(k.value, site.function)]
    assert not prose, "fields built as sentences:\n" + "\n".join(prose)
    assert not [str(site) for site in SITES if "detail" in site.fields]


def test_the_prose_check_sees_the_forms_it_forbids():
    source = ("def f(ctx, name):\n"
              "    detail = f'unknown {name}'\n"
              "    ctx.report(codes.PF101, span, name=name, hint=hint)\n"
              "    make(codes.PF001, span, detail=detail)\n"
              "    make(codes.PF001, span, detail='expected ' + name)\n"
              "    make(codes.PF001, span, detail='{}'.format(name))\n")
    tree = ast.parse(source)
    function = tree.body[0]
    calls = [n for n in ast.walk(tree) if isinstance(n, ast.Call) and _callee(n) == "make"]
    assert [is_prose(c.keywords[0].value, function) for c in calls] == [True, True, True]
    report = next(n for n in ast.walk(tree) if isinstance(n, ast.Call) and _callee(n) == "report")
    assert not any(is_prose(k.value, function) for k in report.keywords)


def test_no_shape_is_dead():
    """Every variant, hint and label of the registry is named somewhere in the code."""
    named = set()
    for path in SOURCES:
        if path.name == "codes.py":
            continue
        named |= {n.value for n in ast.walk(ast.parse(path.read_text("utf-8")))
                  if isinstance(n, ast.Constant) and isinstance(n.value, str)}
    dead = [f"{c.code}:{v}" for c in REGISTRY.values() for v in c.variants if v not in named]
    dead += [f"{c.code} hint {h}" for c in REGISTRY.values() for h in c.hints if h not in named]
    dead += [f"label {name}" for name in LABELS if name not in named]
    assert not dead, dead


def test_labels_are_made_from_registry_shapes():
    """Passes build labels with `label(shape, span, ...)`, so each has its role."""
    direct = []
    for path in SOURCES:
        if path.name in ("model.py", "compiled.py") and path.parent.name in ("diagnostics", "playful"):
            continue  # the constructor itself, and labels read back from the compile cache
        for node in ast.walk(ast.parse(path.read_text("utf-8"))):
            if isinstance(node, ast.Call) and _callee(node) == "Label":
                direct.append(f"{path.relative_to(REPO)}:{node.lineno}")
    assert not direct, direct

"""Compiling IR statements once into fast callables (never ``eval`` of text).

An expression becomes a closure ``f(inst) -> value`` over a statement
instance: constants fold, a definition parameter reads the instance's
environment, an evaluation calls the instance's bound call for that slot
(cached per tick, so an evaluation runs at most once per tick per statement
instance). Result types are checked where the value is used.
"""

from __future__ import annotations

import operator
from dataclasses import dataclass, field
from typing import Any, Callable

from ..ir.paths import segments
from .bind import BoundEvaluation, BoundLeaf, Bindings

Fn = Callable[[Any], Any]

BOOLEAN, NUMBER = "Boolean", "number"


class EvaluationTypeError(TypeError):
    """An evaluation returned a value of the wrong type (a fault)."""


def is_boolean(value: Any) -> bool:
    """bool, or a numpy Boolean scalar (``numpy.bool_``; its class is named ``bool`` in numpy 2)."""
    if value is True or value is False:
        return True
    kind = type(value)
    return kind.__module__ == "numpy" and kind.__name__ in ("bool_", "bool")


def is_number(value: Any) -> bool:
    kind = type(value)
    if kind is int or kind is float:
        return True
    if kind is bool:
        return False
    dtype = getattr(value, "dtype", None)  # numpy scalars
    return dtype is not None and getattr(value, "ndim", 1) == 0 and dtype.kind in "iuf"


def checker(expected: str, name: str) -> Callable[[Any], Any]:
    test = is_boolean if expected == BOOLEAN else is_number

    def check(value: Any) -> Any:
        if not test(value):
            raise EvaluationTypeError(
                f"evaluation {name!r} returned {type(value).__name__} {value!r}, expected a {expected}")
        return bool(value) if expected == BOOLEAN else value
    return check


_BINARY = {
    "+": operator.add, "-": operator.sub, "*": operator.mul, "/": operator.truediv,
    "<": operator.lt, "<=": operator.le, ">": operator.gt, ">=": operator.ge,
    "==": operator.eq, "!=": operator.ne,
}


@dataclass
class EvalSlot:
    """One distinct evaluation a statement calls, with its config kwargs and result check."""

    index: int
    evaluation: BoundEvaluation
    expected: str
    config: dict[str, Any]  # key -> IR value (literal or {"param": name})


@dataclass
class Location:
    file: str
    line: int
    column: int

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.column}"


@dataclass
class CStatement:
    """A compiled statement, shared by all its instances."""

    node: str
    segment: str                     # its path segment among its siblings (name or name#N)
    targeting: str | None
    leaf: BoundLeaf | None
    definition: "CDefinition | None"
    whenever: Fn | None
    priorities: list[tuple[Fn | None, Fn]]
    constant_priority: float | None  # when the priority needs no evaluation
    transitions: list[tuple[int, Fn]] = field(default_factory=list)  # (target slot, condition)
    config: list[dict[str, Any]] = field(default_factory=list)
    slots: list[EvalSlot] = field(default_factory=list)
    location: Location | None = None
    index: int = 0


@dataclass
class Machine:
    """The state machine of a composite body: member slot indices, initial first."""

    states: list[int]

    @property
    def initial(self) -> int:
        return self.states[0]


@dataclass
class CDefinition:
    """A compiled composite body (a definition, an included root, or the program root)."""

    name: str
    params: dict[str, Any]
    statements: list[CStatement]
    machine: Machine | None = None
    targeted: list[int] = field(default_factory=list)  # slot indices of targeting statements


class _ExpressionCompiler:
    def __init__(self, statement: CStatement, bindings: Bindings) -> None:
        self.statement = statement
        self.bindings = bindings
        self.slot_of: dict[str, int] = {}

    def compile(self, expr: dict[str, Any], expected: str) -> Fn:
        if "number" in expr:
            value = expr["number"]
            return lambda inst: value
        if "bool" in expr:
            value = expr["bool"]
            return lambda inst: value
        if "param" in expr:
            name = expr["param"]
            return lambda inst: inst.env[name]
        if "evaluation" in expr:
            return self.evaluation(expr["evaluation"], expected)
        return self.operation(expr["op"], expr["args"])

    def evaluation(self, name: str, expected: str) -> Fn:
        index = self.slot_of.get(name)
        if index is None:
            index = self.slot_of[name] = len(self.statement.slots)
            config = {c["key"]: c["value"] for c in self.statement.config}
            evaluation = self.bindings.evaluations[name]
            self.statement.slots.append(EvalSlot(
                index, evaluation, expected,
                {k: v for k, v in config.items() if k in evaluation.params}))
        return lambda inst: inst.calls[index]()

    def operation(self, op: str, args: list[dict[str, Any]]) -> Fn:
        if op == "not":
            inner = self.compile(args[0], BOOLEAN)
            return lambda inst: not inner(inst)
        if op == "neg":
            inner = self.compile(args[0], NUMBER)
            return lambda inst: -inner(inst)
        if op in ("and", "or"):
            left, right = self.compile(args[0], BOOLEAN), self.compile(args[1], BOOLEAN)
            if op == "and":
                return lambda inst: left(inst) and right(inst)
            return lambda inst: left(inst) or right(inst)
        left, right = self.compile(args[0], NUMBER), self.compile(args[1], NUMBER)
        fn = _BINARY[op]
        return lambda inst: fn(left(inst), right(inst))


def _conjunction(conditions: list[Fn]) -> Fn | None:
    if not conditions:
        return None
    if len(conditions) == 1:
        return conditions[0]
    return lambda inst: all(c(inst) for c in conditions)


def _constant_priority(priorities: list[dict[str, Any]]) -> float | None:
    if not priorities:
        return 1.0
    if len(priorities) == 1 and priorities[0]["if"] is None and "number" in priorities[0]["value"]:
        return float(priorities[0]["value"]["number"])
    return None


def compile_statement(ir: dict[str, Any], segment: str, bindings: Bindings,
                      definitions: dict[str, "CDefinition"], sources: list[dict]) -> CStatement:
    kind = ir["kind"]
    statement = CStatement(
        node=ir["node"], segment=segment, targeting=ir["targeting"],
        leaf=bindings.leaves.get(ir["node"]) if kind == "leaf" else None,
        definition=definitions.get(ir["node"]) if kind == "definition" else None,
        whenever=None, priorities=[], constant_priority=_constant_priority(ir["priority"]),
        config=ir["config"],
    )
    span = ir["statement_span"]
    statement.location = Location(sources[span[0]]["path"], span[1], span[2])
    compiler = _ExpressionCompiler(statement, bindings)
    statement.whenever = _conjunction([compiler.compile(e, BOOLEAN) for e in ir["whenever"]])
    statement.priorities = [
        (compiler.compile(p["if"], BOOLEAN) if p["if"] is not None else None,
         compiler.compile(p["value"], NUMBER))
        for p in ir["priority"]]
    statement.transitions = [(-1, compiler.compile(s["if"], BOOLEAN)) for s in ir["switch"]]
    return statement


def compile_program(ir: dict[str, Any], bindings: Bindings) -> CDefinition:
    """All composite bodies of the IR, compiled; returns the root."""
    definitions: dict[str, CDefinition] = {}
    for d in ir["definitions"]:
        definitions[d["name"]] = CDefinition(
            d["name"], {p["key"]: _literal(p["value"]) for p in d["params"]}, [])
    bodies = [(definitions[d["name"]], d["statements"]) for d in ir["definitions"]]
    root = CDefinition("", {}, [])
    bodies.append((root, ir["root"]["statements"]))
    for body, statements in bodies:
        names = segments(statements)
        for index, (s, segment) in enumerate(zip(statements, names)):
            compiled = compile_statement(s, segment, bindings, definitions, ir["sources"])
            compiled.index = index
            body.statements.append(compiled)
            if compiled.targeting is not None:
                body.targeted.append(index)
        _machine(body, statements)
    return root


def _machine(body: CDefinition, statements: list[dict[str, Any]]) -> None:
    members: set[int] = set()
    index_of = {}
    for i, s in enumerate(statements):
        index_of.setdefault(s["node"], []).append(i)
    for i, s in enumerate(statements):
        if not s["switch"]:
            continue
        members.add(i)
        compiled = body.statements[i]
        resolved = []
        for (_, condition), switch in zip(compiled.transitions, s["switch"]):
            (target,) = index_of[switch["to"]]  # the checker guarantees exactly one sibling
            members.add(target)
            resolved.append((target, condition))
        compiled.transitions = resolved
    if members:
        body.machine = Machine(sorted(members))


def _literal(value: dict[str, Any]) -> Any:
    for kind in ("number", "string", "bool", "name"):
        if kind in value:
            return value[kind]
    raise ValueError(f"not a literal config value: {value}")


def config_value(value: dict[str, Any], env: dict[str, Any]) -> Any:
    """A config value at an instance: literals as they are, ``{"param": p}`` from the environment."""
    if "param" in value:
        return env[value["param"]]
    return _literal(value)

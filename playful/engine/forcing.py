"""Forced values (docs/web.md): an evaluation, or a clause's condition, held at a value until
released — "what if the ball were seen" — or made to raise (fault injection).

A :class:`Force` names the statement instances it applies to by a path pattern (``**``: all)
and either an evaluation (every call of it there gives ``value``) or a clause of theirs
(``whenever``, ``switch#N``, or the condition of ``priority#N``: held true or false). With
``fault`` the evaluation or condition raises :class:`ForcedFault` instead, a fault of its
statement like any other (traced ``fault``, PF901, the back-off).

Nothing is on the engine's path until something is forced: a forced evaluation replaces the
function of the matching instances' bound calls (new instances get it as they are spawned);
a forced clause replaces its statement's compiled closure by one that looks the instance's
path up. Releasing puts the originals back. Forces are set between two ticks (the page's
commands), so a tick never sees half of one.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Any, Callable

from ..ir.paths import any_key_pattern, compile_pattern
from .breaks import path_problem, statement_paths
from .compile import BOOLEAN, is_boolean, is_number
from .instances import walk_instances

CLAUSE = re.compile(r"whenever|(priority|switch)#([1-9][0-9]{0,5})")
_MISSING = object()


class ForceError(ValueError):
    """A force that cannot apply (the message says why)."""


class ForcedFault(Exception):
    """Raised in place of a forced evaluation or condition (fault injection)."""


@dataclass(frozen=True)
class Force:
    """What to force where: an ``evaluation`` or a ``clause`` at the statement instances whose
    path matches ``path``; ``value``, or ``fault`` (the message of the :class:`ForcedFault`)."""

    path: str = "**"
    evaluation: str | None = None
    clause: str | None = None
    value: Any = None
    fault: str | None = None

    @property
    def target(self) -> tuple[str, str | None, str | None]:
        """What it holds (a later force of the same target replaces it; release names it)."""
        return (self.path, self.evaluation, self.clause)

    def as_fields(self) -> dict[str, Any]:
        fields: dict[str, Any] = {"path": self.path}
        if self.evaluation is not None:
            fields["evaluation"] = self.evaluation
        if self.clause is not None:
            fields["clause"] = self.clause
        if self.fault is not None:
            fields["fault"] = self.fault
        else:
            fields["value"] = self.value
        return fields


def checked_force(program_root, bindings, *, path: Any = "**", evaluation: Any = None, clause: Any = None,
                  value: Any = None, fault: Any = None, release: bool = False) -> Force:
    """A force of the program (``program_root``: its compiled root body, ``bindings``: its
    evaluations), or a :class:`ForceError` that says what is wrong with it."""
    if not isinstance(path, str) or path_problem(path) is not None:
        raise ForceError(f"force: {path!r} is not a path pattern ({path_problem(path) if isinstance(path, str) else 'text'})")
    if (evaluation is None) == (clause is None):
        raise ForceError("force: name an evaluation or a clause (whenever, priority#N, switch#N), one of them")
    if fault is not None and (not isinstance(fault, str) or len(fault) > 1000):
        raise ForceError("force: a fault is a message (text, at most 1000 characters)")
    pattern = any_key_pattern(path)
    statements = [s for p, s in statement_paths(program_root) if pattern.match(p)]
    if not statements:
        raise ForceError(f"force: {path!r} matches no statement of the program")
    if evaluation is not None:
        found = bindings.evaluations.get(evaluation) if isinstance(evaluation, str) else None
        if found is None:
            raise ForceError(f"force: the program has no evaluation {evaluation!r}")
        uses = [slot for s in statements for slot in s.slots if slot.evaluation.name == evaluation]
        if not uses:
            raise ForceError(f"force: no statement matching {path!r} evaluates {evaluation!r}")
        if not release and fault is None:
            expected = uses[0].expected
            if not (is_boolean(value) if expected == BOOLEAN else is_number(value) and value == value):
                raise ForceError(f"force: {evaluation!r} gives a {expected}, not {value!r}")
        return Force(path, evaluation, None, None if fault is not None else value, fault)
    if not isinstance(clause, str) or not CLAUSE.fullmatch(clause):
        raise ForceError(f"force: a clause is whenever, priority#N or switch#N, not {clause!r}")
    if not any(_closure(s, clause, None) is not _MISSING for s in statements):
        raise ForceError(f"force: no statement matching {path!r} has a {clause} condition")
    if not release and fault is None and not is_boolean(value):
        raise ForceError(f"force: a condition is held true or false, not {value!r}")
    return Force(path, None, clause, None if fault is not None else bool(value), fault)


def _closure(statement, clause: str, default: Any) -> Any:
    """The condition closure a clause names (``_MISSING`` when the statement has none)."""
    if clause == "whenever":
        return statement.whenever if statement.whenever is not None else _MISSING
    kind, _, number = clause.partition("#")
    n = int(number) - 1
    if kind == "switch":
        return statement.transitions[n][1] if n < len(statement.transitions) else _MISSING
    if statement.constant_priority is not None or n >= len(statement.priorities):
        return _MISSING  # a constant priority is never evaluated
    condition = statement.priorities[n][0]
    return condition if condition is not None else default


class Forcing:
    """The forces of one engine: :meth:`set` and :meth:`release`, applied at once."""

    def __init__(self, engine) -> None:
        self.engine = engine
        self.forces: tuple[Force, ...] = ()
        self._calls: dict[Any, Callable] = {}        # bound call -> its own function
        self._clauses: dict[int, tuple[Any, tuple]] = {}  # id(statement) -> (statement, its plain clauses)
        self._hooked = False

    def set(self, force: Force) -> None:
        """Hold ``force`` (in place of one of the same target)."""
        self.forces = tuple(f for f in self.forces if f.target != force.target) + (force,)
        self.refresh()

    def release(self, target: tuple) -> bool:
        """Let go of the force of ``target``; False when none holds it."""
        kept = tuple(f for f in self.forces if f.target != target)
        if len(kept) == len(self.forces):
            return False
        self.forces = kept
        self.refresh()
        return True

    # -- applying
    def refresh(self) -> None:
        """Put every original back, then apply the forces (in order: a later one wins)."""
        self._hook()
        for call, fn in self._calls.items():
            call.fn = fn
        self._calls.clear()
        for statement, plain in self._clauses.values():
            self._install(statement, plain)
        self._clauses.clear()
        if any(f.evaluation is not None for f in self.forces):
            self._force_calls(walk_instances(self.engine.root))
        clause_forces = [(compile_pattern(f.path), f) for f in self.forces if f.clause is not None]
        if clause_forces:
            self._force_clauses(clause_forces)

    def _hook(self) -> None:
        if self._hooked:
            return
        self._hooked = True
        self.engine.tree.spawned.append(self._spawned)
        self.engine.on_reload.append(self._reloaded)

    def _reloaded(self, engine, report) -> None:
        self._calls.clear()      # the old tree's: gone with it
        self._clauses.clear()
        if self.forces:
            self.refresh()

    def _spawned(self, inst) -> None:
        if any(f.evaluation is not None for f in self.forces):
            self._force_calls(_subtree(inst))

    def _force_calls(self, pairs) -> None:
        forces = [(compile_pattern(f.path), f) for f in self.forces if f.evaluation is not None]
        for _, inst in pairs:
            chosen = {}
            for regex, force in forces:
                if regex.match(inst.path):
                    chosen[force.evaluation] = force
            if not chosen:
                continue
            for index, slot in enumerate(inst.statement.slots):
                force = chosen.get(slot.evaluation.name)
                if force is not None:
                    call = inst.calls[index].__self__  # the EvaluationCall behind the bound method
                    self._calls.setdefault(call, call.fn)
                    call.fn = _forced_function(force)

    def _force_clauses(self, forces: list[tuple[re.Pattern[str], Force]]) -> None:
        for _, statement in statement_paths(self.engine.root.body):
            if id(statement) in self._clauses:  # a definition's body, met again where it is used again
                continue
            mine = [(regex, f) for regex, f in forces if _closure(statement, f.clause, True) is not _MISSING]
            if not mine:
                continue
            plain = self._plain(statement)
            self._clauses[id(statement)] = (statement, plain)
            self._install(statement, _forced_clauses(statement, plain, mine))

    def _plain(self, statement) -> tuple:
        recorder = self.engine.values
        plain = recorder.plain_clauses(statement) if recorder is not None else None
        return plain if plain is not None else (statement.whenever, statement.priorities, statement.transitions)

    def _install(self, statement, clauses: tuple) -> None:
        recorder = self.engine.values
        if recorder is not None and recorder.replace_clauses(statement, clauses):
            return
        statement.whenever, statement.priorities, statement.transitions = clauses


def _subtree(inst):
    yield inst.composite, inst
    if inst.child is not None:
        yield from walk_instances(inst.child)


def _forced_function(force: Force) -> Callable[..., Any]:
    value, fault = force.value, force.fault
    if fault is not None:
        def raising(**_: Any) -> Any:
            raise ForcedFault(fault)
        return raising
    return lambda **_: value


def _forced_clauses(statement, plain: tuple, forces: list[tuple[re.Pattern[str], Force]]) -> tuple:
    """The statement's (whenever, priorities, transitions) with the forced conditions in."""
    whenever, priorities, transitions = plain
    by_clause: dict[str, list] = {}
    for regex, force in forces:
        by_clause.setdefault(force.clause, []).append((regex, force))
    if "whenever" in by_clause:
        whenever = _forced_condition(whenever, by_clause["whenever"])
    priorities = [(_forced_condition(condition, by_clause[f"priority#{n}"])
                   if f"priority#{n}" in by_clause else condition, value)
                  for n, (condition, value) in enumerate(priorities, 1)]
    transitions = [(target, _forced_condition(condition, by_clause[f"switch#{n}"])
                    if f"switch#{n}" in by_clause else condition)
                   for n, (target, condition) in enumerate(transitions, 1)]
    return whenever, priorities, transitions


def _forced_condition(fn: Callable | None, forces: list[tuple[re.Pattern[str], Force]]) -> Callable:
    """``fn`` (None: a condition that always holds) where no force applies; a forced
    instance's value (or its fault) where one does, the last that matches its path."""
    chosen: dict[str, Force | None] = {}

    def forced(inst):
        path = inst.path
        force = chosen.get(path, _MISSING)
        if force is _MISSING:
            force = next((f for regex, f in reversed(forces) if regex.match(path)), None)
            if len(chosen) < 10_000:
                chosen[path] = force
        if force is None:
            return fn(inst) if fn is not None else True
        if force.fault is not None:
            raise ForcedFault(force.fault)
        return force.value
    return forced

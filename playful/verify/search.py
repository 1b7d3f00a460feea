"""The breadth-first walk of abstract states, with a SAT solver deciding each tick.

An abstract state is what the engine carries from one tick to the next that matters
to activation and arbitration: how many keys of each targeted type live (in creation
order), the current state of each *tracked* machine (``NOT_STARTED`` before its
first active tick) and, when faults are free, which leaves may have run so far (only
their hooks can have raised, so only they may back off). The walk starts from the
empty memory; from a state, memory
events (any deletions, then new keys up to the bound) give the tree of the tick, and
the solver answers what the tick can do: reach a goal (a property's bad or wanted
tick), and which tracked machine states it can leave behind. Breadth first, so the
first goal found is at the fewest ticks: the shortest counterexample.
"""

from __future__ import annotations

import itertools
from collections import deque
from dataclasses import dataclass
from typing import Callable, Iterator

from ..ir import model as ir
from . import cnf
from .cnf import FALSE, TRUE, Clauses, Lit
from .encode import NOT_STARTED, TickEncoding
from .tree import KeyRef, Tree, build_tree, targeted_types

Counts = tuple[int, ...]
Place = tuple[str, tuple[KeyRef, ...]]  # a leaf instance: its path template and its keys


@dataclass(frozen=True)
class Event:
    """The memory events before a tick: per type, the ranks deleted and how many keys are new."""

    deleted: tuple[tuple[int, ...], ...]
    added: tuple[int, ...]

    @property
    def empty(self) -> bool:
        return not any(self.deleted) and not any(self.added)


@dataclass(frozen=True)
class State:
    """Before a tick's step: the tree's counts and the tracked machines' states
    (composite index in that tree -> value)."""

    counts: Counts
    machines: tuple[tuple[int, int], ...]
    first: bool = False
    fresh: tuple[tuple[str, int], ...] = ()  # the keys new at this tick (their instances just made)
    ran: frozenset[Place] | None = None      # the leaves that may have run before it (None: faults off)


@dataclass
class Step:
    """One tick of a found run: the memory events applied first, the state stepped from,
    and the tracked machines' states it leaves (None at the run's last tick)."""

    event: Event
    state: State
    after: dict[int, int] | None = None


@dataclass(eq=False)
class Found:
    """A run reaching goals: its ticks (``steps[-1]`` is the tick they hold in) and the
    literal, in that tick's encoding, of every goal the run reaches there."""

    steps: list[Step]
    goal: Lit = "T"


@dataclass
class Outcome:
    """What one search found: per goal, a run or None; ``bound`` names the limit reached."""

    found: dict[str, Found | None]
    states: int
    bound: str | None = None


class Stopped(Exception):
    """The verification was asked to stop (a time bound, or a newer text to verify)."""


class Model:
    """A program's trees and tick encodings, made once per tuple of key counts. ``stop``,
    asked before every solve, ends the verification (:class:`Stopped`) when it says so."""

    def __init__(self, program: ir.Program, instances: int = 2, backend: str | None = None,
                 stop: Callable[[], bool] | None = None) -> None:
        self.stop = stop
        self.program = program
        self.instances = instances
        self.types = targeted_types(program)
        self.backend_name = backend
        self._encodings: dict[Counts, tuple[TickEncoding, Clauses]] = {}
        self._trees: dict[Counts, Tree] = {}
        self._kept: dict[tuple, list] = {}
        self.solves = 0

    def tree(self, counts: Counts) -> Tree:
        tree = self._trees.get(counts)
        if tree is None:
            tree = self._trees[counts] = build_tree(self.program, dict(zip(self.types, counts)))
        return tree

    def largest(self) -> Tree:
        return self.tree(tuple(self.instances for _ in self.types))

    def assumptions(self, state: State, faults: bool) -> list[int]:
        """The assumptions of a tick from ``state``."""
        enc = self.encoding(state.counts)
        raised = None
        if state.ran is not None:
            raised = {leaf.index: (leaf.template, leaf.keys) in state.ran for leaf in self.kept(state)}
        return enc.assumptions(dict(state.machines), faults, state.first, state.fresh, raised)

    def kept(self, state: State) -> list:
        """The leaves of the state's tree whose having run the walk keeps (:func:`kept_leaves`)."""
        key = (state.counts, tuple(index for index, _ in state.machines))
        known = self._kept.get(key)
        if known is None:
            known = self._kept[key] = kept_leaves(self.tree(state.counts), set(key[1]))
        return known

    def encoding(self, counts: Counts) -> TickEncoding:
        known = self._encodings.get(counts)
        if known is None:
            backend = cnf.make_backend(self.backend_name) if self.backend_name else cnf.make_backend()
            clauses = Clauses(backend)
            enc = TickEncoding(self.program, self.tree(counts), clauses)
            # a run found should fault only where it must: its replay then has few faults to make
            clauses.backend.prefer([-lit for lit in enc.fault.values() if lit not in (TRUE, FALSE)])
            known = self._encodings[counts] = (enc, clauses)
        return known[0]

    def solve(self, enc: TickEncoding, assumptions: list[int]) -> bool:
        if self.stop is not None and self.stop():
            raise Stopped
        self.solves += 1
        return enc.c.backend.solve(assumptions)

    # -- memory events
    def events(self, counts: Counts) -> list[Event]:
        per_type = []
        for n in counts:
            options = []
            for size in range(n + 1):
                for deleted in itertools.combinations(range(n), size):
                    for added in range(self.instances - (n - size) + 1):
                        options.append((deleted, added))
            per_type.append(options)
        return [Event(tuple(o[0] for o in combo), tuple(o[1] for o in combo))
                for combo in itertools.product(*per_type)]

    def apply(self, counts: Counts, machines: dict[int, int], event: Event, first: bool = False,
              ran: frozenset[Place] | None = None) -> State:
        """The state before the tick after ``event``: kept keys renumbered, new ones last,
        machines of new instances not started, leaves of deleted instances forgotten."""
        old = self.tree(counts)
        new_counts = tuple(n - len(d) + a for n, d, a in zip(counts, event.deleted, event.added))
        new = self.tree(new_counts)
        renumber = {}
        for t, (n, deleted) in enumerate(zip(counts, event.deleted)):
            kept = [r for r in range(n) if r not in deleted]
            for new_rank, old_rank in enumerate(kept):
                renumber[(self.types[t], new_rank)] = (self.types[t], old_rank)
        by_place = {(c.template, c.keys): c.index for c in old.composites}
        out = {}
        tracked_templates = {old.composites[i].template for i in machines}
        for comp in new.machines:
            if comp.template not in tracked_templates:
                continue
            if any(k not in renumber for k in comp.keys):
                out[comp.index] = NOT_STARTED
                continue
            before = by_place[(comp.template, tuple(renumber[k] for k in comp.keys))]
            out[comp.index] = machines[before]
        fresh = tuple((t, n - len(d) + i) for t, n, d, a in zip(self.types, counts, event.deleted, event.added)
                      for i in range(a))
        if ran is not None and not event.empty:
            newer = {old: new for new, old in renumber.items()}
            ran = frozenset((template, tuple(newer[k] for k in keys)) for template, keys in ran
                            if all(k in newer for k in keys))
        return State(new_counts, tuple(sorted(out.items())), first, fresh, ran)


Goal = Callable[[TickEncoding], Lit]


def search(model: Model, tracked: set[str], goals: dict[str, Goal], *, faults: bool, ran: bool = False,
           max_states: int = 100_000, max_ticks: int | None = None) -> Outcome:
    """Breadth first from the empty memory until every goal is found or no new state is left.

    ``tracked``: the templates of the machines whose states the walk keeps; ``ran``: with
    faults, whether it keeps which leaves may have run (else any leaf may back off at any
    tick but its first). At each state one solve finds a tick reaching some goal still
    pending and collects every pending
    goal it reaches (they share that run), until no tick reaches one: the goals of a
    program are found together, not one walk each."""
    found: dict[str, Found | None] = {name: None for name in goals}
    pending = dict(goals)
    if not model.types:  # one tree: a goal it cannot reach at all needs no walk
        pending = {name: goal for name, goal in goals.items() if goal(model.encoding(())) != FALSE}
    zero = tuple(0 for _ in model.types)
    start = {c.index: NOT_STARTED for c in model.tree(zero).machines if c.template in tracked}
    parent: dict[State, tuple[State | None, dict | None, Event]] = {}
    queue: deque[tuple[State, int]] = deque()
    for event in model.events(zero):
        state = model.apply(zero, start, event, first=True, ran=frozenset() if faults and ran else None)
        if state not in parent:
            parent[state] = (None, None, event)
            queue.append((state, 0))
    bound = None
    while queue and pending:
        state, depth = queue.popleft()
        enc = model.encoding(state.counts)
        assumptions = model.assumptions(state, faults)
        for names, lit in reach(model, enc, assumptions, pending):
            run = Found(_path(parent, state), lit)
            for name in names:
                found[name] = run
                del pending[name]
        if not pending:
            break
        if max_ticks is not None and depth + 1 >= max_ticks:
            bound = f"{max_ticks} ticks"
            continue
        for after in successors(model, enc, assumptions, state):
            ran = None
            if state.ran is not None:  # the leaves a tick leaving these machine states can run
                leaving = [enc.machines[index].after[value] for index, value in after.items()]
                ran = state.ran | runnable(model, state, assumptions + leaving, state.ran)
            for event in model.events(state.counts):
                nxt = model.apply(state.counts, after, event, ran=ran)
                if nxt not in parent:
                    if len(parent) >= max_states:
                        bound = f"{max_states} abstract states"
                        break
                    parent[nxt] = (state, after, event)
                    queue.append((nxt, depth + 1))
    return Outcome(found, len(parent), bound if pending and bound else None)


def reach(model: Model, enc: TickEncoding, assumptions: list[int], pending: dict[str, Goal]
          ) -> list[tuple[list[str], Lit]]:
    """The pending goals one tick from this state reaches, in groups that one tick reaches
    together: (their names, the literal of all of them)."""
    lits = {name: goal(enc) for name, goal in pending.items()}
    return [(list(hit), enc.c.and_(list(hit.values()))) for hit in _covering(model, enc, assumptions, lits)]


def runnable(model: Model, state: State, assumptions: list[int], known: frozenset[Place]) -> set[Place]:
    """The leaves not in ``known`` that run in some tick from this state (found together:
    one solve collects every leaf its tick runs, the solver told to try them running)."""
    enc = model.encoding(state.counts)
    lits = {(leaf.template, leaf.keys): enc.run[leaf.index] for leaf in model.kept(state)
            if (leaf.template, leaf.keys) not in known}
    return {place for hit in _covering(model, enc, assumptions, lits) for place in hit}


def _covering(model: Model, enc: TickEncoding, assumptions: list[int], lits: dict) -> Iterator[dict]:
    """Groups of ``lits`` (key -> literal) that one tick makes true together, each ``{key:
    literal}`` yielded as its solve finds it, until no tick makes another true: one solve per
    group, the solver told to try them true."""
    c = enc.c
    lits = {key: lit for key, lit in lits.items() if lit != FALSE}
    c.backend.prefer([lit for lit in lits.values() if lit != TRUE])
    while lits:
        guard = c.var()
        c.clause([-guard, *lits.values()])
        sat = model.solve(enc, assumptions + [guard])
        hit = [key for key, lit in lits.items() if c.value(lit)]
        c.clause([-guard])
        if not sat:
            return
        yield {key: lits.pop(key) for key in hit}


def kept_leaves(tree: Tree, tracked: set[int]) -> list:
    """The leaves whose having run the walk keeps: those whose back-off can change what
    others do (they hold a resource, or are a state, whose back-off keeps its machine in it)
    and whose every machine above is tracked (``tracked``: composite indices). Another
    leaf's back-off only keeps itself from running, which adds no run of any other leaf;
    a leaf below a machine the walk leaves free may be active at any tick anyway. The walk
    lets the leaves it does not keep back off at any tick but their first."""
    out = []
    for leaf in tree.leaves:
        if not (leaf.resources or leaf.is_state):
            continue
        machines = [a.composite.index for a in tree.ancestors(leaf) if a.composite.machine is not None]
        if all(index in tracked for index in machines):
            out.append(leaf)
    return out


def successors(model: Model, enc: TickEncoding, assumptions: list[int], state: State) -> list[dict[int, int]]:
    """Every combination of tracked machine states a tick from ``state`` can leave."""
    tracked = [index for index, _ in state.machines]
    if not tracked:
        return [{}]
    c = enc.c
    guard = c.var()
    out = []
    while model.solve(enc, assumptions + [guard]):
        after = {}
        for index in tracked:
            mv = enc.machines[index]
            after[index] = next(v for v, lit in mv.after.items() if c.value(lit))
        out.append(after)
        c.clause([-guard] + [-enc.machines[i].after[v] for i, v in after.items()])
    c.clause([-guard])
    return out


def _path(parent: dict, state: State) -> list[Step]:
    steps = []
    current: State | None = state
    after = None
    while current is not None:
        before, leading, event = parent[current]
        steps.append(Step(event, current, after))
        current, after = before, leading
    return steps[::-1]


def tick_model(model: Model, step: Step, goal: Lit | None, faults: bool, extra: list[Lit] = ()) -> bool:
    """Solve one tick of a found run again (leaving the machine states the run goes on from,
    or reaching the goal, and ``extra``), leaving its model in the solver for the inputs to be
    read; False when ``extra`` cannot be had."""
    enc = model.encoding(step.state.counts)
    assumptions = model.assumptions(step.state, faults)
    if goal is not None and goal not in ("T", "F"):
        assumptions.append(goal)
    for index, value in (step.after or {}).items():
        assumptions.append(enc.machines[index].after[value])
    assumptions.extend(lit for lit in extra if lit != "T")
    if "F" in extra:
        return False
    return model.solve(enc, assumptions)

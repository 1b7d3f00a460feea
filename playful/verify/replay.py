"""From a run the search found to the engine itself: concrete inputs, replayed, traced.

Each tick of the run is solved again; its model gives every Boolean evaluation's value
per statement instance, and the comparisons and priority ranks that numbers must
produce, which :func:`_numbers` turns into concrete numbers (checked in Python's
float arithmetic, as the engine computes). Then the program runs lock-step under
:class:`playful.testing.Scenario`: every evaluation answers the run's value for the
instance asking (by its path) at that tick, keys are pushed and deleted at the run's
ticks, a statement faults where the run says, and every leaf is a stand-in with the
original's resources (leaf code does not take part in activation or arbitration).
The run is confirmed when the engine runs the same leaves at every tick.
"""

from __future__ import annotations

import io
import itertools
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

from ..api import Key, Leaf
from ..ir import model as ir
from .cnf import FALSE, TRUE, Lit
from .encode import NOT_STARTED, Option, TickEncoding
from .search import Found, Model, tick_model
from .tree import KeyRef, StatementNode

MAX_COMBINATIONS = 4096
BACKOFF_SECONDS = 1.0  # the engine's fault back-off (RunOptions.fault_backoff), which replays use


class StandIn(Leaf):
    """Does nothing; claims the resources of the leaf it replaces."""


class InjectedFault(Exception):
    """A fault the verifier's run has a statement raise."""


@dataclass
class Tick:
    """The inputs of one tick of a run, and the leaves the abstraction says run."""

    t: float
    pushes: list[str] = field(default_factory=list)      # keys "type:id"
    deletes: list[str] = field(default_factory=list)
    values: dict[tuple[str, str], Any] = field(default_factory=dict)  # (instance path, evaluation)
    faults: list[str] = field(default_factory=list)      # instance paths, faulted before the tick
    raising: set[str] = field(default_factory=set)       # instance paths whose evaluation raises
    running: set[str] = field(default_factory=set)
    unfaithful: bool = False   # a leaf backs off after it, though it could not have raised in it


@dataclass
class Replay:
    """A replayed run: its ticks, whether the engine agreed, the engine's running leaves per
    tick, what it reached, and the trace text."""

    ticks: list[Tick]
    confirmed: bool
    engine_running: list[set[str]]
    ran_statements: set[tuple[str, int]]
    entered_states: set[tuple[str, int]]
    mismatch: str | None = None
    render: Callable[[], str] | None = field(default=None, repr=False)
    _trace: str | None = field(default=None, repr=False)

    @property
    def trace(self) -> str:
        """The run's trace (JSONL, docs/trace.md): the same lock-step run made again, traced
        (a trace is made only for a run someone reads)."""
        if self._trace is None:
            self._trace = self.render() if self.render is not None else ""
        return self._trace


def concrete_run(model: Model, found: Found, faults: bool, frequency: float) -> list[Tick]:
    """The inputs of every tick of ``found``, with the keys named by creation ("1", "2", ...).

    The walk keeps only the machines a property needs (the others may be in any state at
    every tick) and lets a leaf that may have run back off at any later tick; the engine
    is exact about both. So the run is made concrete tick by tick from the first: every
    machine in the state the ticks before left it, a leaf backing off only when it ran or
    backed off at the tick before (its hook raised there), and the run's own tracked
    machines, goal and needed faults kept. When no tick can be had so, the run's ticks as
    the walk found them (a tick that needs an impossible fault marked ``unfaithful``)."""
    ticks, names = _memory_events(model, found, frequency)
    needs = _needed_faults(model, found, faults, names, ticks)
    exact = _exact_run(model, found, faults, names, ticks, needs, frequency)
    return exact if exact is not None else ticks


def _needed_faults(model: Model, found: Found, faults: bool, names, ticks: list[Tick]) -> list[set[str]]:
    """Solved from the last tick back: a leaf backing off from a fault at a tick must run or
    back off at the tick before (its hook raised there), as in the engine; a tick that cannot
    have it so is solved without (and marked ``unfaithful``). Per tick, the leaves (by path)
    that must run or back off in it; ``ticks`` get the inputs found."""
    needs: list[set[str]] = [set() for _ in found.steps]
    need: set[str] = set()
    for k in reversed(range(len(found.steps))):
        step = found.steps[k]
        enc = model.encoding(step.state.counts)
        goal = found.goal if k == len(found.steps) - 1 else None
        c = enc.c
        paths = enc.tree.paths(names[k])
        needs[k] = need
        extra = [c.or_([enc.run[leaf.index], enc.fault[leaf.index]]) for leaf in enc.tree.leaves
                 if paths[leaf.index] in need]
        # the leaves the walk keeps no account of may back off at any tick, but seldom must:
        # first without (the faults of the ticks before then stay those the run needs)
        kept = {leaf.index for leaf in model.kept(step.state)}
        quiet = [c.neg(enc.fault[leaf.index]) for leaf in enc.tree.leaves if leaf.index not in kept]
        if not any(tick_model(model, step, goal, faults, lits) for lits in (extra + quiet, extra)):
            if not tick_model(model, step, goal, faults):  # pragma: no cover - a bug
                raise RuntimeError("a found run does not solve again")
            ticks[k].unfaithful = True
        _read_tick(enc, names[k], ticks[k])
        leaves = {paths[leaf.index] for leaf in enc.tree.leaves}
        need = {path for path in ticks[k].faults if path in leaves}
    return needs


def _exact_run(model: Model, found: Found, faults: bool, names, found_ticks: list[Tick],
               needs: list[set[str]], frequency: float) -> list[Tick] | None:
    """The run's ticks with every machine and every fault as the engine has them (see
    :func:`concrete_run`): a statement backs off for the engine's whole back-off once it
    faulted, and no statement faults that the run does not need to; None when some tick
    cannot be had so."""
    backoff = round(BACKOFF_SECONDS * frequency) - 1  # ticks surely backing off (from the first)
    machines: dict[str, int] = {}    # a machine's composite path -> its state after the tick before
    hot: set[str] = set()            # the leaves that ran or backed off at the tick before
    since: dict[str, int] = {}       # a statement instance backing off -> the tick it began
    out = []
    last = len(found.steps) - 1
    for k, step in enumerate(found.steps):
        enc = model.encoding(step.state.counts)
        tree, c = enc.tree, enc.c
        paths = tree.paths(names[k])
        values = {comp.index: machines.get(comp.path(names[k]), NOT_STARTED) for comp in tree.machines}
        raised = {leaf.index: paths[leaf.index] in hot for leaf in tree.leaves}
        assumptions = enc.assumptions(values, faults, step.state.first, step.state.fresh, raised)
        wanted = [enc.machines[index].after[value] for index, value in (step.after or {}).items()]
        if k == last:
            wanted.append(found.goal)
        backing = {node.index for node in tree.statements  # within a back-off begun before
                   if paths[node.index] in since and k - since[paths[node.index]] < backoff}
        wanted += [enc.fault[index] for index in backing]
        kept = {leaf.index for leaf in model.kept(step.state)}
        needed = [c.or_([enc.run[leaf.index], enc.fault[leaf.index]])  # those the walk kept first
                  for leaf in sorted(tree.leaves, key=lambda leaf: leaf.index not in kept)
                  if paths[leaf.index] in needs[k]]
        faulted = {*found_ticks[k].faults, *found_ticks[k].raising, *(paths[index] for index in backing)}
        quiet = [c.neg(enc.fault[node.index]) for node in tree.statements if paths[node.index] not in faulted]
        calm = [c.neg(enc.fault[node.index]) for node in tree.statements if node.index not in backing]
        if not _solve_keeping(model, enc, assumptions, wanted, [calm + needed, quiet + needed, needed]):
            return None
        tick = Tick(found_ticks[k].t, found_ticks[k].pushes, found_ticks[k].deletes)
        _read_tick(enc, names[k], tick)
        out.append(tick)
        machines = {comp.path(names[k]): next(v for v, lit in enc.machines[comp.index].after.items()
                                              if c.value(lit)) for comp in tree.machines}
        now_faulted = {paths[node.index] for node in tree.statements if c.value(enc.fault[node.index])}
        since = {path: since.get(path, k) for path in now_faulted}
        hot = tick.running | (now_faulted & {paths[leaf.index] for leaf in tree.leaves})
    return out


def _solve_keeping(model: Model, enc: TickEncoding, assumptions: list[int], wanted: list[Lit],
                   wishes: list[list[Lit]]) -> bool:
    """Solve for ``wanted`` and the first of ``wishes`` it can have (else as much of the
    last, in its order, as it can: the faults the later ticks were found with, which they
    perhaps do without), leaving that model in the solver; False when ``wanted`` cannot be had."""
    def solve(lits: list[Lit]) -> bool:
        return FALSE not in lits and model.solve(enc, assumptions + [lit for lit in lits if lit != TRUE])

    if any(solve(wanted + wish) for wish in wishes):
        return True
    kept: list[Lit] = []
    for lit in wishes[-1]:
        if solve(wanted + kept + [lit]):
            kept.append(lit)
    return solve(wanted + kept)


def _memory_events(model: Model, found: Found, frequency: float) -> tuple[list[Tick], list[dict[KeyRef, str]]]:
    """Each tick with its pushes and deletes, and the names of the keys live in it."""
    live: dict[str, list[str]] = {t: [] for t in model.types}
    serial = {t: 0 for t in model.types}
    ticks, names = [], []
    for k, step in enumerate(found.steps):
        tick = Tick(k / frequency)
        for t, deleted, added in zip(model.types, step.event.deleted, step.event.added):
            for rank in deleted:
                tick.deletes.append(f"{t}:{live[t][rank]}")
            live[t] = [ident for r, ident in enumerate(live[t]) if r not in deleted]
            for _ in range(added):
                serial[t] += 1
                live[t].append(str(serial[t]))
                tick.pushes.append(f"{t}:{serial[t]}")
        ticks.append(tick)
        names.append({(t, r): ident for t in model.types for r, ident in enumerate(live[t])})
    return ticks, names


def _read_tick(enc: TickEncoding, names: dict[KeyRef, str], tick: Tick) -> None:
    c = enc.c
    paths = enc.tree.paths(names)
    for node in enc.tree.statements:
        path = paths[node.index]
        if c.value(enc.fault[node.index]):
            mv = enc.machines.get(node.composite.index)
            evaluated = enc.raises(node) or (node.statement.switch and mv is not None
                                             and c.value(mv.before.get(node.position, FALSE)))
            (tick.raising.add if evaluated else tick.faults.append)(path)
        if node.is_leaf and c.value(enc.run[node.index]):
            tick.running.add(path)
        atoms = enc.atoms[node.index]
        if not c.value(enc.active_composite(node.composite)):
            continue  # the engine evaluates nothing of it
        for name, lit in atoms.booleans.items():
            tick.values[(path, name)] = c.value(lit)
        tick.values.update(((path, name), value) for name, value in _numbers(enc, node).items())


def _numbers(enc: TickEncoding, node: StatementNode) -> dict[str, float]:
    """Numbers for the instance's numeric evaluations that give the model's comparisons and
    priority (the closest found to its rank); {} when it needs none."""
    program = enc.program
    names = sorted({e.name for root in ir.statement_expressions(node.statement) for e in ir.walk_expr(root)
                    if type(e) is ir.EvaluationRef and program.evaluations[e.name].returns != "bool"
                    and e.name not in enc.constant_evaluations})
    if not names:
        return {}
    c = enc.c
    env = enc.envs[node.composite.index]
    atoms = enc.atoms[node.index]
    wanted = [(expr, c.value(lit)) for expr, lit in atoms.comparisons]
    option = next((o for o in atoms.options if c.value(o.select)), None)
    target = _position_value(enc, node, option) if option is not None and option.constant is None else None
    candidates = _candidates(node.statement, env, target)
    best, best_score = {n: 0.0 for n in names}, math.inf
    for combo in itertools.islice(itertools.product(candidates, repeat=len(names)), MAX_COMBINATIONS):
        values = dict(zip(names, combo))
        try:
            if any(bool(_evaluate(e, env, values)) != want for e, want in wanted):
                continue
            score = 0.0
            if target is not None and option.expr is not None:
                got = _evaluate(option.expr, env, values)
                if c.value(option.nonneg) != (not got < 0):
                    continue
                score = abs(got - target)
        except (ZeroDivisionError, OverflowError, TypeError):
            continue
        if score < best_score:
            best, best_score = values, score
            if score == 0:
                break
    return best


def _candidates(statement: ir.Statement, env: dict[str, Any], target: float | None) -> list[float]:
    constants = {0.0, 1.0, -1.0}
    for root in ir.statement_expressions(statement):
        for e in ir.walk_expr(root):
            if type(e) is ir.Number:
                constants.add(float(e.value))
            elif type(e) is ir.ParamRef and isinstance(env.get(e.name), (int, float)):
                constants.add(float(env[e.name]))
    out = set()
    for value in constants:
        out.update((value, value - 0.5, value + 0.5, value * 2, -value))
    if target is not None:
        out.add(float(target))
    return sorted(out, key=lambda v: (v != target, abs(v), v))


def _position_value(enc: TickEncoding, node: StatementNode, option: Option) -> float:
    """The number the option's rank position stands for (between its neighbouring constants)."""
    size, m, constants = enc._groups[node.composite.index]
    bits = option.position
    p = sum(1 for b in bits if enc.c.value(b)) if isinstance(bits, list) else bits
    gap, offset = divmod(p, m + 1)
    if offset == m:  # exactly a constant
        return float(constants[gap])
    lo = constants[gap - 1] if gap > 0 else 0.0
    hi = constants[gap] if gap < len(constants) else lo + m + 1
    return lo + (hi - lo) * (offset + 1) / (m + 1)


def _evaluate(expr: ir.Expr, env: dict[str, Any], values: dict[str, float]) -> Any:
    kind = type(expr)
    if kind is ir.Number or kind is ir.Bool:
        return expr.value
    if kind is ir.ParamRef:
        return env.get(expr.name)
    if kind is ir.EvaluationRef:
        return values.get(expr.name, False)
    args = [_evaluate(a, env, values) for a in expr.args]
    op = expr.op
    if op == "not":
        return not args[0]
    if op == "neg":
        return -args[0]
    from .encode import _ARITH, _COMPARE

    if op == "and":
        return args[0] and args[1]
    if op == "or":
        return args[0] or args[1]
    return (_COMPARE.get(op) or _ARITH[op])(args[0], args[1])


class Replayer:
    """Runs the inputs of found runs on the engine, the program prepared and bound once.

    Each replay is a genuine lock-step run of the engine: evaluations answer the run's
    values (or raise where the run has a statement's evaluation fault), keys are pushed and
    deleted at the run's ticks, and every leaf is a stand-in with the original's resources
    whose hook raises in the tick before the run has that leaf backing off from a fault (a
    leaf's hooks may raise; leaf code takes no other part in activation or arbitration).
    Nothing else is forced, so whatever the engine does in a replay, some run does."""

    def __init__(self, script: str | Path, imports: tuple[str, ...], program: ir.Program,
                 frequency: float) -> None:
        self.script = str(script)
        self.imports = tuple(imports)
        self.program = program
        self.frequency = frequency
        self.runs = 0
        self._bindings = None
        self._identity: dict[str, Any] = {}
        self._engine = None
        self._by_tick: dict[int, Tick] = {}
        self._raised: set[str] = set()   # leaves whose hook raised in the tick under way

    def _prepare(self) -> None:
        from ..ir.identity import ir_sha256

        replayer = self

        class Standing(StandIn):
            def tick(self) -> None:
                replayer._hook()

        self._bindings = stand_in_bindings(self.program, Standing, self._answer)
        # the run event's identity, the same in every replay: hashed once, not per engine
        self._identity = {"ir_sha256": ir_sha256(self.program)}
        if self.imports:
            self._identity["imports"] = list(self.imports)

    def _answer(self, name: str, boolean: bool):
        def evaluation(now: float, **_config):
            mark = self._engine.watch.call
            path = mark[1].path if mark is not None else ""
            tick = self._by_tick.get(round(now * self.frequency))
            if tick is not None and path in tick.raising:
                raise InjectedFault("the verifier's run faults here")
            value = tick.values.get((path, name)) if tick is not None else None
            if value is None:
                return False if boolean else 0.0
            return bool(value) if boolean else float(value)
        return evaluation

    def _hook(self) -> None:
        """A stand-in's tick: raise when the run has this leaf backing off from the next tick."""
        engine = self._engine
        leaf = engine.watch.call[1]
        after = self._by_tick.get(engine.clock.tick + 1)
        if after is not None and leaf.path in after.faults and leaf.statement.fault_until <= engine.clock.now:
            self._raised.add(leaf.path)
            raise InjectedFault("the verifier's run faults here")

    def replay(self, ticks: list[Tick]) -> Replay:
        """Run the ticks' inputs on the engine: whether it ran what the run says (the trace is
        made when asked for)."""
        replay = self._run(ticks, None)
        replay.render = lambda: self._traced(ticks)
        return replay

    def _traced(self, ticks: list[Tick]) -> str:
        stream = io.StringIO()
        self._run(ticks, stream)
        return stream.getvalue()

    def _run(self, ticks: list[Tick], stream) -> Replay:
        from ..engine import Engine, RunOptions
        from ..engine.instances import walk_instances

        if self._bindings is None:
            self._prepare()
        self.runs += 1
        frequency = self.frequency
        self._by_tick = {round(tick.t * frequency): tick for tick in ticks}
        memory = {k: tick for k, tick in self._by_tick.items() if tick.pushes or tick.deletes}
        options = RunOptions(frequency=frequency, duration=len(ticks) / frequency, fast=True,
                             keep_trace=False, trace=stream, watchdog=0, stderr=io.StringIO(),
                             fault_backoff=BACKOFF_SECONDS,
                             metadata=dict(self._identity))
        engine = self._engine = Engine(self.program, options, bindings=self._bindings, robot=_NoRobot())
        running: list[set[str]] = []
        ran: set[tuple[str, int]] = set()
        entered: set[tuple[str, int]] = set()

        def memory_events(engine) -> None:
            tick = memory.get(engine.clock.tick)
            if tick is None:
                return
            for key in tick.deletes:
                type_name, _, ident = key.partition(":")
                engine.memory.delete(Key(type_name, ident))
            for key in tick.pushes:
                type_name, _, ident = key.partition(":")
                engine.memory.push(type_name, {}, ident)

        def observe(engine) -> None:
            # the leaves that won the resources: those still running, and those whose hook raised
            now_running = {leaf.path for leaf in engine.running_order} | self._raised
            running.append(now_running)
            self._raised = set()
            for leaf in engine.running_order:
                inst = leaf.statement
                while inst is not None:
                    ran.add((inst.composite.body.name, inst.statement.index))
                    inst = inst.composite.owner
            for comp, inst in walk_instances(engine.root):
                if comp.machine is not None and comp.current is not None:
                    entered.add((comp.body.name, comp.current))

        engine.before_tick.append(memory_events)
        engine.after_tick.append(observe)
        try:
            engine.run()
        finally:
            self._engine = None
        mismatch = None
        for tick, got in zip(ticks, running):
            if got != tick.running:
                mismatch = (f"at t={tick.t:g} the engine runs {sorted(got)}, the abstraction "
                            f"{sorted(tick.running)}")
                break
        return Replay(ticks, mismatch is None and len(running) == len(ticks), running, ran, entered,
                      mismatch)


def stand_in_bindings(program: ir.Program, leaf: type, answer):
    """Bindings of ``program`` that import none of its vocabularies: every leaf is ``leaf``
    with the IR's resources (ticking at every engine tick), every evaluation but the
    built-ins' is ``answer(name, returns_bool)``; the built-ins run as they are."""
    from ..engine.bind import Bindings, BoundEvaluation, BoundLeaf, bind_evaluation
    from ..vocab import builtins

    leaves = {name: BoundLeaf(name, leaf, tuple(s.resources), None, False, {}, s.target)
              for name, s in program.leaves.items()}
    evaluations = {}
    for name, s in program.evaluations.items():
        ref = program.vocabularies[s.vocabulary]
        if ref.kind == "builtin":
            evaluations[name] = bind_evaluation(name, s, builtins, ref.name, builtin=True)
        else:
            evaluations[name] = BoundEvaluation(name, answer(name, s.returns == "bool"), {}, ("now",),
                                                s.returns, s.target)
    return Bindings(leaves, evaluations, {})


class _NoRobot:
    """Stands for a robot a vocabulary asks for: the stand-in leaves never touch it."""

"""Activation (SPEC §3): which nodes are active this tick, in arbitration order.

Top-down from the root: a statement instance is active iff its composite is
active, it is not backing off from a fault, it is its machine's current state
(if a state), its ``whenever`` holds and its priority is not negative. Each
composite's active children are ordered by priority, higher first, stably
(declaration order, then key creation order). The walk returns the active
leaves in that depth-first order, which is the arbitration order.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from .instances import Composite, LeafInstance, StatementInstance
from .scheduler import Fault

if TYPE_CHECKING:
    from .trace import Trace


class Activation:
    """Runs the activation walk: switches and (in)activations go to ``trace``, an
    evaluation that raises anything (any ``BaseException``: user code cannot end the
    run) or returns the wrong type to ``fault``."""

    def __init__(self, trace: "Trace", fault: Fault) -> None:
        self.trace = trace
        self.fault = fault

    def active_leaves(self, root: Composite, now: float) -> list[LeafInstance]:
        """The active leaves at engine time ``now``, in arbitration order.

        Depth first: a composite's active children are evaluated (in declaration order) when
        the walk reaches it, then walked in rank order. A composite whose ranked children are
        all leaves adds them at once (they would be the next ones the walk reaches)."""
        order: list[LeafInstance] = []
        stack: list = [root]
        pop, push, extend = stack.pop, stack.append, order.extend
        set_active = self.set_active
        while stack:
            comp = pop()
            if type(comp) is LeafInstance:
                order.append(comp)
                continue
            # the active children of an active composite, ranked
            machine = comp.machine
            current = self.step_machine(comp, machine, now) if machine is not None else -1
            plan = comp.plan
            if plan is None:
                plan = comp.plan = _plan(comp)
            nodes: list = []
            ranks: list = []  # -priority of each node: the sort key, as it always was
            composites = False
            unsorted = False
            last = -math.inf
            for statement, instances, fixed, state in plan:
                if state is not None and state != current:
                    for inst in instances:
                        if inst.active is not False:
                            set_active(inst, False)
                    continue
                for inst in instances:
                    if fixed is not None and inst.fault_until <= now:
                        priority = fixed  # nothing to evaluate
                    else:
                        priority = None
                        if inst.fault_until <= now:
                            try:  # whenever first (False: nothing else is evaluated), then the priority
                                whenever = statement.whenever
                                if whenever is None or whenever(inst):
                                    priority = statement.constant_priority
                                    if priority is None:  # the first clause whose `if` holds; none: 0
                                        priority = 0.0
                                        for condition, value in statement.priorities:
                                            if condition is None or condition(inst):
                                                priority = value(inst)
                                                break
                                    if priority < 0:
                                        priority = None
                            except BaseException as exc:  # an evaluation raised anything, or returned the wrong type
                                self.fault(inst, exc)
                                priority = None
                        if priority is None:
                            if inst.active is not False:
                                set_active(inst, False)
                            continue
                    if inst.active is not True:
                        set_active(inst, True)
                    node = inst.leaf
                    if node is None:
                        node = inst.child
                        composites = True
                    nodes.append(node)
                    rank = -priority
                    ranks.append(rank)
                    if rank < last:  # exactly when the stable sort below would move something
                        unsorted = True
                    last = rank
            if unsorted:  # stable: the same order as sorting (rank, declaration order) pairs
                nodes = [nodes[n] for n in sorted(range(len(ranks)), key=ranks.__getitem__)]
            if not composites:
                extend(nodes)
            elif len(nodes) == 1:
                push(nodes[0])
            else:
                stack.extend(reversed(nodes))
        return order

    def step_machine(self, comp: Composite, machine, now: float) -> int:
        """The machine's current state for this tick (at most one switch per tick)."""
        if comp.current is None:
            comp.current = machine.initial
            self.trace.event("initial", path=comp.path,
                                    state=comp.slots[comp.current].statement.segment)
            return comp.current
        slot = comp.slots[comp.current]
        inst = slot.instances[0]
        if inst.fault_until > now:
            return comp.current
        try:
            for target, condition in slot.statement.transitions:
                if condition(inst):
                    self.trace.event("switch", path=comp.path, **{
                        "from": slot.statement.segment, "to": comp.slots[target].statement.segment})
                    comp.current = target
                    break
        except BaseException as exc:  # user code: anything it raises is a fault
            self.fault(inst, exc)
        return comp.current

    def set_active(self, inst: StatementInstance, active: bool) -> None:
        if inst.active is active:  # the common case: nothing changed
            return
        inst.active = active
        if inst.child is not None:
            self.trace.event("active" if active else "inactive", path=inst.path)
            if not active:
                self.deactivate_below(inst.child)

    def deactivate_below(self, comp: Composite) -> None:
        """An inactive composite's whole subtree is inactive (traced for snapshots)."""
        stack = [comp]
        while stack:
            current = stack.pop()
            for slot in current.slots:
                for inst in slot.instances:
                    if inst.active:
                        inst.active = False
                        if inst.child is not None:
                            self.trace.event("inactive", path=inst.path)
                            stack.append(inst.child)


def _plan(comp: Composite) -> list[tuple]:
    """What the walk reads of a composite's slots: (statement, its instances, its fixed
    priority, its index if it is a state of the machine)."""
    return [(slot.statement, slot.instances, slot.statement.fixed,
             slot.statement.index if slot.statement.state else None) for slot in comp.slots]

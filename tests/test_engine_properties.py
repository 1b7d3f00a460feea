"""Invariants over random trees, evaluations and memory events, checked after every tick:
resource exclusivity, activation propagates down, no leaf runs under an inactive parent."""

from __future__ import annotations

import tempfile
from pathlib import Path

from hypothesis import HealthCheck, given, settings, strategies as st

from playful.testing import Scenario

from helpers import DATA

PROBE = str(DATA / "vocab" / "probe.py")
LEAVES = ("probe", "legs", "head", "slow")
TARGETED_LEAVES = ("tracker", "legs", "probe")

conditions = st.one_of(
    st.none(),
    st.builds(lambda s: f"after | seconds={s}", st.sampled_from([0.1, 0.2, 0.35, 0.5])),
    st.builds(lambda s: f"before | seconds={s}", st.sampled_from([0.15, 0.3, 0.45])),
)
priorities = st.one_of(
    st.none(),
    st.sampled_from(["priority of 1", "priority of 2", "priority of -1", "priority of ramp",
                     "priority of 3 if after, priority of 0.5", "priority of 1 - ramp"]),
)


@st.composite
def statement(draw, node, targeted=False):
    parts = [("targeting ball: " if targeted else "") + node]
    clause_config = []
    condition = draw(conditions)
    if condition:
        clause, _, config = condition.partition(" | ")
        parts.append(f"whenever {clause}")
        clause_config.append(config)
    priority = draw(priorities)
    if priority:
        if targeted and draw(st.booleans()):
            priority = "priority of value"
        parts.append(priority)
    line = ", ".join(parts)
    if clause_config:
        line += " | " + ", ".join(clause_config)
    return line


@st.composite
def programs(draw):
    n_defs = draw(st.integers(1, 4))
    lines, body_of = [], {}
    for i in range(n_defs):
        children = []
        for _ in range(draw(st.integers(1, 4))):
            kind = draw(st.sampled_from(["leaf", "leaf", "def", "targeted"]))
            if kind == "def" and i + 1 < n_defs:
                children.append(draw(statement(f"d{draw(st.integers(i + 1, n_defs - 1))}")))
            elif kind == "targeted":
                children.append(draw(statement(draw(st.sampled_from(TARGETED_LEAVES)), targeted=True)))
            else:
                children.append(draw(statement(draw(st.sampled_from(LEAVES)))))
        body_of[f"d{i}"] = children
    machine = draw(st.booleans())
    if machine:
        lines += ["d0, switch to rest if after | seconds=0.4", "rest, switch to d0 if after | seconds=0.7",
                  "rest:", "  head"]
    else:
        lines.append("d0")
    for name, children in body_of.items():
        lines.append(f"{name}:")
        lines += ["  " + c for c in children]
    events = draw(st.lists(st.tuples(st.sampled_from(["push", "delete"]),
                                     st.sampled_from([0.0, 0.1, 0.25, 0.3, 0.5]),
                                     st.sampled_from(["a", "b", "c"]),
                                     st.sampled_from([0.5, 1.0, 4.0])), max_size=6))
    return "\n".join(lines) + "\n", events


def ancestors_active(leaf) -> bool:
    inst = leaf.statement
    while inst is not None:
        if not inst.active and inst is not leaf.statement:
            return False
        inst = inst.composite.owner
    return True


def check_invariants(engine) -> None:
    held = {}
    for leaf in engine.running_order:
        for resource in leaf.resources:
            assert resource not in held, f"{resource} held by {held[resource]} and {leaf.path}"
            held[resource] = leaf.path
        assert ancestors_active(leaf), f"{leaf.path} runs under an inactive parent"
    # an inactive composite's whole subtree is inactive
    stack = [(engine.root, True)]
    while stack:
        comp, parent_active = stack.pop()
        for slot in comp.slots:
            for inst in slot.instances:
                if not parent_active:
                    assert not inst.active, f"{inst.path} active under an inactive parent"
                if inst.leaf is not None and inst.leaf.running:
                    assert parent_active and inst.active, f"{inst.path} running while inactive"
                if inst.child is not None:
                    stack.append((inst.child, parent_active and inst.active))


FOLDER = Path(tempfile.mkdtemp(prefix="playful-prop-"))


@settings(max_examples=60, deadline=None, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.too_slow])
@given(programs())
def test_invariants_hold_every_tick(program):
    text, events = program
    script = FOLDER / "main.play"
    script.write_text(f'import "{PROBE}"\n' + text)
    scenario = Scenario(script)
    for kind, at, ident, value in events:
        if kind == "push":
            scenario.push(at, "ball", {"value": value}, ident)
        else:
            scenario.delete(at, ("ball", ident))
    engine = scenario.engine(0.8)
    ticks = []
    engine.after_tick.append(lambda e: (check_invariants(e), ticks.append(e.clock.tick)))
    engine.run()
    assert len(ticks) == 40
    check_invariants(engine)

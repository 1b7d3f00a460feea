"""``--monitor``: a live tree of the running behavior (rich).

Running leaves green, blocked leaves yellow with the resource and its holder,
faulted statements red, inactive ones dim. Inactive subtrees are folded into
one line and long child lists are cut, so large trees stay readable. An
observer: it reads the engine's state and never changes it.
"""

from __future__ import annotations

import contextlib
import time

from .instances import Composite

REFRESH = 0.2          # wall seconds between redraws
MAX_CHILDREN = 12      # shown per composite before "… N more"


def blocked_by(engine, leaf):
    """(resource, holder) of a leaf blocked by a running leaf, else None (at the end of a
    run every leaf has stopped: nothing holds anything)."""
    blocked = engine.blocked.get(leaf)
    if blocked is None or leaf.running or not blocked[1].running:
        return None
    return blocked


def _values(engine, inst) -> dict:
    recorder = engine.values
    return recorder.values_of(inst) if recorder is not None else {}


def _priority(engine, inst) -> str:
    """`` priority = P`` of an active instance whose priority was evaluated."""
    for clause, value in sorted(_values(engine, inst).items()):
        if clause.startswith("priority#") and value is not False:
            return f"  priority = {value:g}" if isinstance(value, (int, float)) else ""
    return ""


def inactive_reason(engine, inst) -> str:
    """Why an instance whose composite is active is not: not the current state, whenever
    False, a negative priority (from the values the engine recorded)."""
    comp = inst.composite
    machine = comp.body.machine
    index = inst.statement.index
    if machine is not None and index in machine.states and comp.current is not None and index != comp.current:
        return f"  (not the current state: {comp.slots[comp.current].statement.segment} is)"
    values = _values(engine, inst)
    if values.get("whenever") is False:
        return "  (whenever is False)"
    for clause, value in sorted(values.items()):
        if clause.startswith("priority#") and value is not False:
            if isinstance(value, (int, float)) and value < 0:
                return f"  (priority {value:g} < 0)"
            break
    constant = inst.statement.constant_priority
    if constant is not None and constant < 0:
        return f"  (priority {constant:g} < 0)"
    return ""


def _label(engine, inst, parent_active: bool):
    from rich.text import Text

    now = engine.clock.now
    if inst.fault_until > now:
        return Text(f"✗ {inst.path.rsplit('/', 1)[-1]}  (faulted, retry at {inst.fault_until:.1f} s)",
                    style="bold red")
    name = inst.path.rsplit("/", 1)[-1]
    leaf = inst.leaf
    if leaf is not None:
        if leaf.running:
            return Text(f"● {name}{_priority(engine, inst)}", style="green")
        blocked = blocked_by(engine, leaf)
        if blocked is not None:
            resource, holder = blocked
            return Text(f"◌ {name}  waits for '{resource}' (held by {holder.path})", style="yellow")
        why = inactive_reason(engine, inst) if parent_active and engine.running else ""
        return Text(f"○ {name}{why}", style="dim")
    if inst.active:
        return Text(f"▸ {name}{_priority(engine, inst)}", style="bold")
    return Text(f"▸ {name}{inactive_reason(engine, inst) if parent_active else ''}", style="dim")


def _count(comp: Composite) -> int:
    total, stack = 0, [comp]
    while stack:
        current = stack.pop()
        for slot in current.slots:
            for inst in slot.instances:
                total += 1
                if inst.child is not None:
                    stack.append(inst.child)
    return total


def render_tree(engine):
    """A rich Tree of the engine's current state."""
    from rich.tree import Tree

    running = len(engine.running)
    blocked = sum(1 for leaf in engine.blocked if blocked_by(engine, leaf) is not None)
    root = Tree(f"[bold]t = {engine.clock.now:.2f} s[/]  ·  {running} running  ·  "
                f"{blocked} blocked", guide_style="dim")
    stack = [(engine.root, root)]
    while stack:
        comp, node = stack.pop()
        instances = [inst for slot in comp.slots for inst in slot.instances]
        parent_active = comp.owner is None or comp.owner.active
        for inst in instances[:MAX_CHILDREN]:
            child = node.add(_label(engine, inst, parent_active))
            if inst.child is None:
                continue
            if inst.active:
                stack.append((inst.child, child))
            else:
                hidden = _count(inst.child)
                if hidden:
                    child.add(f"[dim]… {hidden} inactive below[/]")
        if len(instances) > MAX_CHILDREN:
            node.add(f"[dim]… {len(instances) - MAX_CHILDREN} more[/]")
    return root


@contextlib.contextmanager
def attach_monitor(engine):
    """Show the live tree while the engine runs (inside the ``with``)."""
    from rich.console import Console
    from rich.live import Live

    console = Console(stderr=True)
    if engine.values is None:  # priorities and why a node is inactive: kept, not traced
        from .values import record_values

        engine.values = record_values(engine, lambda ev, **fields: None)
    last = [0.0]
    with Live(render_tree(engine), console=console, refresh_per_second=1 / REFRESH,
              transient=False) as live:
        def redraw(engine) -> None:
            now = time.perf_counter()
            if now - last[0] >= REFRESH:
                last[0] = now
                live.update(render_tree(engine))

        engine.after_tick.append(redraw)
        try:
            yield live
        finally:
            engine.after_tick.remove(redraw)
            live.update(render_tree(engine), refresh=True)
    console.line()  # the last frame ends its line

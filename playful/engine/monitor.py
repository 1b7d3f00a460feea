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


def _label(engine, inst):
    from rich.text import Text

    now = engine.clock.now
    if inst.fault_until > now:
        return Text(f"✗ {inst.path.rsplit('/', 1)[-1]}  (faulted, retry at {inst.fault_until:.1f} s)",
                    style="bold red")
    name = inst.path.rsplit("/", 1)[-1]
    leaf = inst.leaf
    if leaf is not None:
        if leaf.running:
            return Text(f"● {name}", style="green")
        blocked = engine.blocked.get(leaf)
        if blocked is not None:
            resource, holder = blocked
            return Text(f"◌ {name}  waits for '{resource}' (held by {holder.path})", style="yellow")
        return Text(f"○ {name}", style="dim")
    return Text(f"▸ {name}", style="bold" if inst.active else "dim")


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

    running = len(engine.running_order)
    root = Tree(f"[bold]t = {engine.clock.now:.2f} s[/]  ·  {running} running  ·  "
                f"{len(engine.blocked)} blocked", guide_style="dim")
    stack = [(engine.root, root)]
    while stack:
        comp, node = stack.pop()
        instances = [inst for slot in comp.slots for inst in slot.instances]
        for inst in instances[:MAX_CHILDREN]:
            child = node.add(_label(engine, inst))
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
            live.update(render_tree(engine))

"""``playful run --watch``: the command line's side of a reload (messages on stderr)."""

from __future__ import annotations

import sys
from pathlib import Path


def start_watch(engine, request, imports: tuple[str, ...], diagnostics):
    """Watch the program of ``request`` and swap good saves into ``engine`` (a
    :class:`playful.watch.Reloader`, started); stop it when the run ends."""
    from playful.watch import Reloader

    display = request.display

    def shown(path: str) -> str:
        try:
            return str(Path(path).relative_to(Path.cwd()))
        except ValueError:
            return path

    def report(pending, swapped) -> None:
        t = engine.clock.now
        changed = ", ".join(shown(path) for path in pending.files)
        if pending.error is not None:
            print(f"playful: {pending.error}; the old tree keeps running", file=sys.stderr, flush=True)
            return
        loaded = pending.loaded
        diagnostics.renew(loaded.sources)
        diagnostics.extend(loaded.diagnostics)
        if swapped is None:
            print(f"playful: {display} has errors (after {changed} changed); the old tree keeps running",
                  file=sys.stderr, flush=True)
            return
        print(f"playful: reloaded {display} at t = {t:.2f} s ({changed} changed): {len(swapped.kept)} "
              f"running lea{'f' if len(swapped.kept) == 1 else 'ves'} kept, {len(swapped.stopped)} stopped",
              file=sys.stderr, flush=True)

    return Reloader(engine, request.file, display, imports, report).start()

"""What a trace's ``run`` event says about the run that made it (docs/trace.md): the script,
found from any folder, and the vocabularies the script saw besides its own imports.

``script`` is the path as the run was given it; ``cwd``, the run's current folder, is
written beside a relative one, so the script is found from anywhere. Traces written before
``cwd`` existed are still read: their script is looked for from the current folder and
beside the trace.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

#: Robot names that bring no vocabulary.
NO_VOCABULARY = ("none", "null")


def first_run_event(path: Path, limit: int = 64) -> dict[str, Any] | None:
    """The trace's ``run`` event, from its first lines (None: it has none there). A
    :class:`~playful.traces.lines.TraceError` names a line before it that is not an event;
    ``OSError`` a file that cannot be read or is not a regular one."""
    from .. import fs
    from .lines import numbered_events

    with fs.open_regular(path) as f:
        lines = (line for line, _ in zip(f, range(limit)) if line.endswith(b"\n"))
        return next((e for _, e in numbered_events(lines, str(path)) if e["ev"] == "run"), None)


def script_of(run: dict[str, Any] | None, trace: Path) -> Path | None:
    """The script that made the trace, if it is found: the recorded path (absolute, or
    relative to the run's ``cwd``), then relative to the current folder, then beside the trace."""
    script = run.get("script") if run else None
    if not isinstance(script, str) or not script:
        return None
    path = Path(script)
    cwd = run.get("cwd")
    candidates = [path] if path.is_absolute() else [
        *([Path(cwd) / path] if isinstance(cwd, str) and cwd else []), path, trace.parent / path]
    return next((candidate for candidate in candidates if candidate.is_file()), None)


def no_script_reason(run: dict[str, Any] | None, trace: Path) -> str:
    """Why :func:`script_of` found no script for ``trace``, in words (a command adds how to
    give it)."""
    named = run.get("script") if run else None
    return f"{trace}: " + (f"its script {named} is not found" if named else "names no script")


def imports_of(run: dict[str, Any] | None, given: tuple[str, ...] = ()) -> tuple[str, ...]:
    """``given`` and the vocabularies the run's script saw besides its own imports (the
    ``imports`` the run event records; for a trace that records none, the robot's name, which
    was its vocabulary's)."""
    if not run:
        return given
    recorded = run.get("imports")
    if isinstance(recorded, list):
        return given + tuple(dict.fromkeys(v for v in recorded if isinstance(v, str) and v and v not in given))
    sim = run.get("sim")
    if isinstance(sim, str) and sim and ":" not in sim and sim not in NO_VOCABULARY and sim not in given:
        return given + (sim,)
    return given


__all__ = ["first_run_event", "script_of", "no_script_reason", "imports_of"]

"""``playful sweep FILE --robot NAME --seeds A-B``: one lock-step run per seed, rows and aggregates."""

from __future__ import annotations

import os
import sys
from pathlib import Path

import click

from .common import EXIT_FAILED, EXIT_OK, EXIT_USAGE, guarded
from .robots import robot_options

SWEEP_HELP = """Run FILE once per seed, lock-step (--fast is implied), and aggregate.

Each seed gets a robot of its own, made with that seed (--robot: any robot
`playful robots` lists, or MODULE:ATTR / FILE.py:ATTR; --sim is the same), and
nothing one seed leaves behind reaches the next: file vocabularies and FILE.py
robots are imported afresh for each seed, and a run that imports installed
modules of yours gives each seed a worker process of its own. A realtime robot
(hardware) cannot be swept (exit 2). A robot refused (its factory raises, a bad
option) by the first seed to end is refused for every seed: the sweep ends
there, said once (exit 1); refused by a later seed, it is that seed's failed
row and the sweep goes on. Each seed's row — {"seed", "summary", "rtf",
"wall_s"} — goes to --out as one JSON line; `summary` (what was reached when, the switches, the faults, how the
run ended) is the same whether the seed ran alone (--workers 0), in local
worker processes (the default: one per CPU) or on a Dask cluster (--dask
ADDRESS, a scheduler such as tcp://host:8786). The aggregates are printed: per
target, how many runs reached it and the quantiles of the time to reach it;
the faults; the switches; the robots' events. Exit 0 iff every run exited 0.

\b
Examples:
  playful sweep examples/algorithm2.play --robot nao --seeds 1-20 --duration 30 --out rows.jsonl
  playful sweep examples/multiple_balls.play --robot nao --robot-option balls=2 --seeds 1-100 \\
      --duration 40 --dask tcp://scheduler:8786
"""


def _seeds(ctx, param, value):
    from playful.sweep import parse_seeds

    try:
        return parse_seeds(value)
    except ValueError as exc:
        raise click.BadParameter(str(exc)) from None


@click.command("sweep", help=SWEEP_HELP)
@click.argument("file", metavar="FILE")
@robot_options
@click.option("--seeds", callback=_seeds, required=True, metavar="A-B",
              help="The seeds: a range A-B (inclusive), a list A,B,C, or both (1-8,20).")
@click.option("--duration", type=float, required=True, metavar="SECONDS", help="Engine seconds of each run.")
@click.option("--workers", type=click.IntRange(0, 512), default=None, metavar="N",
              help="Local worker processes; 0 runs every seed in this process [default: one per CPU].")
@click.option("--dask", "dask_address", default=None, metavar="ADDRESS",
              help="Run on the Dask scheduler at ADDRESS (needs dask.distributed: pip install 'playful-toolchain[dask]').")
@click.option("--out", type=click.Path(dir_okay=False), default=None, metavar="FILE.jsonl",
              help="Write one JSON line per seed.")
@click.option("--traces", type=click.Path(file_okay=False), default=None, metavar="DIR",
              help="Also write each run's trace, DIR/seed_N.jsonl.")
@click.option("-I", "--import", "imports", multiple=True, metavar="VOCAB",
              help="Vocabulary visible to a .play script, as if it said `import VOCAB` (repeatable).")
@click.option("--frequency", type=float, default=50.0, show_default=True, metavar="HZ", help="Engine tick rate.")
@click.option("--on-fault", type=click.Choice(("isolate", "stop")), default="isolate", show_default=True,
              help="As for `playful run`: stop ends a run at its first fault (that run exits 3).")
@guarded
def sweep_command(file, robot, robot_options, robot_flag, seeds, duration, workers, dask_address, out, traces, imports,
                  frequency, on_fault) -> None:
    sys.exit(sweep(file, robot, seeds, duration, workers, dask_address, out, traces, imports, frequency,
                   robot_options, on_fault))


def _fail(message: str, code: int) -> int:
    print(f"playful: {message}", file=sys.stderr)
    return code


def sweep(file, robot, seeds, duration, workers, dask_address, out, traces, imports, frequency, robot_options,
          on_fault) -> int:
    import math

    from playful.cli.playful import MAX_FREQUENCY, MAX_TICKS
    from playful.output import OutputError, output_target
    from playful.robots import RobotError, implied_vocabulary, resolve
    from playful.robots.settings import choose
    from playful.sweep import SweepError, SweepSpec, aggregate_table, check, progress_line, run_all

    if workers is not None and dask_address:
        return _fail("--workers and --dask exclude each other", EXIT_USAGE)
    for name, value in (("--duration", duration), ("--frequency", frequency)):
        if not math.isfinite(value) or value <= 0 or (name == "--frequency" and value > MAX_FREQUENCY):
            return _fail(f"{name} {value:g} is not a finite positive number{' up to 1e6' if name == '--frequency' else ''}",
                         EXIT_USAGE)
    if duration * frequency > MAX_TICKS:
        return _fail(f"--duration {duration:g} s at {frequency:g} Hz is {duration * frequency:.3g} ticks, "
                     f"more than {MAX_TICKS:g}", EXIT_USAGE)
    try:
        choice = choose(Path(file).parent, robot, robot_options)
    except RobotError as exc:
        return _fail(str(exc), EXIT_FAILED)
    if choice.spec is None:
        return _fail("name the robot to sweep with --robot NAME (or [tool.playful] robot)", EXIT_USAGE)
    spec_name = _absolute(choice.spec, choice.base)
    robot_base = str(choice.base.resolve()) if choice.base is not None else None
    try:
        implied = implied_vocabulary(resolve(spec_name, choice.base))
    except RobotError as exc:
        return _fail(str(exc), EXIT_FAILED)
    if out:
        try:
            output_target(Path(out))
        except OutputError as exc:
            return _fail(f"cannot write {out}: {exc}", EXIT_USAGE)
    if traces:
        problem = _folder_problem(Path(traces))
        if problem is not None:
            return _fail(f"--traces {traces}: {problem}", EXIT_USAGE)
    spec = SweepSpec(file=str(Path(file).resolve()), display=file,
                     imports=tuple(imports) + ((implied,) if implied and implied not in imports else ()),
                     robot=spec_name, robot_base=robot_base, duration=duration, frequency=frequency,
                     robot_options=choice.options, on_fault=on_fault, traces=str(Path(traces).resolve()) if traces else None)
    try:
        loaded = check(spec)
    except SweepError as exc:
        return _fail(str(exc), EXIT_USAGE if exc.usage else EXIT_FAILED)
    if loaded.ir is None:
        from playful.diagnostics.render import render

        sys.stderr.write(render(loaded.diagnostics, loaded.sources, "text"))
        return _fail(f"{file} has errors; nothing was run", EXIT_FAILED)
    where = (f"on the Dask cluster at {dask_address}" if dask_address else
             "in this process" if workers == 0 else f"in {workers or os.cpu_count() or 1} worker processes")
    try:
        rows_out = RowsOut(Path(out)) if out else None
    except OutputError as exc:
        return _fail(f"cannot write {out}: {exc}", EXIT_USAGE)
    print(f"playful: sweeping {len(seeds)} seed{'s' if len(seeds) != 1 else ''} {where}", file=sys.stderr)

    def on_row(row) -> None:
        print(progress_line(row), file=sys.stderr, flush=True)
        if rows_out is not None:
            rows_out.add(row)

    try:
        rows = run_all(spec, seeds, workers=os.cpu_count() or 1 if workers is None else workers,
                       dask=dask_address, on_row=on_row,
                       on_note=lambda note: print(f"playful: {note}", file=sys.stderr, flush=True))
    except SweepError as exc:
        if rows_out is not None:
            rows_out.close()
        kept = f"; {out} holds the rows done" if rows_out is not None and rows_out.count else ""
        return _fail(f"{exc}{kept}", EXIT_USAGE if exc.usage else EXIT_FAILED)
    if rows_out is not None:
        try:
            rows_out.finish(rows)
        except OutputError as exc:
            return _fail(f"cannot write {out}: {exc}", EXIT_FAILED)
    print(aggregate_table(rows))
    exits = {row["summary"].get("exit") for row in rows}
    return EXIT_OK if exits == {0} else EXIT_USAGE if EXIT_USAGE in exits else EXIT_FAILED


def _folder_problem(folder: Path) -> str | None:
    """Why the traces cannot be written into ``folder`` (made when missing), or None."""
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except FileExistsError:
        return "it is not a folder"
    except (OSError, ValueError) as exc:
        return getattr(exc, "strerror", None) or str(exc)
    return None if os.path.isdir(folder) else "it is not a folder"


class RowsOut:
    """``--out``: each row is added to the file as it comes (one line, one write), so a sweep cut
    short keeps the rows it had; at the end the file is replaced, in one rename, by the rows in
    seed order."""

    def __init__(self, path: Path) -> None:
        from playful.output import OutputError, output_target

        self.path = path
        target, _existing = output_target(path)
        try:
            target.parent.mkdir(parents=True, exist_ok=True)
            self.fd: int | None = os.open(target, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o666)
        except OSError as exc:
            raise OutputError(exc.strerror or str(exc)) from exc
        self.count = 0

    def add(self, row) -> None:
        from playful.sweep import row_line

        if self.fd is not None:
            os.write(self.fd, (row_line(row) + "\n").encode("utf-8"))
            self.count += 1

    def close(self) -> None:
        if self.fd is not None:
            os.close(self.fd)
            self.fd = None

    def finish(self, rows) -> None:
        """Replace what was added by ``rows`` (in seed order); raises ``OutputError``."""
        from playful.output import write_output
        from playful.sweep import row_line

        self.close()
        write_output(self.path, "".join(row_line(row) + "\n" for row in rows).encode("utf-8"), durable=False)


def _absolute(spec: str, base: Path | None) -> str:
    """A ``FILE.py:ATTR`` with FILE made absolute (a worker may run elsewhere); names as they are."""
    where, sep, attr = spec.rpartition(":")
    if not sep or not where.endswith(".py"):
        return spec
    return f"{((base or Path.cwd()) / where).resolve()}:{attr}"

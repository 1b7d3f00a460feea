"""``playful sweep``: one lock-step run per seed (docs/development.md), in this process, in local worker
processes, or on a Dask cluster, with the same rows whichever runs them.

    spec = SweepSpec("examples/algorithm2.play", robot="nao", duration=30)
    rows = run_all(spec, range(1, 9), workers=2)          # or dask="tcp://scheduler:8786"
    print(aggregate_table(rows))

Each seed gets a robot of its own, made with that seed (``--robot``: any robot, docs/robots.md).
A row is ``{"seed", "summary", "rtf", "wall_s"}``. ``summary`` holds only what the run decided —
what the run summary's facts hold (:meth:`playful.sim.summary.RunSummary.facts`: the switches,
the faults, the robot's events and, for the robots that say, when each target was reached and
the closest approach) and how it ended — so it is identical for a seed wherever it ran; ``rtf``
(engine seconds per wall second) and ``wall_s`` are the machine's.
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Iterable

from .output import OutputError, output_target

ROUND = 6  # decimals of the times and distances in a summary


class SweepError(Exception):
    """A sweep that cannot start (a clear message); ``usage``: a robot that cannot sweep (exit 2)."""

    def __init__(self, message: str, usage: bool = False) -> None:
        super().__init__(message)
        self.usage = usage


@dataclass(frozen=True)
class SweepSpec:
    """Everything one run needs but its seed (picklable: it travels to workers). ``robot`` is
    named as ``--robot`` takes it (a ``FILE.py:ATTR`` with an absolute path, so that a worker
    anywhere finds it); ``robot_base`` is the absolute folder a ``MODULE:ATTR`` is found in when
    no module of that name can be imported (the folder of the pyproject.toml that names the
    robot; None: the current directory)."""

    file: str
    display: str = ""
    imports: tuple[str, ...] = ()
    robot: str = "nao"
    robot_base: str | None = None
    duration: float = 30.0
    frequency: float = 50.0
    robot_options: dict[str, str] = field(default_factory=dict)
    on_fault: str = "isolate"
    traces: str | None = None  # a folder: one trace per seed, seed_<N>.jsonl


MAX_SEED = 2**32 - 1  # a seed is what numpy's and MuJoCo's generators take


def parse_seeds(text: str) -> list[int]:
    """``A-B`` (inclusive), ``A,B,C``, or a mix (``1-4,9``) of seeds 0 to :data:`MAX_SEED`
    written in ASCII digits; a ValueError says what is wrong."""
    seeds: list[int] = []
    for part in text.replace(" ", "").split(","):
        if not part:
            continue
        first, sep, last = part.partition("-")
        if not all(n.isascii() and n.isdigit() and len(n) <= 10 for n in ((first, last) if sep else (first,))):
            raise ValueError(f"{part!r} is not a seed or a range A-B of seeds (0 to {MAX_SEED})")
        low = int(first)
        high = int(last) if sep else low
        if high > MAX_SEED:
            raise ValueError(f"{part!r}: a seed is at most {MAX_SEED}")
        if high < low:
            raise ValueError(f"{part!r} is an empty range (B < A)")
        if high - low >= 100_000:
            raise ValueError(f"{part!r} is more than 100,000 seeds")
        seeds.extend(range(low, high + 1))
    if not seeds:
        raise ValueError("no seed given")
    return list(dict.fromkeys(seeds))


def check(spec: SweepSpec):
    """Compile and bind once before any run: the program's diagnostics (``loaded``), or a
    :class:`SweepError` (a robot that cannot be named; a robot class that says it is realtime:
    ``usage``). No robot is made here: each seed's run makes its own, and a robot refused by
    the first seed to end is refused for every seed (:func:`run_all`)."""
    from .assembly import PrepareError, factory_says, needs_robot, prepare
    from .robots import RobotError, resolve, says_realtime

    try:
        factory = resolve(spec.robot, _base(spec))
    except RobotError as exc:
        raise SweepError(str(exc)) from None
    if says_realtime(factory):
        raise SweepError(_realtime(spec), usage=True)
    try:
        prepared = prepare(Path(spec.file), spec.display or spec.file, spec.imports)
    except PrepareError as exc:
        raise SweepError(str(exc)) from None
    says = factory_says(factory)  # what a robot class says of itself, without making one
    problem = needs_robot(prepared.bindings, says, spec.display or spec.file) if prepared.ok and says else None
    if problem is not None:
        raise SweepError(problem)
    return prepared.loaded


def _realtime(spec: SweepSpec) -> str:
    from .robots import realtime_refusal

    return realtime_refusal(spec.robot, "playful sweep")


def _base(spec: SweepSpec) -> Path | None:
    return Path(spec.robot_base) if spec.robot_base is not None else None


def run_seed(spec: SweepSpec, seed: int) -> dict[str, Any]:
    """One lock-step run with a robot made for this seed: its row. Never raises for the run's
    own trouble (it is in the row; a robot that cannot be made or cannot sweep is a row marked
    ``refused``, which :func:`run_all` turns into the sweep's end when it is the first row to
    come). The robot is new, and its file and the file vocabularies are
    imported afresh, so nothing of theirs is left over from a seed run before in the same process
    (a robot or vocabulary from an installed module is imported once per process: then the
    worker pools give each seed a process of its own, :func:`needs_own_processes`)."""
    from .assembly import PrepareError, Run, needs_robot, prepare
    from .engine import RunOptions
    from .robots import RobotError, load
    from .sim.summary import RunSummary

    try:
        prepared = prepare(Path(spec.file), spec.display or spec.file, spec.imports, fresh=True)
    except PrepareError as exc:
        return _failed_row(seed, str(exc), 1)
    try:
        backend = load(spec.robot, seed=seed, options=dict(spec.robot_options), base=_base(spec), fresh=True)
    except RobotError as exc:
        return _refused_row(seed, str(exc), usage=exc.usage)
    refusal = _realtime(spec) if backend.realtime else needs_robot(prepared.bindings, backend,
                                                                    spec.display or spec.file)
    if refusal is not None:
        backend.close()
        return _refused_row(seed, refusal, usage=backend.realtime)
    trace_file = None
    try:
        backend.check_period(spec.frequency)
        if spec.traces:
            trace_file = _trace_file(Path(spec.traces) / f"seed_{seed}.jsonl")
        metadata = {"seed": seed, "fast": True, "sim": spec.robot,
                    "sim_options": dict(sorted(spec.robot_options.items()))}
        options = RunOptions(frequency=spec.frequency, duration=spec.duration, fast=True, on_fault=spec.on_fault,
                             trace=trace_file, report=_hang_reporter(seed), metadata=metadata)
        summary = RunSummary(backend.summary_hints())
        run = Run(prepared, options, robot=backend, listeners=(summary,))
    except (RobotError, OSError, OutputError) as exc:
        backend.close()
        if trace_file is not None:
            trace_file.close()
        message = str(exc) if isinstance(exc, RobotError) else \
            f"cannot write a trace: {getattr(exc, 'strerror', None) or exc}"
        return _failed_row(seed, message, 2 if getattr(exc, "usage", False) else 1)
    try:
        reason = run.run()
    finally:
        run.finish()
        if trace_file is not None:
            trace_file.close()
    wall = run.wall_seconds
    exit_code = 3 if reason == "fault" else 1 if reason == "trace-error" else 0
    end = run.engine.clock.now
    return {"seed": seed, "summary": {"end": round(end, ROUND), **summary.facts(), "reason": reason,
                                      "exit": exit_code},
            "rtf": round(end / wall, 2) if wall > 0 else None, "wall_s": round(wall, 3)}


def _trace_file(path: Path):
    """The trace of one seed, written as any output is (never into a FIFO or a device)."""
    from .engine.trace import TraceFile

    output_target(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    return TraceFile(path)


def _failed_row(seed: int, message: str, exit_code: int) -> dict[str, Any]:
    return {"seed": seed, "summary": {"exit": exit_code, "error": message}, "rtf": 0.0, "wall_s": 0.0}


def _refused_row(seed: int, message: str, usage: bool) -> dict[str, Any]:
    """The row of a seed whose robot could not be made or cannot sweep, marked ``refused``
    (:class:`_Rows` decides whether it ends the sweep)."""
    row = _failed_row(seed, message, 2 if usage else 1)
    row["refused"] = True
    return row


class _Rows:
    """The rows as they come, each given to ``on_row``, and what a robot refused means. When
    the first row to come is a refusal (a factory that raises, a bad option, a missing extra, a
    realtime robot), the robot is refused for every seed: :meth:`take` raises its
    :class:`SweepError`, said once rather than in every row, and the seeds not started are not
    run. Once a row has come, a refusal is one seed's failed row like any other and the sweep
    goes on."""

    def __init__(self, on_row: Callable[[dict[str, Any]], None] | None) -> None:
        self.on_row = on_row
        self.rows: list[dict[str, Any]] = []

    def __len__(self) -> int:
        return len(self.rows)

    def take(self, row: dict[str, Any]) -> dict[str, Any]:
        """``row``, kept and given to ``on_row``; the sweep's end when it is the first and a refusal."""
        if row.pop("refused", False) and not self.rows:
            raise SweepError(row["summary"]["error"], usage=row["summary"]["exit"] == 2)
        self.rows.append(row)
        if self.on_row is not None:
            self.on_row(row)
        return row

    def ended_meanwhile(self, row: dict[str, Any]) -> None:
        """A row that ended while the sweep was ending for a refusal: kept, unless it is that
        refusal again."""
        if not row.get("refused"):
            self.take(row)


# ------------------------------------------------------------------ running many

def run_all(spec: SweepSpec, seeds: Iterable[int], *, workers: int = 0, dask: str | None = None,
            on_row: Callable[[dict[str, Any]], None] | None = None,
            on_note: Callable[[str], None] | None = None) -> list[dict[str, Any]]:
    """Every seed's row, in seed order: in this process (``workers=0``), in ``workers`` local
    processes, or on the Dask scheduler at ``dask``. ``on_row`` hears of each row as it comes,
    ``on_note`` of a sweep that waits (a Dask cluster with no worker left). Raises
    :class:`SweepError` when the first row to come is a robot refused (then the robot is refused
    for every seed: the seeds not started are not run; a later refusal is that seed's failed row,
    see :class:`_Rows`) or the cluster cannot be used (a bad address, a scheduler that cannot be
    reached or is lost), the rows done until then having been given to ``on_row``."""
    seeds = list(seeds)
    rows = _Rows(on_row)
    if dask:
        _on_dask(spec, seeds, dask, rows, on_note)
    elif workers and workers > 0 and len(seeds) > 1:
        _in_pool(spec, seeds, workers, rows)
    else:
        for seed in seeds:
            rows.take(run_seed(spec, seed))
    order = {seed: n for n, seed in enumerate(seeds)}
    return sorted(rows.rows, key=lambda row: order[row["seed"]])


def needs_own_processes(spec: SweepSpec) -> bool:
    """Whether each seed needs a worker process of its own: the run imports some of the user's
    code as an installed module (a module vocabulary, a ``MODULE:ATTR`` robot, another package's
    robot), whose module state a reused worker would keep. Playful's own robots and vocabularies
    keep no state between runs, and file vocabularies and ``FILE.py`` robots are imported afresh
    for every seed, so those runs reuse their workers (a process per seed measured 2.4 times the
    wall time of a sweep of 10 s Nao runs)."""
    from .pipeline import load
    from .robots import resolve
    from .robots.registry import is_path_spec

    where, _, _ = spec.robot.rpartition(":")
    if is_path_spec(spec.robot):
        own_robot = where.endswith(".py")
    else:
        own_robot = getattr(resolve(spec.robot, _base(spec)), "__module__", "").startswith("playful.")
    program = load(Path(spec.file), spec.display or spec.file, spec.imports).ir
    modules = program is not None and any(v.kind == "module" for v in program.vocabularies)
    return modules or not own_robot


def _hang_reporter(seed: int):
    """A seed's run-time diagnostics: only a hook that blocks the engine (PF903) is said, on the
    worker's stderr with its seed (faults and the rest are in the row's summary); a sweep that
    stops moving then says why."""
    def report(diagnostic) -> None:
        if diagnostic.code == "PF903":
            print(f"playful: seed {seed}: warning: {diagnostic.message}", file=sys.stderr, flush=True)
    return report


CRASHED = "crashed: its worker process died (a segfault, os._exit or os.abort in the run's code)"


def _in_pool(spec, seeds, workers, rows: _Rows) -> None:
    """The rows of ``seeds`` run in ``workers`` processes, into ``rows``. A process that dies (a
    segfault in a leaf) breaks the whole pool: the seeds it took with it run again, each alone,
    and the one that dies again is a row saying so; the others stand."""
    own = {"max_tasks_per_child": 1} if needs_own_processes(spec) else {}
    broken = _pool_pass(spec, seeds, workers, own, rows)
    for seed in broken if len(broken) > 1 else ():
        if _pool_pass(spec, [seed], 1, own, rows):
            rows.take(_failed_row(seed, CRASHED, 1))
    if len(broken) == 1:
        rows.take(_failed_row(broken[0], CRASHED, 1))


def _pool_pass(spec, seeds, workers, own, rows: _Rows) -> list[int]:
    """Run ``seeds``, their rows into ``rows``: the seeds whose pool broke before they ended."""
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor, as_completed
    from concurrent.futures.process import BrokenProcessPool

    context = multiprocessing.get_context("spawn")  # no state (threads, GL) inherited by a fork
    broken = []
    with ProcessPoolExecutor(max_workers=min(workers, len(seeds)), mp_context=context, **own) as pool:
        futures = {pool.submit(run_seed, spec, seed): seed for seed in seeds}
        left = set(futures)
        for future in as_completed(futures):
            left.discard(future)
            try:
                row = future.result()
            except BrokenProcessPool:
                broken.append(futures[future])
                continue
            try:
                rows.take(row)
            except SweepError:
                pool.shutdown(cancel_futures=True)  # the seeds not started are not run; those running end
                for other in left:
                    if not other.cancelled() and other.exception() is None:
                        rows.ended_meanwhile(other.result())
                raise
    return sorted(broken)


#: Seconds between looks at a Dask cluster's workers while no row comes.
DASK_LOOK_EVERY = 2.0


def _on_dask(spec, seeds, address, rows: _Rows, on_note) -> None:
    from concurrent.futures import CancelledError

    try:
        from distributed import Client, wait
        from distributed.scheduler import KilledWorker
    except ImportError:
        raise SweepError("--dask needs dask.distributed: pip install 'playful-toolchain[dask]'") from None
    try:
        client = Client(address, timeout="10s")
    except (ValueError, TypeError) as exc:  # not an address at all
        raise SweepError(f"--dask {address}: not a Dask scheduler address ({exc}); give one as "
                         "tcp://HOST:PORT", usage=True) from None
    except (OSError, TimeoutError) as exc:
        raise SweepError(f"cannot reach the Dask scheduler at {address}: {exc}") from None
    try:
        pending = client.map(run_seed, [spec] * len(seeds), seeds, pure=False)
        waiting_said = False
        while pending:
            try:
                done, pending = wait(pending, timeout=DASK_LOOK_EVERY, return_when="FIRST_COMPLETED")
            except TimeoutError:  # nothing finished meanwhile: is anyone working?
                idle = not client.nthreads()
                if idle and not waiting_said and on_note is not None:
                    on_note(f"waiting for a Dask worker: the scheduler at {address} has none left "
                            f"({len(rows)} of {len(seeds)} seeds done)")
                waiting_said = idle  # said once for each time the cluster is left without workers
                continue
            waiting_said = False
            done = list(done)
            for n, future in enumerate(done):
                try:
                    rows.take(future.result())
                except SweepError:
                    client.cancel(list(pending))  # the seeds not ended are not run
                    for other in done[n + 1:]:  # those ended at the same time are kept
                        if other.status == "finished":
                            rows.ended_meanwhile(other.result())
                    raise
    except (CancelledError, OSError) as exc:  # OSError: distributed's CommClosedError among them
        raise SweepError(f"lost the Dask scheduler at {address} after {len(rows)} of {len(seeds)} seeds "
                         f"({_first_line(exc)})") from None
    except KilledWorker as exc:
        raise SweepError(f"a seed's run ended the Dask workers that took it ({_first_line(exc)}), after "
                         f"{len(rows)} of {len(seeds)} seeds") from None
    finally:
        client.close()


def _first_line(exc: BaseException) -> str:
    text = str(exc).strip()
    return text.splitlines()[0] if text else type(exc).__name__


# ------------------------------------------------------------------ aggregates

def quantile(values: list[float], q: float) -> float:
    """The q-quantile by linear interpolation (numpy's default)."""
    ordered = sorted(values)
    position = (len(ordered) - 1) * q
    low = math.floor(position)
    high = min(low + 1, len(ordered) - 1)
    return ordered[low] + (ordered[high] - ordered[low]) * (position - low)


def aggregates(rows: list[dict[str, Any]]) -> dict[str, Any]:
    """Reach rate and time-to-reach quantiles per target, faults, switches, the robots' events, speed."""
    n = len(rows)
    summaries = [row["summary"] for row in rows]
    targets = sorted({t for s in summaries for t in list(s.get("reached", {})) + list(s.get("closest", {}))})
    per_target = {}
    for target in targets:
        times = [s["reached"][target] for s in summaries if target in s.get("reached", {})]
        per_target[target] = {"reached": len(times), "rate": len(times) / n if n else 0.0,
                              **({"p50": quantile(times, 0.5), "p90": quantile(times, 0.9), "max": max(times)}
                                 if times else {})}
    rtfs = [row["rtf"] for row in rows if row.get("rtf")]
    events: dict[str, int] = {}
    for summary in summaries:
        for ev, n in summary.get("events", {}).items():
            events[ev] = events.get(ev, 0) + n
    return {
        "runs": n, "failed": sum(1 for s in summaries if s.get("exit", 1) != 0),
        "targets": per_target,
        "faults": sum(len(s.get("faults", ())) for s in summaries),
        "runs_with_faults": sum(1 for s in summaries if s.get("faults")),
        "switches": sum(len(s.get("switches", ())) for s in summaries),
        "events": dict(sorted(events.items())),
        "rtf_median": quantile(rtfs, 0.5) if rtfs else None,
        "wall_s": round(sum(row.get("wall_s") or 0.0 for row in rows), 3),
    }


def aggregate_table(rows: list[dict[str, Any]]) -> str:
    """The aggregates as the text ``playful sweep`` prints."""
    agg = aggregates(rows)
    n = agg["runs"]
    lines = [f"{n} run{'s' if n != 1 else ''}, {n - agg['failed']} exited 0"]
    if agg["targets"]:
        lines.append(f"{'target':<10} {'reached':>9} {'rate':>6} {'p50 s':>7} {'p90 s':>7} {'max s':>7}")
        for target, t in agg["targets"].items():
            times = [f"{t[k]:7.2f}" if k in t else f"{'-':>7}" for k in ("p50", "p90", "max")]
            lines.append(f"{target:<10} {t['reached']:>4}/{n:<4} {100 * t['rate']:5.0f}% {' '.join(times)}")
    lines.append(f"faults: {agg['faults']} (in {agg['runs_with_faults']} run{'s' if agg['runs_with_faults'] != 1 else ''})"
                 f"; switches: {agg['switches']} ({agg['switches'] / n:.1f} per run)" if n else "no run")
    if agg["events"]:
        lines.append("robot events: " + ", ".join(f"{n} {ev}" for ev, n in agg["events"].items()))
    errors = sorted({row["summary"]["error"] for row in rows if "error" in row["summary"]})
    lines += [f"error: {error}" for error in errors]
    if agg["rtf_median"]:
        lines.append(f"speed: {agg['rtf_median']:.0f}x real time per run (median), {agg['wall_s']:.1f} s of runs")
    return "\n".join(lines)


def row_line(row: dict[str, Any]) -> str:
    """One JSON line of ``--out`` (keys in a fixed order)."""
    import json

    return json.dumps({"seed": row["seed"], "summary": row["summary"], "rtf": row["rtf"], "wall_s": row["wall_s"]},
                      separators=(",", ":"), allow_nan=False)


def progress_line(row: dict[str, Any]) -> str:
    """What one finished seed prints on stderr: what it reached (for a robot whose summary has
    targets), its faults, how long it took."""
    s = row["summary"]
    if "error" in s:
        return f"seed {row['seed']}: {s['error']}"
    if "reached" in s:
        reached = ", ".join(f"{c} at {t:.1f} s" for c, t in s["reached"].items()) or "nothing reached"
    else:
        switches = len(s.get("switches", ()))
        reached = f"{switches} switch{'es' if switches != 1 else ''}"
    faults = f", {len(s['faults'])} fault{'s' if len(s['faults']) != 1 else ''}" if s["faults"] else ""
    return f"seed {row['seed']}: {reached}{faults} ({row['wall_s']:.1f} s)"

"""``playful view TRACE``: serve the web view of a recorded (or still growing) trace."""

from __future__ import annotations

import sys
import threading
from pathlib import Path

import click

from .common import EXIT_FAILED, EXIT_OK, EXIT_USAGE, guarded

VIEW_HELP = """Serve the web view of a trace written by `playful run --trace`.

The page draws the tree as `playful graph` does, the running leaves, memory,
resources and their holders, and a timeline with a scrubber. A trace still being
written is followed as it grows. Without --script the trace's own `script` is
used (its `ir_sha256` must match). Prints the URL (with its access token) on
stdout; serves until Ctrl-C.

\b
Examples:
  playful run examples/hello.play --fast --duration 30 --trace hello.jsonl --trace-values
  playful view hello.jsonl
  playful view run.jsonl --script behavior.play --web 8080
"""


def _fail(message: str, code: int) -> int:
    print(f"playful: {message}", file=sys.stderr)
    return code


@click.command("view", help=VIEW_HELP)
@click.argument("trace", metavar="TRACE.jsonl", type=click.Path(dir_okay=False))
@click.option("--script", "script", default=None, metavar="FILE",
              help="The .play script or .json IR that made the trace [default: the trace's `script`].")
@click.option("-I", "--import", "imports", multiple=True, metavar="VOCAB",
              help="Vocabulary visible to a .play script, as if it said `import VOCAB` (repeatable).")
@click.option("--web", "web", default=None, metavar="[HOST:]PORT",
              help="Where to serve [default: 127.0.0.1 and a free port].")
@guarded
def view_command(trace, script, imports, web) -> None:
    sys.exit(serve_trace(Path(trace), script, tuple(imports), web))


def serve_trace(trace: Path, script: str | None, imports: tuple[str, ...], web: str | None) -> int:
    from playful.traces.lines import TraceError
    from playful.ir.identity import ir_sha256
    from playful.pipeline import LoadError, load
    from playful.traces.origin import first_run_event, imports_of, no_script_reason, script_of
    from playful.web.history import History, index_file
    from playful.web.server import AddressError, WebServer, parse_address

    from .stopping import Signalled, StopOnSignal
    from .web import announce, wait_for_signal

    try:
        host, port = parse_address(web)
    except AddressError as exc:
        return _fail(f"--web: {exc}", EXIT_USAGE)
    try:
        run = first_run_event(trace)
    except OSError as exc:
        return _fail(f"cannot read {trace}: {exc.strerror or exc}", EXIT_USAGE)
    except TraceError as exc:
        return _fail(str(exc), EXIT_FAILED)
    path = Path(script) if script else script_of(run, trace)
    if path is None:
        return _fail(no_script_reason(run, trace) + "; give it with --script FILE", EXIT_FAILED)
    imports = imports_of(run, imports)  # what the run's script saw (its robot's vocabulary too)
    try:
        loaded = load(path, str(path), imports)
    except LoadError as exc:
        return _fail(str(exc), EXIT_USAGE if exc.usage else EXIT_FAILED)
    if loaded.ir is None:
        return _fail(f"{path} has errors; nothing to show", EXIT_FAILED)
    recorded = run.get("ir_sha256") if run else None
    if isinstance(recorded, str) and recorded != ir_sha256(loaded.ir):
        return _fail(f"{trace} is a trace of {run.get('script') or 'another program'}, not of {path} "
                     "(its ir_sha256 differs)", EXIT_FAILED)
    from playful.web.history import FileEvents

    history = History(FileEvents(trace))
    stop = threading.Event()
    problems: list[str] = []

    def index() -> None:
        try:
            index_file(trace, history, follow=stop)
        except (TraceError, OSError) as exc:  # the page shows what was read before it, and says why
            problems.append(str(exc))
            history.fail(str(exc))
            print(f"playful: {exc}; the view shows the events before it", file=sys.stderr)

    frequency = float(run.get("frequency", 50.0)) if run else 50.0  # checked by the trace's shape
    server = WebServer(loaded.ir, history, frequency=frequency, script=str(path),
                       duration=run.get("duration") if run else None)
    indexer = threading.Thread(target=index, daemon=True, name="playful-index")
    indexer.start()
    try:
        with StopOnSignal() as signals:
            try:
                url = server.start(host, port)
            except OSError as exc:
                return _fail(f"--web {web}: cannot serve: {exc.strerror or exc}", EXIT_USAGE)
            announce(url, host)
            wait_for_signal(signals)
    except Signalled:
        pass
    finally:
        stop.set()
        server.stop()
    if problems:
        return _fail(problems[0], EXIT_FAILED)
    return EXIT_OK

"""``playful``: run behaviors and draw their trees. Thin: options in, one library call, exit code."""

from __future__ import annotations

import sys
from pathlib import Path

import click

from playful import __version__

from .common import EXIT_FAILED, EXIT_FAULT_STOP, EXIT_OK, EXIT_USAGE, default_format, guarded, use_color

RUN_HELP = """Run a behavior: a .play script (checked and compiled in-process) or a .json IR.

Without --sim there is no robot: pure logic, with vocabularies such as `console`.
Without --duration the run goes on until Ctrl-C, which stops every leaf and
flushes the trace. Exit codes: 0 at the end of --duration or on Ctrl-C (also
after isolated faults), 1 when the script has errors or cannot be loaded, 3 when
--on-fault stop ended the run.

\b
Examples:
  playful run examples/hello.play --duration 6
  playful run examples/hello.play --fast --duration 60 --trace hello.jsonl
  playc compile behavior.play -o behavior.json && playful run behavior.json --fast --duration 10
"""


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, "--version", prog_name="playful")
def main() -> None:
    """playful: run Playful behaviors and draw their trees.

    \b
    playful run FILE      execute a .play script or a compiled .json IR
    """


def _sim_options(values) -> dict[str, str]:
    options = {}
    for item in values:
        key, sep, value = item.partition("=")
        if not sep or not key:
            raise click.BadParameter(f"{item!r} is not KEY=VALUE", param_hint="--sim-option")
        options[key.strip()] = value.strip()
    return options


@main.command("run", help=RUN_HELP)
@click.argument("file", metavar="FILE")
@click.option("-I", "--import", "imports", multiple=True, metavar="VOCAB",
              help="Vocabulary visible to a .play script, as if it said `import VOCAB` (repeatable).")
@click.option("--sim", metavar="NAME", default=None, help="Simulation backend (e.g. nao); implies --import NAME.")
@click.option("--fast", is_flag=True, help="Lock-step: engine time advances as fast as possible, deterministically.")
@click.option("--duration", type=click.FloatRange(min=0), default=None, metavar="SECONDS",
              help="Engine seconds to run [default: until Ctrl-C].")
@click.option("--frequency", type=click.FloatRange(min=0, min_open=True), default=50.0, show_default=True,
              metavar="HZ", help="Engine tick rate.")
@click.option("--trace", "trace_path", type=click.Path(dir_okay=False), default=None, metavar="FILE.jsonl",
              help="Write every event (start, stop, switch, spawn, despawn, fault, ...) as JSON lines.")
@click.option("--seed", type=int, default=0, show_default=True, help="Seed for everything random (sims).")
@click.option("--sim-option", "sim_options", multiple=True, metavar="KEY=VALUE",
              help="A simulation setting, e.g. balls=2 (repeatable).")
@click.option("--perception", default=None, metavar="MODE", help="Alias of --sim-option perception=MODE.")
@click.option("--record", type=click.Path(dir_okay=False), default=None, metavar="FILE.mp4",
              help="Record a video of the simulation.")
@click.option("--viewer", is_flag=True, help="Open the simulation's interactive viewer.")
@click.option("--monitor", is_flag=True, help="Show a live tree of the running behavior.")
@click.option("--on-fault", type=click.Choice(("isolate", "stop")), default="isolate", show_default=True,
              help="isolate: a faulty leaf or evaluation backs off and the run goes on; stop: end the run (exit 3).")
@guarded
def run_command(file, imports, sim, fast, duration, frequency, trace_path, seed, sim_options,
                perception, record, viewer, monitor, on_fault) -> None:
    from playful.cli.run import RunRequest, execute

    options = _sim_options(sim_options)
    if perception:
        options["perception"] = perception
    request = RunRequest(
        file=Path(file), display=file, imports=tuple(imports) + ((sim,) if sim else ()), sim=sim,
        fast=fast, duration=duration, frequency=frequency, trace_path=trace_path, seed=seed,
        sim_options=options, record=record, viewer=viewer, monitor=monitor, on_fault=on_fault,
        diagnostics_format=default_format(), color=use_color(sys.stderr))
    sys.exit(execute(request))


__all__ = ["main", "EXIT_OK", "EXIT_FAILED", "EXIT_USAGE", "EXIT_FAULT_STOP"]

if __name__ == "__main__":  # pragma: no cover
    main()

"""What ``playc`` and ``playful`` share: exit codes, the internal-error guard, output helpers."""

from __future__ import annotations

import atexit
import functools
import gc
import os
import sys
import traceback
from typing import NoReturn

import click

from playful.diagnostics.render import FORMATS  # noqa: F401 - re-exported; renderers load on use
from playful.extras import MissingExtra, missing_extra

from .checking import default_format, plural, show_library_warnings, use_color  # noqa: F401 - shared with the click-free check

EXIT_OK = 0
EXIT_FAILED = 1
EXIT_USAGE = 2
EXIT_FAULT_STOP = 3



def fail_internal(exc: BaseException) -> NoReturn:
    """Report a bug of the toolchain itself (exit 2); the traceback only with PLAYFUL_DEBUG=1."""
    click.echo(f"internal error: {type(exc).__name__}: {exc}", err=True)
    if os.environ.get("PLAYFUL_DEBUG"):
        traceback.print_exception(exc, file=sys.stderr)
    else:
        click.echo("This is a bug in Playful, not in your script. Set PLAYFUL_DEBUG=1 to see "
                   "the traceback, and please report it.", err=True)
    sys.exit(EXIT_USAGE)


def _reader_went_away() -> NoReturn:
    """stdout's reader closed it (``playc check … | head``): stop quietly, as Unix tools do.
    Python would report the broken pipe again when it flushes stdout at exit, so stdout is
    pointed at /dev/null first."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError):
        pass
    sys.exit(EXIT_FAILED)


def guarded(fn):
    """Run a command body; anything unexpected becomes an internal error, never a traceback."""

    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        try:
            return fn(*args, **kwargs)
        except (click.exceptions.Exit, click.ClickException, click.Abort, SystemExit):
            raise
        except KeyboardInterrupt:
            click.echo("interrupted", err=True)
            sys.exit(130)
        except BrokenPipeError:
            _reader_went_away()
        except ImportError as exc:
            missing = missing_extra(exc)
            if missing is None:
                fail_internal(exc)
            _needs_extra(missing)
        except Exception as exc:  # noqa: BLE001 - the last line of defence
            fail_internal(exc)

    return wrapper


def _needs_extra(missing: MissingExtra) -> NoReturn:
    """A part of Playful whose extra is not installed: say which to install (exit 1)."""
    context = click.get_current_context(silent=True)
    program = context.find_root().info_name if context is not None else "playful"
    click.echo(f"{program}: {missing}", err=True)
    sys.exit(EXIT_FAILED)


def run_console(group: click.Group, program: str) -> None:
    """Run a command group as the console script ``program``, and exit without the teardown
    garbage collection.

    At exit the interpreter garbage-collects every object of every imported module;
    with networkx loaded (300 modules) that took 80 ms, longer than checking a
    1,000-statement script. Frozen objects are skipped by those passes. Files are
    closed by then; only cycles left for the collector are not finalized, which the
    process's end makes moot. Registered before the command runs, the freeze comes
    after the exit handlers the command registers (temporary folders, threads).
    """
    atexit.register(gc.freeze)
    show_library_warnings()
    group(prog_name=program)

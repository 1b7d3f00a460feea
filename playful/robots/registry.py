"""Naming a robot: an entry point of the group ``playful.robots``, ``MODULE:ATTR`` or ``FILE.py:ATTR``.

A name leads to a *factory*, called as ``factory(seed=SEED, options=OPTIONS)`` (``OPTIONS`` a
``dict[str, str]``, the ``--robot-option`` values) that returns a :class:`Backend`. A Backend
subclass is a factory itself. ``nao``, ``apollo`` and ``none`` are entry points of this package,
registered the same way a user's are (``[project.entry-points."playful.robots"]`` in its
``pyproject.toml``).

A factory may carry ``vocabulary`` (a Backend subclass has it as a class attribute): a script
then sees that vocabulary (``--robot nao`` implies ``--import nao``) and is checked before the
robot is made.

Every way this can go wrong — an unknown name, a module or file that does not import, an
attribute that is missing, a factory that raises or returns something else — is a
:class:`RobotError` with a clear message (``playful run`` exits 1), never a traceback.
"""

from __future__ import annotations

import importlib
import importlib.util
import sys
from dataclasses import dataclass
from importlib.metadata import EntryPoint, entry_points
from pathlib import Path
from typing import Any, Callable

from ..extras import MissingExtra
from ..importing import error_text, import_file
from .backend import Backend
from .errors import RobotError

GROUP = "playful.robots"
ALIASES = {"null": "none"}  # older spelling of --sim none

Factory = Callable[..., Backend]


@dataclass(frozen=True)
class Registered:
    """A robot of the ``playful.robots`` entry point group: its name, the ``module:attr`` it
    names and the distribution that registers it."""

    name: str
    value: str
    origin: str

    def describe(self) -> str:
        """The first line of the factory's docstring (loading it imports its module), or why it
        cannot be loaded."""
        try:
            factory = _load_entry(self.name, EntryPoint(self.name, self.value, GROUP))
        except RobotError as exc:
            return f"(cannot be loaded: {exc})"
        return first_doc_line(factory)


def first_doc_line(obj: Any) -> str:
    """The first non-blank line of an object's docstring ('' without one)."""
    doc = getattr(obj, "__doc__", None) or ""
    return next((line.strip() for line in doc.splitlines() if line.strip()), "")


def registered() -> list[Registered]:
    """The robots of the entry point group, by name (a name registered twice: the first one)."""
    found: dict[str, Registered] = {}
    for entry in entry_points(group=GROUP):
        dist = getattr(entry, "dist", None)
        origin = f"{dist.metadata['Name']} {dist.version}" if dist is not None else "?"
        found.setdefault(entry.name, Registered(entry.name, entry.value, origin))
    return [found[name] for name in sorted(found)]


def is_path_spec(spec: str) -> bool:
    """``MODULE:ATTR`` or ``FILE.py:ATTR`` (not a registered name)."""
    return ":" in spec


def resolve(spec: str, base: Path | None = None, *, fresh: bool = False) -> Factory:
    """The factory ``spec`` names: a registered name, ``MODULE:ATTR`` or ``FILE.py:ATTR``
    (a relative FILE from ``base``, default the current directory; a MODULE from ``sys.path``,
    else from ``base``). ``fresh``: a FILE is imported afresh (what a previous import left in
    its module is gone)."""
    spec = spec.strip()
    if not spec:
        raise RobotError("no robot named (--robot NAME, MODULE:ATTR or FILE.py:ATTR)")
    if not is_path_spec(spec):
        return _registered_factory(ALIASES.get(spec, spec))
    where, _, attr = spec.rpartition(":")
    if not where or not attr:
        raise RobotError(f"robot {spec!r}: expected NAME, MODULE:ATTR or FILE.py:ATTR")
    if where.endswith(".py"):
        module = _import_file(Path(where) if base is None else base / where, spec, fresh)
    else:
        module = _import_module(where, spec, Path.cwd() if base is None else base)
    return _attribute(module, attr, spec)


def make(factory: Factory, *, seed: int = 0, options: dict[str, str] | None = None,
         spec: str = "") -> Backend:
    """``factory(seed=seed, options=options)``, checked to be a :class:`Backend`: whatever it
    raises is a :class:`RobotError`, but a KeyboardInterrupt (Ctrl-C), which goes through."""
    what = f"robot {spec!r}" if spec else "the robot factory"
    try:
        backend = factory(seed=seed, options=dict(options or {}))
    except RobotError:
        raise
    except MissingExtra as exc:  # the robot's part of Playful is not installed: say which extra
        raise RobotError(str(exc)) from None
    except KeyboardInterrupt:  # Ctrl-C (or a signal, cli/stopping.py) while it is made: the command ends
        raise
    except BaseException as exc:  # user code: whatever else it raised (SystemExit too) is a clear message
        raise RobotError(f"{what} could not be made: {error_text(exc)}") from exc
    if not isinstance(backend, Backend):
        raise RobotError(f"{what} returned {_kind(backend)}, not a playful.robots.Backend")
    return backend


def load(spec: str, *, seed: int = 0, options: dict[str, str] | None = None,
         base: Path | None = None, fresh: bool = False) -> Backend:
    """The robot ``spec`` names, made with ``seed`` and ``options`` (``fresh``: as :func:`resolve`)."""
    return make(resolve(spec, base, fresh=fresh), seed=seed, options=options, spec=spec)


def says_realtime(factory: Factory) -> bool:
    """Whether a factory says, before its robot is made, that the robot is realtime (a Backend
    class with ``realtime = True``): a lock-step run refuses it without making it (connecting)."""
    return getattr(factory, "realtime", False) is True


def realtime_refusal(robot: str, what_runs: str) -> str:
    """Why the realtime robot ``robot`` (its name or spec) cannot run lock-step, as
    ``what_runs`` (``--fast``, ``playful sweep``, ...) would run it."""
    return f"the robot {robot!r} follows the wall clock (realtime): it cannot run lock-step ({what_runs})"


def implied_vocabulary(factory: Factory) -> str | None:
    """The vocabulary a factory says its robot implies, before the robot is made (or None)."""
    vocabulary = getattr(factory, "vocabulary", None)
    return vocabulary if isinstance(vocabulary, str) and vocabulary else None


# ---------------------------------------------------------------- helpers

def _registered_factory(name: str) -> Factory:
    entries = {entry.name: entry for entry in entry_points(group=GROUP)}
    entry = entries.get(name)
    if entry is None:
        from ..suggest import closest

        names = sorted(entries)
        suggestion = closest(name, names)
        maybe = f"did you mean {suggestion!r}? " if suggestion else ""
        listed = ", ".join(names) if names else "none"
        raise RobotError(f"unknown robot {name!r}; {maybe}registered: {listed} "
                         "(or name one as MODULE:ATTR or FILE.py:ATTR; `playful robots` lists them)")
    return _load_entry(name, entry)


def _load_entry(name: str, entry: EntryPoint) -> Factory:
    try:
        factory = entry.load()
    except MissingExtra as exc:
        raise RobotError(str(exc)) from None
    except BaseException as exc:  # a plugin's module is user code
        raise RobotError(f"robot {name!r} ({entry.value}) cannot be loaded: {error_text(exc)}") from exc
    if not callable(factory):
        raise RobotError(f"robot {name!r} ({entry.value}) is {_kind(factory)}, not a factory")
    return factory


def _import_module(name: str, spec: str, folder: Path):
    _find_in_folder(name.partition(".")[0], folder)
    try:
        return importlib.import_module(name)
    except ModuleNotFoundError as exc:
        if exc.name and name.startswith(exc.name):
            raise RobotError(f"robot {spec!r}: no module named {exc.name!r}") from None
        raise RobotError(f"robot {spec!r}: importing {name} failed: {error_text(exc)}") from exc
    except BaseException as exc:
        raise RobotError(f"robot {spec!r}: importing {name} failed: {error_text(exc)}") from exc


def _find_in_folder(top: str, folder: Path) -> None:
    """Let a module (or package) ``top`` of ``folder`` be imported when ``sys.path`` has none of
    that name, as ``python -m`` finds one in the current directory: the folder joins
    ``sys.path``, as a FILE.py robot's folder does."""
    try:
        if importlib.util.find_spec(top) is not None:
            return
    except (ImportError, ValueError):  # not a module name: the import says so
        return
    if (folder / f"{top}.py").is_file() or (folder / top / "__init__.py").is_file():
        where = str(folder.resolve())
        if where not in sys.path:
            sys.path.append(where)


def _import_file(path: Path, spec: str, fresh: bool = False):
    try:
        resolved = path.resolve(strict=True)
    except (OSError, RuntimeError):
        raise RobotError(f"robot {spec!r}: no file {path}") from None
    if not resolved.is_file():
        raise RobotError(f"robot {spec!r}: {path} is not a regular file")
    try:
        return import_file(resolved, f"playful_robot_{resolved.stem}", fresh=fresh)
    except BaseException as exc:
        raise RobotError(f"robot {spec!r}: importing {path} failed: {error_text(exc)}") from exc


def _attribute(module, attr: str, spec: str) -> Factory:
    obj: Any = module
    for part in attr.split("."):
        try:
            obj = getattr(obj, part)
        except AttributeError:
            raise RobotError(f"robot {spec!r}: {getattr(module, '__name__', module)} has no {attr!r}") from None
        except BaseException as exc:
            raise RobotError(f"robot {spec!r}: reading {attr!r} failed: {error_text(exc)}") from exc
    if not callable(obj):
        raise RobotError(f"robot {spec!r} is {_kind(obj)}, not a factory (a Backend class or a function)")
    return obj


def _kind(obj: Any) -> str:
    return "None" if obj is None else f"a {type(obj).__name__}"


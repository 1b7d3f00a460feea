"""Runtime vocabulary binding: import the vocabularies an IR names (only those) and bind symbols.

At load, each bound class or function is checked against what the checker
read (the IR's symbol): a leaf whose resources or parameters changed since
``playc compile``, or a symbol that disappeared, is a :class:`BindError`.
"""

from __future__ import annotations

import hashlib
import importlib
import importlib.util
import inspect
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable


class BindError(Exception):
    """A vocabulary that cannot be imported or no longer matches the IR (a clear message)."""


@dataclass(frozen=True)
class BoundLeaf:
    """A leaf class and what the IR says about it."""

    name: str
    cls: type
    resources: tuple[str, ...]
    frequency: float | None
    threaded: bool
    params: dict[str, Any]        # name -> default (from the IR)
    scheme_params: frozenset[str]
    target: str


@dataclass(frozen=True)
class BoundEvaluation:
    """An evaluation function and what the IR says about it."""

    name: str
    fn: Callable[..., Any]
    params: dict[str, Any]
    injected: tuple[str, ...]
    returns: str | None
    target: str


def _import_vocabulary(entry: dict[str, Any]):
    kind, module = entry["kind"], entry["module"]
    try:
        if kind == "file":
            return _import_file(Path(entry["path"]), module, entry.get("sha256"))
        if kind == "module" and entry.get("sys_path") and entry["sys_path"] not in sys.path:
            sys.path.insert(0, entry["sys_path"])
        return importlib.import_module(module)
    except BindError:
        raise
    except Exception as exc:  # the user's module failed to import: their error, shown plainly
        raise BindError(f"cannot import vocabulary {entry['name']!r} ({module}): "
                        f"{type(exc).__name__}: {exc}") from exc


def _import_file(path: Path, module: str, sha256: str | None):
    if not path.is_file():
        raise BindError(f"vocabulary file {path} is missing (the IR was compiled against it)")
    data = path.read_bytes()
    if sha256 and hashlib.sha256(data).hexdigest() != sha256:
        # Changed since compile: bind anyway, the symbol checks below tell if it still fits.
        pass
    name = f"{module}_{hashlib.sha256(str(path).encode()).hexdigest()[:8]}"
    if name in sys.modules:
        return sys.modules[name]
    spec = importlib.util.spec_from_file_location(name, path)
    if spec is None or spec.loader is None:
        raise BindError(f"cannot load vocabulary file {path}")
    mod = importlib.util.module_from_spec(spec)
    sys.modules[name] = mod
    sys.path.insert(0, str(path.parent))  # its own sibling imports
    try:
        spec.loader.exec_module(mod)
    except Exception:
        del sys.modules[name]
        raise
    return mod


def _attribute(module, qualname: str, what: str, vocabulary: str):
    obj = module
    for part in qualname.split("."):
        obj = getattr(obj, part, None)
        if obj is None:
            raise BindError(f"{what} {qualname!r} is no longer in vocabulary {vocabulary!r}; "
                            "recompile the script")
    return obj


def bind_leaf(name: str, symbol: dict[str, Any], module, vocabulary: str) -> BoundLeaf:
    cls = _attribute(module, symbol["qualname"], "leaf class", vocabulary)
    if not inspect.isclass(cls):
        raise BindError(f"{symbol['qualname']!r} in vocabulary {vocabulary!r} is not a class")
    resources = tuple(getattr(cls, "resources", ()) or ())
    if resources != tuple(symbol["resources"]):
        raise BindError(f"leaf {name!r} now claims resources {resources}, but the IR was "
                        f"compiled when it claimed {tuple(symbol['resources'])}; recompile")
    params = {p["name"]: p["default"] for p in symbol["params"]}
    for param in params:
        if not hasattr(cls, param):
            raise BindError(f"leaf {name!r} has no parameter {param!r} any more; recompile")
    schemes = frozenset(p["name"] for p in symbol["params"] if p["type"] == "SchemeType")
    frequency = getattr(cls, "frequency", None)
    return BoundLeaf(name, cls, resources, float(frequency) if frequency else None,
                     bool(getattr(cls, "threaded", False)), params, schemes, symbol["target"])


def bind_evaluation(name: str, symbol: dict[str, Any], module, vocabulary: str) -> BoundEvaluation:
    fn = _attribute(module, symbol["qualname"], "evaluation", vocabulary)
    if not callable(fn):
        raise BindError(f"{symbol['qualname']!r} in vocabulary {vocabulary!r} is not callable")
    try:
        accepted = set(inspect.signature(fn).parameters)
    except (TypeError, ValueError):
        accepted = None
    wanted = set(symbol["injected"]) | {p["name"] for p in symbol["params"]}
    if accepted is not None and not wanted <= accepted:
        missing = ", ".join(sorted(wanted - accepted))
        raise BindError(f"evaluation {name!r} no longer takes {missing}; recompile")
    return BoundEvaluation(name, fn, {p["name"]: p["default"] for p in symbol["params"]},
                           tuple(symbol["injected"]), symbol["returns"], symbol["target"])


@dataclass
class Bindings:
    leaves: dict[str, BoundLeaf]
    evaluations: dict[str, BoundEvaluation]
    modules: dict[str, Any]  # vocabulary name -> module

    def requires_sim(self) -> set[str]:
        """Sims the imported vocabularies need (a module-level ``REQUIRES_SIM``)."""
        return {getattr(m, "REQUIRES_SIM") for m in self.modules.values() if getattr(m, "REQUIRES_SIM", None)}


def bind(ir: dict[str, Any]) -> Bindings:
    """Import every vocabulary the IR names and bind its leaves and evaluations."""
    vocabularies = ir["vocabularies"]
    modules = [_import_vocabulary(entry) for entry in vocabularies]
    leaves = {}
    for name, symbol in ir["leaves"].items():
        index = symbol["vocabulary"]
        leaves[name] = bind_leaf(name, symbol, modules[index], vocabularies[index]["name"])
    evaluations = {}
    for name, symbol in ir["evaluations"].items():
        index = symbol["vocabulary"]
        evaluations[name] = bind_evaluation(name, symbol, modules[index], vocabularies[index]["name"])
    return Bindings(leaves, evaluations, {v["name"]: m for v, m in zip(vocabularies, modules)})

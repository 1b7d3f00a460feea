"""Project configuration: ``[tool.playful]`` in the nearest ``pyproject.toml`` (SPEC §3).

Keys: ``vocabularies`` (list of names, as if imported), ``include-path`` and
``paths`` (lists of directories, relative to the pyproject.toml).
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from . import fs


@dataclass(frozen=True)
class ConfigProblem:
    """Why ``[tool.playful]`` cannot be used: a PF106 variant of the registry and its fields."""

    variant: str
    fields: tuple[tuple[str, Any], ...]

    @classmethod
    def of(cls, variant: str, **fields: Any) -> "ConfigProblem":
        return cls(variant, tuple(fields.items()))


@dataclass(frozen=True)
class ProjectConfig:
    """What ``[tool.playful]`` says, with directories made absolute."""

    file: Path | None = None
    vocabularies: tuple[str, ...] = ()
    include_path: tuple[Path, ...] = ()
    paths: tuple[Path, ...] = ()
    problems: tuple[ConfigProblem, ...] = ()


def find_pyproject(start: Path) -> Path | None:
    """The nearest ``pyproject.toml`` at or above ``start`` (a directory)."""
    for folder in (start, *start.parents):
        candidate = folder / "pyproject.toml"
        if fs.is_file(candidate):
            return candidate
    return None


def load_config(script_dir: Path) -> ProjectConfig:
    """The configuration that applies to scripts in ``script_dir``.

    A missing file or table gives the empty configuration; an unreadable one
    gives it too, with the reason in ``problems``.
    """
    pyproject = find_pyproject(fs.resolve(script_dir))
    if pyproject is None:
        return ProjectConfig()
    try:
        data = tomllib.loads(fs.read_text(pyproject))
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError) as exc:
        problem = ConfigProblem.of("config-unreadable", file=str(pyproject), error=str(exc))
        return ProjectConfig(pyproject, problems=(problem,))
    tool = data.get("tool", {})
    table = tool.get("playful", {}) if isinstance(tool, dict) else None
    if not isinstance(table, dict):
        problem = ConfigProblem.of("config-not-table", file=str(pyproject))
        return ProjectConfig(pyproject, problems=(problem,))
    base = pyproject.parent
    problems: list[ConfigProblem] = []

    def strings(key: str) -> tuple[str, ...]:
        value = table.get(key, [])
        if isinstance(value, list) and all(isinstance(v, str) for v in value):
            return tuple(value)
        problems.append(ConfigProblem.of("config-not-strings", file=str(pyproject), key=key))
        return ()

    return ProjectConfig(
        file=pyproject,
        vocabularies=strings("vocabularies"),
        include_path=tuple(base / p for p in strings("include-path")),
        paths=tuple(base / p for p in strings("paths")),
        problems=tuple(problems),
    )

"""``playc vocab NAME``: a vocabulary's symbols for users (text) and editors (JSON)."""

from __future__ import annotations

import json
from pathlib import Path

from playful.config import load_config
from playful.diagnostics.codes import PF106
from playful.vocab.builtins import builtin_vocabulary
from playful.vocab.loader import SearchPath, VocabularyError, load_vocabulary
from playful.vocab.model import LeafInfo, Param, Vocabulary, to_json


def _load(name: str, cwd: Path) -> Vocabulary:
    if name == "builtins":
        return builtin_vocabulary()
    config = load_config(cwd)
    is_file = name.endswith(".py")
    vocabulary, _ = load_vocabulary(name, is_file, cwd, SearchPath(cwd, config.paths, config.include_path))
    return vocabulary


def _param(p: Param) -> str:
    default = repr(p.default) if p.default_known else "…"
    return f"{p.name}: {p.type or 'untyped'} = {default}"


def _summary(doc: str) -> str:
    """The first paragraph of a docstring, on one line."""
    return " ".join(doc.strip().split("\n\n")[0].split())


def _unique(mapping: dict) -> list:
    return list({id(v): v for v in mapping.values()}.values())


def _text(vocabulary: Vocabulary) -> str:
    lines = [f"vocabulary {vocabulary.name} ({vocabulary.kind}, module {vocabulary.module})"]
    if vocabulary.path:
        lines.append(f"  {vocabulary.path}")
    lines.append("")
    lines.append("leaves:")
    for leaf in sorted(_unique(vocabulary.leaves), key=lambda i: i.name):
        lines += _leaf_lines(leaf)
    lines.append("")
    lines.append("evaluations:")
    for ev in sorted(_unique(vocabulary.evaluations), key=lambda i: i.name):
        params = ", ".join(_param(p) for p in ev.params)
        returns = {"bool": "bool", "number": "number"}.get(ev.returns or "", "untyped")
        lines.append(f"  {ev.name}({params}) -> {returns}")
        facts = [f"target {ev.target}"] if ev.target != "none" else []
        if ev.injected:
            facts.append("injected: " + ", ".join(ev.injected))
        if ev.aliases:
            facts.append("aliases: " + ", ".join(ev.aliases))
        if facts:
            lines.append("      " + "; ".join(facts))
        if ev.doc:
            lines.append("      " + _summary(ev.doc))
    for problem in vocabulary.problems:
        loc = problem.location
        lines.append(f"problem: {loc.file}:{loc.line}:{loc.column}: {problem.message}")
    return "\n".join(lines) + "\n"


def _leaf_lines(leaf: LeafInfo) -> list[str]:
    lines = [f"  {leaf.name}" + (f" (alias {', '.join(leaf.aliases)})" if leaf.aliases else "")]
    facts = [f"resources: {', '.join(leaf.resources) or '—'}", f"target {leaf.target}"]
    if leaf.frequency:
        facts.append(f"{leaf.frequency:g} Hz")
    if leaf.threaded:
        facts.append("threaded")
    lines.append("      " + "; ".join(facts))
    for p in leaf.params:
        lines.append(f"      | {_param(p)}")
    if leaf.doc:
        lines.append("      " + _summary(leaf.doc))
    return lines


def describe_vocabulary(name: str, fmt: str, cwd: Path) -> tuple[str, bool]:
    """(output, ok): the listing, or the reason the vocabulary cannot be read."""
    try:
        vocabulary = _load(name, cwd)
    except VocabularyError as exc:
        return f"playc: {PF106.format(exc.variant, name=name, **exc.fields)}\n", False
    if fmt == "json":
        data = {**vocabulary.describe(),
                "leaves": [to_json(i) for i in sorted(_unique(vocabulary.leaves), key=lambda i: i.name)],
                "evaluations": [to_json(i) for i in sorted(_unique(vocabulary.evaluations),
                                                             key=lambda i: i.name)],
                "problems": [{"message": p.message, "file": p.location.file,
                              "line": p.location.line, "column": p.location.column}
                             for p in vocabulary.problems]}
        return json.dumps(data, indent=2) + "\n", True
    return _text(vocabulary), True

"""``playc check`` side by side with pyflakes, the pure-Python linter people already run.

What it measures
----------------
Whole cold processes (``subprocess.run``, wall clock with ``time.perf_counter``), every
case once per round, the cases in a shuffled order each round so drift of a shared
machine hits all alike; a row is the median of ``--runs`` rounds (after one untimed
warm-up round) and its ratio to the peer it is set beside:

* **small**: ``playc check -I nao examples/algorithm2.play`` vs ``pyflakes`` on a 5-line
  module. ``playc`` twice: *kept*, the check's output kept in the cache
  (:mod:`playful.checked`; the script unchanged since the last check, the common case
  of an editor's save hook, pre-commit or CI re-runs), and *after an edit*, a copy of
  the script with a different comment appended every run, so the check itself runs
  (the parser's tables and the vocabulary's summary come from their caches, as they
  do for a user). Target: <= 1.5x.
* **large**: ``playc check`` of ``check_bench.py``'s generated 10,000-statement program
  (12,801 lines) vs ``pyflakes`` on the equivalent Python module: the same definitions
  as functions, each statement one call with its conditions and priorities as lambdas
  and its config as keywords, padded to as many lines. Both *after an edit* and
  *kept*. Target: <= 0.75x.
* ``python -c pass``, for the interpreter's own start.

How to run
----------
::

    .venv/bin/python bench/peer_bench.py [--runs 15]

pyflakes is a dev dependency (``pip install -e '.[dev]'``). Each run uses a cache
folder of its own.
"""

from __future__ import annotations

import argparse
import os
import random
import statistics
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from check_bench import ALGORITHM2, playc_argv, write_large_script  # noqa: E402
from compare import Edited, timed  # noqa: E402

FIVE_LINES = 'import os\n\n\ndef joined(x):\n    return os.path.join(x, "a")\n'


def python_equivalent(script: Path) -> str:
    """The generated program as a Python module of as many lines (see the module docstring)."""
    from playful.syntax import parse_text

    module, _ = parse_text(script.read_text("utf-8"), str(script))
    names = sorted(({s.node.text for s in _statements(module)} | _references(module))
                   - {d.name.text for d in module.definitions} - _params(module))
    lines = ["# The Python twin of a generated Playful program (bench/peer_bench.py).",
             f"from bench_vocab import {', '.join(names)}", ""]
    for definition in module.definitions:
        params = ", ".join(f"{p.key.text}={_value(p.value, set())}" for p in definition.params)
        lines += [f"def {definition.name.text}({params}):"]
        lines += [_call(s, "    ", {p.key.text for p in definition.params}) for s in definition.body]
        lines.append("")
    lines += [_call(s, "", set()) for s in module.statements]  # the root, once all is defined
    lines.append("")
    text = "\n".join(lines)
    want = script.read_text("utf-8").count("\n")
    return text + "\n" * max(0, want - text.count("\n"))  # the blank lines of the original


def _statements(module):
    yield from module.statements
    for definition in module.definitions:
        yield from definition.body


def _references(module) -> set[str]:
    from playful.syntax import ast

    found = set()
    for statement in _statements(module):
        for root in ast.statement_expressions(statement):
            found |= {n.name.text for n in ast.walk_expr(root) if isinstance(n, ast.Ref)}
    return found


def _params(module) -> set[str]:
    return {p.key.text for d in module.definitions for p in d.params}


def _expr(node) -> str:
    from playful.syntax import ast

    if isinstance(node, ast.Number):
        return repr(node.value)
    if isinstance(node, ast.Bool):
        return "True" if node.value else "False"
    if isinstance(node, ast.Ref):
        return node.name.text
    if isinstance(node, ast.Unary):
        return f"(not {_expr(node.operand)})" if node.op == "not" else f"(-{_expr(node.operand)})"
    return f"({_expr(node.left)} {node.op} {_expr(node.right)})"


def _value(node, params: set[str]) -> str:
    """A config value: a definition's parameter by name, a bare name (a scheme type) quoted."""
    from playful.syntax import ast

    if isinstance(node, (ast.NumberValue, ast.StringValue)):
        return repr(node.value)
    if isinstance(node, ast.BoolValue):
        return "True" if node.value else "False"
    return node.name.text if node.name.text in params else repr(node.name.text)


def _call(statement, indent: str, params: set[str]) -> str:
    args = [f"target={statement.targeting.text!r}"] if statement.targeting is not None else []
    for clause in statement.clauses:
        kind = type(clause).__name__
        if kind == "Whenever":
            args.append(f"whenever=lambda: {_expr(clause.condition)}")
        elif kind == "Priority":
            condition = "None" if clause.condition is None else f"lambda: {_expr(clause.condition)}"
            args.append(f"priority=(lambda: {_expr(clause.value)}, {condition})")
        else:
            args.append(f"switch=({clause.target.text!r}, lambda: {_expr(clause.condition)})")
    args += [f"{c.key.text}={_value(c.value, params)}" for c in statement.config]
    return f"{indent}{statement.node.text}({', '.join(args)})"


def cases(folder: Path) -> dict[str, tuple[list[str], object]]:
    """name -> (command, a call to make before each run or None)."""
    py = sys.executable
    playc = playc_argv()
    (folder / "five.py").write_text(FIVE_LINES)
    big = write_large_script(folder)
    (folder / "big.py").write_text(python_equivalent(big), encoding="utf-8")
    (folder / "edited").mkdir()
    (folder / "edited" / "bench_vocab.py").write_text((folder / "bench_vocab.py").read_text())
    small_edit = Edited(ALGORITHM2, folder / "edited" / ALGORITHM2.name)
    big_edit = Edited(big, folder / "edited" / big.name)
    return {
        "python -c pass": ([py, "-c", "pass"], None),
        "pyflakes, 5-line module": ([py, "-m", "pyflakes", str(folder / "five.py")], None),
        "playc check -I nao algorithm2, kept": (playc + ["check", "-I", "nao", str(ALGORITHM2)], None),
        "playc check -I nao algorithm2, after an edit": (playc + ["check", "-I", "nao", str(small_edit.path)], small_edit),
        "pyflakes, 12,801-line module": ([py, "-m", "pyflakes", str(folder / "big.py")], None),
        "playc check 10,000 statements, kept": (playc + ["check", str(big)], None),
        "playc check 10,000 statements, after an edit": (playc + ["check", str(big_edit.path)], big_edit),
    }


PEERS = {
    "playc check -I nao algorithm2, kept": ("pyflakes, 5-line module", 1.5),
    "playc check -I nao algorithm2, after an edit": ("pyflakes, 5-line module", 1.5),
    "playc check 10,000 statements, kept": ("pyflakes, 12,801-line module", 0.75),
    "playc check 10,000 statements, after an edit": ("pyflakes, 12,801-line module", 0.75),
}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", type=int, default=15, help="rounds (default 15)")
    args = parser.parse_args(argv)
    rng = random.Random(16)
    with tempfile.TemporaryDirectory(prefix="playful-peer-") as tmp:
        folder = Path(tmp)
        env = {**os.environ, "XDG_CACHE_HOME": str(folder / "cache")}
        env.pop("PLAYFUL_NO_CACHE", None)
        plan = cases(folder)
        samples: dict[str, list[float]] = {name: [] for name in plan}
        for round_ in range(args.runs + 1):  # round 0 fills the caches and is not kept
            order = list(plan)
            rng.shuffle(order)
            for name in order:
                command, before = plan[name]
                spent = timed(command, env, before)
                if round_:
                    samples[name].append(spent)
            print(f"round {round_}/{args.runs}", file=sys.stderr, end="\r")
    medians = {name: statistics.median(s) * 1000 for name, s in samples.items()}
    print(f"{'case':46s} {'median ms':>10s} {'peer':>30s} {'ratio':>6s} {'target':>7s}")
    for name, ms in medians.items():
        peer, target = PEERS.get(name, (None, None))
        if peer is None:
            print(f"{name:46s} {ms:10.1f}")
            continue
        ratio = ms / medians[peer]
        verdict = "ok" if ratio <= target else "over"
        print(f"{name:46s} {ms:10.1f} {peer:>30s} {ratio:6.2f} {f'<= {target}':>7s} {verdict}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

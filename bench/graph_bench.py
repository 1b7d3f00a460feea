"""Benchmark of ``playful graph``: a 1,000-node tree to SVG, side by side with py_trees.

What it measures (whole processes, wall clock, median of ``--runs``):

* ``playful graph tree.play -o tree.svg`` — the full path a user runs: start-up,
  the compiled script (reused from the compile cache, :mod:`playful.compiled`, as
  on every call after the first), build the graph, lay it out with Graphviz. The
  same with ``PLAYFUL_NO_CACHE=1`` shows the cost of compiling afresh.
* The same tree built with py_trees (a Parallel root of Sequences of leaves,
  the same shape) and drawn with ``py_trees.display.render_dot_tree`` — which
  writes its .dot, .png and .svg — in a fresh process.
* ``playful graph ... -o tree.dot`` (no layout) and ``dot -Tsvg`` on our DOT alone,
  to show where the time goes; and ``--rankdir TB``, the top-down drawing that
  ``auto`` replaces for a tree this wide.

Target: playful's SVG time ≤ 0.5× py_trees' in the same run.

    .venv/bin/python bench/graph_bench.py [--runs N] [--nodes 1000]
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

VOCAB = '''from playful import Leaf


class Act(Leaf):
    pass
'''

PY_TREES = '''
import sys, py_trees
width, leaves, out = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
root = py_trees.composites.Parallel("program", policy=py_trees.common.ParallelPolicy.SuccessOnAll())
for i in range(width):
    seq = py_trees.composites.Sequence(f"group_{i}", memory=False)
    seq.add_children([py_trees.behaviours.Running(name=f"act_{i}_{j}") for j in range(leaves)])
    root.add_child(seq)
py_trees.display.render_dot_tree(root, name="tree", target_directory=out)
'''


def shape(nodes: int) -> tuple[int, int]:
    """(composites, leaves per composite) giving about ``nodes`` nodes in all."""
    leaves = 9
    return max(1, round((nodes - 1) / (leaves + 1))), leaves


def write_script(folder: Path, width: int, leaves: int) -> Path:
    (folder / "acts.py").write_text(VOCAB)
    lines = ['import "acts.py"']
    lines += [f"group_{i}" for i in range(width)]
    for i in range(width):
        lines.append(f"group_{i}:")
        lines += ["  act" for _ in range(leaves)]
    script = folder / "tree.play"
    script.write_text("\n".join(lines) + "\n")
    return script


NO_CACHE = {**os.environ, "PLAYFUL_NO_CACHE": "1"}


def timed(cases: dict[str, list[str] | tuple[list[str], dict]], runs: int) -> dict[str, list[float]]:
    """Wall-clock ms of each command (argv, or argv and environment), ``runs`` times,
    round-robin so drift in the machine's speed affects every case alike."""
    samples: dict[str, list[float]] = {name: [] for name in cases}
    for _ in range(runs):
        for name, case in cases.items():
            argv, env = case if isinstance(case, tuple) else (case, None)
            start = time.perf_counter()
            subprocess.run(argv, check=True, capture_output=True, env=env)
            samples[name].append((time.perf_counter() - start) * 1000)
    return samples


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=7)
    parser.add_argument("--nodes", type=int, default=1000)
    args = parser.parse_args(argv)
    if shutil.which("dot") is None:
        print("needs Graphviz's dot (apt-get install graphviz)", file=sys.stderr)
        return 2
    playful = str(Path(sys.executable).parent / "playful")
    width, leaves = shape(args.nodes)
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        script = write_script(folder, width, leaves)
        subprocess.run([playful, "graph", str(script), "-o", str(folder / "warm.svg")], check=True,
                       capture_output=True)
        (folder / "pt").mkdir()
        (folder / "bench_py_trees.py").write_text(PY_TREES)
        subprocess.run([playful, "graph", str(script), "-o", str(folder / "t.dot")], check=True,
                       capture_output=True)
        rows = timed({
            "playful graph -o tree.svg": [playful, "graph", str(script), "-o", str(folder / "t.svg")],
            "py_trees render_dot_tree (dot+png+svg)": [
                sys.executable, str(folder / "bench_py_trees.py"), str(width), str(leaves), str(folder / "pt")],
            "playful graph -o tree.dot (no layout)": [playful, "graph", str(script), "-o",
                                                      str(folder / "t2.dot")],
            "dot -Tsvg on playful's DOT": ["dot", "-Tsvg", str(folder / "t.dot"), "-o", str(folder / "d.svg")],
            "playful graph --rankdir TB -o tree.svg": [playful, "graph", str(script), "--rankdir", "TB",
                                                       "-o", str(folder / "tb.svg")],
            "playful graph -o tree.svg, compiling afresh": (
                [playful, "graph", str(script), "-o", str(folder / "nc.svg")], NO_CACHE),
        }, args.runs)
        direction = re.search(r"rankdir=(\w+)", (folder / "t.dot").read_text()).group(1)
        svg = (folder / "t.svg").read_text()
        assert svg.count("<g id=\"node") == width * (leaves + 1) + 1, "unexpected node count"
    ours = statistics.median(rows["playful graph -o tree.svg"])
    theirs = statistics.median(rows["py_trees render_dot_tree (dot+png+svg)"])
    print(f"tree: {width} composites x {leaves} leaves = {width * (leaves + 1) + 1} nodes, drawn "
          f"{direction} by default; {args.runs} runs each, round-robin\n")
    print(f"{'case':<46} {'median ms':>10} {'min ms':>8} {'max ms':>8}")
    for name, samples in rows.items():
        print(f"{name:<46} {statistics.median(samples):>10.0f} {min(samples):>8.0f} {max(samples):>8.0f}")
    ratio = ours / theirs
    print(f"\nplayful / py_trees = {ratio:.2f}x (target <= 0.5x): {'ok' if ratio <= 0.5 else 'over'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

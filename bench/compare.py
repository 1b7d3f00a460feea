"""Before and after: the same commands from two checkouts, alternated in one run.

What it measures
----------------
Whole processes, wall clock (``time.perf_counter`` around ``subprocess.run``), of
each checkout's own console scripts (``CHECKOUT/.venv/bin/playc`` and
``playful``; run ``bash scripts/setup.sh`` in a checkout first). Every round runs
every case once on each side, the two sides in alternating order, so drift of a
shared machine hits both alike; a row is the median of ``--runs`` rounds and the
ratio this / baseline (below 1: faster now). Cases:

* ``check alg2``: ``playc check -I nao`` on the paper's Algorithm 2 (a checkout that keeps
  check results answers from its cache);
* ``check alg2 (edited)``: the same on a copy of it with a new comment appended before every
  run, so that the check itself runs;
* ``check 10k (edited)``: ``check_bench.py``'s 10,000-statement program, edited likewise;
* ``check 2k``: ``playc check`` on a generated script of 2,000 statements;
* ``compile alg2``: ``playc compile -I nao … -o IR.json``;
* ``run hello``: ``playful run examples/hello.play --fast --duration 20`` (the
  compile cache on, as users have it: the first, untimed round fills it);
* ``run hello (no cache)``: the same with ``PLAYFUL_NO_CACHE=1``;
* ``run hello.json``: ``playful run`` of the IR each side compiled itself;
* ``graph alg2``: ``playful graph -I nao … -o tree.dot``.

Each side gets its own ``XDG_CACHE_HOME`` in a temporary folder.

How to run
----------
::

    git worktree add --detach ../baseline <commit>   # once; then in it: bash scripts/setup.sh
    .venv/bin/python bench/compare.py --baseline ../baseline
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent.parent


def generated_script(n: int) -> str:
    lines = ["import console", "top"]
    for d in range(n // 10):
        lines.append(f"part{d}:")
        for s in range(10):
            lines.append(f"  count, whenever every and not after, priority of {s} + 1 | period=0.5, "
                         f"seconds={d}.5, label=\"c{s}\"")
    lines.append("top:")
    lines += [f"  part{d}" for d in range(n // 10)]
    return "\n".join(lines) + "\n"


class Edited:
    """A copy of a script that gets a new comment at its end before every run."""

    def __init__(self, source: Path, target: Path) -> None:
        self.text, self.path, self.count = source.read_text("utf-8"), target, 0
        self()

    def __call__(self) -> None:
        self.count += 1
        self.path.write_text(f"{self.text}# edit {self.count}\n", encoding="utf-8")


def cases(checkout: Path, work: Path) -> dict[str, tuple[list[str], dict[str, str]]]:
    bin_ = checkout / ".venv" / "bin"
    alg2 = str(HERE / "examples" / "algorithm2.play")
    hello = str(HERE / "examples" / "hello.play")
    big = work / "big.play"
    big.write_text(generated_script(2000))
    ir = work / "hello.json"
    subprocess.run([str(bin_ / "playc"), "compile", hello, "-o", str(ir)], check=True, capture_output=True)
    nocache = {"PLAYFUL_NO_CACHE": "1"}
    sys.path.insert(0, str(HERE / "bench"))
    from check_bench import write_large_script

    alg2_edited = Edited(Path(alg2), work / "algorithm2.play")
    big10k = write_large_script(work)
    big10k_edited = Edited(big10k, work / "edited_10k.play")
    return {
        "check alg2": ([str(bin_ / "playc"), "check", "-I", "nao", alg2], {}),
        "check alg2 (edited)": ([str(bin_ / "playc"), "check", "-I", "nao", str(alg2_edited.path)], {},
                                alg2_edited),
        "check 10k (edited)": ([str(bin_ / "playc"), "check", str(big10k_edited.path)], {}, big10k_edited),
        "check 2k": ([str(bin_ / "playc"), "check", str(big)], {}),
        "compile alg2": ([str(bin_ / "playc"), "compile", "-I", "nao", alg2, "-o", str(work / "a.json")], {}),
        "run hello": ([str(bin_ / "playful"), "run", hello, "--fast", "--duration", "20"], {}),
        "run hello (no cache)": ([str(bin_ / "playful"), "run", hello, "--fast", "--duration", "20"], nocache),
        "run hello.json": ([str(bin_ / "playful"), "run", str(ir), "--fast", "--duration", "20"], {}),
        "graph alg2": ([str(bin_ / "playful"), "graph", "-I", "nao", alg2, "-o", str(work / "t.dot")], {}),
    }


def timed(command: list[str], env: dict[str, str], before=None) -> float:
    if before is not None:
        before()
    start = time.perf_counter()
    done = subprocess.run(command, env=env, capture_output=True)
    spent = time.perf_counter() - start
    if done.returncode not in (0, 1):
        raise SystemExit(f"{' '.join(command)} exited {done.returncode}:\n{done.stderr.decode()[-2000:]}")
    return spent


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--baseline", type=Path, required=True, help="the other checkout (with its .venv)")
    parser.add_argument("--runs", type=int, default=9, help="rounds (default 9)")
    args = parser.parse_args(argv)
    sides = {"baseline": args.baseline.resolve(), "this": HERE}
    for name, checkout in sides.items():
        if not (checkout / ".venv" / "bin" / "playc").exists():
            parser.error(f"{checkout} has no .venv: run `bash scripts/setup.sh` in it")
    with tempfile.TemporaryDirectory() as tmp:
        plans = {}
        for name, checkout in sides.items():
            work = Path(tmp) / name
            work.mkdir()
            env = {**os.environ, "XDG_CACHE_HOME": str(work / "cache"), "MUJOCO_GL": "egl"}
            plans[name] = {case: (spec[0], {**env, **spec[1]}, *spec[2:])
                           for case, spec in cases(checkout, work).items()}
        samples = {name: {case: [] for case in plans[name]} for name in sides}
        for round_ in range(args.runs + 1):  # round 0 warms caches and is not kept
            order = list(sides) if round_ % 2 else list(reversed(sides))
            for case in plans["this"]:
                for name in order:
                    spent = timed(*plans[name][case])
                    if round_:
                        samples[name][case].append(spent)
            print(f"round {round_}/{args.runs}", file=sys.stderr, end="\r")
    print(f"{'case':24s} {'baseline ms':>12s} {'this ms':>10s} {'ratio':>7s}")
    for case in plans["this"]:
        before = statistics.median(samples["baseline"][case]) * 1000
        after = statistics.median(samples["this"][case]) * 1000
        print(f"{case:24s} {before:12.1f} {after:10.1f} {after / before:7.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

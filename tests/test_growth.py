"""The checker's time grows linearly with the program: twice the input, at most 2.5 times the time.

Each shape once took time that grew with the square of its size (a machine's targets
looked up by scanning every sibling, every earlier claim of a resource compared with
every later one, every misspelt name compared with every known one). Times are CPU
times, the best of a few repeats, and the ratio the best of a few attempts, so a loaded
machine does not make a linear check look quadratic; a quadratic one is about 4x.
"""

from __future__ import annotations

import difflib
import time

import pytest

from playful.check import check_file

pytestmark = [pytest.mark.slow, pytest.mark.xdist_group("timing")]  # one after another, on one worker
LIMIT = 2.5


def switch_chain(n: int) -> str:
    """One machine of n states, each switching to the next, all claiming the legs (states of
    one machine never compete: every earlier claim is one that does not conflict)."""
    lines = ["import nao"]
    lines += [f"s{i:05d}, switch to s{(i + 1) % n:05d} if battery_low" for i in range(n)]
    for i in range(n):
        lines += [f"s{i:05d}:", "  turning"]
    return "\n".join(lines) + "\n"


def competing_targets(n: int) -> str:
    """n targeting statements claiming one resource at one priority (a PF301/PF302 each)."""
    lines = ["import nao", "ball_detection | out=ball"]
    lines += ["targeting ball: walk_to, priority of 1"] * n
    return "\n".join(lines) + "\n"


def misspelt_names(n: int) -> str:
    """n definitions, each used once, each with a leaf nobody defines (a PF101 each), of the
    same length as the definitions' names: every pair is worth comparing."""
    lines = ["import console"]
    for i in range(n):
        lines += [f"d{i:05d}:", "  count", f"  x{i:05d}"]
    lines += [f"d{i:05d}" for i in range(n)]
    return "\n".join(lines) + "\n"


def unknown_nodes(n: int) -> str:
    """n lines of one unknown name each: as many diagnostics."""
    return "".join(f"unknown_{i:06d}\n" for i in range(n))


def best_time(path, text: str, repeats: int) -> float:
    """The best CPU time of ``repeats`` checks (a check is one thread: other processes on the
    machine do not count)."""
    times = []
    for _ in range(repeats):
        start = time.process_time()
        check_file(path, text=text)
        times.append(time.process_time() - start)
    return min(times)


def growth(path, make, n: int, repeats: int = 2, attempts: int = 3) -> float:
    small, large = make(n), make(2 * n)
    best_time(path, small, 1)  # warm: the parser's tables, the vocabulary
    ratios = []
    for _ in range(attempts):
        ratios.append(best_time(path, large, repeats) / best_time(path, small, repeats))
        if ratios[-1] <= LIMIT:
            break
    return min(ratios)


@pytest.mark.parametrize("make, n", [
    (switch_chain, 1_500),
    (competing_targets, 2_000),
    (misspelt_names, 400),
    (unknown_nodes, 4_000),
], ids=["switch-chain", "competing-targets", "misspelt-names", "diagnostics"])
def test_twice_the_program_is_at_most_two_and_a_half_times_the_check(tmp_path, make, n):
    path = tmp_path / "grow.play"
    result = check_file(path, text=make(n))
    assert bool(result.diagnostics) != (make is switch_chain)  # the shape does what it says
    ratio = growth(path, make, n)
    assert ratio <= LIMIT, f"{make.__name__}: {n:,} -> {2 * n:,} took {ratio:.2f}x the time"


def test_misspelt_names_still_get_difflibs_suggestion(tmp_path):
    result = check_file(tmp_path / "s.play", text=misspelt_names(3) + "d0000\n")
    (hint,) = [d.hint for d in result.diagnostics if "'d0000'" in d.message]
    known = ["d00000", "d00001", "d00002", "count", "say", "shout", "whisper"]
    assert hint == f"did you mean '{difflib.get_close_matches('d0000', known, n=1, cutoff=0.7)[0]}'?"

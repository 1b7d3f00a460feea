"""Benchmark of ``playful run --sim nao``: real-time factor of Algorithm 2, headless.

What it measures
----------------
The paper's Algorithm 2 (``examples/algorithm2.play``) on the MuJoCo Nao, lock-step
(``--fast``), engine at 50 Hz, physics at 2 ms, one ball placed by the seed, for
``--duration`` seconds of engine time (default 60), seeds 0, 1, 2, in each perception mode:

- ``geometric``: field of view + ``mj_ray`` occlusion + seeded noise (no OpenGL);
- ``render``: the head camera rendered headless at 160x120 and colour-segmented, at the
  ``ball_detection`` rate (15 Hz of engine time; CameraBottom too, for balls CameraTop
  does not see).

Exactly what ``playful run`` does per tick (``playful.sim.scenario.run_sim``: the same
compile path, :class:`SimSession` stepping, ``sample`` events in memory). The timed part is
``engine.run()`` (wall clock, ``time.perf_counter``); "with setup" adds compiling the
script, building the model and creating the renderer. RTF = engine seconds / wall seconds;
the table shows the median over the seeds and the worst. Camera frames: images processed
per engine second. Targets (2-core machine): >= 30x geometric, >= 10x render.

    .venv/bin/python bench/sim_bench.py [--duration 60] [--seeds 0 1 2] [--kick-table]

``--kick-table`` re-measures the kick calibration (swing speed -> roll distance) that
``playful/sim/nao/driver.py`` ships as ``KICK_TABLE``.
"""

from __future__ import annotations

import argparse
import math
import statistics
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO))

TARGETS = {"geometric": 30.0, "render": 10.0}


def one_run(mode: str, seed: int, duration: float) -> dict:
    from playful.sim import create
    from playful.sim.session import SimSession
    from playful.testing import Scenario

    t0 = time.perf_counter()
    backend = create("nao", seed=seed, options={"perception": mode})
    scenario = Scenario(REPO / "examples" / "algorithm2.play", imports=("nao",), robot=backend.robot)
    engine = scenario.engine(duration)
    session = SimSession(engine, backend)
    t1 = time.perf_counter()
    engine.run()
    t2 = time.perf_counter()
    frames = backend.perception.frames
    reached = next((s["t"] for s in engine.trace.events if s["ev"] == "sample"
                    and math.hypot(s["balls"][0]["x"] - s["robot"]["x"], s["balls"][0]["y"] - s["robot"]["y"]) < 0.35),
                   None)
    backend.set_event_sink(None)
    session.finish()
    return {"run": t2 - t1, "total": t2 - t0, "frames": frames / duration, "reached": reached}


def bench(duration: float, seeds: list[int]) -> int:
    rows = []
    for mode in ("geometric", "render"):
        results = [one_run(mode, seed, duration) for seed in seeds]
        rtf = [duration / r["run"] for r in results]
        rtf_total = [duration / r["total"] for r in results]
        rows.append((mode, statistics.median(rtf), min(rtf), statistics.median(rtf_total),
                     statistics.median(r["frames"] for r in results),
                     ", ".join("-" if r["reached"] is None else f"{r['reached']:.1f}" for r in results)))
    print(f"Algorithm 2 on the MuJoCo Nao, {duration:g} s of engine time per run, seeds {seeds}, "
          f"50 Hz engine, 2 ms physics, 1 ball\n")
    header = ("perception", "RTF median", "RTF worst", "RTF with setup", "camera frames/s",
              "ball reached at (s)", "target", "verdict")
    print("| " + " | ".join(header) + " |")
    print("|" + "|".join("---" for _ in header) + "|")
    for mode, med, worst, total, frames, reached in rows:
        target = TARGETS[mode]
        verdict = "ok" if med >= target else "MISSED"
        print(f"| {mode} | {med:.1f}x | {worst:.1f}x | {total:.1f}x | {frames:.1f} | {reached} | "
              f">= {target:g}x | {verdict} |")
    return 0


def kick_table() -> int:
    from playful.sim import configure_gl

    configure_gl()
    from playful.sim.nao.driver import KICK_SPOT, NaoDriver

    print("| swing speed (fraction of max) | roll distance (m) | direction (deg) |")
    print("|---|---|---|")
    for fraction in (0.1, 0.15, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5, 0.55, 0.6, 0.7, 1.0):
        drv = NaoDriver(("red",), obstacles=False)
        drv.place_robot(-2.7, 0.0, 0.0)  # 5.5 m of floor ahead, to the wall
        sx, sy = KICK_SPOT["left"]
        sx -= 2.7
        drv.place_ball("red", sx, sy)
        for _ in range(10):
            drv.step(0.02, 10)
        drv.kick("left", fraction)
        t = 0.0
        while t < 10.0:
            drv.step(0.02, 10)
            t += 0.02
            if t > 1.5 and drv.ball_speed("red") < 1e-3:
                break
        x, y, _ = drv.ball_position("red")
        print(f"| {fraction:.2f} | {math.hypot(x - sx, y - sy):.2f} | "
              f"{math.degrees(math.atan2(y - sy, x - sx)):+.1f} |")
    return 0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--duration", type=float, default=60.0)
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    parser.add_argument("--kick-table", action="store_true")
    args = parser.parse_args()
    if args.kick_table:
        return kick_table()
    return bench(args.duration, args.seeds)


if __name__ == "__main__":
    sys.exit(main())

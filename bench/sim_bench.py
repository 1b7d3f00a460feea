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

    .venv/bin/python bench/sim_bench.py [--duration 60] [--seeds 0 1 2] [--kick-table] [--apollo]

``--apollo`` measures ``playful run --sim apollo`` instead: ``examples/apollo/interaction.play``,
scenario ``full``, lock-step, 50 Hz engine, 2 ms physics, for ``--duration`` seconds (default
36: mirror, handover and place), beside raw ``mj_step`` of the same model in the same run:

- "physics in run": the wall time spent inside ``mj_step`` during the run;
- "overhead": everything else (engine, leaves, controller, IK, perception, people, samples)
  as a ratio of that physics time (target <= 1.0x headless geometric);
- "raw mj_step": the same model stepped alone, as many steps, from the same start, arms held
  at home (what the physics costs without anything around it);
- RTF = engine seconds / wall seconds of the run (targets: >= 10x geometric; with the RGB-D
  head camera rendered at 15 Hz, >= 4x).

``--overhead`` runs Algorithm 2 (geometric) beside raw ``mj_step`` of the same model in the
same process, as many steps from the same start: the overhead is (run - raw) / raw (target
<= 0.3x); set-up is building the model, compiling the script (cached) and the engine (target
<= 0.3 s); also a whole cold ``playful run --sim nao --fast`` process of one tick.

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


APOLLO_TARGETS = {"geometric": 10.0, "render": 4.0}


def apollo_run(mode: str, seed: int, duration: float) -> dict:
    from playful.sim import configure_gl, create

    configure_gl()  # before mujoco is imported: headless EGL
    import mujoco

    from playful.sim.session import SimSession
    from playful.testing import Scenario

    backend = create("apollo", seed=seed, options={"perception": mode})
    driver = backend.driver
    start_state = (driver.data.qpos.copy(), driver.data.ctrl.copy(), driver.data.eq_active.copy(),
                   driver.data.mocap_pos.copy(), driver.data.mocap_quat.copy())
    scenario = Scenario(REPO / "examples" / "apollo" / "interaction.play", imports=("apollo",), robot=backend.robot)
    engine = scenario.engine(duration)
    session = SimSession(engine, backend)
    t0 = time.perf_counter()
    engine.run()
    run = time.perf_counter() - t0
    physics = driver.physics_seconds
    steps = driver.ticks * backend.check_period(engine.frequency)
    grasped = next((e["t"] for e in engine.trace.events if e["ev"] == "grasped"), None)
    released = next((e["t"] for e in engine.trace.events if e["ev"] == "released"), None)
    frames = backend.perception.renders
    backend.set_event_sink(None)
    session.finish()
    # Raw mj_step of the same model, as many steps, from the same start.
    m = driver.model
    d = mujoco.MjData(m)
    qpos, ctrl, eq, mpos, mquat = start_state
    d.qpos[:], d.ctrl[:], d.eq_active[:], d.mocap_pos[:], d.mocap_quat[:] = qpos, ctrl, eq, mpos, mquat
    mujoco.mj_forward(m, d)
    t0 = time.perf_counter()
    for _ in range(steps):
        mujoco.mj_step(m, d)
    raw = time.perf_counter() - t0
    return {"run": run, "physics": physics, "raw": raw, "grasped": grasped, "released": released,
            "frames": frames / duration}


def apollo_bench(duration: float, seeds: list[int]) -> int:
    print(f"interaction.play on the MuJoCo Apollo (scenario full), {duration:g} s of engine time per run, "
          f"seeds {seeds}, 50 Hz engine, 2 ms physics; medians over the seeds\n")
    header = ("perception", "RTF", "physics in run (s)", "raw mj_step (s)", "raw mj_step RTF", "overhead / physics",
              "RGB-D images/s", "grasped, released at (s)", "target", "verdict")
    print("| " + " | ".join(header) + " |")
    print("|" + "|".join("---" for _ in header) + "|")
    for mode in ("geometric", "render"):
        results = [apollo_run(mode, seed, duration) for seed in seeds]
        rtf = statistics.median(duration / r["run"] for r in results)
        physics = statistics.median(r["physics"] for r in results)
        raw = statistics.median(r["raw"] for r in results)
        overhead = statistics.median((r["run"] - r["physics"]) / r["physics"] for r in results)
        events = "; ".join(f"{r['grasped'] or '-'}, {r['released'] or '-'}" for r in results)
        target = APOLLO_TARGETS[mode]
        verdict = "ok" if rtf >= target and (mode == "render" or overhead <= 1.0) else "MISSED"
        goal = f">= {target:g}x" + (", overhead <= 1.0x" if mode == "geometric" else "")
        print(f"| {mode} | {rtf:.1f}x | {physics:.2f} | {raw:.2f} | {duration / raw:.1f}x | {overhead:.2f}x | "
              f"{statistics.median(r['frames'] for r in results):.1f} | {events} | {goal} | {verdict} |")
    return 0


def nao_overhead_run(seed: int, duration: float) -> dict:
    """Algorithm 2 as :func:`one_run` runs it (geometric), then raw ``mj_step`` of the same
    model from the same start, as many calls of as many steps, in the same process."""
    from playful.sim import configure_gl, create

    configure_gl()
    import mujoco

    from playful.sim.session import SimSession
    from playful.testing import Scenario

    t0 = time.perf_counter()
    backend = create("nao", seed=seed, options={"perception": "geometric"})
    driver = backend.driver
    start = (driver.data.qpos.copy(), driver.data.qvel.copy(), driver.data.ctrl.copy())
    scenario = Scenario(REPO / "examples" / "algorithm2.play", imports=("nao",), robot=backend.robot)
    engine = scenario.engine(duration)
    session = SimSession(engine, backend)
    t1 = time.perf_counter()
    engine.run()
    run = time.perf_counter() - t1
    calls, steps = driver.ticks, backend.check_period(engine.frequency)
    backend.set_event_sink(None)
    session.finish()
    m = driver.model
    d = mujoco.MjData(m)
    d.qpos[:], d.qvel[:], d.ctrl[:] = start
    mujoco.mj_forward(m, d)
    t2 = time.perf_counter()
    for _ in range(calls):
        mujoco.mj_step(m, d, steps)
    raw = time.perf_counter() - t2
    return {"setup": t1 - t0, "run": run, "raw": raw}


def cold_first_tick(repeats: int = 3) -> float:
    """A whole ``playful run --sim nao --fast`` process of one tick (import, compile from the
    cache, model, first step, summary), best of ``repeats``."""
    import os
    import subprocess

    playful = Path(sys.executable).with_name("playful")
    command = [str(playful), "run", str(REPO / "examples" / "algorithm2.play"), "--sim", "nao", "--fast",
               "--duration", "0.02"]
    env = {**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")}
    times = []
    for _ in range(repeats + 1):  # the first fills the compile cache
        t0 = time.perf_counter()
        subprocess.run(command, check=True, capture_output=True, env=env)
        times.append(time.perf_counter() - t0)
    return min(times[1:])


def nao_overhead(duration: float, seeds: list[int]) -> int:
    """``--overhead``: what the engine, driver and perception cost beside the physics."""
    results = [nao_overhead_run(seed, duration) for seed in seeds]
    run = statistics.median(r["run"] for r in results)
    raw = statistics.median(r["raw"] for r in results)
    overhead = statistics.median((r["run"] - r["raw"]) / r["raw"] for r in results)
    setup = statistics.median(r["setup"] for r in results)
    cold = cold_first_tick()
    print(f"Algorithm 2 on the MuJoCo Nao (geometric), {duration:g} s of engine time, seeds {seeds}, "
          "50 Hz engine, 2 ms physics; raw mj_step: the same model, as many steps, same process\n")
    header = ("run (s)", "raw mj_step (s)", "overhead / raw mj_step", "RTF", "raw mj_step RTF",
              "set-up in process (s)", "cold process, one tick (s)", "target", "verdict")
    print("| " + " | ".join(header) + " |")
    print("|" + "|".join("---" for _ in header) + "|")
    verdict = "ok" if overhead <= 0.3 and setup <= 0.3 else "MISSED"
    print(f"| {run:.2f} | {raw:.2f} | {overhead:.2f}x | {duration / run:.1f}x | {duration / raw:.1f}x | "
          f"{setup:.2f} | {cold:.2f} | overhead <= 0.30x, set-up <= 0.3 s | {verdict} |")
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
    parser.add_argument("--apollo", action="store_true", help="the Apollo simulation instead of the Nao")
    parser.add_argument("--overhead", action="store_true",
                        help="the Nao run beside raw mj_step of the same model, and its set-up time")
    args = parser.parse_args()
    if args.kick_table:
        return kick_table()
    if args.overhead:
        return nao_overhead(args.duration, args.seeds)
    if args.apollo:
        seeds = args.seeds
        return apollo_bench(args.duration if "--duration" in sys.argv else 36.0, seeds)
    return bench(args.duration, args.seeds)


if __name__ == "__main__":
    sys.exit(main())

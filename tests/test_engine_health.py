"""Run-time health: tick overruns, the watchdog for a blocking tick(), starvation notes."""

from __future__ import annotations

import io

from playful.testing import Scenario

from helpers import DATA

PROBE = str(DATA / "vocab" / "probe.py")


def engine_for(tmp_path, text, duration, **options):
    script = tmp_path / "main.play"
    script.write_text(f'import "{PROBE}"\n' + text)
    engine = Scenario(script).engine(duration)
    engine.stderr = io.StringIO()
    for key, value in options.items():
        setattr(engine.options, key, value)
    return engine


def test_wall_clock_overruns_are_reported_with_the_slowest_leaves(tmp_path):
    engine = engine_for(tmp_path, "dawdler | seconds=0.03\nprobe\n", 0.4, fast=False,
                        overrun_report_every=0.1)
    engine.run()
    out = engine.stderr.getvalue()
    assert "engine ticks overran their 20.0 ms period" in out
    assert "slowest leaf ticks: dawdler (" in out


def test_watchdog_names_a_tick_that_blocks(tmp_path):
    engine = engine_for(tmp_path, "dawdler | seconds=0.6\n", 0.02, watchdog=0.2)
    engine.run()
    assert "tick() of dawdler has blocked the engine for more than 0.2 s" in engine.stderr.getvalue()


def test_a_long_starved_leaf_gets_a_note(tmp_path):
    engine = engine_for(tmp_path, "legs, priority of 2\nlegs | label=\"starved\"\n", 0.8,
                        starvation_note=0.5, fast=False)
    engine.run()
    out = engine.stderr.getvalue()
    assert out.count("note: legs#2 has waited") == 1 and "held by legs" in out


def test_lock_step_runs_report_no_overruns(tmp_path):
    engine = engine_for(tmp_path, "dawdler | seconds=0.03\n", 0.2, overrun_report_every=0.0)
    engine.run()
    assert "overran" not in engine.stderr.getvalue()


def test_lock_step_runs_give_no_starvation_notes(tmp_path):
    # In a lock-step (test, batch) run a branch starved by design is not news.
    engine = engine_for(tmp_path, "legs, priority of 2\nlegs\n", 1.0, starvation_note=0.5)
    engine.run()
    assert "has waited" not in engine.stderr.getvalue()

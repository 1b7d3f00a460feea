"""The stdlib's .play library: `include "ball_tracking.play"` from anywhere finds it."""

from __future__ import annotations

from playful.check import check_file
from playful.testing import Scenario, fake

BEHAVIOR = ('include "ball_tracking.play"\n'
            "ball_tracking, switch to sit if battery_low\n"
            "sit, switch to ball_tracking if battery_high\n")


def test_the_ball_tracking_library_is_found_on_the_include_path(tmp_path):
    script = tmp_path / "main.play"
    script.write_text(BEHAVIOR, "utf-8")
    result = check_file(script, cwd=tmp_path)
    assert result.diagnostics == []
    [library] = result.program.files[1:]
    assert library.real_path.parent.name == "stdlib" and library.real_path.name == "ball_tracking.play"


def test_the_ball_tracking_library_follows_a_ball_on_the_fake_nao(tmp_path):
    script = tmp_path / "main.play"
    script.write_text(BEHAVIOR, "utf-8")
    run = Scenario(str(script), robot=fake("nao", balls=1)).run(duration=4)
    assert run.eventually(lambda r, t: any(p.endswith("/walk_to") for p in r.running_at(t)), within=4)

"""A sim session keeps the run's objects out of the cyclic collector only while it runs."""

from __future__ import annotations

import gc

import pytest

from playful.sim import create
from playful.sim.session import SimSession
from playful.testing import Scenario

STAND = "import nao\nhead_search | amplitude=0.5, period=4.0\n"


def session() -> SimSession:
    backend = create("nao", seed=0, options={"perception": "geometric"})
    engine = Scenario("stand.play", text=STAND, robot=backend.robot).engine(0.1)
    return SimSession(engine, backend)


def test_the_collector_sees_the_run_again_after_it_ends():
    before = gc.get_freeze_count()
    run = session()
    assert gc.get_freeze_count() > before  # frozen while it runs
    run.engine.run()
    run.finish()
    assert gc.get_freeze_count() == 0
    run.finish()  # a second finish unfreezes nothing more (and does not fail)
    assert gc.get_freeze_count() == 0


def test_a_close_that_raises_still_unfreezes(monkeypatch):
    run = session()
    run.engine.run()

    def broken_close() -> None:
        raise RuntimeError("the encoder went away")

    monkeypatch.setattr(run.backend, "close", broken_close)
    with pytest.raises(RuntimeError, match="encoder"):
        run.finish()
    assert gc.get_freeze_count() == 0

"""``playful sweep`` (docs/development.md): one lock-step run per seed; the same rows alone, in a local
pool and on a Dask LocalCluster; aggregates."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import pytest
from click.testing import CliRunner

from playful.cli import playful
from playful.sweep import SweepSpec, aggregate_table, aggregates, parse_seeds, quantile, run_all

REPO = Path(__file__).parent.parent
ALGORITHM2 = REPO / "examples" / "algorithm2.play"
SPEC = SweepSpec(str(ALGORITHM2), imports=("nao",), robot="nao", duration=12.0, robot_options={"balls": "2"})
SEEDS = list(range(1, 9))
pytestmark = pytest.mark.xdist_group("sweep")  # one worker: the rows run alone made once


def test_seeds_parse():
    assert parse_seeds("1-4,9,3") == [1, 2, 3, 4, 9]
    assert parse_seeds("7") == [7]
    for bad, message in (("4-2", "empty range"), ("x", "not a seed"), ("", "no seed"), ("0-100000", "100,000")):
        with pytest.raises(ValueError, match=message):
            parse_seeds(bad)


def test_quantiles_interpolate_as_numpy_does():
    assert quantile([1.0, 2.0, 3.0, 4.0], 0.5) == 2.5 and quantile([3.0], 0.9) == 3.0
    assert quantile([10.0, 0.0, 5.0], 0.9) == pytest.approx(9.0)


@pytest.fixture(scope="module")
def alone():
    return run_all(SPEC, SEEDS, workers=0)


@pytest.mark.slow
def test_eight_seeds_give_identical_rows_alone_in_a_pool_and_on_a_cluster(alone):
    from distributed import LocalCluster

    pooled = run_all(SPEC, SEEDS, workers=2)
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        clustered = run_all(SPEC, SEEDS, dask=cluster.scheduler_address)
    for rows in (alone, pooled, clustered):
        assert [row["seed"] for row in rows] == SEEDS
        assert all(set(row) == {"seed", "summary", "rtf", "wall_s"} for row in rows)
    assert [r["summary"] for r in pooled] == [r["summary"] for r in alone]
    assert [r["summary"] for r in clustered] == [r["summary"] for r in alone]
    # the seeds differ, and something happened in them
    assert len({json.dumps(r["summary"], sort_keys=True) for r in alone}) == len(SEEDS)
    assert any(r["summary"]["reached"] for r in alone)


@pytest.mark.slow
def test_aggregates_count_what_the_rows_say(alone):
    agg = aggregates(alone)
    assert agg["runs"] == 8 and agg["failed"] == 0
    for color in ("red", "green"):
        times = [r["summary"]["reached"][color] for r in alone if color in r["summary"]["reached"]]
        target = agg["targets"][color]
        assert target["reached"] == len(times) and target["rate"] == len(times) / 8
        if times:
            assert target["max"] == max(times) and min(times) <= target["p50"] <= target["p90"] <= max(times)
    table = aggregate_table(alone)
    assert table.splitlines()[0] == "8 runs, 8 exited 0"
    assert f"{agg['targets']['red']['reached']:>4}/8" in table


@pytest.mark.slow
def test_the_command_writes_rows_and_prints_aggregates(tmp_path, alone):
    out = tmp_path / "rows.jsonl"
    result = CliRunner().invoke(playful.main, ["sweep", str(ALGORITHM2), "--sim", "nao", "--seeds", "1-3",
                                               "--duration", "12", "--sim-option", "balls=2", "--workers", "0",
                                               "--out", str(out), "--traces", str(tmp_path / "traces")])
    assert result.exit_code == 0, result.output
    rows = [json.loads(line) for line in out.read_text().splitlines()]
    assert [r["summary"] for r in rows] == [r["summary"] for r in alone[:3]]
    assert "3 runs, 3 exited 0" in result.output and "seed 2:" in result.output
    assert sorted(p.name for p in (tmp_path / "traces").iterdir()) == ["seed_1.jsonl", "seed_2.jsonl", "seed_3.jsonl"]
    first = json.loads((tmp_path / "traces" / "seed_2.jsonl").read_text().splitlines()[0])
    assert (first["seed"], first["sim_options"]) == (2, {"balls": "2"})


def test_a_run_that_faults_under_on_fault_stop_makes_the_sweep_exit_1(tmp_path):
    vocab = tmp_path / "bad.py"
    vocab.write_text("from playful import Leaf\n\nclass boom(Leaf):\n    def tick(self):\n"
                     "        raise RuntimeError('no')\n")
    script = tmp_path / "s.play"
    script.write_text('import "bad.py"\nboom\n')
    result = CliRunner().invoke(playful.main, ["sweep", str(script), "--sim", "none", "--seeds", "1-2",
                                               "--duration", "1", "--workers", "0", "--on-fault", "stop"])
    assert result.exit_code == 1, result.output
    assert "2 runs, 0 exited 0" in result.output and "faults: 2 (in 2 runs)" in result.output


def test_usage_errors(tmp_path):
    def sweep(*args):
        return CliRunner().invoke(playful.main, ["sweep", str(ALGORITHM2), "--sim", "nao", *args])

    assert sweep("--seeds", "3-1", "--duration", "1").exit_code == 2
    result = sweep("--seeds", "1", "--duration", "1", "--workers", "2", "--dask", "tcp://x:1")
    assert result.exit_code == 2 and "exclude each other" in result.output
    result = sweep("--seeds", "1", "--duration", "nan")
    assert result.exit_code == 2 and "finite positive" in result.output
    result = CliRunner().invoke(playful.main, ["sweep", str(ALGORITHM2), "--sim", "none", "--seeds", "1",
                                               "--duration", "1"])
    assert result.exit_code == 1 and "has errors; nothing was run" in result.output  # no nao vocabulary
    result = sweep("--seeds", "1", "--duration", "1", "--sim-option", "balls=9", "--workers", "0")
    assert result.exit_code == 1 and "balls=9" in result.output


@pytest.mark.slow
@pytest.mark.parametrize("how", ["exit", "abort", "segfault"])
@pytest.mark.parametrize("die", ["3", "2+5"])
def test_a_seed_whose_process_dies_is_a_row_and_the_others_stand(tmp_path, how, die):
    robot = f"{Path(__file__).parent / 'data' / 'crashing_robot.py'}:Crashing"
    script = tmp_path / "s.play"
    script.write_text("import console\nsay | text=\"hi\"\n")
    out = tmp_path / "rows.jsonl"
    result = CliRunner().invoke(playful.main, ["sweep", str(script), "--robot", robot, "--robot-option", f"die={die}",
                                               "--robot-option", f"how={how}", "--seeds", "1-6", "--duration", "1",
                                               "--workers", "2", "--out", str(out)])
    assert result.exit_code == 1, result.output
    assert "internal error" not in result.output
    rows = [json.loads(line) for line in out.read_text().splitlines()]
    assert [row["seed"] for row in rows] == [1, 2, 3, 4, 5, 6]
    dead = {int(s) for s in die.split("+")}
    for row in rows:
        if row["seed"] in dead:
            assert row["summary"]["exit"] == 1 and row["summary"]["error"].startswith("crashed"), row
        else:
            assert row["summary"]["exit"] == 0 and row["summary"]["end"] == 1.0, row


@pytest.mark.parametrize("bad", ["-1", "１-２", "٣", "4294967296", "1-99999999999", "0x10"])
def test_a_seed_is_ascii_digits_from_0_to_2_to_the_32(bad):
    with pytest.raises(ValueError, match="seed"):
        parse_seeds(bad)


@pytest.mark.parametrize("args, says", [
    (["--dask", "garbage"], "--dask garbage: not a Dask scheduler address"),
    (["--dask", "inproc://x"], "--dask inproc://x: not a Dask scheduler address"),
    (["--duration", "1e30"], "ticks, more than 1e+12"),
    (["--seeds", "-1"], "not a seed"),
])
def test_sweep_options_out_of_reach_are_usage_errors(tmp_path, args, says):
    if args[0] == "--dask":
        pytest.importorskip("distributed")
    script = tmp_path / "s.play"
    script.write_text("import console\nsay | text=\"hi\"\n")
    # the last of a repeated option wins: the defaults first, then the case's
    result = CliRunner().invoke(playful.main, ["sweep", str(script), "--robot", "none",
                                               "--seeds", "1-2", "--duration", "1", *args])
    assert result.exit_code == 2 and says in result.output, result.output
    assert "internal error" not in result.output and "bug in Playful" not in result.output


@pytest.mark.parametrize("command", [["run"], ["sim", "model"]])
def test_a_negative_seed_is_a_usage_error(command):
    result = CliRunner().invoke(playful.main, [*command, "x.play", "--seed", "-1"])
    assert result.exit_code == 2 and "--seed" in result.output, result.output


GATED = '''\
import os

from playful import Leaf


class gated(Leaf):
    """The first run to start goes through; the others wait (blocking their Dask worker) until
    the file GATE_DIR/open exists."""

    def start(self):
        folder = os.environ["GATE_DIR"]
        try:
            os.close(os.open(os.path.join(folder, "first"), os.O_CREAT | os.O_EXCL))
        except FileExistsError:
            while not os.path.exists(os.path.join(folder, "open")):
                os.sched_yield()
'''


def _dask_process(args, env) -> "subprocess.Popen":
    import subprocess
    import sys

    return subprocess.Popen([sys.executable, "-m", *args], env=env, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)


@pytest.mark.slow
def test_a_dask_cluster_that_loses_its_workers_then_its_scheduler_is_reported_not_a_bug(tmp_path):
    """A sweep on a cluster: rows go to --out as they come; with no worker left the sweep says it
    waits; a lost scheduler is a clear error (exit 1), the rows done kept."""
    import os
    import subprocess
    import sys
    import time

    from helpers import free_endpoint

    (tmp_path / "gate.py").write_text(GATED)
    (tmp_path / "s.play").write_text('import "gate.py"\ngated\n')
    env = {**os.environ, "GATE_DIR": str(tmp_path)}
    port = free_endpoint().rsplit(":", 1)[1]  # a free port (zenoh's endpoint syntax)
    address = f"tcp://127.0.0.1:{port}"
    procs = [_dask_process(["distributed.cli.dask_scheduler", "--host", "127.0.0.1", "--port", port,
                            "--no-dashboard"], env)]
    try:
        from distributed import Client

        with Client(address, timeout="60s") as client:  # the scheduler is up
            procs.append(worker := _dask_process(["distributed.cli.dask_worker", address, "--nthreads", "1",
                                                  "--no-dashboard"], env))
            client.wait_for_workers(1, timeout=60)
        out, err = tmp_path / "rows.jsonl", tmp_path / "sweep.err"
        with open(err, "w") as stderr:
            procs.append(sweep := subprocess.Popen(
                [sys.executable, "-m", "playful.cli.playful", "sweep", str(tmp_path / "s.play"), "--robot",
                 "none", "--seeds", "1-3", "--duration", "0.1", "--dask", address, "--out", str(out)],
                env=env, stdout=subprocess.DEVNULL, stderr=stderr))

        def until(predicate, what):
            deadline = time.monotonic() + 60
            while not predicate():
                assert sweep.poll() is None or what == "the end", err.read_text()
                assert time.monotonic() < deadline, f"no {what}: {err.read_text()}"
                time.sleep(0.05)

        until(lambda: out.exists() and out.read_text().count("\n") == 1, "first row in --out")
        assert json.loads(out.read_text())["summary"]["exit"] == 0
        worker.kill()  # a run is waiting at the gate on it
        until(lambda: "waiting for a Dask worker" in err.read_text(), "waiting note")
        assert "has none left (1 of 3 seeds done)" in err.read_text()
        procs[0].kill()  # the scheduler
        until(lambda: sweep.poll() is not None, "the end")
        said = err.read_text()
        assert sweep.returncode == 1, said
        assert "playful: lost the Dask scheduler at" in said and "after 1 of 3 seeds" in said
        assert "internal error" not in said and "bug in Playful" not in said
        assert out.read_text().count("\n") == 1  # the row done, kept
    finally:
        for proc in procs:
            if proc.poll() is None:
                proc.kill()
            proc.wait()


@pytest.mark.slow
def test_a_hook_that_blocks_a_seeds_run_is_said_with_its_seed(tmp_path):
    (tmp_path / "slow.py").write_text(
        "import time\n\nfrom playful import Leaf\n\n\nclass Nap(Leaf):\n    def start(self):\n"
        "        self.done = False\n\n    def tick(self):\n        if not self.done and self.now() > 0.1:\n"
        "            self.done = True\n            time.sleep(2.4)\n")
    script = tmp_path / "s.play"
    script.write_text('import "slow.py"\nnap\n')
    result = CliRunner().invoke(playful.main, ["sweep", str(script), "--robot", "none", "--seeds", "3",
                                               "--duration", "0.3", "--workers", "0"])
    assert result.exit_code == 0, result.output
    assert "seed 3: warning: tick() of nap has blocked the engine for more than 2 s" in result.output

"""One run, any robot, as a user meets it (docs/robots.md, docs/memory.md): a robot of one's
own named by file, module or entry point, through the ``playful`` command in a subprocess and
through the library; bad factories; realtime robots; sweeps, ``Scenario`` and ``--watch``
with it; schemes read both ways whoever pushed them."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
import time
from pathlib import Path

import pytest

from helpers import free_endpoint
from playful.robots import Backend
from playful.testing import Scenario

#: A user's robots: every one logs how it was made and ended to the file of option ``log``.
ROBOT = '''
import json, os, time
from playful.robots import Backend

MADE = []  # seeds of the robots made in this process


def log(settings, **entry):
    if "log" in settings:
        with open(settings["log"], "a") as f:
            f.write(json.dumps(entry) + "\\n")


class Toy(Backend):
    """A toy robot of the user's: it counts its steps.

    More text that is not the first doc line.
    """

    def __init__(self, seed=0, options=None):
        MADE.append(seed)
        self.seed, self.options, self.steps = seed, dict(options), 0
        log(self.options, made=seed, options=dict(options), pid=os.getpid(), in_process=list(MADE),
            types=sorted({type(k).__name__ for k in options} | {type(v).__name__ for v in options.values()}))

    def step(self, seconds):
        self.steps += 1
        self.period = seconds

    def sample(self):
        return {"toy": {"seed": self.seed, "steps": self.steps, "in_process": len(MADE)}}

    def safe_posture(self, *args, **kwargs):
        log(self.options, ended="safe_posture")

    def close(self):
        log(self.options, ended="close")


def make(*, seed, options):
    """Make a Toy (called with keywords only)."""
    return Toy(seed=seed, options=options)


class Body:
    """What the leaves drive: not the backend itself."""
    driven = 0


class Quiet(Backend):
    """A robot with a body of its own and nothing to sample."""

    def __init__(self, seed=0, options=None):
        self.body = Body()

    @property
    def robot(self):
        return self.body

    def step(self, seconds):
        pass


class Hardware(Toy):
    """A real robot: it follows the wall clock."""

    realtime = True


def make_hardware(seed, options):
    return Hardware(seed=seed, options=options)


def raises(seed, options):
    raise RuntimeError("the robot's port is busy")


def fails_for_seed_3(seed, options):
    if seed == 3:
        raise RuntimeError("no robot for seed 3")
    return Toy(seed=seed, options=options)


def refuses_seed_1(seed, options):
    """Seed 1's robot cannot be made; the others are made once seed 1 has been refused."""
    marker = options["marker"]
    if seed == 1:
        open(marker, "w").close()
        raise RuntimeError("seed 1 has no robot")
    for _ in range(6000):  # the wait has to end: at most 60 s
        if os.path.exists(marker):
            break
        time.sleep(0.01)
    return Toy(seed=seed, options=options)


def interrupted(seed, options):
    """A signal arrives while the robot is being made (a Ctrl-C at start-up)."""
    os.kill(os.getpid(), int(options["signal"]))
    time.sleep(60)


def not_a_backend(seed, options):
    return {"not": "a backend"}
'''

#: The vocabulary its scripts use: ``drive`` counts ticks on ``self.robot``.
NODES = '''
from playful import Leaf, evaluation


class drive(Leaf):
    """Counts its ticks on the robot."""

    def tick(self):
        self.robot.driven = getattr(self.robot, "driven", 0) + 1


class idle(Leaf):
    """Does nothing."""

    def tick(self):
        pass


@evaluation
def stepped(robot, steps: int = 10) -> bool:
    """The robot has stepped ``steps`` times."""
    return robot.steps >= steps
'''


def playful(*args, cwd: Path, env: dict | None = None, timeout: float = 120) -> subprocess.CompletedProcess:
    """``python -m playful ARGS`` in ``cwd``, as a user types it."""
    return subprocess.run([sys.executable, "-m", "playful", *map(str, args)], cwd=cwd, capture_output=True,
                          text=True, env={**os.environ, **(env or {})}, timeout=timeout)


def events(path: Path) -> list[dict]:
    return [json.loads(line) for line in path.read_text().splitlines()]


def samples(path: Path) -> list[dict]:
    return [e for e in events(path) if e["ev"] == "sample"]


def logged(path: Path) -> list[dict]:
    return [json.loads(line) for line in path.read_text().splitlines()] if path.exists() else []


def no_traceback(done: subprocess.CompletedProcess) -> None:
    assert "Traceback" not in done.stderr and "Traceback" not in done.stdout, done.stderr


@pytest.fixture
def project(tmp_path: Path) -> Path:
    """A user's folder: ``toy.py`` (robots), ``nodes.py`` and ``drive.play``."""
    (tmp_path / "toy.py").write_text(ROBOT)
    (tmp_path / "nodes.py").write_text(NODES)
    (tmp_path / "drive.play").write_text('import "nodes.py"\n\ndrive\n')
    return tmp_path


def install_distribution(folder: Path, robots: str) -> Path:
    """A distribution ``toybox 0.3`` in ``folder/site`` registering ``robots`` (entry-point lines)."""
    site = folder / "site"
    site.mkdir()
    (site / "toybox.py").write_text(ROBOT)
    info = site / "toybox-0.3.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: toybox\nVersion: 0.3\n")
    (info / "entry_points.txt").write_text(f"[playful.robots]\n{robots}\n")
    return site


# ---------------------------------------------------------------- a user's robot by file, module, entry point

def test_a_robot_by_file_is_made_with_keywords_seed_and_string_options(project):
    log, trace = project / "log.jsonl", project / "t.jsonl"
    done = playful("run", "drive.play", "--robot", "toy.py:make", "--robot-option", f"log={log}",
                   "--robot-option", "speed=0.5", "--seed", "9", "--fast", "--duration", "1",
                   "--trace", trace, cwd=project)
    assert done.returncode == 0, done.stderr
    made, *ended = logged(log)
    assert made["made"] == 9 and made["options"] == {"log": str(log), "speed": "0.5"} and made["types"] == ["str"]
    assert ended == [{"ended": "safe_posture"}, {"ended": "close"}]  # settled, then closed, at the end
    got = samples(trace)
    assert [s["t"] for s in got] == pytest.approx([k / 10 for k in range(10)])  # 10 Hz of engine time
    assert got[-1]["toy"] == {"seed": 9, "steps": 45, "in_process": 1}  # stepped after every 50 Hz tick


def test_a_robot_by_module_on_the_python_path(project, tmp_path_factory):
    elsewhere = tmp_path_factory.mktemp("elsewhere")
    log = project / "log.jsonl"
    done = playful("run", project / "drive.play", "--robot", "toy:Toy", "--robot-option", f"log={log}",
                   "--seed", "4", "--fast", "--duration", "0.2", cwd=elsewhere, env={"PYTHONPATH": str(project)})
    assert done.returncode == 0, done.stderr
    assert logged(log)[0]["made"] == 4


def test_a_robot_by_module_of_the_current_directory_with_the_console_script(project):
    log = project / "log.jsonl"
    done = subprocess.run([str(Path(sys.executable).parent / "playful"), "run", "drive.play", "--robot", "toy:Toy",
                           "--robot-option", f"log={log}", "--fast", "--duration", "0.2"],
                          cwd=project, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert logged(log)[0]["made"] == 0


def test_a_module_robot_of_a_pyproject_is_found_beside_it(project, tmp_path_factory):
    log = project / "log.jsonl"
    (project / "pyproject.toml").write_text(f'[tool.playful]\nrobot = "toy:Toy"\n\n'
                                            f'[tool.playful.robot-options]\nlog = "{log}"\n')
    done = playful("run", project / "drive.play", "--fast", "--duration", "0.2",
                   cwd=tmp_path_factory.mktemp("elsewhere"))
    assert done.returncode == 0, done.stderr
    assert logged(log)[0]["made"] == 0


@pytest.mark.parametrize("workers", ["0", "1"])
def test_a_module_robot_of_a_pyproject_is_found_beside_it_by_a_sweep(project, tmp_path_factory, workers):
    log = project / "log.jsonl"
    (project / "pyproject.toml").write_text(f'[tool.playful]\nrobot = "toy:Toy"\n\n'
                                            f'[tool.playful.robot-options]\nlog = "{log}"\n')
    done = playful("sweep", project / "drive.play", "--seeds", "1-2", "--duration", "0.2", "--workers", workers,
                   cwd=tmp_path_factory.mktemp("elsewhere"))
    assert done.returncode == 0, done.stderr
    assert sorted(entry["made"] for entry in logged(log) if "made" in entry) == [1, 2]


def test_a_robot_by_entry_point_is_listed_and_runs(project):
    site = install_distribution(project, "toy = toybox:make\nquiet = toybox:Quiet")
    env = {"PYTHONPATH": str(site)}
    listing = playful("robots", cwd=project, env=env)
    assert listing.returncode == 0, listing.stderr
    lines = listing.stdout.splitlines()
    for name in ("nao", "apollo", "none", "naoqi", "toy", "quiet"):
        assert any(line.split()[:1] == [name] for line in lines), (name, listing.stdout)
    toy = next(i for i, line in enumerate(lines) if line.split()[:1] == ["toy"])
    assert "Make a Toy (called with keywords only)." in lines[toy]
    assert "toybox:make" in listing.stdout and "toybox 0.3" in listing.stdout
    quiet = next(i for i, line in enumerate(lines) if line.split()[:1] == ["quiet"])
    assert "A robot with a body of its own and nothing to sample." in lines[quiet]
    log = project / "log.jsonl"
    done = playful("run", "drive.play", "--robot", "toy", "--robot-option", f"log={log}", "--seed", "3",
                   "--fast", "--duration", "0.2", cwd=project, env=env)
    assert done.returncode == 0, done.stderr
    assert logged(log)[0]["made"] == 3


def test_the_first_doc_line_of_a_class_is_its_first_line_only(project):
    site = install_distribution(project, "toyclass = toybox:Toy")
    listing = playful("robots", cwd=project, env={"PYTHONPATH": str(site)})
    assert "A toy robot of the user's: it counts its steps." in listing.stdout
    assert "More text" not in listing.stdout


def test_the_robot_and_its_options_from_pyproject_in_the_scripts_folder(project):
    log = project / "log.jsonl"
    (project / "pyproject.toml").write_text(f'[tool.playful]\nrobot = "toy.py:Toy"\n\n'
                                            f'[tool.playful.robot-options]\nlog = "{log}"\nwheels = 2\n')
    trace = project / "t.jsonl"
    done = playful("run", "drive.play", "--fast", "--duration", "0.2", "--trace", trace, cwd=project)
    assert done.returncode == 0, done.stderr
    assert logged(log)[0]["options"] == {"log": str(log), "wheels": "2"}
    assert samples(trace)  # the file's robot, sampled
    done = playful("run", "drive.play", "--sim-option", "wheels=4", "--fast", "--duration", "0.2", cwd=project)
    assert done.returncode == 0, done.stderr
    assert logged(log)[-3]["options"] == {"log": str(log), "wheels": "4"}  # the command line wins


def test_sim_and_sim_option_are_the_same_as_robot_and_robot_option(project):
    log = project / "log.jsonl"
    done = playful("run", "drive.play", "--sim", "toy.py:Toy", "--sim-option", f"log={log}", "--seed", "2",
                   "--fast", "--duration", "0.2", cwd=project)
    assert done.returncode == 0, done.stderr
    assert logged(log)[0] == {**logged(log)[0], "made": 2, "options": {"log": str(log)}}


# ---------------------------------------------------------------- what a run does with the backend

def test_leaves_get_the_backends_robot_and_no_samples_when_it_has_none(project, monkeypatch):
    trace = project / "t.jsonl"
    done = playful("run", "drive.play", "--robot", "toy.py:Quiet", "--fast", "--duration", "0.3",
                   "--trace", trace, cwd=project)
    assert done.returncode == 0, done.stderr
    assert not samples(trace) and not [e for e in events(trace) if e["ev"] == "fault"]
    monkeypatch.syspath_prepend(str(project))
    monkeypatch.delitem(sys.modules, "toy", raising=False)  # gone again after the test
    from toy import Quiet

    backend = Quiet()
    result = Scenario(project / "drive.play", robot=backend).run(0.3)
    assert not result.faults() and backend.robot.driven == 15 and "driven" not in vars(backend)


def test_the_robot_implies_its_vocabulary(project):
    (project / "implying.py").write_text(
        "from playful.robots import Backend\n\n"
        "class Implying(Backend):\n"
        f"    vocabulary = {str(project / 'nodes.py')!r}\n\n"
        "    def __init__(self, seed=0, options=None):\n        self.driven = 0\n\n"
        "    def step(self, seconds):\n        pass\n")
    (project / "bare.play").write_text("drive\n")
    assert playful("run", "bare.play", "--fast", "--duration", "0.1", cwd=project).returncode == 1
    done = playful("run", "bare.play", "--robot", "implying.py:Implying", "--fast", "--duration", "0.1",
                   cwd=project)
    assert done.returncode == 0, done.stderr


# ---------------------------------------------------------------- what goes wrong

@pytest.mark.parametrize("spec, says", [
    ("no_such_robot", ["no_such_robot", "nao", "apollo", "none"]),
    ("toy.py:raises", ["toy.py:raises", "the robot's port is busy"]),
    ("toy.py:not_a_backend", ["toy.py:not_a_backend", "Backend"]),
    ("toy.py:missing", ["toy.py", "missing"]),
    ("nowhere.py:Toy", ["nowhere.py"]),
    ("broken.py:Toy", ["broken.py", "line 2"]),
    ("no_such_module:Toy", ["no_such_module"]),
])
def test_a_bad_robot_is_exit_1_with_a_clear_message_and_no_traceback(project, spec, says):
    (project / "broken.py").write_text("from playful.robots import Backend\nclass Toy(Backend:\n")
    done = playful("run", "drive.play", "--robot", spec, "--fast", "--duration", "0.1", cwd=project)
    assert done.returncode == 1, (done.returncode, done.stderr)
    no_traceback(done)
    for word in says:
        assert word in done.stderr, (word, done.stderr)


@pytest.mark.parametrize("workers", ["0", "2"])
def test_a_bad_robot_in_a_sweep_is_exit_1_said_once_and_in_a_scenario_an_exception(project, workers):
    out = project / "rows.jsonl"
    done = playful("sweep", "drive.play", "--robot", "toy.py:raises", "--seeds", "1-6", "--duration", "0.1",
                   "--workers", workers, "--out", out, cwd=project)
    assert done.returncode == 1 and done.stderr.count("the robot's port is busy") == 1, done.stderr
    assert out.read_text() == ""  # no row: the sweep ended at the first seed that met the robot
    no_traceback(done)
    with pytest.raises(Exception, match="port is busy"):
        Scenario(project / "drive.play", robot=f"{project / 'toy.py'}:raises").run(0.1)


def test_a_robot_refused_for_a_later_seed_only_is_that_seeds_row_and_the_sweep_goes_on(project):
    out = project / "rows.jsonl"
    done = playful("sweep", "drive.play", "--robot", "toy.py:fails_for_seed_3", "--seeds", "1-4", "--duration",
                   "0.1", "--workers", "0", "--out", out, cwd=project)
    assert done.returncode == 1, done.stderr
    no_traceback(done)
    rows = {row["seed"]: row["summary"] for row in map(json.loads, out.read_text().splitlines())}
    assert sorted(rows) == [1, 2, 3, 4]
    assert rows[3] == {"exit": 1, "error": rows[3]["error"]} and "no robot for seed 3" in rows[3]["error"]
    assert all(rows[seed]["exit"] == 0 for seed in (1, 2, 4))
    assert "4 runs, 3 exited 0" in done.stdout


@pytest.mark.slow
def test_a_sweep_ended_by_a_refused_robot_keeps_the_rows_of_the_seeds_running_meanwhile(project):
    out, marker = project / "rows.jsonl", project / "seed_1_refused"
    done = playful("sweep", "drive.play", "--robot", "toy.py:refuses_seed_1", "--robot-option", f"marker={marker}",
                   "--seeds", "1-6", "--duration", "2", "--workers", "2", "--out", out, cwd=project)
    assert done.returncode == 1 and done.stderr.count("seed 1 has no robot") == 1, done.stderr
    no_traceback(done)
    rows = {row["seed"]: row["summary"] for row in map(json.loads, out.read_text().splitlines())}
    assert 1 not in rows and rows[2]["exit"] == 0  # seed 2 was running when seed 1 ended the sweep


@pytest.mark.parametrize("command, signum", [("run", 2), ("run", 15), ("sweep", 2)])  # 2: Ctrl-C; 15: SIGTERM
def test_a_signal_while_the_robot_is_made_ends_the_command_as_a_signal_does(project, command, signum):
    args = ["--fast", "--duration", "0.1"] if command == "run" else ["--seeds", "1-2", "--duration", "0.1",
                                                                      "--workers", "0"]
    done = playful(command, "drive.play", "--robot", "toy.py:interrupted", "--robot-option", f"signal={signum}",
                   *args, cwd=project)
    assert done.returncode == 128 + signum, (done.returncode, done.stderr)
    assert "could not be made" not in done.stderr
    no_traceback(done)


@pytest.mark.parametrize("spec", ["toy.py:Hardware", "toy.py:make_hardware"])
def test_a_realtime_robot_is_refused_by_every_lock_step_run(project, spec):
    log = project / "log.jsonl"
    fast = playful("run", "drive.play", "--robot", spec, "--fast", "--duration", "0.1", cwd=project)
    assert fast.returncode == 2 and "realtime" in fast.stderr, fast.stderr
    no_traceback(fast)
    sweep = playful("sweep", "drive.play", "--robot", spec, "--seeds", "1-2", "--duration", "0.1", cwd=project)
    assert sweep.returncode == 2 and "realtime" in sweep.stderr, sweep.stderr
    no_traceback(sweep)
    with pytest.raises(Exception, match="realtime|wall clock"):
        Scenario(project / "drive.play", robot=f"{project / 'toy.py'}:{spec.split(':')[1]}").run(0.1)
    trace = project / "t.jsonl"
    paced = playful("run", "drive.play", "--robot", spec, "--robot-option", f"log={log}", "--duration", "0.5",
                    "--trace", trace, cwd=project)
    assert paced.returncode == 0, paced.stderr
    found = re.search(r"([0-9.]+) s of engine time in ([0-9.]+) s of wall time", paced.stderr)
    assert found and float(found[1]) == 0.5, paced.stderr
    assert float(found[2]) >= 0.45, paced.stderr  # engine time followed the wall clock
    assert samples(trace) and logged(log)[-1] == {"ended": "close"}


# ---------------------------------------------------------------- sweeps

#: A file vocabulary with module state: what a seed left in it must not reach the next.
LEFTOVER = '''
from playful import Leaf

SEEN = []


class remember(Leaf):
    """Faults in the first run of its process only."""

    def start(self):
        SEEN.append(1)
        if len(SEEN) == 1:
            raise RuntimeError("first time here")
'''


@pytest.mark.slow
def test_a_sweep_makes_a_fresh_robot_per_seed_even_in_one_reused_worker(project):
    log = project / "log.jsonl"
    (project / "leftover.py").write_text(LEFTOVER)
    (project / "drive.play").write_text('import "nodes.py"\nimport "leftover.py"\n\ndrive\nremember\n')
    rows = {}
    for workers in ("0", "1"):
        out = project / f"rows{workers}.jsonl"
        done = playful("sweep", "drive.play", "--robot", "toy.py:Toy", "--robot-option", f"log={log}",
                       "--seeds", "1-3", "--duration", "0.3", "--workers", workers, "--out", out,
                       "--traces", project / f"traces{workers}", cwd=project)
        assert done.returncode == 0, done.stderr
        rows[workers] = {r["seed"]: r["summary"] for r in map(json.loads, out.read_text().splitlines())}
        for seed in (1, 2, 3):
            got = samples(project / f"traces{workers}" / f"seed_{seed}.jsonl")
            assert {s["toy"]["seed"] for s in got} == {seed} and {s["toy"]["in_process"] for s in got} == {1}
    made = [entry for entry in logged(log) if "made" in entry]
    assert sorted(entry["made"] for entry in made) == [1, 1, 2, 2, 3, 3]  # per sweep: one robot per seed
    assert all(len(entry["in_process"]) == 1 for entry in made)  # nothing left from the seed before
    assert sum(entry == {"ended": "close"} for entry in logged(log)) == 6
    assert rows["0"] == rows["1"]
    for seed, summary in rows["0"].items():  # each seed faulted once: its file vocabulary was fresh
        assert [fault[1] for fault in summary["faults"]] == ["remember"], (seed, summary)


@pytest.mark.slow
def test_a_sweeps_row_holds_what_the_run_summary_holds(project):
    (project / "switching.play").write_text('import "nodes.py"\n\ndrive, switch to idle if stepped\nidle\n')
    out = project / "rows.jsonl"
    sweep = playful("sweep", "switching.play", "--robot", "toy.py:Toy", "--seeds", "5", "--duration", "0.3",
                    "--out", out, cwd=project)
    assert sweep.returncode == 0, sweep.stderr
    row = json.loads(out.read_text())
    alone = playful("run", "switching.play", "--robot", "toy.py:Toy", "--seed", "5", "--fast", "--duration",
                    "0.3", "--trace", project / "t.jsonl", cwd=project)
    assert alone.returncode == 0, alone.stderr
    switches = [[e["t"], e["path"], e["from"], e["to"]] for e in events(project / "t.jsonl") if e["ev"] == "switch"]
    assert switches and row["summary"]["switches"] == switches
    assert "switches: drive->idle at 0.2 s" in alone.stderr and "seed 5: 1 switch" in sweep.stderr


# ---------------------------------------------------------------- Scenario

def test_scenario_takes_a_registered_name_of_another_package(project, monkeypatch):
    site = install_distribution(project, "toy = toybox:make")
    monkeypatch.syspath_prepend(str(site))
    log = project / "log.jsonl"
    scenario = Scenario(project / "drive.play", robot="toy", seed=6, robot_options={"log": str(log)})
    first = scenario.run(0.3)
    second = scenario.run(0.3)
    assert [entry["made"] for entry in logged(log) if "made" in entry] == [6, 6]  # fresh for every run
    assert [s["toy"]["steps"] for s in first.samples] == [s["toy"]["steps"] for s in second.samples]
    assert [s["t"] for s in first.samples] == pytest.approx([0.0, 0.1, 0.2])


def test_scenario_uses_a_backend_as_given_and_its_samples(project):
    class Given(Backend):
        """A backend a test makes itself."""

        def __init__(self):
            self.steps = 0

        def step(self, seconds):
            self.steps += 1

        def sample(self):
            return {"given": {"steps": self.steps}}

    backend = Given()
    result = Scenario(project / "drive.play", robot=backend).run(0.5)
    assert backend.steps == 25 and backend.driven == 25
    assert [s["given"]["steps"] for s in result.samples] == [0, 5, 10, 15, 20]
    assert result.running_at(0.2) == {"drive"}


# ---------------------------------------------------------------- --watch

@pytest.mark.slow
def test_watch_makes_the_robot_once_and_keeps_it_across_reloads(project):
    log, trace = project / "log.jsonl", project / "t.jsonl"
    proc = subprocess.Popen([sys.executable, "-m", "playful", "run", "drive.play", "--robot", "toy.py:Toy",
                             "--robot-option", f"log={log}", "--watch", "--trace", str(trace)],
                            cwd=project, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)

    def wait(predicate, what):
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            if trace.exists():
                got = [json.loads(line) for line in trace.read_text().splitlines() if line.endswith("}")]
                if predicate(got):
                    return got
            assert proc.poll() is None, proc.communicate()
            time.sleep(0.05)
        pytest.fail(f"no {what}")

    try:
        wait(lambda got: any(e["ev"] == "sample" for e in got), "sample")
        (project / "drive.play").write_text('import "nodes.py"\n\ndrive\ndrive\n')
        got = wait(lambda got: sum(e["ev"] == "reload" for e in got) == 1, "first reload")
        (project / "nodes.py").write_text(NODES + "\n# edited\n")  # a file vocabulary re-imported
        got = wait(lambda got: sum(e["ev"] == "reload" for e in got) == 2, "second reload")
        last = max(e["t"] for e in got if e["ev"] == "reload")
        got = wait(lambda got: any(e["ev"] == "sample" and e["t"] > last + 0.2 for e in got), "a later sample")
        steps = [e["toy"]["steps"] for e in got if e["ev"] == "sample"]
        assert steps == sorted(steps) and {e["toy"]["in_process"] for e in got if e["ev"] == "sample"} == {1}
        proc.terminate()
        assert proc.wait(timeout=30) == 0
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    entries = logged(log)
    assert [e for e in entries if "made" in e].__len__() == 1 and entries[-1] == {"ended": "close"}


# ---------------------------------------------------------------- schemes, whoever pushed them

#: Reads its target both ways, compares it with the data, tries to change it; writes what it saw.
CHECKER = '''
import json, os
from playful import Key, Leaf

EXPECTED = {"x": 1, "p": {"q": [{"r": 2}]}}


def refused(change):
    try:
        change()
    except Exception:
        return True
    return False


class check_both(Leaf):
    """Targeted: writes how its scheme read to $SCHEME_LOG, once."""

    target: Key

    def start(self):
        s = self.memory.pull(self.target)
        seen = {"item": s["x"], "attribute": s.x, "nested": [s["p"]["q"][0]["r"], s.p.q[0].r],
                "equal": s == EXPECTED, "nested_equal": s.p == EXPECTED["p"],
                "refused": [refused(lambda: s.__setitem__("x", 5)), refused(lambda: setattr(s, "x", 5)),
                            refused(lambda: s.p.q.append(3)), refused(lambda: s.p.__setitem__("q", 0))],
                "after": s["x"]}
        with open(os.environ["SCHEME_LOG"], "a") as f:
            f.write(json.dumps({"id": self.target.id, **seen}) + "\\n")
'''

SEEN = {"item": 1, "attribute": 1, "nested": [2, 2], "equal": True, "nested_equal": True,
        "refused": [True, True, True, True], "after": 1}


def test_a_locally_pushed_dict_reads_both_ways_and_read_only(project, monkeypatch):
    (project / "checker.py").write_text(CHECKER)
    (project / "check.play").write_text('import "checker.py"\n\ntargeting ball: check_both\n')
    monkeypatch.setenv("SCHEME_LOG", str(project / "seen.jsonl"))
    scenario = Scenario(project / "check.play")
    scenario.push(0.1, "ball", {"x": 1, "p": {"q": [{"r": 2}]}}, id="local")
    result = scenario.run(0.3)
    assert not result.faults()
    assert logged(project / "seen.jsonl") == [{"id": "local", **SEEN}]


@pytest.mark.slow
def test_a_scheme_pushed_from_a_shell_over_zenoh_reads_both_ways_and_read_only(project):
    (project / "checker.py").write_text(CHECKER)
    (project / "check.play").write_text('import "checker.py"\n\ntargeting ball: check_both\n')
    seen, trace, here = project / "seen.jsonl", project / "t.jsonl", free_endpoint()
    env = {**os.environ, "SCHEME_LOG": str(seen)}
    engine = subprocess.Popen([sys.executable, "-m", "playful", "run", "check.play", "--memory", "zenoh",
                               "--zenoh-listen", here, "--trace", str(trace), "--duration", "60"],
                              cwd=project, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 60
        while not (trace.exists() and '"ev":"run"' in trace.read_text().replace(" ", "")):
            assert engine.poll() is None and time.monotonic() < deadline, engine.communicate()
            time.sleep(0.05)
        pushed = playful("memory", "push", "--connect", here, "ball", "shell",
                         json.dumps({"x": 1, "p": {"q": [{"r": 2}]}}), cwd=project, env=env)
        assert pushed.returncode == 0, pushed.stderr
        while not seen.exists():
            assert engine.poll() is None and time.monotonic() < deadline, engine.communicate()
            time.sleep(0.05)
        engine.terminate()
        assert engine.wait(timeout=30) == 0
    finally:
        if engine.poll() is None:
            engine.kill()
            engine.wait()
    assert logged(seen) == [{"id": "shell", **SEEN}]
    assert not [e for e in events(trace) if e["ev"] == "fault"]

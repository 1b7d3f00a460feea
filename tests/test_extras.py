"""A plain ``pip install playful-toolchain`` runs ``playc`` and a robot-less ``playful``; a command
whose extra is missing says which extra to install (exit 1), never a traceback.

Most tests run the commands in a child process where every module that only an extra (or the test
suite) brings cannot be imported, nor in the processes it starts (tests/not_installed); one,
marked slow, installs the package into a fresh virtual environment with its base dependencies only.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import tomllib
from importlib.metadata import packages_distributions
from pathlib import Path

import pytest

from playful.extras import EXTRAS, MODULE_EXTRAS, MissingExtra, missing_extra, require

REPO = Path(__file__).parent.parent
EXAMPLES = REPO / "examples"
PROJECT = tomllib.loads((REPO / "pyproject.toml").read_text())["project"]
NOT_INSTALLED_SITE = Path(__file__).parent / "not_installed"  # its sitecustomize hides modules
CONSOLES = {"playc": "playful.cli.checking", "playful": "playful.cli.playful"}  # the console scripts' modules


def distribution(requirement: str) -> str:
    """The normalised distribution name of a requirement (``"dask[distributed]>=2024.1"`` -> ``dask``)."""
    name = re.match(r"[A-Za-z0-9._-]+", requirement).group(0)
    return re.sub(r"[-_.]+", "-", name).lower()


BASE = {distribution(r) for r in PROJECT["dependencies"]}
OPTIONAL = {distribution(r) for requirements in PROJECT["optional-dependencies"].values() for r in requirements
            if distribution(r) != distribution(PROJECT["name"])} - BASE


def modules_of(distributions: set[str]) -> set[str]:
    """The top-level modules the installed ``distributions`` provide (and no base distribution does)."""
    found = set()
    for module, owners in packages_distributions().items():
        owners = {distribution(owner) for owner in owners}
        if owners & distributions and not owners & BASE:
            found.add(module)
    return found


NOT_INSTALLED = sorted(modules_of(OPTIONAL))


def without_extras(program: str, *args: str, cwd: Path, timeout: float = 120) -> subprocess.CompletedProcess:
    """``program ARGS`` in a child process (and its children) where no optional library imports."""
    path = os.pathsep.join(filter(None, (str(NOT_INSTALLED_SITE), os.environ.get("PYTHONPATH"))))
    env = dict(os.environ, PYTHONPATH=path, PLAYFUL_TEST_NOT_INSTALLED=",".join(NOT_INSTALLED),
               PLAYFUL_NO_CACHE="1", XDG_CACHE_HOME=str(cwd / "cache"))
    env.pop("PLAYFUL_DEBUG", None)
    return subprocess.run([sys.executable, "-m", CONSOLES[program], *args], capture_output=True, text=True,
                          cwd=cwd, env=env, timeout=timeout, stdin=subprocess.DEVNULL)


def needs_extra(program: str, what: str, extra: str) -> str:
    return f"{program}: {what} needs the '{extra}' extra: pip install 'playful-toolchain[{extra}]'\n"


# ------------------------------------------------------------------------- what pyproject declares


def test_the_blocked_modules_are_the_optional_libraries():
    """The child processes below lack every optional library, and only those."""
    for module in ("mujoco", "numpy", "pygls", "lsprotocol", "matplotlib", "imageio_ffmpeg", "PIL",
                   "dask", "distributed", "aiohttp", "zenoh", "selenium", "jsonschema", "pytest", "hypothesis"):
        assert module in NOT_INSTALLED, module
    for module in ("lark", "click", "rich", "networkx", "graphviz"):
        assert module not in NOT_INSTALLED, module


def test_the_base_is_what_playc_and_a_robotless_run_need():
    assert BASE == {"lark", "click", "rich", "networkx", "graphviz"}


def applies(requirement: str) -> bool:
    """Whether a requirement is for this interpreter (``qi; python_version < '3.12'`` is not on 3.13)."""
    from packaging.requirements import Requirement

    marker = Requirement(requirement).marker
    return marker is None or marker.evaluate()


def test_each_extra_of_the_code_is_declared_with_its_libraries():
    extras = PROJECT["optional-dependencies"]
    for extra, modules in EXTRAS.items():
        if not all(applies(r) for r in extras[extra]):
            continue  # not installable here (a wheel for other Pythons only): nothing to compare
        declared = {distribution(r) for r in extras[extra]}
        provided = modules_of(declared)
        assert set(modules) <= provided, (extra, modules, provided)
    for module, extra in MODULE_EXTRAS.items():
        if all(applies(r) for r in extras[extra]):
            assert module in modules_of({distribution(r) for r in extras[extra]}), (module, extra)


def test_all_is_every_runtime_extra_and_dev_brings_all():
    extras = PROJECT["optional-dependencies"]
    assert extras["all"] == [f"playful-toolchain[{','.join(EXTRAS)}]"]
    assert "playful-toolchain[all]" in extras["dev"]
    assert set(extras) == {*EXTRAS, "all", "dev"}


def test_pinned_as_the_code_needs():
    extras = PROJECT["optional-dependencies"]
    assert "mujoco>=4" in extras["sim"]             # MjSpec, in the forms of mujoco 4
    assert any(distribution(r) == "numpy" for r in extras["sim"])
    pygls = next(r for r in extras["lsp"] if distribution(r) == "pygls")
    assert re.search(r"<\d", pygls), "the server overrides pygls internals: bound its major"
    assert any(distribution(r) == "lsprotocol" for r in extras["lsp"])
    tests_only = {distribution(r) for r in extras["dev"]} - {"playful-toolchain"}
    assert "jsonschema" in tests_only
    assert "jsonschema" not in {distribution(r) for e in EXTRAS for r in extras[e]} | BASE


# ------------------------------------------------------------------------- playful.extras


def test_require_names_the_extra_and_the_part(monkeypatch):
    require("sim", "the nao simulation")  # installed here
    monkeypatch.setitem(EXTRAS, "absent", ("no_such_module_for_playful",))
    with pytest.raises(MissingExtra) as raised:
        require("absent", "the thing")
    assert str(raised.value) == "the thing needs the 'absent' extra: pip install 'playful-toolchain[absent]'"
    assert raised.value.extra == "absent" and raised.value.name == "no_such_module_for_playful"


def test_an_unguarded_import_of_an_optional_library_still_names_its_extra():
    found = missing_extra(ModuleNotFoundError("No module named 'matplotlib.figure'", name="matplotlib.figure"))
    assert isinstance(found, MissingExtra) and found.extra == "plot"
    assert "pip install 'playful-toolchain[plot]'" in str(found)
    assert missing_extra(ModuleNotFoundError("No module named 'yaml'", name="yaml")) is None
    assert missing_extra(ImportError("cannot import name 'x' from 'numpy'", name="numpy")) is None


def test_a_missing_extra_survives_the_trip_from_a_worker_process():
    import pickle

    exc = MissingExtra("the nao simulation needs the 'sim' extra", extra="sim", name="mujoco")
    back = pickle.loads(pickle.dumps(exc))
    assert (str(back), back.extra, back.name) == (str(exc), "sim", "mujoco")


# ------------------------------------------------------------------------- without the extras


@pytest.mark.parametrize("args,expected", [
    (("playc", "check", "hello.play"), "no problems in 1 file"),
    (("playc", "compile", "hello.play", "-o", "hello.json"), ""),
    (("playc", "fmt", "--check", "hello.play"), "already formatted"),
    (("playc", "vocab", "nao"), "ball_detection"),
    (("playc", "explain", "PF201"), "PF201"),
    (("playful", "graph", "hello.play", "-o", "hello.dot"), "wrote hello.dot"),
    (("playful", "run", "hello.play", "--fast", "--duration", "1"), "Hello, world!"),
], ids=lambda value: " ".join(value[:2]) if isinstance(value, tuple) else None)
def test_base_commands_work_without_any_extra(tmp_path, args, expected):
    shutil.copy(EXAMPLES / "hello.play", tmp_path)
    done = without_extras(*args, cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert expected in done.stdout + done.stderr
    assert "Traceback" not in done.stderr and "internal error" not in done.stderr


def test_the_compiled_ir_and_the_graph_are_written_without_extras(tmp_path):
    shutil.copy(EXAMPLES / "hello.play", tmp_path)
    assert without_extras("playc", "compile", "hello.play", "-o", "hello.json", cwd=tmp_path).returncode == 0
    assert '"playful_ir"' in (tmp_path / "hello.json").read_text()
    assert without_extras("playful", "graph", "hello.play", "-o", "hello.dot", cwd=tmp_path).returncode == 0
    assert (tmp_path / "hello.dot").read_text().startswith("digraph")


@pytest.mark.parametrize("script,sim", [("ball_tracking.play", "nao"), ("apollo/interaction.play", "apollo")])
def test_a_simulation_without_the_sim_extra_says_which_to_install(tmp_path, script, sim):
    done = without_extras("playful", "run", str(EXAMPLES / script), "--sim", sim, "--fast", "--duration", "1",
                          cwd=tmp_path)
    assert done.returncode == 1, done.stderr
    assert done.stderr.endswith(needs_extra("playful", f"the {sim} simulation", "sim"))
    assert "Traceback" not in done.stderr


def test_a_sweep_without_the_sim_extra_says_which_to_install(tmp_path):
    done = without_extras("playful", "sweep", str(EXAMPLES / "ball_tracking.play"), "--sim", "nao",
                          "--seeds", "0-1", "--workers", "1", "--duration", "1", "--out", "rows.jsonl",
                          cwd=tmp_path)
    assert done.returncode == 1, done.stderr
    assert needs_extra("playful", "the nao simulation", "sim") in done.stderr
    assert "Traceback" not in done.stderr


def test_a_dask_sweep_without_the_dask_extra_says_which_to_install(tmp_path):
    shutil.copy(EXAMPLES / "hello.play", tmp_path)
    done = without_extras("playful", "sweep", "hello.play", "--sim", "none", "--seeds", "0-1", "--dask",
                          "tcp://127.0.0.1:9", "--duration", "1", "--out", "rows.jsonl", cwd=tmp_path)
    assert done.returncode == 1, done.stderr
    assert "pip install 'playful-toolchain[dask]'" in done.stderr
    assert "Traceback" not in done.stderr


def test_the_language_server_without_its_extra_says_which_to_install(tmp_path):
    done = without_extras("playc", "lsp", cwd=tmp_path)
    assert (done.returncode, done.stderr) == (1, needs_extra("playc", "the language server", "lsp"))


def test_the_web_view_without_the_web_extra_says_which_to_install(tmp_path):
    shutil.copy(EXAMPLES / "hello.play", tmp_path)
    done = without_extras("playful", "run", "hello.play", "--fast", "--duration", "1", "--web", "0",
                          cwd=tmp_path)
    assert (done.returncode, done.stderr) == (1, needs_extra("playful", "the web view", "web"))


def test_memory_over_zenoh_without_the_zenoh_extra_says_which_to_install(tmp_path):
    shutil.copy(EXAMPLES / "hello.play", tmp_path)
    done = without_extras("playful", "run", "hello.play", "--fast", "--duration", "1", "--memory", "zenoh",
                          cwd=tmp_path)
    assert (done.returncode, done.stderr) == (1, needs_extra("playful", "memory over zenoh", "zenoh"))
    listed = without_extras("playful", "memory", "list", cwd=tmp_path)
    assert (listed.returncode, listed.stderr) == (1, needs_extra("playful", "memory over zenoh", "zenoh"))


def test_a_timeline_without_the_plot_extra_says_which_to_install(tmp_path):
    shutil.copy(EXAMPLES / "hello.play", tmp_path)
    ran = without_extras("playful", "run", "hello.play", "--fast", "--duration", "1", "--trace", "t.jsonl",
                         cwd=tmp_path)
    assert ran.returncode == 0, ran.stderr
    summary = without_extras("playful", "trace", "summary", "t.jsonl", cwd=tmp_path)
    assert summary.returncode == 0 and "say" in summary.stdout, summary.stderr
    done = without_extras("playful", "trace", "timeline", "t.jsonl", "-o", "t.svg", cwd=tmp_path)
    assert (done.returncode, done.stderr) == (1, needs_extra("playful", "the timeline picture", "plot"))
    assert not (tmp_path / "t.svg").exists()


# ------------------------------------------------------------------------- a real base install


def _source_copy(target: Path) -> Path:
    """The files a wheel is built from (no virtual environments, caches or tests)."""
    ignored = shutil.ignore_patterns(".git", ".venv*", "__pycache__", "build", "*.egg-info", ".pytest_cache",
                                     ".hypothesis", "tests", "bench", "docs", "editors")
    return Path(shutil.copytree(REPO, target / "src", ignore=ignored))


@pytest.mark.slow
def test_a_fresh_environment_with_the_base_dependencies_checks_and_runs(tmp_path):
    source = _source_copy(tmp_path)
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True, timeout=120)
    python = venv / "bin" / "python"
    install = subprocess.run([str(python), "-m", "pip", "install", "--quiet", str(source)],
                             capture_output=True, text=True, timeout=600)
    assert install.returncode == 0, install.stderr
    listed = subprocess.run([str(python), "-m", "pip", "list", "--format=freeze"], capture_output=True,
                            text=True, check=True).stdout
    installed = {distribution(line.partition("==")[0]) for line in listed.splitlines()}
    assert not installed & OPTIONAL, installed & OPTIONAL
    work = tmp_path / "work"
    work.mkdir()
    shutil.copy(EXAMPLES / "hello.play", work)
    env = dict(os.environ, XDG_CACHE_HOME=str(tmp_path / "cache"))
    check = subprocess.run([str(venv / "bin" / "playc"), "check", "hello.play"], capture_output=True, text=True,
                           cwd=work, env=env, timeout=60)
    assert (check.returncode, check.stdout) == (0, "no problems in 1 file\n"), check.stderr
    run = subprocess.run([str(venv / "bin" / "playful"), "run", "hello.play", "--fast", "--duration", "1"],
                         capture_output=True, text=True, cwd=work, env=env, timeout=60)
    assert run.returncode == 0 and "Hello, world!" in run.stdout, run.stderr
    sim = subprocess.run([str(venv / "bin" / "playful"), "run", str(EXAMPLES / "ball_tracking.play"), "--sim",
                          "nao", "--fast", "--duration", "1"], capture_output=True, text=True, cwd=work, env=env,
                         timeout=60)
    assert (sim.returncode, sim.stderr) == (1, needs_extra("playful", "the nao simulation", "sim"))

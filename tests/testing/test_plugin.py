"""The pytest plugin, as a user's suite sees it: test files written to a temporary folder and run
by pytest in a subprocess, with the plugin loaded by ``-p`` and by its entry point."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap

import pytest

from helpers import REPO

USER_TEST = '''
import os

from pdnn_circuit import QP
from pdnn_circuit.testing import assert_converges

SMALL = QP([[2.0, 0.0], [0.0, 2.0]], [-2.0, -5.0], E=[[1.0, 1.0]], b=[1.0], lb=[0.0, 0.0], ub=[10.0, 10.0])


def test_converges():
    assert_converges(SMALL, rate_min=0.1, within=100e-6)


def test_unattainable_rate():
    assert_converges(SMALL, rate_min=50.0)


def test_scenario_board(pdnn_scenario, pdnn_circuit_spec):
    sc = pdnn_scenario("loop.toml")
    assert sc.circuit.name == pdnn_circuit_spec.name == os.environ.get("EXPECT_BOARD", "ideal")
'''

SCENARIO = '''
name = "short"
duration = 0.3
[solver]
backend = "emulator"
[circuit]
preset = "ideal"
'''


def _run(folder, *args, env=None):
    """pytest on ``folder`` in a subprocess, this tree first on the path."""
    e = dict(os.environ)
    e["PYTHONPATH"] = os.pathsep.join([REPO] + [p for p in [e.get("PYTHONPATH")] if p])
    e.pop("PYTEST_ADDOPTS", None)
    e.update(env or {})
    cmd = [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-p", "no:randomly", *args]
    return subprocess.run(cmd, cwd=folder, env=e, capture_output=True, text=True, timeout=300)


@pytest.fixture(scope="module")
def user_suite(tmp_path_factory):
    folder = tmp_path_factory.mktemp("user_suite")
    (folder / "test_board.py").write_text(textwrap.dedent(USER_TEST))
    (folder / "loop.toml").write_text(SCENARIO)
    (folder / "board.toml").write_text('name = "myboard"\npreset = "typical"\n')
    return folder


def test_a_converging_board_passes_and_an_unattainable_rate_fails_readably(user_suite):
    r = _run(user_suite, "-p", "pdnn_circuit", "-k", "not scenario_board")
    out = r.stdout + r.stderr
    assert r.returncode == 1, out
    assert "1 passed" in out and "1 failed" in out, out
    assert "test_unattainable_rate" in out and "test_converges PASSED" not in out
    # the diagnosis: the numbers, the fitted window and a hint
    assert "below rate_min = 50/λ" in out, out
    assert "fitted ‖d(t) − d*‖" in out and "hint:" in out, out


@pytest.mark.slow
def test_the_option_runs_each_scenario_test_once_per_board(user_suite):
    r = _run(user_suite, "-p", "pdnn_circuit.testing.plugin", "-k", "scenario_board",
             "--pdnn-circuit", "ideal", "--pdnn-circuit", "board.toml", env={"EXPECT_BOARD": "ideal"})
    out = r.stdout + r.stderr
    assert "1 failed, 1 passed" in out, out
    # the ideal run passed; the board file (relative to where pytest runs) replaced the circuit
    assert "FAILED test_board.py::test_scenario_board[board]" in out and "+ myboard" in out, out


@pytest.mark.slow
def test_p_pdnn_circuit_loads_the_fixtures_and_the_option(user_suite):
    r = _run(user_suite, "-p", "pdnn_circuit", "-k", "scenario_board", "--pdnn-circuit", "ideal",
             env={"EXPECT_BOARD": "ideal"})
    assert r.returncode == 0 and "1 passed" in r.stdout, r.stdout + r.stderr


@pytest.mark.slow
def test_a_bad_board_is_a_usage_error(user_suite):
    r = _run(user_suite, "-p", "pdnn_circuit.testing.plugin", "-k", "scenario_board", "--pdnn-circuit", "nosuch")
    out = r.stdout + r.stderr
    assert r.returncode != 0 and "--pdnn-circuit nosuch" in out and "unknown preset" in out, out


@pytest.mark.slow
def test_the_entry_point_loads_the_plugin_and_tolerates_p(user_suite, tmp_path):
    """Installed, the package's ``pytest11`` entry point loads the plugin; ``-p`` with the same
    name then does not register it twice (a distribution's metadata on the path stands for the
    installed package)."""
    import tomllib

    with open(os.path.join(REPO, "pyproject.toml"), "rb") as fh:
        eps = tomllib.load(fh)["project"]["entry-points"]["pytest11"]
    assert eps == {"pdnn_circuit.testing.plugin": "pdnn_circuit.testing.plugin"}
    site = tmp_path / "site"
    dist = site / "pdnn_circuit_plugin_probe-0.dist-info"
    dist.mkdir(parents=True)
    (dist / "METADATA").write_text("Metadata-Version: 2.1\nName: pdnn-circuit-plugin-probe\nVersion: 0\n")
    (dist / "entry_points.txt").write_text("[pytest11]\n" + "".join(f"{k} = {v}\n" for k, v in eps.items()))
    env = {"PYTHONPATH": os.pathsep.join([REPO, str(site)])}
    for extra in ([], ["-p", "pdnn_circuit.testing.plugin"], ["-p", "pdnn_circuit"]):
        r = _run(user_suite, *extra, "-k", "scenario_board", env=env)
        assert r.returncode == 0, (extra, r.stdout + r.stderr)

"""Every script in ``examples/`` runs (in a subprocess, from a temporary folder) and checks what it
prints about; the user test file there passes with the pytest plugin."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

from helpers import REPO, require_tool

EXAMPLES = os.path.join(REPO, "examples")
SLOW = {"fmu_with_your_qp.py": "gcc", "closed_loop_csv_reference.py": None, "monte_carlo_plot.py": None}


def _env():
    env = dict(os.environ, MPLBACKEND="Agg")
    env["PYTHONPATH"] = os.pathsep.join([REPO] + [p for p in [env.get("PYTHONPATH")] if p])
    env.pop("PYTEST_ADDOPTS", None)
    return env


def _run(args, cwd):
    return subprocess.run([sys.executable, *args], cwd=cwd, env=_env(), capture_output=True, text=True, timeout=600)


def _scripts():
    names = sorted(f for f in os.listdir(EXAMPLES) if f.endswith(".py"))
    return [pytest.param(n, marks=[pytest.mark.slow] if n in SLOW else []) for n in names]


def test_every_example_is_run_here():
    names = sorted(f for f in os.listdir(EXAMPLES) if f.endswith(".py"))
    assert names == sorted(["solve_qpsolvers_form.py", *SLOW]), names


@pytest.mark.parametrize("name", _scripts())
def test_example_runs(name, tmp_path):
    if SLOW.get(name):
        require_tool(SLOW[name])
    out = tmp_path / "out.png" if name == "monte_carlo_plot.py" else tmp_path / "out"
    r = _run([os.path.join(EXAMPLES, name), str(out)], tmp_path)
    assert r.returncode == 0, r.stdout + r.stderr
    assert r.stdout.strip(), name
    if name == "monte_carlo_plot.py":
        assert out.is_file()
    if name == "closed_loop_csv_reference.py":
        assert (out / "reference.csv").is_file() and (out / "log.csv").is_file()


@pytest.mark.slow
def test_user_test_file_passes_with_the_plugin(tmp_path):
    r = _run(["-m", "pytest", "-q", "-p", "no:cacheprovider", "-p", "pdnn_circuit.testing.plugin",
              os.path.join(EXAMPLES, "user_tests")], tmp_path)
    assert r.returncode == 0 and "2 passed" in r.stdout, r.stdout + r.stderr

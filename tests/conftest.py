"""Fixtures and hooks shared by the whole test suite (the plain helpers are in ``helpers.py``).

* a deterministic hypothesis profile (``derandomize=True``, no deadline, few examples);
* the ``solve_cli`` fixture (runs ``pdnn_circuit.cli.main.main`` and captures its exit code,
  stdout and stderr) and the ``rng`` fixture;
* the accuracy summary printed at the end of the run (figures from ``helpers.record_error``);
* single-threaded BLAS in the test processes (``OPENBLAS_NUM_THREADS=1`` unless set): set
  before pytest-xdist starts its workers, which inherit it. With one worker per core, each
  worker's own BLAS threads only compete for the same cores — and OpenBLAS's threads spin
  while they wait: the numpy-heavy tests took a third less wall time and 40 % less CPU so.

This folder is put on ``sys.path`` here, so that a test module in any sub-folder can
``import helpers``.
"""

from __future__ import annotations

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):  # before numpy, and before the workers
    os.environ.setdefault(_var, "1")

import json  # noqa: E402
import sys  # noqa: E402
from dataclasses import dataclass  # noqa: E402

import numpy as np  # noqa: E402
import pytest  # noqa: E402
from hypothesis import HealthCheck, settings  # noqa: E402

if os.path.dirname(os.path.abspath(__file__)) not in sys.path:
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
pytest.register_assert_rewrite("helpers")

from helpers import STATS  # noqa: E402  (needs the folder on sys.path)

# --------------------------------------------------------------------------- hypothesis
settings.register_profile(
    "pdnn",
    derandomize=True,          # the same examples on every run: the suite is deterministic
    database=None,             # ... and no example database carried between runs
    deadline=None,             # circuit solves vary in wall time; timing is not under test
    max_examples=25,
    print_blob=True,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.load_profile("pdnn")


# ----------------------------------------------------------------------------- CLI
@dataclass
class CliResult:
    code: int
    out: str
    err: str


@pytest.fixture
def solve_cli(capsys):
    """Run ``pdnn_circuit.cli.main.main(argv)``; returns ``CliResult(code, out, err)``.

    argparse's ``--help``/``--version`` end with ``SystemExit``; its code is returned.
    """
    from pdnn_circuit.cli.main import main

    def run(argv) -> CliResult:
        capsys.readouterr()  # discard anything printed before
        try:
            code = main([str(a) for a in argv])
        except SystemExit as exc:
            code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
        cap = capsys.readouterr()
        return CliResult(code, cap.out, cap.err)

    return run


@pytest.fixture
def rng():
    return np.random.default_rng(20160601)


def pytest_sessionfinish(session):
    """Under pytest-xdist a worker hands its accuracy figures to the controller."""
    workeroutput = getattr(session.config, "workeroutput", None)
    if workeroutput is not None:
        workeroutput["pdnn_stats"] = json.dumps(STATS)


@pytest.hookimpl(optionalhook=True)
def pytest_testnodedown(node, error):
    """pytest-xdist, on the controller: merge a finished worker's accuracy figures."""
    data = getattr(node, "workeroutput", {}).get("pdnn_stats")
    for category, errs in (json.loads(data) if data else {}).items():
        STATS.setdefault(category, []).extend(errs)


def pytest_terminal_summary(terminalreporter):
    if not STATS:
        return
    terminalreporter.section("PDNN accuracy against OSQP/DAQP")
    total = 0
    for category, errs in STATS.items():
        total += len(errs) if category.startswith("random") else 0
        terminalreporter.write_line(f"{category}: {len(errs)} problems, largest {max(errs):.3e}, "
                                    f"median {float(np.median(errs)):.3e}")
    terminalreporter.write_line(f"random QPs checked: {total}")

"""The pytest plugin of pdnn-circuit (entry point ``pytest11``: loaded by pytest whenever the
package is installed; ``-p pdnn_circuit`` or ``-p pdnn_circuit.testing.plugin`` loads it explicitly).

Fixtures
--------
pdnn_scenario
    A loader: ``pdnn_scenario("circle.toml")`` reads a scenario TOML (a path relative to the
    test file, or absolute) into a :class:`~pdnn_circuit.loop.scenario.Scenario`, with its
    circuit replaced by the ``--pdnn-circuit`` board when one is given.
pdnn_circuit_spec
    The :class:`~pdnn_circuit.circuit.spec.CircuitSpec` of the ``--pdnn-circuit`` board
    (``ideal`` without the option).
pdnn_board
    The ``--pdnn-circuit`` value the test runs with (a preset name or a file path), or None.

Option
------
``--pdnn-circuit PRESET|FILE``
    Override the circuit of every scenario fixture (``typical``, ``analog-multiplier`` or a
    circuit TOML, relative to the directory pytest was started in). Given several times,
    each test that uses the fixtures runs once per board (its id names the board).

Nothing of the package beyond this module is imported until a fixture is used, and tests
that use none of the fixtures are not touched.
"""

from __future__ import annotations

import os

import pytest

__all__ = ["pytest_addoption", "pytest_generate_tests", "pdnn_board", "pdnn_circuit_spec", "pdnn_scenario"]

OPTION = "--pdnn-circuit"


def pytest_addoption(parser):
    group = parser.getgroup("pdnn-circuit", "pdnn-circuit convergence checks")
    group.addoption(OPTION, action="append", default=[], dest="pdnn_circuit", metavar="PRESET|FILE",
                    help="run the pdnn_scenario / pdnn_circuit_spec fixtures on this circuit (a preset such as "
                         "typical, or a circuit TOML); give it several times to run each such test on each board")


def _boards(config) -> list:
    """The ``--pdnn-circuit`` values, file paths made absolute (from the invocation directory)."""
    out = []
    base = str(config.invocation_params.dir)
    for value in config.getoption("pdnn_circuit") or []:
        if value.endswith(".toml") or os.sep in value:
            value = os.path.normpath(os.path.join(base, value))
        out.append(value)
    return out


def pytest_generate_tests(metafunc):
    boards = _boards(metafunc.config)
    if boards and "pdnn_board" in metafunc.fixturenames:
        ids = [os.path.splitext(os.path.basename(b))[0] for b in boards]
        metafunc.parametrize("pdnn_board", boards, indirect=True, ids=ids)


@pytest.fixture
def pdnn_board(request):
    """The ``--pdnn-circuit`` board of this test (preset name or absolute TOML path), or None."""
    return getattr(request, "param", None)


def _spec(board):
    from pdnn_circuit.circuit.spec import get_spec

    try:
        return get_spec(board or "ideal")
    except ValueError as exc:
        raise pytest.UsageError(f"{OPTION} {board}: {exc}") from None


@pytest.fixture
def pdnn_circuit_spec(pdnn_board):
    """The CircuitSpec of the ``--pdnn-circuit`` board (``ideal`` without the option)."""
    return _spec(pdnn_board)


@pytest.fixture
def pdnn_scenario(request, pdnn_board):
    """Loader of scenario TOML files relative to the test file: ``pdnn_scenario("circle.toml")``;
    the ``--pdnn-circuit`` board, when given, replaces the scenario's circuit."""
    from pdnn_circuit.loop.scenario import load_scenario

    here = os.path.dirname(str(request.path))
    spec = _spec(pdnn_board) if pdnn_board is not None else None

    def load(path, **changes):
        """The scenario at ``path`` (relative to the test file); ``changes`` override its fields
        (``duration=1.0``, ``solver="emulator"`` …)."""
        full = os.path.join(here, os.fspath(path))
        sc = load_scenario(full)
        if spec is not None:
            sc = sc.with_(circuit=spec)
        return sc.with_(**changes) if changes else sc

    return load

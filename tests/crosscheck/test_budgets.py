"""Cross-checks that end: each simulation has a wall-time budget, and a run that does not
reach its stop time gives no verdict (exit 3 with the reason), never a comparison of a
truncated trajectory.

The board is the ``analog-multiplier`` board at the paper's λ = 1 µs on the lane-change QP,
which oscillates (its 1 MHz multipliers and 8 MHz op-amps are too slow for the loop gain at
that λ, see docs/design.md): 1000 λ of it take ngspice, rumoca and the emulator far longer
than the 2 s budgets given here, so the budgets end the runs.
"""

from __future__ import annotations

import json

import pytest

from helpers import require, require_tool
from pdnn_circuit.crosscheck.common import Unfinished, check_finished

OSCILLATING = {"preset": "analog-multiplier", "integrator": {"lam": 1e-6}}


@pytest.fixture(scope="module")
def lane(tmp_path_factory):
    """The crosscheck flags of the oscillating board (a TOML file) on the lane-change QP."""
    path = tmp_path_factory.mktemp("budgets") / "am1us.toml"
    path.write_text('preset = "analog-multiplier"\n[integrator]\nlam = 1e-6\n')
    return ["--example", "paper-lane-change", "--circuit", str(path), "--t-end", "1e-3", "--max-wall", "2"]


def test_the_board_oscillates():
    from pdnn_circuit.circuit.emulator import CircuitModel, pole_stability, prepare
    from pdnn_circuit.loop.examples import example_problem

    st = pole_stability(CircuitModel(prepare(example_problem("paper-lane-change"), OSCILLATING)))
    assert not st.stable and st.freq > 1e4


@pytest.mark.slow
def test_ngspice_budget_ends_the_run_with_no_verdict(solve_cli, lane):
    require_tool("ngspice")
    res = solve_cli(["crosscheck", "--tool", "ngspice", *lane])
    assert res.code == 3
    assert "no verdict" in res.err and "ngspice: wall-time budget of 2 s" in res.err


@pytest.mark.slow
def test_emulator_budget_ends_the_rumoca_crosscheck(solve_cli, lane):
    require("rumoca")
    res = solve_cli(["crosscheck", "--tool", "rumoca", *lane, "--json"])
    assert res.code == 3
    doc = json.loads(res.out)
    assert doc["finished"] is False and doc["agrees"] is None
    assert doc["reason"].startswith("emulator: stopped at t = ") and "wall_time" in doc["reason"]


@pytest.mark.slow
def test_rumoca_budget_raises_unfinished():
    require("rumoca")
    from pdnn_circuit.crosscheck.rumoca import run_rumoca
    from pdnn_circuit import QP
    from pdnn_circuit.export.modelica import modelica_model

    # a k = 4 board (compiled in a second) over 10⁶ λ at rtol 1e-10: far more than the 1 s budget
    qp = QP([[2.0, 0.0], [0.0, 2.0]], [-2.0, -5.0], lb=[0.0, 0.0], ub=[10.0, 10.0])
    text = modelica_model(qp, circuit=OSCILLATING)
    with pytest.raises(Unfinished, match="rumoca: wall-time budget of 1 s"):
        run_rumoca(text, 1.0, max_wall=1.0)


class _Run:
    def __init__(self, status):
        self.status, self.message, self.t_reached = status, "why", 1e-6


@pytest.mark.parametrize("status", ["wall_time", "max_steps", "diverged"])
def test_an_emulator_run_short_of_t_end_is_unfinished(status):
    with pytest.raises(Unfinished, match=f"emulator: stopped at t = 1e-06 s of t_end = 2e-06 s \\({status}: why\\)"):
        check_finished(_Run(status), 2e-6)


@pytest.mark.parametrize("status", ["t_end", "settled"])
def test_a_complete_emulator_run_passes(status):
    check_finished(_Run(status), 2e-6)


def test_crosscheck_flags_are_validated(solve_cli):
    res = solve_cli(["crosscheck", "--tool", "ngspice", "--max-wall", "0"])
    assert res.code == 2 and "--max-wall" in res.err
    res = solve_cli(["crosscheck", "--tool", "ngspice", "--t-end", "100"])
    assert res.code == 2 and "MAX_T_LAMBDA" in res.err


@pytest.mark.slow
def test_ngspice_default_stop_time_needs_a_settling_board(solve_cli, lane):
    """Without --t-end the stop time comes from the emulator's settling time; a board that
    does not settle within the budget gives no verdict and asks for --t-end."""
    require_tool("ngspice")
    res = solve_cli(["crosscheck", "--tool", "ngspice", *lane[:4], "--max-wall", "2"])
    assert res.code == 3
    assert "did not settle" in res.err and "--t-end" in res.err

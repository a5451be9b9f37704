"""Cross-checks that end: each simulation has a wall-time budget, and a run that does not
reach its stop time gives no verdict (exit 3 with the reason), never a comparison of a
truncated trajectory.

The board is the dense ``typical`` board on the lane-change QP, which oscillates (its
summer poles are too slow for the loop gain, see docs/circuit-model.md): 1000 λ of it
take ngspice, rumoca and the emulator far longer than the 2 s budgets given here (each
needs more than 2 s for 3–30 λ of it on this machine), so the budgets end the runs.
"""

from __future__ import annotations

import json

import pytest

from helpers import require, require_tool
from pdnn_circuit.crosscheck.common import Unfinished, check_finished

LANE = ["--example", "paper-lane-change", "--circuit", "typical", "--t-end", "1e-3", "--max-wall", "2"]


@pytest.mark.slow
def test_ngspice_budget_ends_the_run_with_no_verdict(solve_cli):
    require_tool("ngspice")
    res = solve_cli(["crosscheck", "--tool", "ngspice", *LANE])
    assert res.code == 3
    assert "no verdict" in res.err and "ngspice: wall-time budget of 2 s" in res.err


@pytest.mark.slow
def test_emulator_budget_ends_the_rumoca_crosscheck(solve_cli):
    require("rumoca")
    res = solve_cli(["crosscheck", "--tool", "rumoca", *LANE, "--json"])
    assert res.code == 3
    doc = json.loads(res.out)
    assert doc["finished"] is False and doc["agrees"] is None
    assert doc["reason"].startswith("emulator: stopped at t = ") and "wall_time" in doc["reason"]


@pytest.mark.slow
def test_rumoca_budget_raises_unfinished():
    require("rumoca")
    from pdnn_circuit.crosscheck.rumoca import run_rumoca
    from pdnn_circuit.export.modelica import modelica_model
    from pdnn_circuit.loop.examples import example_problem

    text = modelica_model(example_problem("paper-lane-change"), circuit="typical")
    with pytest.raises(Unfinished, match="rumoca: wall-time budget of 1 s"):
        run_rumoca(text, 1e-3, max_wall=1.0)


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
def test_ngspice_default_stop_time_needs_a_settling_board(solve_cli):
    """Without --t-end the stop time comes from the emulator's settling time; a board that
    does not settle within the budget gives no verdict and asks for --t-end."""
    require_tool("ngspice")
    res = solve_cli(["crosscheck", "--tool", "ngspice", *LANE[:4], "--max-wall", "2"])
    assert res.code == 3
    assert "did not settle" in res.err and "--t-end" in res.err

"""Solving QPs on an exported FMU from Python (:class:`FMUSolver`, :func:`solve_fmu`): the FMU's
answer is the emulator's, programmed and unscaled as the export does. Needs gcc (one export of
the paper's lane-change QP on the typical board, whose weights are equilibrated to fit)."""

from __future__ import annotations

import numpy as np
import pytest

from helpers import require_tool
from pdnn_circuit import QP, solve
from pdnn_circuit.loop.examples import example_problem, mpc_example
from pdnn_circuit.testing import assert_agrees

pytestmark = pytest.mark.slow  # one FMU export (gcc), about 20 s on a loaded machine


@pytest.fixture(scope="module")
def lane(tmp_path_factory):
    require_tool("gcc")
    from pdnn_circuit.export.fmu import export_fmu

    qp = example_problem("paper-lane-change")
    return qp, export_fmu(qp, tmp_path_factory.mktemp("fmu") / "lane.fmu", circuit="typical", seed=0)


def test_solve_fmu_equals_the_emulator_on_the_same_board(lane):
    from pdnn_circuit.export.fmu import solve_fmu

    qp, exp = lane
    assert exp.board.programming == "scaled" and np.max(np.abs(qp.to_lvi().M)) > 1  # equilibrated to fit
    ref = solve(qp, circuit="typical", seed=0)
    for fmu in (exp, exp.path):  # the export's board, or the file alone
        sol = solve_fmu(qp, fmu)
        if fmu is exp:
            assert sol.success and sol.status == "solved", sol.message
        else:  # the typical board has rails, and the file alone cannot tell whether a net rests there
            assert not sol.success and sol.status == "not_settled" and "cannot be checked" in sol.message
        assert np.max(np.abs(sol.x - ref.x)) < 1e-6
        assert sol.settle_time == pytest.approx(ref.settle_time, rel=1e-3)
        assert sol.nit > 0 and sol.extra["convergence_rate"] > 0
        assert sol.residual == pytest.approx(ref.residual, rel=1e-3)  # the board's offsets bias both alike


def test_a_solver_takes_mpc_problems_in_turn_from_the_last_state(lane):
    from pdnn_circuit.export.fmu import FMUSolver
    from pdnn_circuit.loop.mpc import build_qp

    qp, exp = lane
    prob = mpc_example("paper-lane-change")
    other = build_qp(prob.x_e * 0.5, prob.u_prev, prob.v_r, prob.omega_r, prob.config)
    with FMUSolver(exp) as fmu:
        first, second = fmu.solve(prob), fmu.solve(other)
    assert first.success and second.success
    # the same board's equilibrium, reached from another start (the FMU carries its summers over):
    # settled to tol = 1e-6 in ‖λḋ‖, so within tol/√ρ ≈ 1e-4 of each other on this QP
    ref = solve(other.qp, circuit="typical", seed=0, d0=first.d)
    assert second.nit > 0 and np.max(np.abs(second.x - ref.x)) < 1e-4


def test_a_recorded_transient_agrees_with_the_emulators(lane):
    from pdnn_circuit.export.fmu import solve_fmu

    qp, exp = lane
    sol = solve_fmu(qp, exp, record=True)
    ref = solve(qp, circuit="typical", seed=0, record=True)
    assert sol.t.size > 3 and sol.trajectory.shape == (sol.t.size, qp.n + qp.m + qp.meq)
    # every FMU point within the emulator's run (it stops at quiescence, the FMU a sub-step later)
    assert assert_agrees(sol, ref, tube=1e-4, time_tol=0.1 * sol.lam) >= sol.t.size - 1


def test_errors_name_the_argument(lane, tmp_path):
    from pdnn_circuit.export.fmu import FMUSolver, solve_fmu

    qp, exp = lane
    with pytest.raises(ValueError, match="^problem: k = 1, n = 1, but the FMU"):
        solve_fmu(QP([[1.0]], [0.0]), exp)
    with pytest.raises(TypeError, match="^problem: expected a QP"):
        solve_fmu("qp", exp)
    with pytest.raises(ValueError, match="^fmu: .*no such file"):
        FMUSolver(tmp_path / "missing.fmu")
    (tmp_path / "bad.fmu").write_bytes(b"not a zip")
    with pytest.raises(ValueError, match="^fmu: .*not a readable FMU"):
        FMUSolver(tmp_path / "bad.fmu")
    with pytest.raises(ValueError, match="M\\[.*beyond the FMU's mul_range"):
        solve_fmu(qp, exp.path, programming="raw")

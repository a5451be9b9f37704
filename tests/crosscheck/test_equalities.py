"""Native equality constraints through every exporter (Stage 7, item 1): the FMU, the
ngspice deck and the Modelica model of a QP with ``Aeq u = beq`` settle on its solution.

The equalities' multipliers are free (thresholds ±∞, which a circuit with rails maps to
±rail); the same circuit must give the same answer as the digital reference."""

import shutil

import numpy as np
import pytest

from pdnn_circuit import QP, solve
from pdnn_circuit.core.baselines import solve_daqp
from pdnn_circuit.crosscheck.common import ToolMissing, tools_required

# min ½‖u‖² + cᵀu  s.t.  u1 + u2 + u3 = 1,  u1 − u3 ≤ 0.2,  −1 ≤ u ≤ 1
EQ_QP = QP(W=np.diag([2.0, 1.0, 3.0]), c=[-1.0, 0.5, -0.2], E=[[1.0, 0.0, -1.0]], b=[0.2],
           lb=[-1.0, -1.0, -1.0], ub=[1.0, 1.0, 1.0], Aeq=[[1.0, 1.0, 1.0]], beq=[1.0])


@pytest.fixture(scope="module")
def reference():
    ref = solve_daqp(EQ_QP)
    assert ref.solved
    return ref.u


def _tool_or_skip(exc):
    if tools_required():
        pytest.fail(f"required tool missing: {exc}")
    pytest.skip(str(exc))


def test_native_equality_solve_equals_daqp(reference):
    sol = solve(EQ_QP, tol=1e-10)
    assert sol.status == "solved" and sol.nu.shape == (1,)
    np.testing.assert_allclose(sol.u, reference, atol=1e-7)  # tol 1e-10, ρ ≳ 1e-3 here
    assert abs(sol.u.sum() - 1.0) < 1e-7


def test_equality_through_the_fmu(tmp_path, reference):
    if shutil.which("gcc") is None:
        _tool_or_skip("gcc not found")
    from pdnn_circuit.export.fmu.writer import export_fmu
    from pdnn_circuit.export.fmu.runner import FMUInstance

    path = tmp_path / "eq.fmu"
    export_fmu(EQ_QP, path, tol=1e-10)
    fmu = FMUInstance(path, params={"tol": 1e-10})
    try:
        fmu.program(EQ_QP.to_lvi())
        fmu.step(0.1)
        assert fmu.settled
        np.testing.assert_allclose(fmu.d[:3], reference, atol=1e-7)
    finally:
        fmu.close()


@pytest.mark.parametrize("tool", ["ngspice", "rumoca"])
def test_equality_through_spice_and_modelica(tool, reference):
    try:
        if tool == "ngspice":
            from pdnn_circuit.crosscheck.ngspice import crosscheck_ngspice as check
        else:
            from pdnn_circuit.crosscheck.rumoca import crosscheck_rumoca as check
        res = check(EQ_QP)
    except ToolMissing as exc:
        _tool_or_skip(exc)
    assert res.agrees, res.to_dict()
    assert res.extra["optimum_error"] < 1e-6

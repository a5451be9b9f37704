"""``solve`` in scipy's terms: ``atol``/``rtol`` mapped onto the settling criterion, and the
result's scipy names (``x``, ``success``, ``fun``, ``nit``)."""

from __future__ import annotations

import numpy as np
import pytest

from pdnn_circuit import QP, solve

QP1 = QP([[2.0]], [-2.0], lb=[-0.5], ub=[0.5])
SMALL_DATA = QP([[2e-3, 0.0], [0.0, 2e-3]], [-2e-3, -5e-3], E=[[1e-3, 1e-3]], b=[1e-3])


def test_solution_has_scipy_names():
    sol = solve(QP1)
    assert sol.x is sol.u and sol.success is True and sol.fun == sol.objective and sol.nit == sol.steps > 0
    assert "x" not in sol.to_dict()  # the JSON keeps its own names


@pytest.mark.parametrize("qp", [QP1, SMALL_DATA], ids=["unit data", "small data"])
def test_atol_rtol_map_onto_the_settling_threshold(qp):
    """The threshold ‖λḋ‖₂ ≤ tol·ς is atol + rtol·S, S the data's magnitude."""
    lvi = qp.to_lvi()
    S, sigma = lvi.data_scale, lvi.settle_scale
    for atol, rtol in ((1e-8, None), (None, 1e-7), (1e-9, 1e-6)):
        sol = solve(qp, atol=atol, rtol=rtol)
        want = (atol or 0.0) + (rtol or 0.0) * S
        assert sol.extra["tol_from"]["tol"] == pytest.approx(want / sigma, rel=1e-12)
        assert sol.extra["settle_threshold"] == pytest.approx(want, rel=1e-12)
        assert sol.success and sol.residual <= want / sigma
    tight, loose = solve(qp, atol=1e-10), solve(qp, atol=1e-5)
    assert tight.settle_time > loose.settle_time


def test_atol_rtol_are_validated():
    with pytest.raises(ValueError, match="^atol: must be a finite number ≥ 0"):
        solve(QP1, atol=-1.0)
    with pytest.raises(ValueError, match="^rtol: must be a finite number ≥ 0"):
        solve(QP1, rtol=float("nan"))
    with pytest.raises(ValueError, match="^atol: atol \\+ rtol·S must be > 0"):
        solve(QP1, atol=0.0, rtol=0.0)


def test_cli_atol_rtol_and_a_qpsolvers_file(solve_cli, tmp_path):
    import json

    path = tmp_path / "qp.npz"
    np.savez(path, P=[[2.0, 0.0], [0.0, 2.0]], q=[-2.0, -5.0], G=[[1.0, 1.0]], h=[1.0])
    r = solve_cli(["solve", path, "--atol", "1e-9", "--rtol", "1e-8", "--json"])
    out = json.loads(r.out)
    assert r.code == 0 and out["tol"] == pytest.approx(1e-9 + 1e-8 * 5.0)
    np.testing.assert_allclose(out["u"], [-0.25, 1.25], atol=1e-7)

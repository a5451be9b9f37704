"""Programming within the multipliers' range: equilibrate() and lower(programming=...)."""

import math

import numpy as np
import pytest
from hypothesis import given, strategies as st
from helpers import random_qp

from pdnn_circuit import solve
from pdnn_circuit.circuit.board import lower
from pdnn_circuit.circuit.emulator import prepare
from pdnn_circuit.circuit.spec import get_spec
from pdnn_circuit.core.lvi import LVI, project
from pdnn_circuit.core.precondition import equilibrate
from pdnn_circuit.core.qp import QP
from pdnn_circuit.loop.examples import example_problem

IDEAL_MDAC = get_spec("ideal").with_(mul_range=1.0)
"""Ideal components, but multipliers that realise only |w| ≤ 1 (a multiplying DAC)."""


def _spread_qp(seed: int, n: int, m: int) -> QP:
    """A random QP whose weights span several decades (|M_ij| up to ~20, as the random QPs
    of the issue): W and E of random_qp with rows and columns scaled by 10^U(-1, 1.3)."""
    rng = np.random.default_rng(seed)
    q = random_qp(rng, n, m, inf_bounds=False).qp
    s = 10.0 ** rng.uniform(-1.0, 1.3, size=n)
    r = 10.0 ** rng.uniform(-1.0, 1.0, size=m)
    return QP(W=s[:, None] * q.W * s[None, :], c=s * q.c, E=r[:, None] * q.E * s[None, :], b=r * q.b,
              lb=q.lb / s, ub=q.ub / s)


def _step_residual(lvi: LVI, d, step) -> np.ndarray:
    """|P_Ω(d − step⊙(Md + p)) − d| componentwise."""
    return np.abs(project(d - step * (lvi.M @ d + lvi.p), lvi.lo, lvi.hi) - d)


@given(seed=st.integers(0, 10 ** 6), n=st.integers(1, 6), m=st.integers(0, 6),
       target=st.sampled_from([1.0, 0.5, 0.1]))
def test_equilibrated_weights_fit_and_the_map_is_exact(seed, n, m, target):
    """Every programmed weight is within the target; T ∈ (0, 1] with max T = 1 and c ≤ 1;
    and the map is exact: row i of the programmed projection equation at d̃ = d/T is row i of
    the problem's with the step c·T_i² (divided by T_i), at ANY d — so the two have the same
    solutions (a projection residual is zero for one positive step iff for every one)."""
    qp = _spread_qp(seed, n, m)
    lvi = qp.to_lvi()
    eq = equilibrate(lvi, target)
    M = eq.lvi.M
    assert np.max(np.abs(M)) <= target
    assert np.all(eq.T > 0) and np.max(eq.T) == 1.0 and 0 < eq.c <= 1.0
    np.testing.assert_allclose(M, eq.c * eq.T[:, None] * lvi.M * eq.T[None, :], rtol=1e-15, atol=0)
    np.testing.assert_array_equal(eq.lvi.lo, lvi.lo / eq.T)
    d = np.random.default_rng(seed + 1).standard_normal(lvi.k) * 3.0
    lhs = eq.T * _step_residual(eq.lvi, d / eq.T, 1.0)
    rhs = _step_residual(lvi, d, eq.c * eq.T ** 2)
    scale = 1.0 + np.abs(d) + eq.c * eq.T ** 2 * np.abs(lvi.M @ d + lvi.p)
    np.testing.assert_allclose(lhs, rhs, rtol=0, atol=1e-12 * float(np.max(scale)))
    np.testing.assert_allclose(eq.unscale(eq.scale(d)), d, rtol=1e-15)


def test_a_problem_that_fits_is_programmed_as_posed():
    """The circle QP's weights are within 1 already (max |M_ij| = 1): scaled programming
    leaves it as posed, so raw and scaled boards are the same board."""
    qp = example_problem("paper-circle")
    scaled, raw = lower(qp, "typical"), lower(qp, "typical", programming="raw")
    assert scaled.programming == "scaled" and raw.programming == "raw"
    assert scaled.lvi is scaled.problem and np.all(scaled.equilibration.T == 1.0)
    np.testing.assert_array_equal(scaled.MA, raw.MA)
    np.testing.assert_array_equal(scaled.p_v, raw.p_v)
    assert scaled.kappa == raw.kappa
    lvi = example_problem("paper-lane-change").to_lvi()
    assert equilibrate(lvi, math.inf).lvi is lvi  # no range (the ideal preset): as posed


def test_raw_beyond_range_is_an_error_naming_the_weight():
    qp = example_problem("paper-lane-change")  # |M_ij| up to 3.40
    with pytest.raises(ValueError, match=r"^M\[\d+,\d+\] = -?3\.40\d* is beyond multiplier\.range = 1 .*"
                                         r"use programming 'scaled'"):
        lower(qp, "typical", programming="raw")
    with pytest.raises(ValueError, match="programming: expected one of scaled, raw, got 'both'"):
        lower(qp, "typical", programming="both")
    with pytest.raises(ValueError, match="beyond multiplier.range"):  # a re-programmed raw board too
        lower(example_problem("paper-circle"), "typical", programming="raw").programmed(qp.to_lvi())
    assert lower(qp, get_spec("typical").with_(mul_range=math.inf, mul_bits=math.inf),
                 programming="raw").max_abs_weight == pytest.approx(3.403, abs=1e-3)


def test_default_is_scaled_everywhere_a_board_is_lowered():
    qp = example_problem("paper-lane-change")
    for board in (lower(qp, "typical"), prepare(qp, "typical"), lower(qp, "analog-multiplier")):
        assert board.programming == "scaled"
        assert board.max_abs_weight <= board.spec.mul_range
    # re-programming keeps the board's programming
    again = lower(qp, "typical").programmed(example_problem("paper-lane-change").to_lvi())
    assert again.programming == "scaled" and again.max_abs_weight <= 1.0


@given(seed=st.integers(0, 10 ** 6), n=st.integers(1, 5), m=st.integers(0, 5),
       top=st.sampled_from([1.0, 0.25]))
def test_scaled_boards_fit_the_range_on_random_qps(seed, n, m, top):
    qp = _spread_qp(seed, n, m)
    board = lower(qp, get_spec("ideal").with_(mul_range=top))
    assert board.max_abs_weight <= top
    assert np.max(np.abs(board.MA)) <= top  # ideal gains: what the multipliers realise


@pytest.mark.parametrize("name", ["paper-circle", "paper-lane-change"])
def test_scaled_solution_agrees_with_the_ideal_solution(name):
    """Scaled programming on ideal components with range-1 multipliers against the ideal
    circuit (eq. (32) as posed) to 1e-10.

    Tolerance: the circuit stops at ‖λḋ̃‖₂ ≤ tol·ς on its programmed state, which bounds the
    read-out's ‖λḋ‖₂ (T ≤ 1). At rest λḋ̃ = (I + M̃ᵀ)ẽ, so ‖ẽ‖₂ ≤ ‖(I + M̃ᵀ)⁻¹‖₂·tol; row i of
    the problem's residual is at most T_i·max(1, 1/(c T_i²))·|ẽ_i| (the exact map tested
    above); the solution error then follows the residual with the problem's own constant,
    and 100× that bound on the residual is asked of u (measured: well inside)."""
    qp = example_problem(name)
    tol = 1e-6
    ref = solve(qp, tol=1e-10)
    sol = solve(qp, circuit=IDEAL_MDAC, tol=tol)
    assert sol.status == "solved" and sol.extra["programming"] == "scaled"
    assert sol.extra["max_abs_weight"] <= 1.0
    board = lower(qp, IDEAL_MDAC)
    eq = board.equilibration
    inv = np.linalg.norm(np.linalg.inv(np.eye(board.k) + board.lvi.M.T), 2)
    bound = float(np.max(eq.T * np.maximum(1.0, 1.0 / (eq.c * eq.T ** 2)))) * inv * tol
    assert sol.residual <= bound, (sol.residual, bound)
    assert np.max(np.abs(sol.u - ref.u)) <= 100 * bound


def test_raw_and_scaled_agree_on_an_unbounded_range():
    """With multipliers of unbounded range the lane-change QP can be programmed raw too:
    both circuits' outputs agree with the ideal solution within their settling tolerance."""
    qp = example_problem("paper-lane-change")
    ref = solve(qp, tol=1e-10)
    wide = get_spec("ideal").with_(mul_range=math.inf)
    raw = solve(qp, circuit=wide, tol=1e-8, programming="raw")
    scaled = solve(qp, circuit=IDEAL_MDAC, tol=1e-8)
    assert raw.extra["max_abs_weight"] > 3.4 and scaled.extra["max_abs_weight"] <= 1.0
    for sol in (raw, scaled):
        assert sol.status == "solved"
        assert np.max(np.abs(sol.u - ref.u)) < 1e-6  # 100 × tol: the bound argued above


def test_solve_scales_d0_and_tol_in_problem_units():
    """A warm start d0 is given in the problem's units: starting at the solution, the scaled
    board is quiescent at once."""
    qp = example_problem("paper-lane-change")
    ref = solve(qp, tol=1e-10)
    sol = solve(qp, circuit=IDEAL_MDAC, tol=1e-6, d0=ref.d)
    assert sol.status == "solved" and sol.settle_time_lambda < 1.0
    np.testing.assert_allclose(sol.d, ref.d, atol=1e-6)

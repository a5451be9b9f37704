"""The two MPC predictions: ``condensed`` (the default, exact for the linear error model)
and ``paper`` (the paper's G as printed under its eq. (20): plain ``g = τ B_c`` blocks).

Closed forms: the paper's G is ``tril(1_{N×N_u}) ⊗ B`` with zero lateral-error rows; the
condensed G's block ``(j, i)`` is ``Σ_{l=0}^{j−i} A^l B``. In closed loop on the paper's
circle from a pure lateral offset the paper's G leaves the lateral error where it started,
the condensed one reduces it.
"""

import math

import numpy as np
import pytest

from helpers import require
from pdnn_circuit import MPCConfig, build_qp
from pdnn_circuit.loop.cosim import run_closed_loop
from pdnn_circuit.loop.mpc import PAPER_CIRCLE, PREDICTIONS, error_model, prediction, structural_pattern
from pdnn_circuit.loop.trajectory import Circle

HORIZONS = [(1, 1), (3, 1), (3, 2), (3, 3), (5, 3), (10, 4)]


def _sample(seed):
    rng = np.random.default_rng(seed)
    return (rng.uniform(0.2, 1.0), rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5, 3), rng.uniform(-1, 1, 2))


@pytest.mark.parametrize("N,Nu", HORIZONS)
@pytest.mark.parametrize("seed", range(3))
def test_paper_G_is_plain_g_blocks_with_zero_lateral_rows(N, Nu, seed):
    v_r, w_r, x_e, u_prev = _sample([N, Nu, seed])
    tau = 0.1
    A, B = error_model(v_r, w_r, tau)
    pred = prediction(A, B, x_e, u_prev, N, Nu, "paper")
    assert pred.kind == "paper"
    g = tau * np.array([[1.0, 0.0], [0.0, 0.0], [0.0, 1.0]])  # the paper's g(x_e) (13)
    # block (j, i) = g for i <= j, 0 above the diagonal: exact (copies, no arithmetic)
    np.testing.assert_array_equal(pred.G, np.kron(np.tril(np.ones((N, Nu))), g))
    np.testing.assert_array_equal(pred.G[1::3], 0.0)  # y_e(k+1) ... y_e(k+N) rows
    # f and g̃ are the same in both options: only G differs
    cond = prediction(A, B, x_e, u_prev, N, Nu)
    np.testing.assert_array_equal(pred.f, cond.f)
    np.testing.assert_array_equal(pred.g, cond.g)


@pytest.mark.parametrize("N,Nu", HORIZONS)
def test_condensed_G_is_the_stacked_products_of_A_powers_and_B(N, Nu):
    v_r, w_r, x_e, u_prev = _sample([N, Nu, 9])
    A, B = error_model(v_r, w_r, 0.1)
    G = prediction(A, B, x_e, u_prev, N, Nu).G
    ref = np.zeros_like(G)
    for j in range(N):
        for i in range(min(j + 1, Nu)):
            ref[3 * j:3 * j + 3, 2 * i:2 * i + 2] = sum(np.linalg.matrix_power(A, l) @ B for l in range(j - i + 1))
    # the same sum accumulated in another order: rounding only (entries ≤ N τ ≈ 1)
    np.testing.assert_allclose(G, ref, rtol=0, atol=1e-15 * N)


def test_condensed_lateral_row_is_tau_squared_coupling():
    """y_e(k+2) responds to Δu(k) by τ²(−ω_r, v_r) (A B's lateral row); the paper's G has 0 there."""
    tau, v_r, w_r = 0.1, 0.5, 0.25
    A, B = error_model(v_r, w_r, tau)
    cond = prediction(A, B, np.zeros(3), np.zeros(2), 3, 2)
    paper = prediction(A, B, np.zeros(3), np.zeros(2), 3, 2, "paper")
    np.testing.assert_allclose(cond.G[4, 0:2], [-tau ** 2 * w_r, tau ** 2 * v_r], rtol=1e-14, atol=0)
    np.testing.assert_array_equal(cond.G[1, :], 0.0)  # one step: y_e is not actuated directly
    np.testing.assert_array_equal(paper.G[4, :], 0.0)


def test_default_is_condensed_and_unchanged():
    assert PAPER_CIRCLE.prediction == "condensed" and MPCConfig().prediction == "condensed"
    assert PREDICTIONS == ("condensed", "paper")
    args = ([0.05, -0.3, 0.1], [0.02, -0.01], 0.5, 0.25)
    a = build_qp(*args, PAPER_CIRCLE).qp
    b = build_qp(*args, MPCConfig(prediction="condensed")).qp
    for name in ("W", "c", "E", "b", "lb", "ub"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)
    assert MPCConfig().to_dict()["prediction"] == "condensed"


def test_paper_qp_uses_the_paper_G_in_cost_and_constraints():
    cfg = MPCConfig(prediction="paper")
    prob = build_qp([0.05, -0.3, 0.1], [0.02, -0.01], 0.5, 0.25, cfg)
    G = prob.prediction.G
    np.testing.assert_array_equal(G, np.kron(np.tril(np.ones((3, 2))), 0.1 * np.array([[1, 0], [0, 0], [0, 1.0]])))
    np.testing.assert_allclose(prob.qp.W, 2 * (G.T @ G + 0.1 * np.eye(4)), rtol=1e-15)
    # E = [−T; T; −G; G]: the lateral state-bound rows are zero rows
    np.testing.assert_array_equal(prob.qp.E[8:][1::3], 0.0)
    # the sparse board's pattern follows the prediction: the paper's M is sparser
    assert structural_pattern(cfg).sum() < structural_pattern(PAPER_CIRCLE).sum()


@pytest.mark.parametrize("bad", ["Paper", "exact", "", 1, None])
def test_prediction_is_validated(bad):
    with pytest.raises(ValueError, match="^prediction: "):
        MPCConfig(prediction=bad)
    A, B = error_model(0.5, 0.25, 0.1)
    with pytest.raises(ValueError, match="^prediction: "):
        prediction(A, B, np.zeros(3), np.zeros(2), 3, 2, bad)


# ------------------------------------------------------------------------ closed loop
Y0 = 0.3
POSE0 = (2.0 + Y0, 0.0, math.pi / 2)  # on the circle's normal at t = 0: x_e = θ_e = 0, y_e = 0.3 m


def _lateral(kind, duration=20.0):
    require("osqp")
    res = run_closed_loop(Circle(), duration=duration, config=MPCConfig(prediction=kind), pose0=POSE0,
                          solver="osqp")
    assert res.failed_steps == 0 and res.infeasible_steps == 0
    return res.log


def test_closed_loop_paper_prediction_keeps_the_lateral_offset():
    """Measured (osqp, 200 samples of 0.1 s): y_e stays in [0.29939, 0.3] m and ends at 0.29947 m
    (the same at 40 s and 80 s); the MPC never turns the robot (max |θ_e| 2e-15 rad) and only
    regulates x_e (max 0.0061 m, final 1e-16 m)."""
    L = _lateral("paper")
    assert L["y_e"][0] == pytest.approx(Y0, abs=1e-12)
    assert np.min(L["y_e"]) >= 0.99 * Y0
    assert abs(L["y_e"][-1] - L["y_e"][100]) < 1e-4  # stationary: no lateral correction at all
    assert np.max(np.abs(L["theta_e"])) < 1e-9
    assert abs(L["x_e"][-1]) < 1e-9


def test_closed_loop_condensed_prediction_reduces_the_lateral_offset():
    """Measured (osqp): y_e falls from 0.3 m to 0.184 m in 20 s (0.113 m at 40 s, 0.042 m at 80 s),
    monotonically after the first second."""
    L = _lateral("condensed")
    assert L["y_e"][-1] < 0.7 * Y0
    assert np.all(np.diff(L["y_e"][10:]) < 0)

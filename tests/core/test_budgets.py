"""Budgets scaled to the problem (:mod:`pdnn_circuit.core.budgets`)."""

from __future__ import annotations

import numpy as np
import pytest

from pdnn_circuit import QP
from pdnn_circuit.core import budgets
from pdnn_circuit.core.pwl import integrate_pwl


def test_slow_rate_of_an_unconstrained_qp_is_its_flattest_mode():
    lvi = QP(np.diag([1.0, 1e-3]), [1.0, 1.0]).to_lvi()
    rate, basis = budgets.slow_rate(lvi)
    assert rate == pytest.approx(1e-3 * (1 + 1e-3))
    assert basis.startswith("smallest")  # W = M here: both terms agree


def test_horizon_floor_scaled_and_cap():
    easy = QP(np.eye(2), [1.0, 1.0]).to_lvi()
    h = budgets.horizon(easy, 1e-9)
    assert h["t_max_lambda"] == budgets.HORIZON_FLOOR_LAMBDA and h["basis"].startswith("the floor")
    slow = QP(np.diag([1.0, 1e-5]), [1.0, 1.0]).to_lvi()
    h = budgets.horizon(slow, 1e-9)
    assert h["t_max_lambda"] == pytest.approx(budgets.HORIZON_SAFETY * h["expected_lambda"])
    assert 1e5 < h["t_max_lambda"] < 1e7
    # and the run settles within it, where the old fixed 1e5 λ ends first
    run = integrate_pwl(slow, np.zeros(2), t_end=h["t_max_lambda"], settle_tol=1e-9)
    assert run.status == "settled" and run.t > 1e5
    flat = QP(np.diag([1.0, 1e-8]), [1.0, 1.0]).to_lvi()
    h = budgets.horizon(flat, 1e-9, t_limit=3e6)
    assert h["t_max_lambda"] == 3e6 and "MAX_T_LAMBDA" in h["basis"]


def test_horizon_without_an_estimate_is_the_floor():
    h = budgets.horizon(QP(np.zeros((1, 1)), [0.0], lb=[-1.0], ub=[1.0]).to_lvi(), 1e-6)
    assert h["t_max_lambda"] == budgets.HORIZON_FLOOR_LAMBDA and h["rate"] is None


def test_step_budget():
    lvi = QP(np.eye(2), [1.0, 1.0]).to_lvi()
    assert budgets.step_budget("pwl", lvi, 1e5, 10.0)[0] == budgets.PWL_MAX_STEPS
    n, basis = budgets.step_budget("dopri5", lvi, 1e5, 100.0)
    assert n == int(2 * 1e5 * 100 / budgets.DOPRI5_STABILITY) and "stability" in basis
    assert budgets.step_budget("dopri5", lvi, 1.0, 1.0)[0] == budgets.DOPRI5_MIN_STEPS


def test_region_outlook_predicts_the_remaining_time():
    lvi = QP(np.diag([1.0, 1e-3]), [1.0, 1.0]).to_lvi()
    run = integrate_pwl(lvi, np.zeros(2), t_end=1e3, settle_tol=1e-9)
    look = budgets.region_outlook(lvi, run.y[0], float(run.quiet[0]), 1e-9)
    assert look["rate"] == pytest.approx(1e-3 * (1 + 1e-3), rel=1e-6)
    run2 = integrate_pwl(lvi, run.y[0], t_end=1e7, settle_tol=1e-9)
    assert run2.status == "settled"
    assert run2.t == pytest.approx(look["more_lambda"], rel=0.05)


def test_relative_residual():
    qp = QP([[2.0]], [-2.0], E=[[1.0]], b=[0.5])
    lvi = qp.to_lvi()
    d = np.array([0.5, 1.0])  # u = 0.5 on the constraint, y = 1: the solution
    assert budgets.relative_residual(lvi, d, 1, 1) == pytest.approx(0.0, abs=1e-15)
    d_bad = np.array([0.5, 1.0 + 1e-6])
    r = budgets.relative_residual(lvi, d_bad, 1, 1)
    assert 0 < r <= lvi.residual(d_bad) / lvi.settle_scale
    # the same answer in other units of the objective: the relative residual does not move
    big = QP([[2e6]], [-2e6], E=[[1.0]], b=[0.5])
    assert budgets.relative_residual(big.to_lvi(), np.array([0.5, 1e6 * (1 + 1e-6)]), 1, 1) == pytest.approx(
        r, rel=1e-6)
    assert np.isnan(budgets.relative_residual(lvi, np.array([np.nan, 0.0]), 1, 1))

"""``solve``'s verdicts: ``solved`` is checked against the problem as posed, never assumed.

A deliberately wrong integrator (it reports "settled" after a few steps, far from the
solution) must end ``not_settled`` with reason ``check`` — on the plain path and on the
preconditioned one, whose read-out quiescence alone does not certify the answer.
"""

from __future__ import annotations

import numpy as np
import pytest

import pdnn_circuit.core.pwl as pwl
from pdnn_circuit import QP, solve


def _liar(monkeypatch, steps=3):
    real = pwl.integrate_pwl

    def lying(lvi, d0, **kw):
        run = real(lvi, d0, **dict(kw, max_steps=steps))
        run.status, run.message = "settled", "quiescent (claimed)"
        run.settle_time = np.array([run.t])
        return run

    monkeypatch.setattr(pwl, "integrate_pwl", lying)


def _stiff_qp():
    # badly scaled: stiffness far above AUTO_STIFFNESS, so "auto" preconditions it
    return QP([[1e4, 0.0], [0.0, 1e-2]], [-1e3, 1.0], E=[[1e3, 1.0]], b=[10.0])


def test_plain_false_settle_is_refused(monkeypatch):
    qp = QP([[2.0, 0.5], [0.5, 1.0]], [-1.0, -1.0], E=[[1.0, 1.0]], b=[0.5])
    _liar(monkeypatch)
    sol = solve(qp, tol=1e-9, method="pwl")
    assert sol.status == "not_settled"
    assert sol.extra["stop"]["reason"] == "check"
    assert "exceeds tol" in sol.message and np.isnan(sol.settle_time)


def test_preconditioned_false_settle_is_refused(monkeypatch):
    qp = _stiff_qp()
    _liar(monkeypatch)
    sol = solve(qp, tol=1e-9, precondition="auto", method="pwl")
    assert sol.extra["choices"]["precondition"]["applied"] is True
    assert sol.status == "not_settled"
    assert sol.extra["stop"]["reason"] == "check"
    assert sol.extra["residual_rel"] > 1e-9
    assert "problem as posed" in sol.message


def test_preconditioned_answer_is_certified_on_the_problem_as_posed():
    qp = _stiff_qp()
    sol = solve(qp, tol=1e-9, precondition="auto")
    assert sol.status == "solved", sol.message
    assert sol.extra["residual_rel"] <= 1e-9
    ref = solve(qp, tol=1e-9, precondition=False)  # as posed it settles too, more slowly
    assert ref.status == "solved"
    assert sol.objective == pytest.approx(ref.objective, rel=1e-8)


def test_auto_keeps_a_well_posed_problem_as_posed():
    qp = QP([[2.0, 0.5], [0.5, 1.0]], [-1.0, -1.0], E=[[30.0, 1.0]], b=[0.5])  # imbalance 30
    sol = solve(qp, tol=1e-9, precondition="auto")
    assert sol.status == "solved"
    assert sol.extra["choices"]["precondition"]["applied"] is False
    assert "stiffness" in sol.extra["choices"]["precondition"]["reason"]


def test_tiny_budget_is_not_settled_with_reason():
    qp = _stiff_qp()
    sol = solve(qp, tol=1e-9, precondition="auto", t_max=1e-6)  # 1 λ
    assert sol.status == "not_settled"
    assert sol.extra["stop"]["reason"] == "t_max"
    assert sol.extra["budgets"]["t_max_lambda"] == pytest.approx(1.0)
    assert sol.extra["budgets"]["t_max_basis"] == "as given"


def test_max_steps_must_be_a_positive_integer():
    qp = QP([[1.0]], [-1.0])
    for bad in (0, -3, 2.5, True):
        with pytest.raises(ValueError, match="max_steps"):
            solve(qp, max_steps=bad)

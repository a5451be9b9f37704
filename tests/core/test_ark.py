"""The IMEX integrator (ARK5(4)8L[2]SA) for boards with summer poles (Stage 6).

Checked independently of the circuit code: the tables' order conditions, convergence order
on a split problem with a closed-form solution (non-stiff and stiff), the exact stage solve
of the circuit model against its own right-hand side, and the typical board's transient
against a fine-step DOPRI5 reference.
"""

from __future__ import annotations

import numpy as np
import pytest

from pdnn_circuit.core import ode
from pdnn_circuit.circuit.emulator import prepare, program, run_model
from pdnn_circuit.loop.examples import example_problem
from pdnn_circuit.core.ode import ARK_C, ARK_GAMMA, _ark_step, _log_fraction, integrate
from pdnn_circuit.core.ideal import local_error_tol


def _full(rows, diag=0.0):
    s = len(rows)
    A = np.zeros((s, s))
    for i, r in enumerate(rows):
        A[i, :len(r)] = r
        if i:
            A[i, i] = diag
    return A


AE = _full(ode.ARK_AE)
AI = _full(ode.ARK_AI, ARK_GAMMA)
B = ode.ARK_B
BHAT = ode.ARK_B - ode.ARK_E


@pytest.mark.parametrize("A", [AE, AI], ids=["explicit", "implicit"])
def test_tables_order_conditions(A):
    c = ARK_C
    np.testing.assert_allclose(A.sum(axis=1), c, atol=1e-14)
    # the classical conditions up to order 4 for b (5th-order pair: the rest is the
    # coupling, checked by the convergence test below), up to order 3 for the embedding
    for w, order in ((B, 4), (BHAT, 3)):
        conds = [(w.sum(), 1.0), (w @ c, 1 / 2)]
        if order >= 3:
            conds += [(w @ c**2, 1 / 3), (w @ A @ c, 1 / 6)]
        if order >= 4:
            conds += [(w @ c**3, 1 / 4), (w @ (c * (A @ c)), 1 / 8), (w @ A @ c**2, 1 / 12),
                      (w @ A @ A @ c, 1 / 24)]
        for got, want in conds:
            assert got == pytest.approx(want, abs=1e-12)
    # the implicit table is stiffly accurate: b is its last row
    np.testing.assert_allclose(AI[-1], B, atol=1e-15)


class _LagProblem(ode.SplitODE):
    """``y' = −y`` (explicit) driving a lag ``ε x' = y − x`` (implicit)."""

    def __init__(self, eps):
        self.eps = eps

    def rhs(self, s):
        return np.stack([-s[:, 0], (s[:, 0] - s[:, 1]) / self.eps], axis=1)

    def split(self, s):
        f = self.rhs(s)
        fe, fi = f.copy(), f.copy()
        fe[:, 1] = 0.0
        fi[:, 0] = 0.0
        return fe, fi

    def solve_stage(self, Z, ha):
        Y = Z.copy()
        c = ha / self.eps
        Y[:, 1] = Z[:, 0] + (Z[:, 1] - Z[:, 0]) / (1 + c)
        fi = np.zeros_like(Z)
        fi[:, 1] = (Y[:, 1] - Z[:, 1]) / ha
        fe = np.zeros_like(Z)
        fe[:, 0] = -Y[:, 0]
        return Y, fe, fi

    def exact(self, t, x0):
        a = 1.0 / (1.0 - self.eps)
        return np.exp(-t), a * np.exp(-t) + (x0 - a) * np.exp(-t / self.eps)


def _fixed_steps(prob, h, T, x0):
    s = np.array([[1.0, x0]])
    for _ in range(int(round(T / h))):
        s, _, _, _ = _ark_step(prob, s, prob.split(s), h)
    return s[0]


def test_fifth_order_on_a_non_stiff_split_problem():
    prob = _LagProblem(0.5)
    errs = []
    for h in (0.2, 0.1, 0.05):
        y, x = _fixed_steps(prob, h, 1.0, 0.3)
        ye, xe = prob.exact(1.0, 0.3)
        errs.append(max(abs(y - ye), abs(x - xe)))
    orders = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert np.all(orders > 4.6), orders


def test_stiff_lag_takes_few_steps_and_stays_accurate():
    eps = 1e-5  # an explicit method needs ~ 1/(3 eps) steps per unit time
    prob = _LagProblem(eps)
    # y to 1e-9 relative, the stiff lag x to 1e-7 absolute per step (its error is
    # second order in h: the ESDIRK's stage order, as expected in the stiff limit)
    kw = dict(t_end=0.5, settle_tol=0.0, rtol=np.array([1e-9, 0.0]), atol=np.array([1e-12, 1e-7]),
              stop_on_settle=False)
    run = integrate(prob.rhs, np.array([[1.0, 0.0]]), split=prob, record=True, **kw)
    assert run.status == "t_end"
    assert run.steps < 1000
    t = np.asarray(run.ts)
    ys = np.asarray(run.ys)[:, 0, :]
    ye, xe = prob.exact(t, 0.0)
    assert np.max(np.abs(ys[:, 0] - ye)) < 1e-10
    # past the initial layer (which the L-stable stages damp rather than resolve)
    assert np.max(np.abs(ys[t > 50 * eps, 1] - xe[t > 50 * eps])) < 1e-5
    assert np.max(np.abs(ys[t > 0.05, 1] - xe[t > 0.05])) < 1e-7
    dp = integrate(prob.rhs, np.array([[1.0, 0.0]]), max_steps=100_000, **kw)
    assert dp.steps > 20 * run.steps  # what the explicit pair pays on the same problem


def test_log_fraction_is_exact_for_an_exponential():
    q = lambda t: 3.0 * np.exp(-2.0 * t)  # noqa: E731
    tol = 0.01
    t_cross = np.log(3.0 / tol) / 2.0
    ta, tb = 2.5, 3.1
    frac = _log_fraction(q(ta), q(tb), tol)
    assert ta + frac * (tb - ta) == pytest.approx(t_cross, rel=1e-12)
    assert _log_fraction(np.array(1.0), np.array(2.0), 0.5) == 1.0  # not a decrease: end of step


# ------------------------------------------------------------------ the circuit model
@pytest.fixture(scope="module")
def typical_model():
    qp = example_problem("paper-circle")
    board = prepare(qp, "typical", seed=0)
    net, real, kappa = board.netlist, board.real, board.kappa
    return program(real, net.lvi, kappa)


def test_stage_solve_satisfies_the_stage_equation(typical_model):
    m = typical_model
    rng = np.random.default_rng(1)
    y = m.initial_state() + rng.normal(scale=0.05, size=(1, m.n_states))
    fe, fi = m.split(y)
    np.testing.assert_array_equal(fe + fi, m.rhs(y))
    for ha in (1e-4, 1e-2, 1.0):
        Z = y + rng.normal(scale=0.01, size=y.shape)
        Y, fe, fi = m.solve_stage(Z, ha)
        f = m.rhs(Y)
        k = m.k
        np.testing.assert_array_equal(Y[:, :k], Z[:, :k])  # integrators explicit
        np.testing.assert_allclose(fe[:, :k], f[:, :k], rtol=1e-15, atol=0)
        # f_I(Y) from the model's own lags, and Y = Z + ha f_I(Y)
        np.testing.assert_allclose(fi[:, k:], f[:, k:], rtol=1e-7, atol=1e-9 * np.max(np.abs(f[:, k:])))
        np.testing.assert_allclose(Y, Z + ha * fi, rtol=0, atol=1e-12)


def test_typical_transient_matches_fine_dopri5(typical_model):
    """IMEX vs a DOPRI5 run with steps ≤ 0.005 λ (each resolves the fastest pole
    τ ≈ 0.005 λ) interpolated at the IMEX step points by cubic Hermite interpolation (its
    derivatives are the model's rates there; with linear interpolation the reference
    needs 2.5× the steps to be as fine: ≤ 0.002 λ gave 9e-7 V, 0.005 λ 8e-6 V): integrator
    outputs within 1e-5 V (10⁻⁵ of the signal range; the step tolerance is ~1e-9
    relative), summer outputs within 1e-4 V after the first 0.2 λ, settle times within 1 %."""
    from scipy.interpolate import CubicHermiteSpline

    m = typical_model
    k, kap = m.k, m.kappa
    etol = local_error_tol(1e-6, m.lvi)
    ref = integrate(m.rhs, m.initial_state(), t_end=100.0, settle_tol=1e-6 * kap, rtol=etol, atol=etol * kap,
                    quiet=m.quiescence, record=True, post_step=m.clamp, h_max=0.005, max_steps=200_000)
    assert ref.status == "settled"
    run = run_model(m, tol=1e-6, t_max=1e-4, record=True, max_wall=np.inf)  # "auto": the IMEX pair on this board
    assert run.status == "settled"
    assert run.steps < ref.steps / 10
    t = run.t / m.real.spec.lam
    rt, ry = np.asarray(ref.ts), np.asarray(ref.ys)[:, 0, :]
    sel = t <= rt[-1]
    yi = CubicHermiteSpline(rt, ry, m.rhs(ry), axis=0)(t[sel])  # rhs of all step points at once
    Y = run.ys[sel, 0, :]
    assert np.max(np.abs(yi[:, :k] - Y[:, :k])) < 1e-5
    assert np.max(np.abs(yi[t[sel] > 0.2, k:] - Y[t[sel] > 0.2, k:])) < 1e-4
    assert run.settle_time[0] / m.real.spec.lam == pytest.approx(ref.settle_time[0], rel=0.01)
    np.testing.assert_allclose(run.d[0], ref.y[0, :k] / kap, atol=2e-6)


def test_integrator_name_is_checked(typical_model):
    with pytest.raises(ValueError, match="integrator"):
        run_model(typical_model, tol=1e-6, t_max=1e-5, integrator="rk4")


def test_ark_on_a_board_without_poles_is_refused():
    qp = example_problem("paper-circle")
    board = prepare(qp, "ideal", seed=0)
    net, real, kappa = board.netlist, board.real, board.kappa
    with pytest.raises(ValueError, match="needs lags"):
        run_model(program(real, net.lvi, kappa), tol=1e-6, t_max=1e-5, integrator="ark")

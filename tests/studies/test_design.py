"""λ designed for stability (pdnn_circuit.studies.design) against a hand linearisation."""

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from pdnn_circuit.circuit.emulator import pole_stability, prepare, program
from pdnn_circuit.circuit.spec import CircuitSpec
from pdnn_circuit.core.qp import QP
from pdnn_circuit.loop.backends.base import Programmed
from pdnn_circuit.studies.design import (DesignSample, check_problem, check_programmed, check_stability,
                                         design_lambda, lag_free, linearise)

# One variable, min ½·w·u² + c·u on a box far from the solution u* = −c/w: the LVI is
# k = 1, M = [w], p = [c], and the limiter stays linear. Only the summers have poles.
W, C, GBW = 3.0, -1.5, 1e6
QP1 = QP([[W]], [C], lb=[-10.0], ub=[10.0])
SPEC = CircuitSpec(name="poles", gbw=GBW)


def hand_matrix(lam, noise_gain):
    """λ ẋ = A x for x = [d, Md, s, e, MTe, r] (V, κ = 1), written from the circuit of
    Fig. 1: Md = w d, s = d − Md − p, g = s (inside the box), e = g − d, MTe = w e,
    r = e + MTe, ḋ = r; each summer a first-order lag τ = noise gain/(2π GBW)/λ."""
    t = np.asarray(noise_gain) / (2 * np.pi * GBW) / lam
    A = np.zeros((6, 6))
    A[0, 5] = 1.0
    A[1, [0, 1]] = [W / t[0], -1 / t[0]]
    A[2, [0, 1, 2]] = [1 / t[1], -1 / t[1], -1 / t[1]]
    A[3, [0, 2, 3]] = [-1 / t[2], 1 / t[2], -1 / t[2]]
    A[4, [3, 4]] = [W / t[3], -1 / t[3]]
    A[5, [3, 4, 5]] = [1 / t[4], 1 / t[4], -1 / t[4]]
    return A


@pytest.fixture(scope="module")
def board():
    return prepare(QP1, SPEC, seed=0)


@pytest.fixture(scope="module")
def closed_form(board):
    """λ* where the hand matrix's largest real part crosses 0 (it is unstable at 1 µs,
    stable at 10 µs), and the noise gains (1 + inputs: 2, 4, 3, 2, 3)."""
    ng = board.real.noise_gain[:, 0]
    assert list(ng) == [2, 4, 3, 2, 3]

    def rate(lam):
        return np.linalg.eigvals(hand_matrix(lam, ng)).real.max()

    assert rate(1e-6) > 0 > rate(1e-5)
    return brentq(rate, 1e-6, 1e-5, xtol=1e-14, rtol=1e-12), ng


def sample(board):
    return DesignSample(index=0, t=0.0, lvi=board.lvi, kappa=board.kappa, d_eq=np.array([-C / W]))


@pytest.mark.parametrize("lam", [3e-7, 1e-6, 4e-6, 1e-5])
def test_linearise_is_the_hand_matrix(board, closed_form, lam):
    ng = closed_form[1]
    lin = linearise(program(prepare(QP1, SPEC.with_(lam=lam), seed=0)), [-C / W])
    ev = np.linalg.eigvals(hand_matrix(lam, ng))
    top = ev[np.argmax(ev.real)]
    assert lin.rate == pytest.approx(top.real, abs=1e-6)
    assert lin.freq == pytest.approx(abs(top.imag) / (2 * np.pi * lam), rel=1e-6, abs=1e-3)
    assert lin.n_states == 6


def test_linearise_agrees_with_pole_stability(board):
    model = program(prepare(QP1, SPEC.with_(lam=2e-6), seed=0))
    ps = pole_stability(model)
    lin = linearise(model, ps.d_eq)
    assert lin.rate == pytest.approx(ps.rate, abs=1e-6)


@pytest.mark.parametrize("margin", [0.0, 0.5, 1.0])
def test_designed_lambda_is_the_closed_form(board, closed_form, margin):
    lam_star = closed_form[0]
    rtol = 1e-3
    res = design_lambda([sample(board)], board.netlist, SPEC, margin=margin, rtol=rtol)
    assert res.ok, res.reason
    assert res.limited_by == "stability"
    # lambda_c is the stable end of the last bracket: within [λ*, λ*·(1 + rtol)]
    assert lam_star <= res.lambda_c <= lam_star * (1 + rtol)
    assert res.lambda_s == pytest.approx((1 + margin) * res.lambda_c, rel=1e-12)
    assert res.least_stable["sample"] == 0 and res.least_stable["stable"]
    assert res.cross_check["ran"] and res.cross_check["agrees"]
    assert res.critical["sample"] == 0 and -1e-2 < res.critical["rate_per_lambda"] < 0  # just stable at lambda_c


def test_margin_means_slower_parts(board, closed_form):
    """At lambda_s the board stays stable with every pole (1 + M)× slower (GBW/(1 + M)),
    and not with poles slower still by more than the search's tolerance."""
    margin, rtol = 1.0, 1e-3
    res = design_lambda([sample(board)], board.netlist, SPEC, margin=margin, rtol=rtol)
    for factor, stable in ((1 + margin), True), ((1 + margin) * (1 + 3 * rtol), False):
        slow = SPEC.with_(gbw=GBW / factor, lam=res.lambda_s)
        chk = check_stability(prepare(QP1, slow, seed=0))
        assert chk.checked and chk.stable is stable, (factor, chk.lin)


def test_lambda_min_bounds_the_search(board, closed_form):
    lam_star = closed_form[0]
    res = design_lambda([sample(board)], board.netlist, SPEC, lambda_range=(2 * lam_star, 1e-3))
    assert res.ok and res.limited_by == "range" and res.lambda_c == pytest.approx(2 * lam_star, rel=1e-12)


@pytest.mark.parametrize("hi, why", [(0.5, "no λ up to lambda_max"), (1.5, "exceeds")])
def test_no_lambda_in_range(board, closed_form, hi, why):
    lam_star = closed_form[0]
    res = design_lambda([sample(board)], board.netlist, SPEC, lambda_range=(1e-8, hi * lam_star))
    assert not res.ok and why in res.reason
    assert res.lambda_s is None


def test_check_lambdas(board, closed_form):
    lam_star = closed_form[0]
    res = design_lambda([sample(board)], board.netlist, SPEC, check_lambdas=[1e-6, 1.5 * lam_star, 3 * lam_star])
    got = [(c["stable"], c["with_margin"]) for c in res.checks]
    assert got == [(False, False), (True, False), (True, True)]


def test_no_parasitic_poles_any_lambda(board):
    spec = CircuitSpec(name="offsets", sum_offset=1e-3, mul_gain_tol=0.01)
    ideal = prepare(QP1, spec, seed=0)
    res = design_lambda([sample(ideal)], ideal.netlist, spec, check_lambdas=[1e-6])
    assert res.ok and res.limited_by == "no_lags" and res.checks[0]["stable"]
    assert res.limit_rate["rate_per_lambda"] == pytest.approx(-W * (1 + W), rel=0.05)  # ideal: −w(1 + w)


def test_invalid_arguments(board):
    s = [sample(board)]
    with pytest.raises(ValueError, match="margin"):
        design_lambda(s, board.netlist, SPEC, margin=-1)
    with pytest.raises(ValueError, match="lambda_range"):
        design_lambda(s, board.netlist, SPEC, lambda_range=(1e-5, 1e-6))
    with pytest.raises(ValueError, match="rtol"):
        design_lambda(s, board.netlist, SPEC, rtol=0)
    with pytest.raises(ValueError, match="samples"):
        design_lambda([], board.netlist, SPEC)
    with pytest.raises(ValueError, match="check_lambdas"):
        design_lambda(s, board.netlist, SPEC, check_lambdas=[-1.0])


def test_lag_free_keeps_the_tolerances():
    from pdnn_circuit.circuit.spec import PRESETS

    spec = PRESETS["analog-multiplier"]
    free = lag_free(spec)
    assert not free.has_lags
    assert (free.mul_gain_tol, free.sum_offset, free.rail, free.lim_knee) == (
        spec.mul_gain_tol, spec.sum_offset, spec.rail, spec.lim_knee)


# ------------------------------------------------------------------ the warnings
def test_check_problem_verdicts(closed_form):
    lam_star = closed_form[0]
    bad = check_problem(QP1, SPEC, lam=0.5 * lam_star)
    assert bad.checked and bad.stable is False
    assert "unstable" in bad.warning("this QP") and "pdnn-circuit design" in bad.warning("this QP")
    good = check_problem(QP1, SPEC, lam=2 * lam_star)
    assert good.checked and good.stable and good.warning() is None
    ideal = check_problem(QP1, "ideal")
    assert ideal.stable and ideal.warning() is None


def test_check_programmed(board, closed_form):
    lam_star = closed_form[0]
    b = prepare(QP1, SPEC.with_(lam=0.5 * lam_star), seed=0)
    prog = Programmed(b.real, b.lvi, b.kappa, np.zeros(1), 1e-6)
    assert check_programmed(prog).stable is False
    none = check_programmed(None)
    assert not none.checked and "could not check" in none.warning()


def test_unsettled_equilibrium_is_not_a_verdict():
    """A board whose pole-free version does not settle (here: no time for it) is reported
    as not checked, never as stable or unstable."""
    b = prepare(QP1, SPEC, seed=0)
    chk = check_stability(b, max_wall=0.0)
    assert not chk.checked and chk.stable is None
    assert "could not check" in chk.warning()
    assert math.isfinite(chk.lam)


def test_a_sample_failing_at_any_lambda_is_not_a_design(board, monkeypatch):
    """A sample the pole-free board does not solve: λ is still designed over the others,
    but the result is not ok (exit 3) and names the sample."""
    import pdnn_circuit.studies.design as design
    from pdnn_circuit.loop.scenario import default_scenario_path, load_scenario

    bad = {"sample": 7, "t_s": 0.7, "status": "saturated", "why": "comes to rest with nets at the rails"}
    monkeypatch.setattr(design, "collect_samples",
                        lambda sc, spec, **k: ([sample(board)], board.netlist, None, [bad]))
    sc = load_scenario(default_scenario_path("paper_circle"))
    res = design.design_scenario(sc, SPEC, verify=False)
    assert not res.ok and res.lambda_s is not None and res.unsolved == [bad]
    assert "sample 7" in res.reason and "at any λ" in res.reason

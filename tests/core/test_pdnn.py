"""The ideal LVI-PDNN (eq. (32)): its equilibrium is the QP's solution, it converges
exponentially (Theorem 1) at a rate ∝ 1/λ, and it handles the edge cases.

Choice of the settling tolerance. ``solve`` stops when ``‖λ ḋ‖₂ = ‖(I + Mᵀ)e(d)‖₂ ≤ tol``,
which implies ``‖e(d)‖₂ ≤ tol`` (``xᵀ(I + Mᵀ)x ≥ ‖x‖²``), and Theorem 1 gives
``ρ‖d − d*‖² ≤ ‖e(d)‖²``, so ``‖u − u*‖∞ ≤ tol/√ρ``. With ``TOL = 1e-8`` the 1e-6
acceptance bound holds whenever ``ρ ≥ 1e-4``; the generated problems keep the active
constraints well conditioned (unit rows, LICQ, eigenvalues of W in [0.2, 2]) and the
observed error is ≲ 10·tol, so the margin is ≳ 10×. (A tighter tol would only cost time:
the number of integrator steps grows like log(1/tol).)
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from helpers import random_qp, record_error, require, scaled_error
from hypothesis import Phase, given, settings
from hypothesis import strategies as st

from pdnn_circuit import QP, MPCConfig, build_qp, solve
from pdnn_circuit.core.baselines import solve_daqp, solve_osqp
from pdnn_circuit.loop.examples import example_problem

TOL = 1e-8
ACCEPT = 1e-6  # acceptance bound on the scaled error
BUDGET = 20_000
"""Integrator step budget of the accuracy tests. Generated problems need a median of
~300-800 steps and at most ~12 000 (a singular W); the budget bounds the run time of a
failure (the package default, 200 000 steps, takes ~40 s per failing problem)."""

N_SEEDED = 250   # numpy-seeded random QPs
N_HYPO = 50      # hypothesis-generated random QPs (together: 300)


def references(qp: QP):
    """OSQP (eps 1e-10, polished) and DAQP results that claim success and are feasible."""
    require("osqp")
    require("daqp")
    out = []
    for ref in (solve_osqp(qp), solve_daqp(qp)):
        # OSQP (eps 1e-10, polished) and DAQP (active set) are feasible to ~1e-10; a point
        # violating the constraints by more than 1e-8 is a failed reference
        if ref.solved and qp.violation(ref.u) <= 1e-8 * max(1.0, float(np.max(np.abs(ref.u)))):
            out.append(ref)
    assert out, "no digital reference solved the problem"
    return out


def check_random_qp(rq, label: str) -> None:
    """Compare the circuit's equilibrium with the references; record the scaled error."""
    qp = rq.qp
    sol = solve(qp, tol=TOL, max_steps=BUDGET)
    refs = references(qp)
    info = (f"{label}: n={qp.n} m={qp.m} singular={rq.singular} kkt={rq.kkt_optimum} "
            f"status={sol.status} steps={sol.steps} residual={sol.residual:.2e}")
    if not rq.singular:
        # W ≻ 0: the primal solution is unique, compare it directly
        errs = {r.solver: scaled_error(sol.u, r.u) for r in refs}
        if rq.kkt_optimum:  # x0 was made the optimum by construction: an exact reference
            errs["constructed"] = scaled_error(sol.u, rq.x0)
        err = min(errs[k] for k in errs if k != "constructed")
        record_error("random QPs, W ≻ 0: ‖u − u*‖∞ / max(1, ‖u*‖∞)", err)
        assert err <= ACCEPT, f"{info} errors={errs}"
        if "constructed" in errs:
            assert errs["constructed"] <= ACCEPT, f"{info} errors={errs}"
    else:
        # W singular: the primal optimum may be a whole face, so the circuit and the
        # references can legitimately return different points; what is unique is the
        # optimal value. Compare objective and feasibility instead.
        fstar = min(r.objective for r in refs)
        if rq.kkt_optimum:
            fstar = min(fstar, qp.objective(rq.x0))
        scale = max(1.0, abs(fstar))
        gap = abs(sol.objective - fstar) / scale
        viol = sol.violation / max(1.0, float(np.max(np.abs(sol.u))))
        record_error("random QPs, W singular: |f(u) − f*| / max(1, |f*|)", gap)
        assert gap <= ACCEPT and viol <= ACCEPT, f"{info} gap={gap:.2e} violation={viol:.2e}"
    # a 'solved' run must be quiescent, so its projection residual is below tol
    assert sol.status == "solved", f"{info} (message: {sol.message})"
    assert sol.residual <= TOL, info


@pytest.mark.parametrize("seed", range(N_SEEDED))
def test_random_qp_matches_osqp_daqp(seed):
    rng = np.random.default_rng([2016, seed])
    n, m = int(rng.integers(1, 21)), int(rng.integers(0, 61))
    singular = bool(rng.random() < 0.15)
    rq = random_qp(rng, n, m, singular=singular, kkt=bool(rng.random() < 0.75),
                   equal_bounds=bool(rng.random() < 0.1))
    check_random_qp(rq, f"seed {seed}")


@pytest.mark.slow
@settings(max_examples=N_HYPO,
          # no shrinking: each shrink step is a full circuit solve, and a failing example
          # is reported as found (the example is deterministic: derandomize=True)
          phases=[Phase.explicit, Phase.reuse, Phase.generate])
@given(n=st.integers(1, 20), m=st.integers(0, 60), singular=st.booleans(), kkt=st.booleans(),
       inf_bounds=st.booleans(), equal_bounds=st.booleans(),
       seed=st.integers(0, 2**32 - 1))
def test_random_qp_matches_osqp_daqp_hypothesis(n, m, singular, kkt, inf_bounds, equal_bounds, seed):
    rq = random_qp(np.random.default_rng(seed), n, m, singular=singular, kkt=kkt,
                   inf_bounds=inf_bounds, equal_bounds=equal_bounds)
    check_random_qp(rq, f"hypothesis seed {seed}")


# -------------------------------------------------------------------------- MPC QPs
MPC_CASES = ([((3, 2), s) for s in range(8)] + [((5, 3), s) for s in range(6)]
             + [pytest.param((10, 4), s, marks=pytest.mark.slow) for s in range(5)])


@pytest.mark.parametrize("horizons,seed", MPC_CASES)
def test_paper_mpc_qp_matches_references(horizons, seed):
    N, Nu = horizons
    rng = np.random.default_rng([32, N, Nu, seed])
    x_e = rng.uniform(-0.5, 0.5, 3)
    u_prev = rng.uniform(-1.0, 1.0, 2)
    v_r, omega_r = rng.uniform(0.2, 1.0), rng.uniform(-0.5, 0.5)
    prob = build_qp(x_e, u_prev, v_r, omega_r, MPCConfig(N=N, Nu=Nu))
    qp = prob.qp
    if qp.check_feasibility().status != "feasible":
        # a large |x_e| can make the state bounds unreachable; the paper's fallback
        prob = build_qp(x_e, u_prev, v_r, omega_r, MPCConfig(N=N, Nu=Nu), soften_state=True)
        qp = prob.qp
    sol = solve(qp, tol=TOL, max_steps=BUDGET)
    refs = references(qp)
    err = min(scaled_error(sol.u, r.u) for r in refs)
    record_error("paper MPC QPs: ‖Δu − Δu*‖∞ / max(1, ‖Δu*‖∞)", err)
    info = (f"N={N} Nu={Nu} x_e={np.round(x_e, 3)} u_prev={np.round(u_prev, 3)} v_r={v_r:.3f} "
            f"omega_r={omega_r:.3f}: status={sol.status} steps={sol.steps} "
            f"residual={sol.residual:.2e} err={err:.2e}")
    assert err <= ACCEPT, info
    assert sol.status == "solved", f"{info} ({sol.message})"


@pytest.mark.parametrize("name", ["paper-circle", "paper-lane-change"])
def test_paper_examples(name):
    qp = example_problem(name)
    assert qp.to_lvi().k == 30
    sol = solve(qp, tol=TOL)
    ref = references(qp)
    assert sol.status == "solved"
    assert min(scaled_error(sol.u, r.u) for r in ref) <= ACCEPT
    if name == "paper-circle":
        # the paper QP has active and inactive increment bounds at the solution
        at_bound = np.isclose(np.abs(ref[0].u), 0.1, atol=1e-7)  # reference exact to ~1e-10
        assert at_bound.any() and not at_bound.all()


# ---------------------------------------------------------- scaled large-‖M‖ problems
@pytest.mark.parametrize("scale", [1.0, 10.0, 30.0])
def test_settles_when_a_constraint_row_is_scaled(scale):
    """``min ½u² − 2u s.t. s·u ≤ s`` is the same problem for every s > 0 (u* = 1).

    Scaling the row scales ‖M‖ by s, so the integrator needs more (stability-limited)
    steps, but the circuit still converges and must report 'solved'. For s = 30 the
    state is within 1e-8 of u* after ~240 steps, far inside the budget."""
    qp = QP([[1.0]], [-2.0], E=[[scale]], b=[scale])
    sol = solve(qp, tol=1e-6, max_steps=BUDGET)
    info = (f"s={scale}: status={sol.status} steps={sol.steps} u={sol.u} "
            f"residual={sol.residual:.2e} ({sol.message})")
    assert abs(sol.u[0] - 1.0) <= 1e-5, info  # tol/√ρ with ρ ≈ 1/100 here
    assert sol.status == "solved", info


# ---------------------------------------------------------------- Theorem 1: rate ∝ 1/λ
def convergence_fit(qp, lam):
    """Least-squares line through log‖d(t) − d*‖ over the tail where the error lies
    between 1e-2·‖d(0) − d*‖ and 1e-8; returns (α, max |residual|, number of points)."""
    star = solve(qp, tol=1e-12, max_steps=100_000)
    assert star.status == "solved"
    # DOPRI5's step points sample the tail densely (pwl's checkpoints double in spacing)
    run = solve(qp, lam=lam, tol=1e-10, record=True, max_steps=BUDGET, method="dopri5")
    assert run.status == "solved"
    err = np.linalg.norm(run.trajectory - star.d, axis=1)
    start = int(np.argmax(err <= 1e-2 * err[0]))
    stop = int(np.argmax(err < 1e-8))
    assert stop > start + 10, "too few points in the tail"
    t, le = run.t[start:stop], np.log(err[start:stop])
    A = np.vstack([t, np.ones_like(t)]).T
    coef, *_ = np.linalg.lstsq(A, le, rcond=None)
    resid = le - A @ coef
    return -coef[0], float(np.max(np.abs(resid))), len(t), le


@pytest.mark.parametrize("name", ["paper-circle", "paper-lane-change"])
def test_exponential_convergence(name):
    qp = example_problem(name)
    alpha, resid, npts, le = convergence_fit(qp, 1e-6)
    assert alpha > 0
    # the tail spans about 12 e-folds; a straight line must explain it to within half an
    # e-fold (the error oscillates a little: (I + Mᵀ)M has complex eigenvalues)
    span = le.max() - le.min()
    assert span > 10
    assert resid < 0.5, f"alpha={alpha:.3g} max residual={resid:.3g} over {npts} points"


def test_convergence_rate_scales_as_one_over_lambda():
    qp = example_problem("paper-circle")
    a1, _, _, _ = convergence_fit(qp, 1e-6)
    a10, _, _, _ = convergence_fit(qp, 1e-5)
    assert a1 * 1e-6 == pytest.approx(0.26, rel=0.2)  # ≈ 0.26/λ measured; a regression guard
    assert a10 == pytest.approx(a1 / 10, rel=0.05)


@pytest.mark.slow  # two re-runs on the emulator with dense output, d* 10⁴ times tighter
def test_users_convergence_check_measures_the_same_rate():
    """pdnn_circuit.testing.assert_converges (the convergence figure's fit, on the emulator)
    reads the rate this file fits from the ideal dynamics, and holds it to rate_min."""
    from pdnn_circuit.testing import assert_converges

    qp = example_problem("paper-circle")
    res = assert_converges(qp, rate_min=0.2, within=60e-6)
    assert res.rate_per_lambda == pytest.approx(0.26, rel=0.2)
    with pytest.raises(AssertionError, match="below rate_min = 0.5/λ"):
        assert_converges(qp, rate_min=0.5)


def test_lambda_scales_circuit_time_only():
    qp = example_problem("paper-circle")
    s1, s2 = solve(qp, lam=1e-6, tol=TOL), solve(qp, lam=1e-4, tol=TOL)
    # the integration runs in s = t/λ, so both runs take the same steps: equal to rounding
    np.testing.assert_allclose(s2.u, s1.u, rtol=0, atol=1e-12)
    assert s2.settle_time == pytest.approx(100 * s1.settle_time, rel=1e-9)
    assert s1.settle_time_lambda == pytest.approx(s2.settle_time_lambda, rel=1e-9)
    assert s1.lam == 1e-6 and s2.lam == 1e-4


# ------------------------------------------------------------------------- edge cases
def test_no_inequalities_no_bounds_is_the_linear_solve():
    rng = np.random.default_rng(41)
    rq = random_qp(rng, 6, 0, inf_bounds=False)
    W = rq.qp.W
    qp = QP(W, rq.qp.c)
    sol = solve(qp, tol=1e-10)
    assert sol.status == "solved"
    ustar = np.linalg.solve(W, -qp.c)
    # ‖u − u*‖ ≤ ‖W⁻¹‖·‖Wu + c‖ ≤ 5·1e-10 (eigenvalues of W ≥ 0.2)
    np.testing.assert_allclose(sol.u, ustar, rtol=0, atol=1e-8)
    assert sol.y.shape == (0,) and sol.d.shape == (6,)


def test_infinite_bounds_mixed_with_rows():
    qp = QP(np.eye(2), [-2.0, -2.0], E=[[1.0, 1.0]], b=[1.0], lb=[-np.inf, 0.8], ub=[np.inf, np.inf])
    sol = solve(qp, tol=1e-10)
    assert sol.status == "solved"
    # u2 pinned at its lower bound 0.8, then u1 = 1 − 0.8 on the row
    np.testing.assert_allclose(sol.u, [0.2, 0.8], rtol=0, atol=1e-8)  # tol/√ρ, ρ = O(1)
    assert sol.y[0] == pytest.approx(1.8, abs=1e-8)  # multiplier: ∇f = −(2 − 0.2)


def test_equal_bounds_fix_components():
    qp = QP(np.eye(3), [1.0, -1.0, 0.5], E=[[1.0, 1.0, 1.0]], b=[0.5],
            lb=[0.3, -1.0, -0.25], ub=[0.3, 1.0, -0.25])
    sol = solve(qp, tol=1e-10)
    assert sol.status == "solved"
    # the integrator state approaches the fixed value exponentially (e_i = lb_i − d_i):
    # within the settling tolerance, not exactly
    assert sol.u[0] == pytest.approx(0.3, abs=1e-9) and sol.u[2] == pytest.approx(-0.25, abs=1e-9)
    # u2 = 1 unconstrained, but the row caps it at 0.5 − 0.3 + 0.25 = 0.45 (tol/√ρ, ρ = O(1))
    assert sol.u[1] == pytest.approx(0.45, abs=1e-8)


@pytest.mark.parametrize("seed", range(4))
def test_linear_program_in_a_box(seed):
    """W = 0 (an LP): M is skew-symmetric, the LVI is only monotone, still the circuit
    settles on the LP's vertex."""
    rng = np.random.default_rng([42, seed])
    n, m = 4, 3
    E = rng.standard_normal((m, n))
    E /= np.linalg.norm(E, axis=1, keepdims=True)
    x0 = rng.uniform(-0.5, 0.5, n)
    qp = QP(np.zeros((n, n)), rng.standard_normal(n), E, E @ x0 + rng.uniform(0.0, 0.5, m),
            lb=-np.ones(n), ub=np.ones(n))
    sol = solve(qp, tol=1e-9, max_steps=BUDGET)
    refs = references(qp)
    assert sol.status == "solved", sol.message
    fstar = min(r.objective for r in refs)
    # an LP's vertex may be non-unique (ties): compare value and feasibility, at ACCEPT
    assert abs(sol.objective - fstar) <= ACCEPT * max(1.0, abs(fstar))
    assert sol.violation <= ACCEPT


def test_infeasible_status():
    qp = QP([[1.0]], [0.0], E=[[1.0], [-1.0]], b=[0.0, -1.0])
    sol = solve(qp)
    assert sol.status == "infeasible" and not sol.solved
    assert np.all(np.isnan(sol.u))
    json.dumps(sol.to_dict(), allow_nan=False)


@pytest.mark.parametrize("kw", [dict(W=[[0.0]], c=[-1.0]),
                                dict(W=[[1.0, 0.0], [0.0, 0.0]], c=[0.0, 1.0], lb=[-1.0, -np.inf])])
def test_unbounded_status(kw):
    sol = solve(QP(**kw))
    assert sol.status == "unbounded"
    json.dumps(sol.to_dict(), allow_nan=False)


def test_no_check_on_an_infeasible_qp_does_not_claim_solved():
    qp = QP([[1.0]], [0.0], E=[[1.0], [-1.0]], b=[0.0, -1.0])
    sol = solve(qp, check=False, max_steps=2_000)
    assert sol.status == "not_settled"


def test_warm_start_at_the_solution_is_quiescent_at_once():
    qp = example_problem("paper-circle")
    sol = solve(qp, tol=1e-10)
    again = solve(qp, tol=1e-9, d0=sol.d)
    assert again.status == "solved" and again.settle_time == 0.0 and again.steps == 0


@pytest.mark.parametrize("kw,field", [(dict(lam=0.0), "lam"), (dict(lam=-1e-6), "lam"),
                                      (dict(tol=-1.0), "tol"), (dict(tol=np.nan), "tol"),
                                      (dict(d0=[0.0, 0.0]), "d0"), (dict(t_max=0.0), "t_max")])
def test_solve_argument_validation(kw, field):
    with pytest.raises(ValueError, match=f"^{field}:"):
        solve(example_problem("paper-circle"), **kw)


def test_solve_rejects_a_non_qp():
    with pytest.raises(TypeError, match="^qp:"):
        solve({"W": [[1.0]], "c": [0.0]})


def test_solution_to_dict_is_json():
    qp = example_problem("paper-circle")
    sol = solve(qp, record=True)
    d = sol.to_dict()
    text = json.dumps(d, allow_nan=False)
    back = json.loads(text)
    for key in ("status", "u", "y", "residual", "settle_time_s", "lambda_s", "objective",
                "wall_time_s", "settle_time_lambda", "violation"):
        assert key in back
    assert back["u"] == list(sol.u)  # JSON floats round-trip exactly
    assert back["lambda_s"] == sol.lam
    assert back["settle_time_lambda"] == pytest.approx(sol.settle_time / sol.lam, rel=1e-12)
    assert sol.t is not None and sol.trajectory.shape == (len(sol.t), qp.to_lvi().k)
    assert sol.t[-2] <= sol.settle_time <= sol.t[-1]  # interpolated within the last step

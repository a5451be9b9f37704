"""QP validation, its LVI (29)-(31), and the digital feasibility pre-check."""

from __future__ import annotations

import numpy as np
import pytest
from helpers import kkt_duals, random_qp, require

from pdnn_circuit import QP, load_qp
from pdnn_circuit.core.baselines import solve_daqp, solve_osqp

W2 = np.array([[2.0, 0.5], [0.5, 1.0]])
C2 = np.array([1.0, -1.0])
E2 = np.array([[1.0, 1.0], [1.0, -1.0]])
B2 = np.array([0.5, 0.3])


def base(**over):
    kw = dict(W=W2, c=C2, E=E2, b=B2, lb=[-1.0, -1.0], ub=[1.0, 1.0])
    kw.update(over)
    return kw


# --------------------------------------------------------------------------- validation
NAN, INF = np.nan, np.inf
BAD = [
    ("W", dict(W=np.ones((2, 3)))),
    ("W", dict(W=np.ones(2))),
    ("W", dict(W=np.ones((2, 2, 2)))),
    ("W", dict(W=np.zeros((0, 0)), c=np.zeros(0), E=None, b=None, lb=None, ub=None)),
    ("W", dict(W="abc")),
    ("c", dict(c=[1.0, 2.0, 3.0])),
    ("c", dict(c=np.ones((2, 2)))),
    ("E", dict(E=np.ones((2, 3)))),
    ("E", dict(E=np.ones((2, 2, 1)))),
    ("b", dict(b=[1.0, 2.0, 3.0])),
    ("E", dict(b=None)),                      # E without b
    ("b", dict(E=None)),                      # b without E
    ("W", dict(W=[[NAN, 0.0], [0.0, 1.0]])),
    ("W", dict(W=[[INF, 0.0], [0.0, 1.0]])),
    ("W", dict(W=[[1.0, -INF], [-INF, 1.0]])),
    ("c", dict(c=[NAN, 0.0])),
    ("c", dict(c=[INF, 0.0])),
    ("E", dict(E=[[NAN, 1.0], [1.0, 1.0]])),
    ("E", dict(E=[[INF, 1.0], [1.0, 1.0]])),
    ("b", dict(b=[NAN, 0.0])),
    ("b", dict(b=[INF, 0.0])),
    ("b", dict(b=[0.0, -INF])),
    ("W", dict(W=[[1.0, 0.5], [0.4, 1.0]])),  # asymmetric
    ("W", dict(W=[[1.0, 0.0], [0.0, -1.0]])),  # indefinite
    ("W", dict(W=[[1.0, 2.0], [2.0, 1.0]])),  # symmetric, eigenvalue −1
    ("lb", dict(lb=[0.5, 0.0], ub=[0.4, 1.0])),
    ("lb", dict(lb=[NAN, 0.0])),
    ("lb", dict(lb=[INF, 0.0])),
    ("lb", dict(lb=[0.0, 0.0, 0.0])),
    ("ub", dict(ub=[NAN, 1.0])),
    ("ub", dict(ub=[-INF, 1.0])),
    ("Aeq", dict(Aeq=[[1.0, 1.0]])),          # Aeq without beq
    ("beq", dict(beq=[1.0])),                 # beq without Aeq
    ("Aeq", dict(Aeq=[[1.0, 1.0, 1.0]], beq=[1.0])),
    ("beq", dict(Aeq=[[1.0, 1.0]], beq=[NAN])),
    # an E with no rows must come with an empty b
    ("b", dict(E=np.zeros((0, 2)), b=[1.0])),
    ("b", dict(E=np.zeros((0, 2)), b=[NAN])),
    ("beq", dict(Aeq=np.zeros((0, 2)), beq=[1.0, 2.0])),
]


@pytest.mark.parametrize("field,over", BAD, ids=[f"{f}-{i}" for i, (f, _) in enumerate(BAD)])
def test_invalid_qp_raises_naming_the_field(field, over):
    with pytest.raises(ValueError) as exc:
        QP(**base(**over))
    assert str(exc.value).startswith(f"{field}:"), str(exc.value)


@pytest.mark.parametrize("scale", [1e-3, 1.0, 1e4])
def test_symmetry_tolerance_is_relative_1e_9(scale):
    """Asymmetry up to 1e-9·max(1, max|W|) is rounding (accepted and symmetrised); beyond, an error."""
    W = scale * np.array([[2.0, 0.5], [0.5, 1.0]])
    tol = 1e-9 * max(1.0, float(np.max(np.abs(W))))
    ok = W.copy()
    ok[0, 1] += 0.5 * tol
    qp = QP(ok, C2)
    np.testing.assert_array_equal(qp.W, qp.W.T)
    assert qp.W[0, 1] == pytest.approx(W[0, 1] + 0.25 * tol, rel=1e-15, abs=0)
    bad = W.copy()
    bad[0, 1] += 2.0 * tol
    with pytest.raises(ValueError, match="^W:.*symmetric"):
        QP(bad, C2)


def test_empty_E_with_empty_b_is_no_constraint():
    qp = QP(W2, C2, E=np.zeros((0, 2)), b=np.zeros(0))
    assert qp.m == 0 and qp.to_lvi().k == 2


def test_valid_qp_defaults_and_immutability():
    qp = QP(W2, C2)
    assert (qp.n, qp.m, qp.meq) == (2, 0, 0)
    assert np.all(qp.lb == -np.inf) and np.all(qp.ub == np.inf)
    with pytest.raises(ValueError):
        qp.W[0, 0] = 5.0  # read-only arrays: a QP cannot be changed after validation
    assert QP([[2.0]], [-2.0], lb=[-0.5], ub=[0.5]).objective([0.5]) == -0.75
    # a PSD W that is singular is fine, and so is lb == ub
    QP([[1.0, 1.0], [1.0, 1.0]], C2, lb=[0.2, 0.0], ub=[0.2, 1.0])


def test_objective_and_violation():
    qp = QP(**base())
    u = np.array([0.9, -0.2])
    assert qp.objective(u) == pytest.approx(0.5 * u @ W2 @ u + C2 @ u, rel=1e-15)
    # E u = [0.7, 1.1] against b = [0.5, 0.3]: violation 0.8
    assert qp.violation(u) == pytest.approx(0.8, abs=1e-15)
    assert qp.violation([0.0, 0.0]) == 0.0
    assert qp.violation([-1.5, 0.0]) == pytest.approx(0.5, abs=1e-15)


# ------------------------------------------------------------------------------ the LVI
def test_to_lvi_blocks():
    Aeq, beq = np.array([[1.0, 2.0]]), np.array([0.25])
    qp = QP(**base(Aeq=Aeq, beq=beq))
    lvi = qp.to_lvi()
    n, m, me = 2, 2, 1
    assert lvi.k == n + m + me == 5 and lvi.n == n and lvi.m == m + me
    M = lvi.M
    np.testing.assert_array_equal(M[:n, :n], W2)
    np.testing.assert_array_equal(M[:n, n:n + m], E2.T)
    np.testing.assert_array_equal(M[:n, n + m:], Aeq.T)
    np.testing.assert_array_equal(M[n:n + m, :n], -E2)
    np.testing.assert_array_equal(M[n + m:, :n], -Aeq)
    np.testing.assert_array_equal(M[n:, n:], np.zeros((m + me, m + me)))
    np.testing.assert_array_equal(lvi.p, np.concatenate([C2, B2, beq]))
    np.testing.assert_array_equal(lvi.lo, [-1.0, -1.0, 0.0, 0.0, -np.inf])
    np.testing.assert_array_equal(lvi.hi, [1.0, 1.0, np.inf, np.inf, np.inf])
    # M + Mᵀ = diag(W + Wᵀ, 0) is PSD: the LVI is monotone
    assert np.linalg.eigvalsh(M + M.T)[0] >= -1e-12


def test_to_lvi_without_constraints_and_infinite_bounds():
    lvi = QP(W2, C2).to_lvi()
    assert lvi.k == 2
    np.testing.assert_array_equal(lvi.M, W2)
    assert np.all(np.isinf(lvi.lo)) and np.all(np.isinf(lvi.hi))


@pytest.mark.parametrize("seed", range(12))
def test_lvi_residual_zero_at_reference_solution_and_positive_elsewhere(seed):
    require("osqp")
    require("daqp")
    rng = np.random.default_rng([31, seed])
    n, m = int(rng.integers(1, 9)), int(rng.integers(0, 15))
    qp = random_qp(rng, n, m).qp
    lvi = qp.to_lvi()
    for ref in (solve_osqp(qp), solve_daqp(qp)):
        assert ref.solved, ref.status
        d = np.concatenate([ref.u, kkt_duals(qp, ref.u)])
        # reference tolerances (OSQP eps 1e-10 polished, DAQP exact up to rounding) and
        # the NNLS multipliers leave a residual far below 1e-6
        assert lvi.residual(d) <= 1e-7, (ref.solver, lvi.residual(d))
        # moving the primal part off the (unique, W ≻ 0) solution by 0.05 is detected: the
        # residual is then of the order of 0.05 (limiter at a bound) or 0.05·λ_min(W) ≥ 1e-2
        for i in range(n):
            d2 = d.copy()
            d2[i] += 0.05 if d2[i] < qp.ub[i] - 0.05 else -0.05
            assert lvi.residual(d2) > 1e-4, (ref.solver, i, lvi.residual(d2))
        # a multiplier of a row inactive at the solution must be zero
        slack = qp.b - qp.E @ ref.u if m else np.zeros(0)
        for j in np.flatnonzero(slack > 1e-3)[:3]:
            d3 = d.copy()
            d3[n + j] += 0.1
            assert lvi.residual(d3) > 1e-4  # the dual residual is min(0.1, slack) ≥ 1e-3
    # batched evaluation agrees with the single one (up to BLAS summation order)
    batch = np.vstack([d, d2])
    np.testing.assert_allclose(lvi.residual(batch), [lvi.residual(d), lvi.residual(d2)],
                               rtol=1e-12, atol=1e-14)


def test_lvi_residual_of_the_origin_is_the_projected_gradient():
    qp = QP([[2.0]], [-2.0], lb=[-0.5], ub=[0.5])
    lvi = qp.to_lvi()
    # P(0 − (2·0 − 2)) − 0 = clip(2, −0.5, 0.5) = 0.5; at u = 0.5: clip(0.5 − (1 − 2)) − 0.5 = 0
    assert lvi.residual(np.array([0.0])) == 0.5
    assert lvi.residual(np.array([0.5])) == 0.0
    assert lvi.residual(np.array([0.2])) == pytest.approx(0.3, abs=1e-15)


# -------------------------------------------------------------------- feasibility check
FEAS = [
    ("infeasible", dict(W=[[1.0]], c=[0.0], E=[[1.0], [-1.0]], b=[0.0, -1.0])),      # x ≤ 0, x ≥ 1
    ("infeasible", dict(W=np.eye(2), c=[0.0, 0.0], E=[[1.0, 1.0]], b=[-3.0],
                        lb=[-1.0, -1.0], ub=[1.0, 1.0])),                          # box vs row
    ("infeasible", dict(W=np.eye(2), c=[0.0, 0.0], Aeq=[[1.0, 0.0]], beq=[2.0], ub=[1.0, 1.0])),
    ("unbounded", dict(W=[[0.0]], c=[-1.0])),                                        # LP, no bounds
    ("unbounded", dict(W=[[1.0, 0.0], [0.0, 0.0]], c=[0.0, 1.0], lb=[-1.0, -np.inf])),
    ("unbounded", dict(W=[[0.0, 0.0], [0.0, 0.0]], c=[1.0, 1.0], E=[[1.0, -1.0]], b=[0.0],
                       lb=[-np.inf, -5.0])),  # x1 ≤ x2, x2 ≥ −5, but x1 → −∞
    ("feasible", dict(W=[[1.0, 0.0], [0.0, 0.0]], c=[1.0, 0.0])),                   # c ⟂ null(W)
    ("feasible", dict(W=[[0.0]], c=[-1.0], ub=[3.0])),                               # bounded LP
    ("feasible", dict(W=[[0.0, 0.0], [0.0, 0.0]], c=[1.0, 1.0], E=[[-1.0, -1.0]], b=[1.0])),
    ("feasible", dict(W=np.eye(3), c=[5.0, -5.0, 0.0])),                             # W ≻ 0
    ("feasible", dict(W=[[1.0]], c=[0.0], lb=[1.0], ub=[1.0])),                      # a single point
]


@pytest.mark.parametrize("expected,kw", FEAS, ids=[f"{e}-{i}" for i, (e, _) in enumerate(FEAS)])
def test_check_feasibility(expected, kw):
    assert QP(**kw).check_feasibility().status == expected


@pytest.mark.parametrize("seed", range(10))
def test_generated_qps_are_feasible_and_bounded(seed):
    rng = np.random.default_rng([32, seed])
    rq = random_qp(rng, int(rng.integers(1, 21)), int(rng.integers(0, 61)), singular=seed % 2 == 0)
    assert rq.qp.violation(rq.x0) <= 1e-12          # feasible by construction
    assert rq.qp.check_feasibility().status == "feasible"
    if rq.singular:
        assert np.all(np.isfinite(rq.qp.lb)) and np.all(np.isfinite(rq.qp.ub))


# --------------------------------------------------------------------------- npz files
def test_npz_round_trip(tmp_path):
    qp = QP(**base(lb=[-1.0, -np.inf], ub=[np.inf, 2.0], Aeq=[[1.0, 0.0]], beq=[0.1]))
    path = tmp_path / "qp.npz"
    qp.to_npz(path)
    back = load_qp(path)
    for name in ("W", "c", "E", "b", "lb", "ub", "Aeq", "beq"):
        np.testing.assert_array_equal(getattr(back, name), getattr(qp, name))


def test_load_qp_errors(tmp_path):
    with pytest.raises(ValueError, match="no such file"):
        load_qp(tmp_path / "missing.npz")
    bad = tmp_path / "bad.npz"
    bad.write_bytes(b"\x00not a zip\xff" * 20)
    with pytest.raises(ValueError, match="not .*npz"):
        load_qp(bad)
    only_c = tmp_path / "c.npz"
    np.savez(only_c, c=C2)
    with pytest.raises(ValueError, match="^W: missing"):
        load_qp(only_c)


# ------------------------------------------------------------ qpsolvers' and OSQP's forms
def _same(a: QP, b: QP):
    for name in ("W", "c", "E", "b", "lb", "ub", "Aeq", "beq"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)


def test_from_qpsolvers_maps_the_names_and_accepts_sparse():
    import scipy.sparse as sp

    P, q = np.array([[4.0, 1.0], [1.0, 2.0]]), np.array([1.0, 1.0])
    G, h, A, b = np.array([[1.0, 1.0]]), np.array([1.0]), np.array([[1.0, -1.0]]), np.array([0.2])
    ours = QP(P, q, E=G, b=h, Aeq=A, beq=b, lb=[0.0, -1.0], ub=[1.0, np.inf])
    _same(QP.from_qpsolvers(P, q, G, h, A, b, lb=[0.0, -1.0], ub=[1.0, np.inf]), ours)
    _same(QP.from_qpsolvers(sp.csc_matrix(P), q, sp.csr_matrix(G), h, sp.csc_matrix(A), b,
                            lb=[0.0, -1.0], ub=[1.0, np.inf]), ours)
    _same(QP.from_qpsolvers(P, q, G=[1.0, 1.0], h=[1.0]), QP(P, q, E=G, b=h))  # a 1-D G is one row


@pytest.mark.parametrize("kw, message", [
    (dict(P=[[1.0, 2.0], [0.0, 1.0]], q=[0.0, 0.0]), r"^P: not symmetric \(max \|P - Pᵀ\|"),
    (dict(P=[[1.0]], q=[0.0, 1.0]), "^q: expected a vector of length 1"),
    (dict(P=[[1.0]], q=[0.0], A=[[1.0]]), "^A: given without b$"),
    (dict(P=[[1.0]], q=[0.0], G=[[1.0]]), "^G: given without h$"),
    (dict(P=[[1.0]], q=[0.0], b=[1.0]), "^b: given without A$"),
])
def test_from_qpsolvers_errors_name_its_arguments(kw, message):
    with pytest.raises(ValueError, match=message):
        QP.from_qpsolvers(**kw)


def test_from_osqp_two_sided_rows_equalities_and_the_upper_triangle():
    import scipy.sparse as sp

    P = np.array([[4.0, 1.0], [1.0, 2.0]])
    A = np.array([[1.0, 1.0], [1.0, 0.0], [0.0, 1.0], [1.0, -1.0]])
    l = np.array([1.0, -np.inf, -0.5, -1e30])  # noqa: E741 (OSQP's name)
    u = np.array([1.0, 0.7, 0.5, 1e30])        # row 0 equality, row 3 free (OSQP's infinity)
    qp = QP.from_osqp(sp.triu(sp.csc_matrix(P)), [1.0, -1.0], sp.csc_matrix(A), l, u)
    _same(qp, QP(P, [1.0, -1.0], E=[[1.0, 0.0], [0.0, 1.0], [0.0, -1.0]], b=[0.7, 0.5, 0.5],
                 Aeq=[[1.0, 1.0]], beq=[1.0]))
    _same(QP.from_osqp(P, [1.0, -1.0], A, l, u), qp)  # a full symmetric P is the same problem
    with pytest.raises(ValueError, match=r"^l: l\[0\] = 2 exceeds u\[0\] = 1"):
        QP.from_osqp(P, [0.0, 0.0], A[:1], [2.0], [1.0])


def test_from_osqp_solution_matches_osqp():
    osqp = require("osqp")
    import scipy.sparse as sp

    from pdnn_circuit import solve

    P = sp.csc_matrix([[4.0, 1.0], [1.0, 2.0]])
    q, A = np.array([1.0, 1.0]), sp.csc_matrix([[1.0, 1.0], [1.0, 0.0], [0.0, 1.0]])
    l, u = np.array([1.0, 0.0, 0.0]), np.array([1.0, 0.7, 0.7])  # noqa: E741
    m = osqp.OSQP()
    m.setup(P=sp.triu(P, format="csc"), q=q, A=A, l=l, u=u, eps_abs=1e-10, eps_rel=1e-10, polishing=True,
            verbose=False)
    ref = m.solve(raise_error=True).x
    sol = solve(QP.from_osqp(P, q, A, l, u), tol=1e-10)
    assert sol.success and np.max(np.abs(sol.x - ref)) < 1e-7


@pytest.mark.parametrize("convention", ["ours", "qpsolvers", "osqp"])
def test_load_qp_reads_each_key_convention(tmp_path, convention):
    P, q, G, h = np.array([[2.0, 0.0], [0.0, 2.0]]), np.array([-2.0, -5.0]), np.array([[1.0, 1.0]]), np.array([1.0])
    want = QP(P, q, E=G, b=h, lb=[0.0, 0.0], ub=[10.0, 10.0])
    path = tmp_path / "p.npz"
    if convention == "ours":
        want.to_npz(path)
    elif convention == "qpsolvers":
        np.savez(path, P=P, q=q, G=G, h=h, lb=[0.0, 0.0], ub=[10.0, 10.0])
    else:
        np.savez(path, P=P, q=q, A=np.vstack([G, np.eye(2)]), l=[-1e30, 0.0, 0.0], u=[1.0, 10.0, 10.0])
        want = QP(P, q, E=np.vstack([G, np.eye(2), -np.eye(2)]), b=[1.0, 10.0, 10.0, 0.0, 0.0])
    _same(load_qp(path), want)


def test_load_qp_refuses_mixed_conventions(tmp_path):
    path = tmp_path / "mixed.npz"
    np.savez(path, W=np.eye(1), c=[0.0], P=np.eye(1), q=[0.0])
    with pytest.raises(ValueError, match="^P: .* holds both W"):
        load_qp(path)
    np.savez(path, P=np.eye(1))
    with pytest.raises(ValueError, match="^q: missing"):
        load_qp(path)

"""The ideal LVI-PDNN, eq. (32), as a continuous-time system.

    λ ḋ = (I + Mᵀ) { P_Ω(d − (M d + p)) − d },     γ = 1/λ

By Theorem 1 ``d(t)`` converges exponentially to the LVI solution ``d*`` from every
start. The integration runs in normalised time ``s = t/λ`` (so the dynamics does not
depend on λ and circuit seconds are ``t = λ s``) and stops when the integrators are
quiescent:

    ‖λ ḋ‖₂ = ‖(I + Mᵀ) e(d)‖₂ ≤ tol·ς,    ς = min(1, max(max|M_ij|, max|p_i|))

(``ς``: :attr:`LVI.settle_scale` — absolute for data of order one or more, relative for
problems whose data are all small). Since ``xᵀ(I + Mᵀ)x ≥ ‖x‖²`` (``M + Mᵀ`` is PSD) this
implies ``‖e(d)‖∞ ≤ ‖e(d)‖₂ ≤ tol·ς ≤ tol``: the projection residual is below ``tol``
whenever the ideal circuit reports ``solved`` (checked on the result). A ``tol`` below
what double precision can certify for the problem (:func:`min_tol`) is refused.
"""

from __future__ import annotations

import time

import numpy as np

from pdnn_circuit.core.lvi import LVI
from pdnn_circuit.core.ode import integrate
from pdnn_circuit.core.qp import QP
from pdnn_circuit.core.solution import Solution

__all__ = ["pdnn_rhs", "ideal_transient", "stiffness", "local_error_tol", "rounding_bound", "min_tol", "check_tol",
           "check_positive", "empty_solution", "finish_solution", "DEFAULT_LAMBDA", "DEFAULT_TOL",
           "DEFAULT_T_MAX_LAMBDA", "METHODS", "AUTO_PWL_MAX_K", "ERR_FACTOR", "STIFF_ERR_FACTOR", "STIFFNESS_ITERATIONS",
           "STIFFNESS_MARGIN", "TOL_ULPS"]

METHODS = ("dopri5", "pwl", "auto")
"""Integrators of the ideal circuit (see ``solve``)."""

AUTO_PWL_MAX_K = 400
"""``method="auto"`` runs ``"pwl"`` up to this many neurons (it costs O(k³) per limiter
pattern), ``"dopri5"`` beyond. Measured once (``solve``, this shared machine; the benchmark
suite's run in docs/performance.md differs by its load): ``pwl`` is 4–16× faster
than DOPRI5 on the paper QPs (k = 30: ~6 vs ~30 ms), random QPs (k = 16) and MPC QPs
up to k = 72, and settles the stiff MPC QPs that DOPRI5 cannot within its budgets
(k = 138: 0.34 s vs 19 s; k = 180: 1.7 s vs not settled in 30 s)."""

DEFAULT_LAMBDA = 1e-6
"""Default integrator time constant λ = RC, s (1 µs)."""

DEFAULT_TOL = 1e-6
"""Default settling tolerance (problem units)."""

DEFAULT_T_MAX_LAMBDA = 1e5
"""Default circuit-time budget, in units of λ."""

ERR_FACTOR = 0.01
"""Local error tolerances of the integrator, relative to the settling tolerance.

Where the step size is limited by stability (the fast modes of (I + Mᵀ)M), an
error-controlled explicit method wanders by about its local tolerance per step; that
noise must stay well below ``tol`` or quiescence is never observed (measured on the
paper QP: rtol = atol = tol stalls for 2·10⁴ steps, 0.01·tol settles in ~100)."""


STIFF_ERR_FACTOR = 0.1
"""Local error tolerance of the compiled stiff integrator (RODAS4), relative to the settling
tolerance. Unlike :data:`ERR_FACTOR` it is not divided by the stiffness: an L-stable step
damps the fast modes to their equilibrium at any step size, so the state does not wander
along them and the step follows the slow modes only. (Measured on the MPC QPs k = 30 … 138
and the paper QPs: settle times within 0.11 % of DOPRI5's at 0.1, within 0.08 % at 0.01,
with 40 % fewer steps at 0.1; the settled state is set by the quiescence test, not by it.)"""

STIFFNESS_ITERATIONS = 20
"""Power iterations behind :func:`stiffness`."""

STIFFNESS_MARGIN = 1.05
"""Factor on the power-iteration estimate of ``‖M‖₂`` in :func:`stiffness` (the iteration
approaches it from below).

:data:`ERR_FACTOR`, :data:`STIFFNESS_ITERATIONS` and :data:`STIFFNESS_MARGIN` are defined
here only; the compiled circuit core (``pdnn_circuit/native/model.c``) reads them from the
generated header ``pdnn_constants.h`` (:mod:`pdnn_circuit.native.constants`)."""


def stiffness(lvi: LVI) -> float:
    """``σ(1 + σ)`` with ``σ ≈ ‖M‖₂``: an estimate of the fastest rate (per λ) of eq. (32).

    ``‖(I + Mᵀ)M‖₂ ≤ (1 + ‖M‖₂)‖M‖₂``, and this tracks the spectral radius of the
    circuit's Jacobian closely (paper QP: 9.8 against 6.3; ``E = [[30]]``: 961 against
    902), where norm bounds such as ``‖M‖∞(1 + ‖M‖₁)`` overshoot 4×. σ comes from
    :data:`STIFFNESS_ITERATIONS` power iterations on ``MᵀM`` from the all-ones vector,
    times :data:`STIFFNESS_MARGIN` (power iteration approaches σ from below) — the same arithmetic as the
    compiled core's ``program()``, O(k²) per iteration."""
    M = lvi.M
    k = lvi.k
    if not k or not np.any(M):
        return 0.0
    x = np.full(k, 1.0 / np.sqrt(k))
    sig2 = 0.0
    for _ in range(STIFFNESS_ITERATIONS):
        y = M.T @ (M @ x)
        sig2 = float(np.sqrt(y @ y))
        if sig2 == 0.0:
            break
        x = y / sig2
    sigma = STIFFNESS_MARGIN * np.sqrt(sig2)
    return float(sigma * (1.0 + sigma))


def local_error_tol(tol: float, lvi: LVI) -> float:
    """Local error tolerance of the explicit integrator for a settling tolerance ``tol``.

    Where the step is limited by stability, the state wanders by about the local error
    tolerance per step, and the fastest modes amplify that into ``λḋ`` by up to the
    stiffness ``‖(I + Mᵀ)M‖``; so the local tolerance is ``ERR_FACTOR·tol`` (0.01·tol) divided by the
    stiffness (when above 1), or quiescence ``‖λḋ‖ ≤ tol`` would never be observed.
    (Measured: ``QP([[1]], [-2], E=[[30]], b=[30])`` with ``0.01·tol`` stalls at
    ``‖λḋ‖ ≈ 3.6·tol`` for 2·10⁵ steps; divided by its stiffness 930 it settles.)
    """
    return ERR_FACTOR * tol / max(1.0, stiffness(lvi))


TOL_ULPS = 4
"""Rounding margin of :func:`min_tol` and :func:`rounding_bound`, in units of ``√k·ε``."""


def rounding_bound(lvi: LVI, d) -> float:
    """How much rounding can move ``‖λḋ‖`` at the state ``d`` (problem units).

    Evaluating ``λḋ = (I + Mᵀ)e(d)`` sums ``k`` products per entry, each rounded by about
    ``ε = 2.2·10⁻¹⁶`` of its magnitude; rounding errors of such sums grow like ``√k``
    (the statistical bound; the worst case ``k`` is rarely approached):
    ``4·√k·ε·(‖d‖∞ + ‖|M||d|‖∞ + ‖p‖∞)``.
    """
    d = np.abs(np.asarray(d, dtype=float))
    md = float(np.max(np.abs(lvi.M) @ d)) if lvi.k else 0.0
    scale = float(np.max(d)) + md + (float(np.max(np.abs(lvi.p))) if lvi.k else 0.0)
    return TOL_ULPS * np.sqrt(max(lvi.k, 1)) * float(np.finfo(float).eps) * scale


def min_tol(lvi: LVI) -> float:
    """The smallest settling tolerance double precision can certify for this problem
    before it runs: the threshold ``tol·ς`` must exceed :func:`rounding_bound` at
    ``d = 0`` with a unit floor, so ``tol ≥ 4·√k·ε·max(1, ‖p‖∞)/ς`` (k = 30, unit data:
    4.9e-15). After settling, the verdict is checked against the rounding bound at the
    settled state."""
    p = float(np.max(np.abs(lvi.p))) if lvi.k else 0.0
    return (TOL_ULPS * np.sqrt(max(lvi.k, 1)) * float(np.finfo(float).eps) * max(1.0, p)
            / lvi.settle_scale)


def check_tol(tol, lvi: LVI, name: str = "tol") -> float:
    """``tol`` as a float, or ``ValueError`` if it is not a number > 0, is below
    :func:`min_tol` for the problem, or the problem's data are too large for its dynamics
    to be evaluated in double precision."""
    tol = check_positive(name, tol)
    floor = min_tol(lvi)
    if tol < floor:
        raise ValueError(f"{name}: {tol:g} is below what double precision can certify for this problem "
                         f"(k = {lvi.k}, data up to {lvi.data_scale:.3g}: {name} ≥ {floor:.3g}); raise it, "
                         "or rescale the problem (precondition)")
    if not np.isfinite(stiffness(lvi)):
        raise ValueError(f"qp: its data (up to {lvi.data_scale:.3g}) are too large for the circuit's dynamics "
                         "in double precision (‖M‖² overflows); rescale the problem (precondition)")
    return tol


def ideal_transient(lvi: LVI, *, tol: float = DEFAULT_TOL, record: bool = False,
                    max_steps: int = 200_000, max_wall: float = 30.0):
    """Eq. (32) from ``d = 0`` to quiescence ``tol`` with DOPRI5, in units of λ.

    The one ideal run the other modules build on (signal scaling, cross-check horizons);
    returns the :class:`~pdnn_circuit.core.ode.OdeRun`.
    """
    etol = local_error_tol(tol, lvi)
    return integrate(pdnn_rhs(lvi), np.zeros((1, lvi.k)), settle_tol=tol, rtol=etol, atol=etol,
                     record=record, max_steps=max_steps, max_wall=max_wall)


def pdnn_rhs(lvi: LVI):
    """Normalised right-hand side ``s ↦ (I + Mᵀ) e(d)`` of eq. (32) for a batch (B, k)."""
    M, p, lo, hi = lvi.M, lvi.p, lvi.lo, lvi.hi
    MT = np.ascontiguousarray(M.T)

    def f(d):
        e = np.minimum(np.maximum(d - d @ MT - p, lo), hi) - d
        return e + e @ M

    return f


def check_positive(name, value):
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: must be a number, got {value!r}") from None
    if not np.isfinite(v) or v <= 0:
        raise ValueError(f"{name}: must be a finite number > 0, got {value!r}")
    return v


def empty_solution(qp: QP, status, message, lam, wall0, circuit):
    nan = np.full
    return Solution(status=status, u=nan(qp.n, np.nan), y=nan(qp.m, np.nan), nu=nan(qp.meq, np.nan),
                    d=nan(qp.n + qp.m + qp.meq, np.nan), residual=np.nan, objective=np.nan,
                    violation=np.nan, settle_time=np.nan, lam=lam,
                    wall_time=time.perf_counter() - wall0, message=message, circuit=circuit)


def finish_solution(qp: QP, d, status, message, settle_time, lam, wall0, *, circuit="ideal",
                    steps=0, nfev=0, t=None, trajectory=None, extra=None) -> Solution:
    """Assemble a :class:`Solution` from a final circuit state ``d`` (problem units)."""
    lvi = qp.to_lvi()
    n, m = qp.n, qp.m
    d = np.asarray(d, dtype=float)
    u = d[:n].copy()
    finite = bool(np.all(np.isfinite(d)))
    return Solution(
        status=status, u=u, y=d[n:n + m].copy(), nu=d[n + m:].copy(), d=d.copy(),
        residual=lvi.residual(d) if finite else np.nan,
        objective=qp.objective(u) if finite else np.nan,
        violation=qp.violation(u) if finite else np.nan,
        settle_time=settle_time, lam=lam, wall_time=time.perf_counter() - wall0,
        message=message, circuit=circuit, steps=steps, nfev=nfev, t=t, trajectory=trajectory,
        extra=extra or {})

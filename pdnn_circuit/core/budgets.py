"""Budgets of an ideal-circuit run, scaled to the problem, and the check of its verdict.

The ideal circuit, eq. (32), converges exponentially; how long it takes depends on the
problem: from ``d = 0`` to quiescence ``tol·ς`` it needs about ``ln(R / (tol·ς)) / ρ``
circuit time (units of λ), ``R`` the size of the solution and ``ρ`` the slowest decay rate
of the limiter region it settles in. Neither is known before the run, so the horizon
uses estimates from the programmed LVI (:func:`horizon`):

* ``ρ`` ≈ ``min(μ(1 + μ), s(1 + s))`` with ``μ`` the smallest positive eigenvalue of the
  Hessian block ``W`` and ``s`` the smallest nonzero singular value of ``M`` — the rates
  of the unconstrained region, ``λḋ = −(I + Mᵀ)M d + …``, along ``W``'s flattest
  direction and ``M``'s weakest one. It is an estimate, not a bound: on the
  Maros–Mészáros peer set it is at most 1.6× above the slowest rate of the region each
  problem settles in (QAFIRO 1.6×, HS51/HS52/HS53/ZECEVIC2 ≤ 1.1×; TAME, whose solution
  is the start d = 0, aside) and below it on the other twelve, up to 10³× (DUALC1) — the
  safety factor covers the first, the second only lengthens the budget;
* ``R`` ≈ ``√k · max(1, ‖p‖∞, the finite bounds)``;

and the horizon is :data:`HORIZON_SAFETY` times that settle time, at least
:data:`HORIZON_FLOOR_LAMBDA` and at most the work limit ``MAX_T_LAMBDA``
(:mod:`pdnn_circuit.core.limits`). A longer horizon costs the exact piecewise-linear
integrator almost nothing (its steps double in a region that does not switch), so the
estimate errs long.

When a run ends at a budget, :func:`region_outlook` looks at the limiter region the
circuit is in and says how much longer it would need there (its slowest rate and the
remaining quiescence ratio) — what the stop message proposes to try.

:func:`relative_residual` is the check of a ``solved`` verdict against the problem as
posed (not the programmed one): the projection residual ``e(d)`` block by block —
stationarity rows ``u``, inequality rows ``y``, equality rows ``ν`` — each relative to
the magnitude of the terms that form its rows, ``max_i ((|M||d|)_i + |p_i|)`` over the
block, with floor ``ς``. It does not depend on how the circuit was programmed
(equilibration, cost scaling), and where the absolute residual is ``≤ tol·ς`` it is
``≤ tol`` too.
"""

from __future__ import annotations

import math

import numpy as np

from pdnn_circuit.core.lvi import LVI

__all__ = ["HORIZON_FLOOR_LAMBDA", "HORIZON_SAFETY", "SPECTRAL_MAX_K", "PWL_MAX_STEPS", "DOPRI5_MIN_STEPS",
           "DOPRI5_MAX_STEPS", "DOPRI5_STABILITY", "slow_rate", "horizon", "step_budget", "region_outlook",
           "relative_residual"]

HORIZON_FLOOR_LAMBDA = 1e5
"""Shortest horizon the defaults give, in λ (a run that settles within it is unaffected
by the estimate)."""

HORIZON_SAFETY = 4.0
"""Factor on the estimated settle time ``ln(R/(tol·ς))/ρ`` of :func:`horizon`."""

SPECTRAL_MAX_K = 400
"""The rate estimate needs an SVD of ``M`` (O(k³)); beyond this many neurons the horizon is
:data:`HORIZON_FLOOR_LAMBDA` (the same bound as the exact integrator's, ``AUTO_PWL_MAX_K``)."""

PWL_MAX_STEPS = 1_000_000
"""Step budget of the exact piecewise-linear integrator (checkpoints and bisection probes).
Its steps double in a region that does not switch, so a run of any horizon needs a few
hundred per limiter switching; the wall-time budget bounds a run that chatters."""

DOPRI5_STABILITY = 3.3
"""DOPRI5's stability interval on the negative real axis, ``h·ρ_fast ≤ 3.3``: its steps
cannot be longer on a stiff problem, whatever the accuracy asked."""

DOPRI5_MIN_STEPS = 200_000
"""Smallest step budget the defaults give DOPRI5."""

DOPRI5_MAX_STEPS = 10_000_000
"""Largest step budget the defaults give DOPRI5 (the wall-time budget usually ends it first)."""


def _log_ratio(lvi: LVI, tol: float) -> float:
    """``ln(R / (tol·ς))`` with ``R = √k · max(1, ‖p‖∞, finite bounds)``: the decades a
    run from ``d = 0`` must cover, as e-folds."""
    k = max(lvi.k, 1)
    parts = [1.0]
    if lvi.k:
        parts.append(float(np.max(np.abs(lvi.p))))
        for b in (lvi.lo, lvi.hi):
            fin = np.abs(b[np.isfinite(b)])
            if fin.size:
                parts.append(float(np.max(fin)))
    R = math.sqrt(k) * max(parts)
    return max(1.0, math.log(R / (tol * lvi.settle_scale)))


def slow_rate(lvi: LVI) -> tuple[float, str]:
    """``(ρ, basis)``: the estimate of the slowest decay rate (per λ) described in the
    module notes, and which term set it; ``(nan, why)`` when there is none (``k`` above
    :data:`SPECTRAL_MAX_K`, or no positive eigenvalue and no nonzero singular value)."""
    k = lvi.k
    if k == 0:
        return float("nan"), "no neurons"
    if k > SPECTRAL_MAX_K:
        return float("nan"), f"k = {k} > {SPECTRAL_MAX_K}: no spectral estimate"
    M = np.asarray(lvi.M, dtype=float)
    sv = np.linalg.svd(M, compute_uv=False)
    cands = []
    if sv.size and sv[0] > 0:
        nz = sv[sv > 1e-12 * sv[0]]
        s = float(nz.min())
        cands.append((s * (1.0 + s), f"smallest nonzero singular value of M, {s:.3g}"))
    n = lvi.n
    if n:
        W = 0.5 * (M[:n, :n] + M[:n, :n].T)
        ev = np.linalg.eigvalsh(W)
        top = float(np.max(np.abs(ev))) if ev.size else 0.0
        pos = ev[ev > 1e-12 * top] if top > 0 else ev[:0]
        if pos.size:
            mu = float(pos.min())
            cands.append((mu * (1.0 + mu), f"smallest positive eigenvalue of W, {mu:.3g}"))
    if not cands:
        return float("nan"), "M = 0: no slow mode"
    rate, basis = min(cands, key=lambda c: c[0])
    return float(rate), basis


def horizon(lvi: LVI, tol: float, *, t_limit: float | None = None) -> dict:
    """The default circuit-time budget of an ideal run, units of λ (see the module notes).

    Parameters
    ----------
    lvi : LVI — the LVI programmed onto the circuit
    tol : float — settling tolerance (problem units; the threshold is ``tol·ς``)
    t_limit : float, optional — upper bound, λ (default: the work limit ``MAX_T_LAMBDA``)

    Returns
    -------
    dict
        ``t_max_lambda`` (the budget), ``expected_lambda`` (the estimated settle time,
        ``None`` without a rate), ``rate`` (``ρ`` per λ, ``None`` without one), ``basis``
        (one line: how the budget was set).
    """
    from pdnn_circuit.core import limits

    cap = float(limits.get("MAX_T_LAMBDA")) if t_limit is None else float(t_limit)
    floor = min(HORIZON_FLOOR_LAMBDA, cap)
    rate, why = slow_rate(lvi)
    if not (np.isfinite(rate) and rate > 0):
        return {"t_max_lambda": floor, "expected_lambda": None, "rate": None,
                "basis": f"fixed {floor:g} λ ({why})"}
    expected = _log_ratio(lvi, tol) / rate
    est = f"the settle time {expected:.3g} λ estimated from the slowest rate ρ ≈ {rate:.3g}/λ ({why})"
    t = HORIZON_SAFETY * expected
    if t <= floor:
        basis = f"the floor {floor:g} λ; {est} is shorter"
        t = floor
    elif t >= cap:
        basis = f"the limit MAX_T_LAMBDA = {cap:g} λ; {HORIZON_SAFETY:g} × {est} is longer"
        t = cap
    else:
        basis = f"{HORIZON_SAFETY:g} × {est}"
    return {"t_max_lambda": float(t), "expected_lambda": float(expected), "rate": float(rate), "basis": basis}


def step_budget(method: str, lvi: LVI, t_lambda: float, stiff: float) -> tuple[int, str]:
    """``(max_steps, basis)``: the default step budget of ``method`` over a horizon of
    ``t_lambda`` λ on a problem of stiffness ``stiff`` (:func:`~pdnn_circuit.core.ideal.stiffness`)."""
    if method == "pwl":
        return PWL_MAX_STEPS, "fixed for pwl, whose steps double between limiter switchings"
    need = t_lambda * max(stiff, 1.0) / DOPRI5_STABILITY
    steps = int(min(DOPRI5_MAX_STEPS, max(DOPRI5_MIN_STEPS, 2.0 * need)))
    return steps, (f"2 × t_max·stiffness/{DOPRI5_STABILITY:g} = {2.0 * need:.3g}, DOPRI5's stability-bound "
                   f"steps, within [{DOPRI5_MIN_STEPS:g}, {DOPRI5_MAX_STEPS:g}]")


def _pattern(lvi: LVI, d) -> np.ndarray:
    s = d - lvi.M @ d - lvi.p
    return np.where(s < lvi.lo, -1, np.where(s > lvi.hi, 1, 0))


def region_outlook(lvi: LVI, d, q: float, threshold: float) -> dict | None:
    """How much longer the circuit needs in the limiter region it is in at ``d``.

    ``q`` is the quiescence measure there and ``threshold`` the one to reach (the same
    weights). In the region the field is linear, ``ḋ = J_S d + c_S``; its slowest decay
    rate ``ρ_S`` (smallest positive ``−Re`` of ``J_S``'s eigenvalues) gives
    ``ln(q / threshold) / ρ_S`` λ more, if the circuit stays in the region. Returns
    ``{"rate", "more_lambda"}`` (``more_lambda`` ``None`` when the region has no decaying
    mode) or ``None`` for ``k`` above :data:`SPECTRAL_MAX_K` or a non-finite state.
    """
    d = np.asarray(d, dtype=float).reshape(-1)
    k = lvi.k
    if k == 0 or k > SPECTRAL_MAX_K or not np.all(np.isfinite(d)):
        return None
    pas = _pattern(lvi, d) == 0
    inner = -np.eye(k)
    inner[pas] += (np.eye(k) - lvi.M)[pas]
    J = (np.eye(k) + lvi.M.T) @ inner
    ev = np.linalg.eigvals(J)
    re = -ev.real
    top = float(np.max(np.abs(ev))) if ev.size else 0.0
    pos = re[re > 1e-9 * max(top, 1e-300)]
    if not pos.size:
        return {"rate": 0.0, "more_lambda": None}
    rate = float(pos.min())
    ratio = max(float(q) / float(threshold), 1.0)
    return {"rate": rate, "more_lambda": math.log(ratio) / rate}


def relative_residual(lvi: LVI, d, n: int, m: int) -> float:
    """The block-relative projection residual of ``d`` on ``lvi`` (module notes).

    Parameters
    ----------
    lvi : LVI — the problem as posed, neurons ``[u (n); y (m); ν (rest)]``
    d : array_like (k,) — the circuit's answer in the problem's units
    n, m : int — primal variables and inequality rows

    Returns
    -------
    float
        ``max_B ‖e_B(d)‖∞ / max(ς, max_{i∈B} ((|M||d|)_i + |p_i|))``; ``nan`` for a
        non-finite ``d``.
    """
    d = np.asarray(d, dtype=float).reshape(-1)
    if not np.all(np.isfinite(d)):
        return float("nan")
    if lvi.k == 0:
        return 0.0
    e = np.abs(lvi.error(d))
    terms = np.abs(lvi.M) @ np.abs(d) + np.abs(lvi.p)
    floor = lvi.settle_scale
    worst = 0.0
    for a, b in ((0, n), (n, n + m), (n + m, lvi.k)):
        if b > a:
            worst = max(worst, float(np.max(e[a:b])) / max(floor, float(np.max(terms[a:b]))))
    return worst

"""Adaptive Dormand-Prince 5(4) integration of autonomous circuit ODEs, batched.

The circuit's inputs are held constant while it settles, so its ODE is autonomous,
``ẏ = f(y)``. States carry a leading batch axis (one row per circuit instance); all
instances share one step size (the error norm is the worst instance's). The run stops
when every instance is *quiescent* — ``q(y, f(y)) ≤ settle_tol`` — or at ``t_end``, or
when a work budget (steps, wall time) is spent, or when the state diverges.

Explicit Runge-Kutta steps keep equilibria exactly (all stages vanish where
``f = 0``), so the settled state's accuracy is set by ``settle_tol``, not by the local
error tolerances, which only shape the transient.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

__all__ = ["OdeRun", "integrate"]

# Dormand-Prince 5(4) tableau (Hairer, Nørsett & Wanner, Table 5.2).
_C = np.array([0.0, 1 / 5, 3 / 10, 4 / 5, 8 / 9, 1.0, 1.0])
_A = [
    [],
    [1 / 5],
    [3 / 40, 9 / 40],
    [44 / 45, -56 / 15, 32 / 9],
    [19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729],
    [9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656],
    [35 / 384, 0.0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84],
]
_A_ROWS = [np.array(a, dtype=float) for a in _A]
_B = np.array([35 / 384, 0.0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84, 0.0])
_E = _B - np.array([5179 / 57600, 0.0, 7571 / 16695, 393 / 640, -92097 / 339200, 187 / 2100, 1 / 40])


@dataclass
class OdeRun:
    """Result of :func:`integrate` (time in the ODE's own units).

    Attributes
    ----------
    t : float — time reached
    y : ndarray (B, n) — final state
    f : ndarray (B, n) — ``f(y)`` at the final state
    quiet : ndarray (B,) — quiescence measure at the end
    settle_time : ndarray (B,) — first time each instance was quiescent (nan if never)
    status : str — ``"settled"``, ``"t_end"``, ``"max_steps"``, ``"wall_time"``, ``"diverged"``
    message : str
    steps, rejected, nfev : int — work counters
    ts, ys, qs : list — recorded step points (time, state, quiescence) if requested
    """

    t: float
    y: np.ndarray
    f: np.ndarray
    quiet: np.ndarray
    settle_time: np.ndarray
    status: str
    message: str
    steps: int = 0
    rejected: int = 0
    nfev: int = 0
    ts: list = field(default_factory=list)
    ys: list = field(default_factory=list)
    qs: list = field(default_factory=list)


def _combine(coef, K):
    """``Σ_j coef[j]·K[j]`` elementwise (no BLAS: every batch row gets the same floating-
    point operations, so identical circuit instances stay bit-identical in a batch)."""
    acc = None
    for c, k in zip(coef, K):
        if c != 0.0:
            acc = c * k if acc is None else acc + c * k
    return acc


def _l2(y, f):
    return np.sqrt(np.einsum("...i,...i->...", f, f))


def integrate(fun, y0, *, t_end=np.inf, settle_tol=1e-6, rtol=1e-6, atol=1e-9,
              quiet=None, h0=None, h_max=np.inf, max_steps=200_000, max_wall=np.inf,
              stop_on_settle=True, record=False, diverge_at=1e12, post_step=None) -> OdeRun:
    """Integrate ``ẏ = fun(y)`` from ``y0`` (shape (B, n)) with adaptive DOPRI5.

    Parameters
    ----------
    fun : callable ``(B, n) -> (B, n)``
    y0 : ndarray (B, n)
    t_end : float — stop time (may be ``inf`` when ``stop_on_settle``)
    settle_tol : float — quiescence threshold for ``quiet(y, f)``
    rtol, atol : float — local error tolerances
    quiet : callable ``(y, f) -> (B,)``; default ``‖f‖₂`` per instance
    h0, h_max : float — first and largest step
    max_steps : int — step budget (accepted + rejected)
    max_wall : float — wall-time budget, s
    stop_on_settle : bool — stop when every instance is quiescent
    record : bool — keep every accepted step point
    diverge_at : float — a state entry beyond this magnitude ends the run as diverged
    post_step : callable ``y -> y`` applied after each accepted step (e.g. clamping
        a state at a rail); it must not move a state that ``fun`` holds still.
    """
    qfun = quiet or _l2
    y = np.array(y0, dtype=float, copy=True)
    if y.ndim != 2:
        raise ValueError(f"y0: expected shape (B, n), got {y.shape}")
    t = 0.0
    f = fun(y)
    nfev = 1
    q = qfun(y, f)
    settle = np.where(q <= settle_tol, 0.0, np.nan)
    run = OdeRun(t, y, f, q, settle, "t_end", "", 0, 0, nfev)
    if record:
        run.ts.append(t)
        run.ys.append(y.copy())
        run.qs.append(q.copy())
    if stop_on_settle and np.all(q <= settle_tol):
        run.status, run.message = "settled", "quiescent at t = 0"
        return run
    scale0 = atol + rtol * np.abs(y)
    if h0 is None:
        d0 = np.sqrt(np.mean((y / scale0) ** 2))
        d1 = np.sqrt(np.mean((f / scale0) ** 2))
        h0 = 0.01 * d0 / d1 if d0 > 1e-5 and d1 > 1e-5 else 1e-6
        h0 = min(h0, 0.1)
    h = min(h0, h_max, t_end)
    steps = rejected = 0
    wall0 = time.perf_counter()
    K = np.empty((7,) + y.shape)
    status, message = "t_end", f"reached t_end = {t_end:g}"
    while True:
        if t >= t_end * (1 - 1e-15):
            break
        if steps + rejected >= max_steps:
            status, message = "max_steps", f"step budget of {max_steps} spent at t = {t:.6g}"
            break
        if time.perf_counter() - wall0 > max_wall:
            status, message = "wall_time", f"wall-time budget of {max_wall:g} s spent at t = {t:.6g}"
            break
        h = min(h, t_end - t, h_max)
        K[0] = f
        for s in range(1, 7):
            ys = y + h * _combine(_A_ROWS[s], K)
            K[s] = fun(ys)
        nfev += 6
        y_new = ys  # stage 7 is evaluated at the 5th-order solution (FSAL)
        err_vec = h * _combine(_E, K)
        scale = atol + rtol * np.maximum(np.abs(y), np.abs(y_new))
        err = float(np.sqrt(np.max(np.mean((err_vec / scale) ** 2, axis=-1))))
        if not np.isfinite(err):
            err = 1e10
        if err <= 1.0:
            t += h
            steps += 1
            if post_step is not None:
                y_new = post_step(y_new)
                f = fun(y_new)
                nfev += 1
            else:
                f = K[6].copy()
            y = y_new
            q = qfun(y, f)
            newly = np.isnan(settle) & (q <= settle_tol)
            settle[newly] = t
            if record:
                run.ts.append(t)
                run.ys.append(y.copy())
                run.qs.append(q.copy())
            if not np.all(np.isfinite(y)) or np.max(np.abs(y)) > diverge_at:
                status, message = "diverged", f"state grew beyond {diverge_at:g} at t = {t:.6g}"
                break
            if stop_on_settle and np.all(~np.isnan(settle)):
                status, message = "settled", f"quiescent (≤ {settle_tol:g}) at t = {t:.6g}"
                break
            fac = 0.9 * err ** -0.2 if err > 0 else 5.0
            h *= min(5.0, max(0.2, fac))
        else:
            rejected += 1
            h *= max(0.1, 0.9 * err ** -0.2)
            if h < 1e-14 * max(1.0, t):
                status, message = "max_steps", f"step size underflow at t = {t:.6g}"
                break
    run.t, run.y, run.f, run.quiet, run.settle_time = t, y, f, q, settle
    run.status, run.message = status, message
    run.steps, run.rejected, run.nfev = steps, rejected, nfev
    return run

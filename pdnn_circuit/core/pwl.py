"""Exact piecewise-linear integration of the ideal PDNN, eq. (32).

Between two limiter switchings the ideal circuit is *linear*. With ``S = diag(σ)``,
``σ_i = 1`` where limiter ``i`` passes its input and 0 where it clips to the threshold
``b_i`` (``lo_i`` or ``hi_i``), the normalised dynamics (time ``s = t/λ``) is

    ḋ = J_S d + c_S,   J_S = (I + Mᵀ)(S(I − M) − I),   c_S = (I + Mᵀ)((I − S) b − S p).

The flow over a time ``h`` is exact: ``[d(s+h) − d̄; 1] = expm(h Z_S) [d(s) − d̄; 1]``
with ``d̄`` the least-squares equilibrium of the region (``J_S d̄ ≈ −c_S``) and the
augmented matrix ``Z_S = [[J_S, J_S d̄ + c_S], [0, 0]]`` — valid also when ``J_S`` is
singular (free variables, degenerate constraints: the residual drift stays in). For each region the integrator builds the
dyadic ladder ``P_j = expm(2^j h₀ Z_S)`` (one ``scipy.linalg.expm`` and repeated
squaring), marches with steps ``H = 2^j h₀`` checked at quarter points, and on a
switching bisects on that ladder (matrix–vector products only) to the first grid point
``h₀`` past it. ``h₀ ≈ 10⁻³/‖J_S‖`` so a switching is located to ``10⁻³`` of the fastest
time constant; since the field is continuous across a switching the local error is
``O(h₀²)``. Stiffness costs nothing (the fast modes are integrated exactly), and a
settled state is an exact equilibrium of the final region.

Quiescence is observed as in :mod:`pdnn`: ``q = ‖w ⊙ λḋ‖₂ ≤ tol`` (``w = 1`` by
default; a preconditioned circuit reads out through its unscaling weights). The first
time below ``tol`` is bisected on the same ladder to ``10⁻³`` relative. A ``tol`` below
the rounding floor of ``ḋ`` (``1 ulp·‖I+Mᵀ‖·(1 + ‖I−M‖)·signal scale·max w``) is
raised to it (reported as ``settle_tol``) — unless that would loosen it more than 10⁴-fold:
then the asked ``tol`` stands and an unobservable quiescence ends ``not_settled``.

Limiter states have a small hysteresis ``δ``: a passing limiter counts as clipped only
once its input is ``δ`` beyond the threshold (and vice versa), so rounding noise on an
input that rides exactly on a threshold (a weakly active constraint) cannot chatter.
``δ`` is ``10⁻¹²`` of the signal scale, reduced so that the field error it allows,
``‖I + Mᵀ‖∞ δ``, stays below 1 % of the settling tolerance (but not below 8 ulps).
"""

from __future__ import annotations

import math
import time
from collections import OrderedDict
from dataclasses import dataclass

import numpy as np
from scipy.linalg import expm

from pdnn_circuit.core.lvi import LVI
from pdnn_circuit.core.ode import OdeRun

__all__ = ["integrate_pwl", "PwlRun"]

_LOC = 1e-3          # h₀·‖J‖: switching located to this fraction of the fastest mode
_SETTLE_REL = 1e-3   # settle time bisected to this relative resolution
_CACHE_BYTES = 64e6  # propagator ladders kept (regions revisited by oscillating limiters)
_FLOOR_ULPS = 1.0    # effective tolerance ≥ this many ulps of the field's terms...
_FLOOR_CAP = 1e4     # ...but never raised by more than this factor


@dataclass
class PwlRun(OdeRun):
    """:class:`~pdnn_circuit.core.ode.OdeRun` plus ``switches`` (limiter switchings seen),
    ``regions`` (distinct limiter patterns) and ``expms`` (matrix exponentials computed)."""

    switches: int = 0
    regions: int = 0
    expms: int = 0
    settle_tol: float = 0.0


class _Region:
    """One limiter pattern: its affine field and its propagator ladder."""

    def __init__(self, lvi: LVI, IpMT, pattern, h0_floor, d_scale=1.0, ImM=None):
        k = lvi.k
        M, p = lvi.M, lvi.p
        ImM = np.eye(k) - M if ImM is None else ImM
        pas = pattern == 0
        b = np.where(pattern < 0, lvi.lo, np.where(pattern > 0, lvi.hi, 0.0))
        b = np.where(pas, 0.0, b)
        inner = -np.eye(k)
        inner[pas] += ImM[pas]
        self.J = IpMT @ inner
        self.c = IpMT @ np.where(pas, -p, b)
        self.pattern = pattern
        nrm = float(np.max(np.sum(np.abs(self.J), axis=1))) if k else 0.0
        h0 = _LOC / max(nrm, 1e-12)
        self.h0 = 2.0 ** np.floor(np.log2(max(min(h0, 1.0), h0_floor)))
        # Deviation coordinates about the region's (least-squares) equilibrium: the
        # propagator acts on d − d_eq and on the small residual drift r = J d_eq + c, so
        # the rounding of the ladder (which grows like 2^j ulps) scales with the distance
        # to equilibrium, not with |d| — squaring [[J, c], [0, 0]] from h₀ directly
        # loses the slow modes (measured on DUALC1: a spurious floor ‖ḋ‖ ≈ 4e-6).
        self.d_eq = np.zeros(k)
        if k:
            d_eq = np.linalg.lstsq(self.J, -self.c, rcond=None)[0]
            # a far-away pseudo-equilibrium (nearly singular J) would only add rounding
            if np.all(np.isfinite(d_eq)) and np.max(np.abs(d_eq)) <= 1e6 * max(1.0, d_scale):
                self.d_eq = d_eq
        Z = np.zeros((k + 1, k + 1))
        Z[:k, :k] = self.J
        Z[:k, k] = self.J @ self.d_eq + self.c
        self.Z = Z
        self.ladder = []
        self.views = []  # (A, a) views of the ladder (the integrator's step)
        self.lb = self.ub = None  # the limiter inputs' band in which the pattern holds (set by the integrator)

    def P(self, j):
        """``expm(2^j h₀ Z)`` as ``(A, a)``: ``d ↦ A d + a``."""
        while len(self.ladder) <= j:
            if not self.ladder:
                E = expm(self.h0 * self.Z)
            else:
                prev = self.ladder[-1]
                E = prev @ prev
            self.ladder.append(E)
        return self.ladder[j]

    @property
    def nbytes(self):
        return sum(x.nbytes for x in self.ladder) + self.Z.nbytes * 2


def integrate_pwl(lvi: LVI, d0, *, t_end: float, settle_tol: float, weights=None,
                  max_steps: int = 200_000, max_wall: float = 60.0, record: bool = False,
                  stop_on_settle: bool = True, diverge_at: float = 1e12) -> PwlRun:
    """Integrate the ideal PDNN (normalised time) exactly between limiter switchings.

    Parameters
    ----------
    lvi : LVI
    d0 : array_like (k,) or (1, k) — initial state
    t_end : float — time budget, units of λ
    settle_tol : float — quiescence threshold on ``‖w ⊙ ḋ‖₂``
    weights : array_like (k,), optional — ``w`` (default ones)
    max_steps : int — budget of accepted checkpoints plus bisection probes
    max_wall : float — wall-time budget, s
    record : bool — keep checkpoints (times, states, quiescence)
    stop_on_settle : bool
    diverge_at : float — ``max |d|`` treated as divergence

    Returns
    -------
    PwlRun
        ``status`` ``"settled"``, ``"t_end"``, ``"max_steps"``, ``"wall_time"`` or
        ``"diverged"``; ``y``/``f`` of shape (1, k) like :func:`~pdnn_circuit.core.ode.integrate`.
    """
    k = lvi.k
    M, p, lo, hi = lvi.M, lvi.p, lvi.lo, lvi.hi
    IpMT = np.eye(k) + M.T
    ImM = np.eye(k) - M
    w = np.ones(k) if weights is None else np.asarray(weights, dtype=float)
    d = np.array(d0, dtype=float).reshape(-1).copy()
    if d.shape != (k,):
        raise ValueError(f"d0: expected {k} values, got shape {np.shape(d0)}")
    thr = np.concatenate([lo[np.isfinite(lo)], hi[np.isfinite(hi)], p, [1.0]])
    scale = float(np.max(np.abs(thr)))
    # hysteresis: a wrong pattern within δ of a threshold perturbs the field by at most
    # ‖I + Mᵀ‖∞·δ; keep that (weighted) below 1 % of the settling tolerance, but never
    # below a few ulps of the signal scale
    gain = float(np.max(np.sum(np.abs(IpMT), axis=1))) * float(np.max(np.abs(w)))
    delta = max(8 * np.finfo(float).eps * scale, min(1e-12 * scale, 0.01 * settle_tol / gain))
    # rounding floor of ‖w ⊙ ḋ‖ at an equilibrium: ḋ is a difference of terms of size
    # ‖I + Mᵀ‖·(‖I − M‖ |d| + |p|); a tolerance below ~100 ulps of that is unobservable
    floor = _FLOOR_ULPS * np.finfo(float).eps * gain * scale * (1.0 + float(np.max(np.sum(np.abs(ImM), axis=1))))
    tol_asked = float(settle_tol)
    if tol_asked < floor <= _FLOOR_CAP * tol_asked:
        settle_tol = floor
    else:  # far below the floor: keep it (the run then ends not_settled, not falsely solved)
        settle_tol = tol_asked
    fin_lo, fin_hi = np.isfinite(lo), np.isfinite(hi)
    lo_ = np.where(fin_lo, lo, -np.inf)
    hi_ = np.where(fin_hi, hi, np.inf)

    def field(x):
        e = np.minimum(np.maximum(x - M @ x - p, lo), hi) - x
        return IpMT @ e

    if weights is None:
        def quiet(f):  # = np.linalg.norm(f) for a real vector, with less overhead
            return math.sqrt(f.dot(f))
    else:
        def quiet(f):
            wf = w * f
            return math.sqrt(wf.dot(wf))

    def classify(x, prev=None):
        s = ImM @ x - p
        if prev is None:
            pat = np.where(s < lo_, -1, np.where(s > hi_, 1, 0)).astype(np.int8)
            tie_lo, tie_hi = s == lo_, s == hi_
            if np.any(tie_lo | tie_hi):  # on a threshold: the flow decides
                sd = ImM @ field(x)
                pat[tie_lo & (sd < 0)] = -1
                pat[tie_hi & (sd > 0)] = 1
            return pat
        pat = prev.copy()
        pas = prev == 0
        pat[pas & (s < lo_ - delta)] = -1
        pat[pas & (s > hi_ + delta)] = 1
        pat[(prev < 0) & (s > lo_ + delta)] = 0
        pat[(prev > 0) & (s < hi_ - delta)] = 0
        # a clipped input can also jump straight across to the other threshold
        pat[(prev < 0) & (s > hi_ + delta)] = 1
        pat[(prev > 0) & (s < lo_ - delta)] = -1
        return pat

    cache: OrderedDict = OrderedDict()
    counters = {"expms": 0}

    def region(pat):
        key = pat.tobytes()
        if key in cache:
            cache.move_to_end(key)
            return cache[key]
        r = _Region(lvi, IpMT, pat, h0_floor=1e-300, d_scale=scale, ImM=ImM)
        # the band of classify(·, pat): passing [lo − δ, hi + δ], clipped low (−∞, lo + δ],
        # clipped high [hi − δ, ∞)
        r.lb = np.where(pat == 0, lo_ - delta, np.where(pat < 0, -np.inf, hi_ - delta))
        r.ub = np.where(pat == 0, hi_ + delta, np.where(pat < 0, lo_ + delta, np.inf))
        counters["expms"] += 1
        cache[key] = r
        while len(cache) > 1 and sum(v.nbytes for v in cache.values()) > _CACHE_BYTES:
            cache.popitem(last=False)
        return r

    any_of, max_of = np.logical_or.reduce, np.maximum.reduce  # the ufuncs behind .any(), .max()

    def step(r, j, x):
        views = r.views
        while len(views) <= j:  # (A, a) of the ladder's d ↦ A d + a, as views
            E = r.P(len(views))
            views.append((E[:k, :k], E[:k, k]))
        A, a = views[j]
        return r.d_eq + (A @ (x - r.d_eq) + a)

    def changed(x, r):
        # classify(x, r.pattern) != r.pattern, without building the pattern: the
        # pattern holds while every limiter input lies in its band [lb, ub]
        s = ImM @ x - p
        return bool(any_of(s < r.lb) or any_of(s > r.ub))

    def diverged(x):  # not finite, or beyond diverge_at (NaN fails the comparison)
        return not (max_of(np.abs(x)) <= diverge_at)

    wall0 = time.perf_counter()
    t = 0.0
    f = field(d)
    q = quiet(f)
    settle = np.nan
    run = PwlRun(t, d[None, :], f[None, :], np.array([q]), np.array([np.nan]), "t_end", "", 0, 0, 1,
                 settle_tol=settle_tol)
    ts, ys, qs = run.ts, run.ys, run.qs

    def rec(tt, x, qq):
        if record:
            ts.append(tt)
            ys.append(x[None, :].copy())
            qs.append(np.array([qq]))

    rec(t, d, q)
    if q <= settle_tol:
        settle = 0.0
        if stop_on_settle:
            run.settle_time = np.array([0.0])
            run.status, run.message = "settled", "quiescent at t = 0"
            return run
    pat = classify(d)
    r = region(pat)
    j = 2
    work = 0
    switches = 0
    seen = {pat.tobytes()}
    status, message = "t_end", f"reached t_end = {t_end:g}"
    while True:
        if t >= t_end * (1 - 1e-15):
            break
        if work >= max_steps:
            status, message = "max_steps", f"step budget of {max_steps} spent at t = {t:.6g}"
            break
        if time.perf_counter() - wall0 > max_wall:
            status, message = "wall_time", f"wall-time budget of {max_wall:g} s spent at t = {t:.6g}"
            break
        jq = max(j - 2, 0)
        hq = r.h0 * 2.0 ** jq
        while jq > 0 and t + hq > t_end:  # do not overshoot the budget by much
            jq -= 1
            hq = r.h0 * 2.0 ** jq
        event = None  # ("switch" | "settle", t_a, d_a)
        x, tt = d, t
        for _ in range(4):
            xn = step(r, jq, x)
            work += 1
            if diverged(xn):
                event = ("diverged", tt, x)
                break
            if changed(xn, r):
                event = ("switch", tt, x)
                flagged = (xn, tt + hq)
                break
            fn = r.J @ xn + r.c
            qn = quiet(fn)
            if qn <= settle_tol and np.isnan(settle):
                event = ("settle", tt, x)
                break
            x, tt = xn, tt + hq
            rec(tt, x, qn)
        if event is None:
            d, t = x, tt
            j = jq + 3  # grow: next quarter step doubles
            continue
        kind, ta, xa = event
        if kind == "diverged":
            d, t = xa, ta
            status, message = "diverged", f"state grew beyond {diverge_at:g} at t = {t:.6g}"
            break
        # bisect [ta, ta + hq] on the ladder for the first grid point past the event
        jb = jq
        while jb > 0:
            if kind == "settle" and r.h0 * 2.0 ** jb <= _SETTLE_REL * max(ta, r.h0):
                break
            jb -= 1
            xm = step(r, jb, xa)
            work += 1
            if kind == "switch":
                passed = changed(xm, r)
            else:
                passed = quiet(r.J @ xm + r.c) <= settle_tol
            if not passed:
                xa, ta = xm, ta + r.h0 * 2.0 ** jb
        if kind == "settle" and jb > 0:
            hb = r.h0 * 2.0 ** jb
        else:
            hb = r.h0
            jb = 0
        xb = step(r, jb, xa)
        work += 1
        d, t = xb, ta + hb
        if kind == "switch" and not changed(xb, r):
            # the crossing was not bracketed (an excursion, or rounding of the ladder):
            # move on to the checkpoint that saw it rather than creep in steps of h₀
            d, t = flagged
        f = field(d)
        q = quiet(f)
        rec(t, d, q)
        if kind == "settle" or q <= settle_tol:
            if np.isnan(settle):
                settle = t
            if stop_on_settle:
                status, message = "settled", f"quiescent (≤ {settle_tol:g}) at t = {t:.6g}"
                if settle_tol > tol_asked:
                    message += f" (tol {tol_asked:g} raised to the rounding floor)"
                break
        if changed(d, r):
            newpat = classify(d, pat)
            switches += 1
            pat = newpat
            seen.add(pat.tobytes())
            old_h = r.h0 * 2.0 ** jq
            r = region(pat)
            # restart the step ladder near the last quarter step (at least 4 h₀)
            j = int(max(2, min(60, np.floor(np.log2(max(old_h, r.h0) / r.h0)) + 2)))
        else:
            j = max(jb + 2, 2)
    f = field(d)
    run.t, run.y, run.f = t, d[None, :], f[None, :]
    run.quiet = np.array([quiet(f)])
    run.settle_time = np.array([settle])
    run.status, run.message = status, message
    run.steps, run.nfev = work, work
    run.switches, run.regions, run.expms = switches, len(seen), counters["expms"]
    run.settle_tol = settle_tol
    return run

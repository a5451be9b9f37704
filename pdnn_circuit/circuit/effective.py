"""The projection equation a non-ideal circuit actually solves, read off its components.

With gain errors, offsets, threshold errors and quantised weights (but no saturation,
input clip or slew limit active at the equilibrium), every summer and multiplier is
affine, so the circuit's equilibrium satisfies a perturbed projection equation (31)::

    L_Ω̃(z − (M̃ z + p̃)) = z,     d = D⁻¹(z − δ) / κ

where ``L`` is the limiters' transfer: the projection ``P_Ω̃`` for a hard clip, or with a
soft knee of width κ_n the smooth clip ``lo + κ_n·softplus((x − lo)/κ_n) −
κ_n·softplus((x − hi)/κ_n)`` the emulator's limiters use. Poles, slew limits and overdrive
recovery do not move an equilibrium (every lag rests at its target).

with ``(M̃, p̃, Ω̃, D, δ)`` computed here from the realised component values only — not
from a simulation. :func:`solve_projection` solves it by a semismooth Newton method,
independently of the emulator's ODE, so that the two can be compared.

Derivation (volts, B = 1): ``s = Ã v + ã`` (Σ1, Σ2 with the A multipliers),
``e = G₃ g − G₃d v + o₃`` (Σ3), ``r = Γ̃ e + c_r`` (Σ4, Σ5 with the B multipliers), and
at rest ``r + o_I − v/A₀ = 0``, so ``e = Γ̃⁻¹(v/A₀ − c_r − o_I)``; solving Σ3 for
``g = P(s)`` gives ``P(Ã v + ã) = D v + δ``; substituting ``z = D v + δ`` yields the form
above with ``M̃ = I − Ã D⁻¹`` and ``p̃ = Ã D⁻¹ δ − ã``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


__all__ = ["EffectiveLVI", "effective_lvi", "solve_projection"]


@dataclass(frozen=True)
class EffectiveLVI:
    """Perturbed projection equation of one circuit instance (volts).

    Attributes
    ----------
    M, p : ndarray — ``M̃`` (k, k), ``p̃`` (k,)
    lo, hi : ndarray (k,) — limiter thresholds as built, V
    D : ndarray (k, k) — ``z = D v + δ``
    delta : ndarray (k,)
    kappa : float — V per problem unit
    knee : float — the limiters' soft-knee width, V (0: hard clip)
    """

    M: np.ndarray
    p: np.ndarray
    lo: np.ndarray
    hi: np.ndarray
    D: np.ndarray
    delta: np.ndarray
    kappa: float
    knee: float = 0.0

    def to_d(self, z) -> np.ndarray:
        """Integrator outputs in problem units for a solution ``z``."""
        return np.linalg.solve(self.D, z - self.delta) / self.kappa

    def solve(self, z0=None, *, tol=1e-13, max_iter=100) -> np.ndarray:
        """The solution ``z`` of the perturbed equation with the limiters' own transfer
        (:func:`solve_projection` with this board's knee)."""
        return solve_projection(self.M, self.p, self.lo, self.hi, z0, tol=tol, max_iter=max_iter,
                                knee=self.knee)


def effective_lvi(model, b: int = 0) -> EffectiveLVI:
    """Read ``(M̃, p̃, Ω̃, D, δ)`` off instance ``b`` of a programmed circuit (a
    :class:`~pdnn_circuit.circuit.emulator.CircuitModel`)."""
    R = model.real
    k = model.k
    I = np.eye(k)
    bd = model.board
    GA, cA = bd.GA[b], bd.cA[b]
    GB, cB = bd.GB[b], bd.cB[b]
    hasMd, hasMTe = R.hasMd.astype(float), R.hasMTe.astype(float)
    g2, g3, g5 = R.g2[b], R.g3[b], R.g5[b]
    # s = Ã v + ã
    At = np.diag(g2[:, 0]) - (g2[:, 1] * hasMd)[:, None] * GA
    at = -g2[:, 1] * hasMd * cA - g2[:, 2] * model.p_v + R.o2[b]
    # r = Γ̃ e + c_r
    Gam = np.diag(g5[:, 0]) + (g5[:, 1] * hasMTe)[:, None] * GB
    cr = g5[:, 1] * hasMTe * cB + R.o5[b]
    Gi = np.linalg.inv(Gam)
    # integrator at rest: r + oI − v/(A0) = 0 (scaled by λ_i, which drops out)
    A0 = R.spec.int_dc_gain
    leak = (1.0 / A0) if np.isfinite(A0) else 0.0
    e_const = -Gi @ (cr + R.oI[b])
    # Σ3: e = g3g·g − g3d·v + o3  ->  g = (e + g3d v − o3)/g3g
    D = (np.diag(g3[:, 1]) + leak * Gi) / g3[:, 0][:, None]
    delta = (e_const - R.o3[b]) / g3[:, 0]
    Dinv = np.linalg.inv(D)
    Mt = I - At @ Dinv
    pt = At @ Dinv @ delta - at
    return EffectiveLVI(M=Mt, p=pt, lo=model.lo_v[b].copy(), hi=model.hi_v[b].copy(), D=D,
                        delta=delta, kappa=model.kappa, knee=float(R.spec.lim_knee))


def _limiter(x, lo, hi, knee):
    """The limiters' transfer and its derivative: the projection (knee 0) or the soft clip
    of the emulator (:func:`pdnn_circuit.circuit.emulator` ``_soft_clip``'s formula)."""
    if knee <= 0:
        return np.clip(x, lo, hi), ((x > lo) & (x < hi)).astype(float)
    out, slope = x.copy(), np.ones_like(x)
    fl, fh = np.isfinite(lo), np.isfinite(hi)
    zl = np.where(fl, (x - lo) / knee, 0.0)
    zh = np.where(fh, (x - hi) / knee, 0.0)
    out = np.where(fl, lo + knee * np.logaddexp(0.0, zl), out)
    out = out - np.where(fh, knee * np.logaddexp(0.0, zh), 0.0)
    sig = lambda z: 0.5 * (1.0 + np.tanh(0.5 * z))  # noqa: E731 - the logistic function, overflow-free
    slope = np.where(fl, sig(zl), slope) - np.where(fh, sig(zh), 0.0)
    return out, slope


def solve_projection(M, p, lo, hi, z0=None, *, tol=1e-13, max_iter=100, knee=0.0):
    """Solve ``L_[lo,hi](z − (Mz + p)) = z`` by (semismooth) Newton with backtracking.

    ``L`` is the projection ``P`` (``knee = 0``) or the soft clip of width ``knee`` (V).
    The residual ``F(z) = z − L(z − Mz − p)`` has the (generalised) Jacobian
    ``I − S(I − M)`` with ``S`` the diagonal of the limiters' slopes (1 where unclipped
    for the projection). Returns ``z``; raises ``RuntimeError`` if it does not converge.
    """
    M = np.asarray(M, float)
    k = M.shape[0]
    I = np.eye(k)
    z = np.zeros(k) if z0 is None else np.asarray(z0, float).copy()

    def F(z):
        return z - _limiter(z - M @ z - p, lo, hi, knee)[0]

    f = F(z)
    for _ in range(max_iter):
        nf = np.linalg.norm(f)
        if nf <= tol * max(1.0, np.linalg.norm(z)):
            return z
        w = z - M @ z - p
        S = _limiter(w, lo, hi, knee)[1]
        J = I - S[:, None] * (I - M)
        dz = np.linalg.lstsq(J, -f, rcond=None)[0]
        t = 1.0
        while t > 1e-8:
            zn = z + t * dz
            fn = F(zn)
            if np.linalg.norm(fn) < (1 - 1e-4 * t) * nf:
                break
            t *= 0.5
        z, f = zn, fn
    if np.linalg.norm(f) <= 1e3 * tol * max(1.0, np.linalg.norm(z)):
        return z
    raise RuntimeError(f"Newton did not converge (‖F‖ = {np.linalg.norm(f):.3g})")

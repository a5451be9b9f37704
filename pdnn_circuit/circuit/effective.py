"""The projection equation a non-ideal circuit actually solves, read off its components.

With gain errors, offsets and threshold errors (but no saturation, soft knee or slew
limit active at the equilibrium), every summer and multiplier is affine, so the
circuit's equilibrium satisfies a perturbed projection equation (31)::

    P_Ω̃(z − (M̃ z + p̃)) = z,     d = D⁻¹(z − δ) / κ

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

from pdnn_circuit.circuit.emulator import CircuitModel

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
    """

    M: np.ndarray
    p: np.ndarray
    lo: np.ndarray
    hi: np.ndarray
    D: np.ndarray
    delta: np.ndarray
    kappa: float

    def to_d(self, z) -> np.ndarray:
        """Integrator outputs in problem units for a solution ``z``."""
        return np.linalg.solve(self.D, z - self.delta) / self.kappa


def effective_lvi(model: CircuitModel, b: int = 0) -> EffectiveLVI:
    """Read ``(M̃, p̃, Ω̃, D, δ)`` off instance ``b`` of a programmed circuit."""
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
                        delta=delta, kappa=model.kappa)


def solve_projection(M, p, lo, hi, z0=None, *, tol=1e-13, max_iter=100):
    """Solve ``P_[lo,hi](z − (Mz + p)) = z`` by semismooth Newton with backtracking.

    The residual ``F(z) = z − P(z − Mz − p)`` is piecewise linear; its generalised
    Jacobian is ``I − S(I − M)`` with ``S`` the diagonal of unclipped components.
    Returns ``z``; raises ``RuntimeError`` if it does not converge.
    """
    M = np.asarray(M, float)
    k = M.shape[0]
    I = np.eye(k)
    z = np.zeros(k) if z0 is None else np.asarray(z0, float).copy()

    def F(z):
        return z - np.clip(z - M @ z - p, lo, hi)

    f = F(z)
    for _ in range(max_iter):
        nf = np.linalg.norm(f)
        if nf <= tol * max(1.0, np.linalg.norm(z)):
            return z
        w = z - M @ z - p
        S = ((w > lo) & (w < hi)).astype(float)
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
    raise RuntimeError(f"semismooth Newton did not converge (‖F‖ = {np.linalg.norm(f):.3g})")

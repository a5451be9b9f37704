"""Per-instance component values of a netlist: the circuit as built, drawn from a seed.

A :class:`Realization` holds, for a batch of ``B`` circuit instances of one netlist, every
component's sampled gain errors, offsets, thresholds errors, time constants and
bandwidth poles, laid out as arrays indexed like the components (``Component.index``).
It does not depend on the programmable inputs (``M, p, lo, hi``): the same physical
board is re-programmed at every MPC sample.

Models (per component; ε uniform in ±tolerance, offsets uniform in ± their bound):

* multiplier ``y = sat((1 + ε_m) w x + o_m)``
* summer ``y = sat(Σ_j (1 + ε_j) σ_j x_j + (1 + n_in) V_os)``, σ_j = ±1 nominal signs,
  optional pole ``τ ẏ = y_target − y`` with ``τ = (1 + n_in)/(2π GBW)``
* limiter: thresholds ``lo + δ_lo``, ``hi + δ_hi``; optional soft knee
* integrator ``λ(1 + ε_λ) ḋ = r + V_os − d/A₀``, slew-limited, saturating at the rails
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .netlist import Netlist
from .spec import CircuitSpec

__all__ = ["Realization", "realize"]


@dataclass(frozen=True, eq=False)
class Realization:
    """Sampled component values for ``B`` instances of a netlist (arrays lead with B).

    Attributes (k = neurons)
    ------------------------
    gmA, omA, gsA : (B, k, k) — A multipliers' gain factor and offset (V), Σ1 input gains
    o1 : (B, k) — Σ1 (``Md``) output offset, V
    g2 : (B, k, 3) — Σ2 (``s``) gain factors of inputs ``d, Md, p``; o2 : (B, k)
    dlo, dhi : (B, k) — limiter threshold errors, V
    g3 : (B, k, 2) — Σ3 (``e``) gain factors of inputs ``g, d``; o3 : (B, k)
    gmB, omB, gsB : (B, k, k) — B multipliers and Σ4 (``MTe``) input gains; o4 : (B, k)
    g5 : (B, k, 2) — Σ5 (``r``) gain factors of inputs ``e, MTe``; o5 : (B, k)
    lam_ratio : (B, k) — each integrator's λ_i / λ
    oI : (B, k) — integrator input offsets, V
    tau : (B, 5, k) — summer output poles (Md, s, e, MTe, r) in units of λ (0: none)
    hasMd, hasMTe : (k,) bool — whether neuron i has the Σ1 / Σ4 summer
    spec : CircuitSpec; seed : int or None; B : int
    """

    spec: CircuitSpec
    seed: object
    B: int
    maskA: np.ndarray
    maskB: np.ndarray
    hasMd: np.ndarray
    hasMTe: np.ndarray
    gmA: np.ndarray
    omA: np.ndarray
    gsA: np.ndarray
    o1: np.ndarray
    g2: np.ndarray
    o2: np.ndarray
    dlo: np.ndarray
    dhi: np.ndarray
    g3: np.ndarray
    o3: np.ndarray
    gmB: np.ndarray
    omB: np.ndarray
    gsB: np.ndarray
    o4: np.ndarray
    g5: np.ndarray
    o5: np.ndarray
    lam_ratio: np.ndarray
    oI: np.ndarray
    tau: np.ndarray
    noise_gain: np.ndarray = field(repr=False)

    @property
    def k(self) -> int:
        return int(self.maskA.shape[0])

    @property
    def has_bandwidth(self) -> bool:
        return bool(np.any(self.tau > 0))

    def instance(self, b: int) -> "Realization":
        """The single instance ``b`` of the batch (B = 1)."""
        kw = {}
        for name in self.__dataclass_fields__:
            v = getattr(self, name)
            if name in ("maskA", "maskB", "hasMd", "hasMTe", "spec", "seed", "noise_gain"):
                kw[name] = v
            elif name == "B":
                kw[name] = 1
            else:
                kw[name] = v[b:b + 1]
        return Realization(**kw)


def realize(netlist: Netlist, spec: CircuitSpec, seed=0, batch: int = 1) -> Realization:
    """Draw the component values of ``batch`` instances of ``netlist`` from ``seed``.

    The structure (which multipliers and summers exist, each summer's inputs) is read
    from the netlist's components; the sampling order is fixed, so the same
    ``(netlist, spec, seed, batch)`` always gives the same circuit.
    """
    if not isinstance(netlist, Netlist):
        raise TypeError(f"netlist: expected a Netlist, got {type(netlist).__name__}")
    B = int(batch)
    if B < 1:
        raise ValueError(f"batch: must be ≥ 1, got {batch!r}")
    k = netlist.k
    maskA = np.zeros((k, k), dtype=bool)
    maskB = np.zeros((k, k), dtype=bool)
    hasMd = np.zeros(k, dtype=bool)
    hasMTe = np.zeros(k, dtype=bool)
    n_in = np.zeros((5, k))
    role_row = {r: i for i, r in enumerate(("Md", "s", "e", "MTe", "r"))}
    for comp in netlist.components:
        if comp.kind == "multiplier":
            (maskA if comp.name.startswith("mulA") else maskB)[comp.index] = True
        elif comp.kind == "summer":
            role = comp.param("role")
            n_in[role_row[role], comp.index[0]] = len(comp.inputs)
            if role == "Md":
                hasMd[comp.index] = True
            elif role == "MTe":
                hasMTe[comp.index] = True
    noise_gain = 1.0 + n_in  # unit-weight summing amplifiers
    rng = np.random.default_rng(seed)

    def rel(tol, shape):
        if tol == 0:
            return np.ones(shape)
        return 1.0 + rng.uniform(-tol, tol, size=shape)

    def off(bound, shape):
        if bound == 0:
            return np.zeros(shape)
        return rng.uniform(-bound, bound, size=shape)

    s = spec
    kk, kv = (B, k, k), (B, k)
    gmA = rel(s.mul_gain_tol, kk)
    omA = off(s.mul_offset, kk) * maskA
    gsA = rel(s.sum_gain_tol, kk)
    o1 = off(s.sum_offset, kv) * noise_gain[0] * hasMd
    g2 = rel(s.sum_gain_tol, (B, k, 3))
    o2 = off(s.sum_offset, kv) * noise_gain[1]
    dlo = off(s.lim_threshold_tol, kv)
    dhi = off(s.lim_threshold_tol, kv)
    g3 = rel(s.sum_gain_tol, (B, k, 2))
    o3 = off(s.sum_offset, kv) * noise_gain[2]
    gmB = rel(s.mul_gain_tol, kk)
    omB = off(s.mul_offset, kk) * maskB
    gsB = rel(s.sum_gain_tol, kk)
    o4 = off(s.sum_offset, kv) * noise_gain[3] * hasMTe
    g5 = rel(s.sum_gain_tol, (B, k, 2))
    o5 = off(s.sum_offset, kv) * noise_gain[4]
    lam_ratio = rel(s.lam_tol, kv)
    oI = off(s.int_offset, kv)
    if np.isfinite(s.gbw):
        tau1 = noise_gain / (2 * np.pi * s.gbw) / s.lam  # units of λ
        tau = np.broadcast_to(tau1 * (n_in > 0), (B, 5, k)).copy()
    else:
        tau = np.zeros((B, 5, k))
    return Realization(spec=spec, seed=seed, B=B, maskA=maskA, maskB=maskB, hasMd=hasMd, hasMTe=hasMTe,
                       gmA=gmA, omA=omA, gsA=gsA, o1=o1, g2=g2, o2=o2, dlo=dlo, dhi=dhi, g3=g3, o3=o3,
                       gmB=gmB, omB=omB, gsB=gsB, o4=o4, g5=g5, o5=o5, lam_ratio=lam_ratio, oI=oI,
                       tau=tau, noise_gain=noise_gain)

"""Signal scaling: problem units → volts, and the headroom of every net.

The circuit is homogeneous in its signals: scaling ``d, p, lo, hi`` by κ (V per problem
unit) scales every net by κ and leaves the weights ``M`` (dimensionless multiplier
gains) unchanged, so the equilibrium becomes ``κ d*``. "auto" scaling picks the largest
κ that keeps the peak net of the *ideal* circuit's transient (from d = 0) within
``headroom × rail``: the largest signals, hence the smallest relative effect of the
offsets. Infinite thresholds (the "+∞" dual bound) become the rail.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pdnn_circuit.circuit.roles import NET_ROLES
from pdnn_circuit.core.lvi import LVI, project

__all__ = ["ideal_nets", "net_peaks", "choose_scale", "Headroom", "NET_ROLES"]


def ideal_nets(lvi: LVI, D: np.ndarray) -> dict:
    """Every net family of the ideal circuit at states ``D`` (T, k), problem units.

    Multiplier families give the largest output per neuron, ``max_j |M_ij d_j|`` and
    ``max_j |M_ji e_j|`` (shape (T, k)).
    """
    D = np.atleast_2d(D)
    M, p = lvi.M, lvi.p
    Md = D @ M.T
    s = D - Md - p
    g = project(s, lvi.lo, lvi.hi)
    e = g - D
    MTe = e @ M
    r = e + MTe
    absM = np.abs(M)
    mA = np.max(absM[None, :, :] * np.abs(D)[:, None, :], axis=2)
    mB = np.max(absM.T[None, :, :] * np.abs(e)[:, None, :], axis=2)
    nets = {"d": D, "mA": mA, "Md": Md, "s": s, "g": g, "e": e, "mB": mB, "MTe": MTe, "r": r}
    return {role: nets[role] for role in NET_ROLES}


def net_peaks(nets: dict) -> dict:
    """Peak |value| of each net family over time and neurons."""
    return {k: float(np.max(np.abs(v))) if v.size else 0.0 for k, v in nets.items()}


def choose_scale(lvi: LVI, rail: float, headroom: float = 0.5, *, tol: float = 1e-6):
    """κ (V per unit) for "auto" scaling, and the ideal run's peaks (problem units).

    Runs the ideal PDNN (eq. (32)) from d = 0 to quiescence, evaluates every net at every
    step point, and returns ``κ = headroom·rail / max peak`` (κ = 1 when ``rail`` is
    infinite) together with the per-family peaks.
    """
    from pdnn_circuit.core.ideal import ideal_transient

    run = ideal_transient(lvi, tol=tol, record=True, max_steps=50_000, max_wall=20.0)
    D = np.asarray(run.ys)[:, 0, :]
    peaks = net_peaks(ideal_nets(lvi, D))
    # finite thresholds are signals too (sources feeding the limiters)
    fin = np.concatenate([lvi.lo[np.isfinite(lvi.lo)], lvi.hi[np.isfinite(lvi.hi)], lvi.p])
    peaks["sources"] = float(np.max(np.abs(fin))) if fin.size else 0.0
    top = max(peaks.values())
    if not np.isfinite(rail) or top == 0.0:
        return 1.0, peaks
    return headroom * rail / top, peaks


@dataclass(frozen=True)
class Headroom:
    """Which nets of a circuit run came within a margin of the rails.

    Attributes
    ----------
    rail : float — V
    peaks : dict — peak |V| per net family over the run
    saturated : list of str — net names (1-based) that reached the rail
    """

    rail: float
    peaks: dict
    saturated: list

    def to_dict(self) -> dict:
        return {"rail_V": self.rail if np.isfinite(self.rail) else None,
                "peak_V": self.peaks, "saturated_nets": self.saturated}

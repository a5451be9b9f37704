"""Linear variational inequality (LVI) of a QP, eqs. (29)-(31) of Li et al. (2016).

A convex QP ``min ½uᵀWu + cᵀu s.t. Eu ≤ b, lb ≤ u ≤ ub`` is equivalent to the
LVI: find ``d* ∈ Ω`` with ``(d − d*)ᵀ(M d* + p) ≥ 0`` for all ``d ∈ Ω``, where

    d = [u; y],  M = [[W, Eᵀ], [−E, 0]],  p = [c; b],
    Ω = {d : d⁻ ≤ d ≤ d⁺},  d⁻ = [lb; 0],  d⁺ = [ub; +∞],

and ``y`` are the multipliers of ``Eu ≤ b``. The LVI holds iff the piecewise-linear
projection equation (31) ``P_Ω(d − (Md + p)) = d`` holds.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["LVI", "project"]


def project(x: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """Piecewise-linear projection ``P_Ω`` onto the box ``[lo, hi]`` (paper's limiter).

    Parameters
    ----------
    x : ndarray, shape (..., k)
        Values to clip.
    lo, hi : ndarray, shape (k,)
        Lower and upper thresholds (``±inf`` allowed).

    Returns
    -------
    ndarray, shape (..., k)
        ``min(max(x, lo), hi)`` componentwise.
    """
    return np.minimum(np.maximum(x, lo), hi)


@dataclass(frozen=True)
class LVI:
    """The LVI ``(M, p, d⁻, d⁺)`` of a QP (eq. (29)-(30)).

    Attributes
    ----------
    M : ndarray, shape (k, k)
        ``[[W, Eᵀ], [−E, 0]]``.
    p : ndarray, shape (k,)
        ``[c; b]``.
    lo, hi : ndarray, shape (k,)
        Box ``Ω``: ``d⁻ = [lb; 0]``, ``d⁺ = [ub; +inf]``.
    n : int
        Number of primal variables (the first ``n`` entries of ``d``).
    """

    M: np.ndarray
    p: np.ndarray
    lo: np.ndarray
    hi: np.ndarray
    n: int

    @property
    def k(self) -> int:
        """Dimension of ``d`` (number of neurons), ``n + m``."""
        return int(self.p.shape[0])

    @property
    def m(self) -> int:
        """Number of inequality rows (dual variables)."""
        return self.k - self.n

    @property
    def data_scale(self) -> float:
        """``max(max |M_ij|, max |p_i|)``: the magnitude of the problem's data (its units)."""
        a = float(np.max(np.abs(self.M))) if self.M.size else 0.0
        b = float(np.max(np.abs(self.p))) if self.p.size else 0.0
        return max(a, b)

    @property
    def settle_scale(self) -> float:
        """``ς = min(1, data_scale)`` (1 for all-zero data): the settling test is
        ``‖λḋ‖₂ ≤ tol·ς``.

        The absolute test ``‖λḋ‖₂ ≤ tol`` is kept for problems whose data are of order
        one or larger; on a problem whose data are all small (``W = 10⁻⁷ I``) it would hold
        at once, far from the solution, since ``λḋ`` is of the data's size. Scaling the
        threshold by the data's magnitude makes ``tol`` relative there, as a solver's
        relative tolerance (OSQP's ``eps_rel``) does; it never loosens the absolute test.
        """
        d = self.data_scale
        return 1.0 if d == 0.0 else min(1.0, d)

    def F(self, d: np.ndarray) -> np.ndarray:
        """The limiter input ``d − (Md + p)`` (the paper's ``F(d) − p``), shape (..., k)."""
        return d - (d @ self.M.T + self.p)

    def error(self, d: np.ndarray) -> np.ndarray:
        """``e(d) = P_Ω(d − (Md + p)) − d``; zero exactly at a solution (eq. (31))."""
        return project(self.F(d), self.lo, self.hi) - d

    def residual(self, d: np.ndarray) -> float | np.ndarray:
        """Projection residual ``‖P_Ω(d − (Md + p)) − d‖∞``.

        Needs no reference solution: it is zero iff ``d`` solves the LVI (31), and by
        Theorem 1 it bounds the distance to the solution, ``ρ‖d − d*‖² ≤ ‖e(d)‖²``.
        Returns a float for ``d`` of shape (k,), an array for a batch (..., k).
        """
        r = np.max(np.abs(self.error(d)), axis=-1)
        return float(r) if np.ndim(r) == 0 else r

    def rhs(self, d: np.ndarray, gamma: float = 1.0) -> np.ndarray:
        """Right-hand side of the PDNN, eq. (32): ``γ (I + Mᵀ) e(d)``."""
        e = self.error(d)
        return gamma * (e + e @ self.M)

    def to_dict(self) -> dict:
        """JSON-ready dictionary (``inf`` rendered as ``None``)."""

        def _vec(v):
            return [None if not np.isfinite(x) else float(x) for x in v]

        return {
            "k": self.k,
            "n": self.n,
            "M": self.M.tolist(),
            "p": self.p.tolist(),
            "lo": _vec(self.lo),
            "hi": _vec(self.hi),
        }

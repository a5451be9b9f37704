"""Preconditioning: scale a QP before it is programmed onto the circuit.

The PDNN's settling time in units of λ and the signal range its nets need both grow
with the conditioning of ``M = [[W, Aᵀ], [−A, 0]]`` (``A = [E; Aeq]``). Programming the
circuit with a *scaled* problem is free in hardware (it only changes the programmed
weights and sources) and is undone on the read-out. We use the scaling of OSQP
(Stellato et al., 2020, §5.1): modified Ruiz equilibration of the KKT matrix

    K = [[W, Aᵀ], [A, 0]]  →  diag(D, Ē) K diag(D, Ē)

with every row/column ∞-norm driven towards 1, interleaved with a cost scaling ``σ``.
The scaled QP is

    W̃ = σ D W D,  c̃ = σ D c,  Ẽ = Ē_E E D,  b̃ = Ē_E b,  Ãeq = Ē_eq Aeq D,  b̃eq = Ē_eq beq,
    l̃b = lb / D,  ũb = ub / D,

and its circuit output unscales as ``u = D ũ``, ``y = Ē_E ỹ / σ``, ``ν = Ē_eq ν̃ / σ``.
Its LVI matrix is ``M̃ = T [[σW, Aᵀ], [−A, 0]] T`` with ``T = diag(D, Ē)``: a symmetric
diagonal scaling, so the PDNN's Theorem 1 still applies to it.

Default rule (see :func:`should_precondition`): ``peer`` always preconditions;
``solve`` preconditions when asked (``precondition=True``), or with ``"auto"`` when the
cheap estimate :func:`imbalance` of the KKT matrix (ratio of the largest to the smallest
row ∞-norm, together with the spread of ``|W|``'s diagonal) exceeds
``AUTO_THRESHOLD``. The paper's MPC QPs (imbalance ≈ 10) are left untouched.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from pdnn_circuit.core.qp import QP

__all__ = ["Preconditioned", "precondition", "imbalance", "should_precondition",
           "AUTO_THRESHOLD", "lvi_report"]

AUTO_THRESHOLD = 100.0
"""``"auto"`` preconditions when :func:`imbalance` exceeds this (a ratio of norms)."""

_SCALE_MIN, _SCALE_MAX = 1e-4, 1e4  # OSQP's bounds on each Ruiz step and on σ


def _kkt(qp: QP) -> np.ndarray:
    A = np.vstack([qp.E, qp.Aeq])
    n, m = qp.n, A.shape[0]
    K = np.zeros((n + m, n + m))
    K[:n, :n] = qp.W
    K[:n, n:] = A.T
    K[n:, :n] = A
    return K


def imbalance(qp: QP) -> float:
    """Cheap conditioning estimate: max/min nonzero row ∞-norm of the KKT matrix.

    A row of zeros (a variable that appears nowhere) is ignored. Cost: one pass over
    ``W, E, Aeq``; no factorisation.
    """
    K = _kkt(qp)
    r = np.max(np.abs(K), axis=1)
    r = r[r > 0]
    if r.size == 0:
        return 1.0
    return float(r.max() / r.min())


def should_precondition(qp: QP, precondition) -> bool:
    """Resolve ``precondition`` (True/False/"auto") for a problem."""
    if isinstance(precondition, str):
        if precondition != "auto":
            raise ValueError(f"precondition: expected True, False or 'auto', got {precondition!r}")
        return imbalance(qp) > AUTO_THRESHOLD
    if precondition is None:
        return False
    return bool(precondition)


def lvi_report(lvi) -> dict:
    """Norms and condition numbers of an LVI's ``M`` that set the circuit's speed.

    ``norm_M`` (2-norm), ``cond_M`` (2-norm condition number; inf when singular),
    ``stiffness``: ``‖(I+Mᵀ)M‖₂``, the fastest rate of eq. (32) (explicit integrators
    need steps ≲ 1/stiffness), and ``row_ratio``: max/min row ∞-norm of ``M``.
    """
    M = lvi.M
    k = M.shape[0]
    sv = np.linalg.svd(M, compute_uv=False) if k else np.zeros(0)
    rows = np.max(np.abs(M), axis=1) if k else np.zeros(0)
    rows = rows[rows > 0]
    return {
        "norm_M": float(sv[0]) if sv.size else 0.0,
        "cond_M": float(sv[0] / sv[-1]) if sv.size and sv[-1] > 1e-14 * sv[0] else float("inf"),
        "stiffness": float(np.linalg.norm((np.eye(k) + M.T) @ M, 2)) if k else 0.0,
        "row_ratio": float(rows.max() / rows.min()) if rows.size else 1.0,
    }


@dataclass(frozen=True, eq=False)
class Preconditioned:
    """A scaled QP and the factors that map its circuit output back.

    Attributes
    ----------
    qp : QP — the original problem
    scaled : QP — the problem programmed onto the circuit
    D : ndarray (n,) — variable scaling, ``u = D ũ``
    Ee : ndarray (m,) — row scaling of ``E``
    Eq : ndarray (meq,) — row scaling of ``Aeq``
    sigma : float — cost scaling
    iterations : int — Ruiz iterations run
    report : dict — ``before``/``after`` :func:`lvi_report` of the two LVIs
    """

    qp: QP
    scaled: QP
    D: np.ndarray
    Ee: np.ndarray
    Eq: np.ndarray
    sigma: float
    iterations: int
    report: dict = field(default_factory=dict)

    @property
    def T(self) -> np.ndarray:
        """Diagonal of ``T`` with ``d = T d̃ / [1; σ]``: the state map of the LVIs."""
        return np.concatenate([self.D, self.Ee / self.sigma, self.Eq / self.sigma])

    def unscale(self, d) -> np.ndarray:
        """Circuit state ``d̃ = [ũ; ỹ; ν̃]`` of the scaled problem → ``d = [u; y; ν]``.

        Works on a trajectory (..., k) too.
        """
        return np.asarray(d, dtype=float) * self.T

    def scale(self, d) -> np.ndarray:
        """Inverse of :meth:`unscale` (e.g. for a warm start ``d0``)."""
        return np.asarray(d, dtype=float) / self.T

    def to_dict(self) -> dict:
        from pdnn_circuit.core.solution import jsonable

        return jsonable({"sigma": self.sigma, "iterations": self.iterations,
                          "D_range": [float(self.D.min()), float(self.D.max())],
                          "E_range": ([float(np.min(np.r_[self.Ee, self.Eq])),
                                       float(np.max(np.r_[self.Ee, self.Eq]))]
                                      if self.Ee.size + self.Eq.size else None),
                          **self.report})


def precondition(qp: QP, *, iterations: int = 25, cost_scaling: bool = False,
                 report: bool = True) -> Preconditioned:
    """Ruiz-equilibrate a QP's KKT matrix and scale its cost (OSQP's scheme).

    Parameters
    ----------
    qp : QP
    iterations : int, default 25
        Ruiz sweeps (OSQP uses 10; a few more balance the small peer problems better at
        negligible cost).
    cost_scaling : bool, default True
        Scale the objective by ``σ = 1 / max(mean col-∞-norm of W̃, ‖c̃‖∞)`` after each
        sweep (bounded to [1e-4, 1e4]).
    report : bool, default True
        Compute :func:`lvi_report` before and after (an SVD of each ``M``).

    Returns
    -------
    Preconditioned

    Examples
    --------
    >>> qp = QP([[1e4, 0.0], [0.0, 1.0]], [1.0, 1.0])
    >>> pre = precondition(qp)
    >>> np.allclose(pre.unscale(pre.scaled.to_lvi().p * 0)[:2], 0)
    True
    """
    if not isinstance(qp, QP):
        raise TypeError(f"qp: expected a QP, got {type(qp).__name__}")
    iterations = int(iterations)
    if iterations < 0:
        raise ValueError(f"iterations: must be ≥ 0, got {iterations}")
    n, m, me = qp.n, qp.m, qp.meq
    W, c = qp.W.copy(), qp.c.copy()
    A = np.vstack([qp.E, qp.Aeq])
    D = np.ones(n)
    Er = np.ones(m + me)
    sigma = 1.0
    for _ in range(iterations):
        # column ∞-norms of the current KKT matrix [[σ W, Aᵀ], [A, 0]]
        cw = np.max(np.abs(W), axis=0) if n else np.zeros(0)
        ca = np.max(np.abs(A), axis=0) if A.shape[0] else np.zeros(n)
        col_u = np.maximum(cw, ca)
        col_y = np.max(np.abs(A), axis=1) if A.shape[0] else np.zeros(0)
        du = np.where(col_u > 0, 1.0 / np.sqrt(np.where(col_u > 0, col_u, 1.0)), 1.0)
        dy = np.where(col_y > 0, 1.0 / np.sqrt(np.where(col_y > 0, col_y, 1.0)), 1.0)
        du = np.clip(du, _SCALE_MIN, _SCALE_MAX)
        dy = np.clip(dy, _SCALE_MIN, _SCALE_MAX)
        W = du[:, None] * W * du[None, :]
        c = du * c
        A = dy[:, None] * A * du[None, :]
        D *= du
        Er *= dy
        if cost_scaling:
            wn = float(np.mean(np.max(np.abs(W), axis=0))) if n else 0.0
            cn = float(np.max(np.abs(c))) if n else 0.0
            g = max(wn, cn)
            g = 1.0 if g < 1e-12 else 1.0 / g
            g = min(max(g, _SCALE_MIN), _SCALE_MAX)
            W *= g
            c *= g
            sigma *= g
    Ee, Eq = Er[:m], Er[m:]
    scaled = QP(W=0.5 * (W + W.T), c=c,
                E=A[:m] if m else None, b=Ee * qp.b if m else None,
                lb=qp.lb / D, ub=qp.ub / D,
                Aeq=A[m:] if me else None, beq=Eq * qp.beq if me else None)
    rep = {}
    if report:
        rep = {"before": lvi_report(qp.to_lvi()), "after": lvi_report(scaled.to_lvi())}
    return Preconditioned(qp=qp, scaled=scaled, D=D, Ee=Ee, Eq=Eq, sigma=sigma,
                          iterations=iterations, report=rep)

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

Programming within the multipliers' range (:func:`equilibrate`) works on the LVI itself:
for any positive diagonal ``T`` and any ``c > 0`` the projection equation
``P_Ω(d − (Md + p)) = d`` has the solutions ``d = T d̃`` of

    P_Ω̃(d̃ − (M̃ d̃ + p̃)) = d̃,   M̃ = c T M T,  p̃ = c T p,  Ω̃ = [lo / T, hi / T]

(a box maps to a box, and each row of the projection equation keeps its solutions when
its step is multiplied by the positive ``c T_i²``). ``T`` comes from Ruiz sweeps over
``|M|`` (the same steps as :func:`precondition`, whose KKT matrix has the same absolute
values) that only attenuate; ``c`` brings the largest weight within the bound. The
congruence keeps ``M̃`` monotone (``xᵀM̃x = c (Tx)ᵀM(Tx)``), so Theorem 1 still applies.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from pdnn_circuit.core.qp import QP

__all__ = ["Preconditioned", "precondition", "imbalance", "should_precondition",
           "AUTO_THRESHOLD", "lvi_report", "Equilibrated", "equilibrate"]

AUTO_THRESHOLD = 100.0
"""``"auto"`` preconditions when :func:`imbalance` exceeds this (a ratio of norms)."""

_SCALE_MIN, _SCALE_MAX = 1e-4, 1e4  # OSQP's bounds on each Ruiz step and on σ


def _ruiz_factor(norms: np.ndarray) -> np.ndarray:
    """One Ruiz sweep's scaling of rows/columns with ∞-norms ``norms``: ``1/√norm``
    (1 for an empty row), bounded to OSQP's ``[1e-4, 1e4]``."""
    f = np.where(norms > 0, 1.0 / np.sqrt(np.where(norms > 0, norms, 1.0)), 1.0)
    return np.clip(f, _SCALE_MIN, _SCALE_MAX)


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
        du = _ruiz_factor(col_u)
        dy = _ruiz_factor(col_y)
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


@dataclass(frozen=True, eq=False)
class Equilibrated:
    """An LVI programmed as ``M̃ = c T M T``, ``p̃ = c T p``, ``Ω̃ = Ω / T`` (see the module
    notes), and the map of its solution back: ``d = T d̃``.

    Attributes
    ----------
    problem : LVI — the LVI as posed
    lvi : LVI — the equilibrated LVI (what is programmed)
    T : ndarray (k,) — the state map ``d = T d̃``, ``0 < T_i ≤ 1`` with ``max T = 1``
    c : float — the common step, ``0 < c ≤ 1``
    target : float — the bound asked for, ``|M̃_ij| ≤ target`` (``inf``: none)
    sweeps : int — Ruiz sweeps run
    """

    problem: object
    lvi: object
    T: np.ndarray
    c: float
    target: float
    sweeps: int

    def unscale(self, d) -> np.ndarray:
        """Circuit state ``d̃`` (programmed units) → ``d = T d̃`` (the problem's units);
        works on a trajectory (..., k) too."""
        return np.asarray(d, dtype=float) * self.T

    def scale(self, d) -> np.ndarray:
        """Inverse of :meth:`unscale` (e.g. a warm start ``d0`` into programmed units)."""
        return np.asarray(d, dtype=float) / self.T

    def quiescence_tol(self, tol: float) -> float:
        """The tolerance for the programmed LVI's quiescence test ``‖λḋ̃‖₂ ≤ tol̃·ς̃`` that
        implies the problem's ``‖λḋ‖₂ ≤ tol·ς`` (``ς`` each LVI's
        :attr:`~pdnn_circuit.core.lvi.LVI.settle_scale`): since ``T ≤ 1``,
        ``‖λḋ‖₂ = ‖T ⊙ λḋ̃‖₂ ≤ ‖λḋ̃‖₂``, so ``tol̃ = tol·ς/ς̃``."""
        return float(tol) * self.problem.settle_scale / self.lvi.settle_scale

    def to_dict(self) -> dict:
        return {"c": self.c, "target": self.target, "sweeps": self.sweeps,
                "T_range": [float(self.T.min()), float(self.T.max())] if self.T.size else None,
                "max_abs_weight_problem": _max_abs(self.problem.M),
                "max_abs_weight_programmed": _max_abs(self.lvi.M)}


def _max_abs(M) -> float:
    return float(np.max(np.abs(M))) if np.size(M) else 0.0


RUIZ_RTOL = 1e-3
""":func:`equilibrate` stops its sweeps once no factor of ``T`` moves by more than this
(relative); the common step ``c`` then fits the weights exactly."""


def equilibrate(lvi, target: float = 1.0, *, iterations: int = 25) -> Equilibrated:
    """Scale an LVI so that every weight satisfies ``|M̃_ij| ≤ target``, attenuating only
    the rows that need it.

    Ruiz sweeps over ``|M|`` (the absolute KKT matrix, as in :func:`precondition`), each
    multiplying ``T_i`` by ``√(target / ‖row i‖∞)`` but keeping ``T_i ≤ 1``: the rows above
    ``target`` are attenuated towards ∞-norm ``target`` and no row is amplified beyond the
    problem as posed; then ``T`` is normalised to ``max T = 1`` and the common step
    ``c ≤ 1`` brings the largest weight to ``target`` at most. A problem
    whose weights already fit is returned as posed (``T = 1``, ``c = 1``).

    Full (two-sided) equilibration is not used: it also amplifies rows with small
    coefficients (on the paper's circle QP a dual row by ``c T_i² ≈ 4·10⁴``), so their
    limiter inputs grow by as much and the signal scale that keeps them inside the rails
    shrinks the solution's share of the voltage range by the same factor.

    Parameters
    ----------
    lvi : LVI
        The problem ``(M, p, lo, hi)``.
    target : float, default 1
        The bound on ``|M̃_ij|`` (e.g. the multipliers' range), > 0; ``inf``: none (the
        problem is returned as posed).
    iterations : int, default 25
        Largest number of sweeps (they stop once ``T`` moves by less than
        :data:`RUIZ_RTOL`).

    Returns
    -------
    Equilibrated

    Examples
    --------
    >>> from pdnn_circuit.core.qp import QP
    >>> eq = equilibrate(QP([[8.0, 0.0], [0.0, 0.5]], [1.0, -1.0]).to_lvi())
    >>> [round(float(t), 4) for t in eq.T], round(float(eq.lvi.M[0, 0]), 12), round(float(eq.lvi.M[1, 1]), 12)
    ([0.3536, 1.0], 1.0, 0.5)
    """
    from pdnn_circuit.core.lvi import LVI

    if not isinstance(lvi, LVI):
        raise TypeError(f"lvi: expected an LVI, got {type(lvi).__name__}")
    target = float(target)
    if not target > 0:  # NaN fails this too
        raise ValueError(f"target: must be a number > 0, got {target!r}")
    iterations = int(iterations)
    if iterations < 0:
        raise ValueError(f"iterations: must be ≥ 0, got {iterations}")
    k = lvi.k
    if not np.isfinite(target):  # no range to fit: the problem as posed
        return Equilibrated(problem=lvi, lvi=lvi, T=np.ones(k), c=1.0, target=target, sweeps=0)
    hit = _EQ_LAST.get("last")  # one tuple, so that threads see a consistent entry
    if (hit is not None and hit[1] == target and hit[2] == iterations and hit[0].shape == lvi.M.shape
            and np.array_equal(hit[0], lvi.M)):
        # the same weights as the previous call (a closed loop's samples): the same scaling
        return _equilibrated(lvi, hit[3].copy(), hit[4], target, hit[5])
    A = np.abs(np.asarray(lvi.M, dtype=float))
    T = np.ones(k)
    sweeps = 0
    if k:
        for sweeps in range(1, iterations + 1):
            S = T[:, None] * A * T[None, :]
            # a Ruiz step towards ∞-norm target, but T ≤ 1: an attenuated row may recover
            # (up to as posed), a row that fits is never amplified
            new = np.minimum(1.0, T * _ruiz_factor(np.maximum(np.max(S, axis=0), np.max(S, axis=1)) / target))
            done = np.allclose(new, T, rtol=RUIZ_RTOL, atol=0.0)
            T = new
            if done:
                break
        T = T / np.max(T)  # the same M̃ (c absorbs it); T ≤ 1 makes ‖λḋ̃‖ bound the read-out's motion
    peak = float(np.max(T[:, None] * A * T[None, :])) if k else 0.0
    c = min(1.0, target / peak) if peak > 0 else 1.0
    M = c * (T[:, None] * lvi.M * T[None, :]) if c != 1.0 or np.any(T != 1.0) else lvi.M
    while k and np.max(np.abs(M)) > target:  # rounding: at most an ulp or two above
        c = float(np.nextafter(c, 0.0))
        M = c * (T[:, None] * lvi.M * T[None, :])
    c = 1.0 if M is lvi.M else float(c)
    _EQ_LAST["last"] = (np.array(lvi.M, dtype=float, copy=True), target, iterations, T.copy(), c, sweeps)
    return _equilibrated(lvi, T, c, target, sweeps)


_EQ_LAST: dict = {}
"""The last scaling :func:`equilibrate` computed, by its weights (one entry)."""


def _equilibrated(lvi, T, c, target, sweeps):
    """The :class:`Equilibrated` of ``lvi`` with the scaling ``(T, c)`` (as :func:`equilibrate` forms it)."""
    from pdnn_circuit.core.lvi import LVI

    M = c * (T[:, None] * lvi.M * T[None, :]) if c != 1.0 or np.any(T != 1.0) else lvi.M
    if M is lvi.M:
        return Equilibrated(problem=lvi, lvi=lvi, T=T, c=1.0, target=target, sweeps=sweeps)
    scaled = LVI(M=M, p=c * T * lvi.p, lo=lvi.lo / T, hi=lvi.hi / T, n=lvi.n)
    return Equilibrated(problem=lvi, lvi=scaled, T=T, c=float(c), target=target, sweeps=sweeps)

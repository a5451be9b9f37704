"""The paper's MPC as a QP (SPEC §2-§3, eqs. (7), (12)-(28)).

Error model (7), discretised with the sampling interval τ (13)::

    x_e(k+1) = A x_e(k) + B u_e(k),   A = I + τ A_c,  B = τ B_c,
    A_c = [[0, ω_r, 0], [−ω_r, 0, v_r], [0, 0, 0]],  B_c = [[1, 0], [0, 0], [0, 1]].

Decision variable: the input increments ``Δu ∈ R^{2N_u}``; inputs are held after
``N_u``. Condensed prediction (20) ``X = G Δu + f + g̃``; QP (26)-(28)::

    W = 2(GᵀQG + R),  c = 2GᵀQ(f + g̃),
    E = [−T; T; −G; G],  b = [−u_min + U; u_max − U; −x_min + f + g̃; x_max − f − g̃],
    Δu_min ≤ Δu ≤ Δu_max.

Two predictions (``MPCConfig.prediction``):

``"condensed"`` (the default)
    The exact prediction of the linear model: block ``G[j, i] = Σ_{l=0}^{j−i} A^l B``
    (``i ≤ min(j, N_u − 1)``), the stacked products ``A^l B``.
``"paper"``
    The paper's G exactly as printed under (20): every nonzero block is the plain input
    matrix ``g(x_e) = τ B_c`` (= ``B``), ``G[j, i] = g(x_e(k+j|k−1))`` for ``i ≤ j``, so
    ``G = tril(1_{N×N_u}) ⊗ B``. An increment then acts on each predicted state only
    through one step of ``B``, never through ``A``; since ``B``'s lateral row is zero, the
    lateral-error rows of G are zero: the QP sees no effect of ``Δu`` on ``y_e`` and
    cannot correct a lateral offset.

Both use the same ``f + g̃``. The paper evaluates ``f(x_e) = A x_e`` and
``g̃ = g u(k−1)`` along predicted states ``x_e(k+j|k−1)``; taken along the prediction with
``u(k−1)`` held from the measured ``x_e(k)``, that sum is the condensed free response
``A^{j+1} x_e(k) + Σ_{l≤j} A^l B u(k−1)``, so the two options differ only in G.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field

import numpy as np

from pdnn_circuit.core.qp import QP

__all__ = [
    "MPCConfig",
    "PREDICTIONS",
    "PAPER_CIRCLE",
    "PAPER_LANE_CHANGE",
    "error_model",
    "Prediction",
    "prediction",
    "build_qp",
    "MPCProblem",
    "structural_pattern",
]


PREDICTIONS = ("condensed", "paper")
"""The predictions :class:`MPCConfig` offers (see the module docstring)."""


def _bound(name, value, size, sign):
    v = np.array(value, dtype=float)
    if v.ndim == 0:
        v = np.full(size, float(v))
    if v.shape != (size,):
        raise ValueError(f"{name}: expected a scalar or {size} values, got shape {v.shape}")
    if np.any(np.isnan(v)):
        raise ValueError(f"{name}: contains NaN")
    if sign < 0 and np.any(v == np.inf):
        raise ValueError(f"{name}: a lower bound cannot be +inf")
    if sign > 0 and np.any(v == -np.inf):
        raise ValueError(f"{name}: an upper bound cannot be -inf")
    return tuple(float(a) for a in v)


@dataclass(frozen=True)
class MPCConfig:
    """Parameters of the MPC (SPEC §3).

    Parameters
    ----------
    N : int — prediction horizon (samples), N ≥ N_u
    Nu : int — control horizon (samples), N_u ≥ 1
    q : float — state weight, ``Q = q I_{3N}``
    r : float — increment weight, ``R = r I_{2N_u}``
    tau : float — sampling interval τ, s (paper: 0.1)
    u_min, u_max : float or 2 values — bounds on ``u_e = (u_1, u_2)`` (m/s, rad/s)
    du_min, du_max : float or 2 values — bounds on each increment ``Δu``
    x_min, x_max : float or 3 values — bounds on predicted ``x_e`` (m, m, rad);
        ``±inf`` drops those rows from ``E``.
    prediction : str — ``"condensed"`` (default: the exact prediction of the linear
        model) or ``"paper"`` (the paper's printed G of plain ``g = τ B_c`` blocks, whose
        lateral-error rows are zero); see the module docstring.

    Defaults are the paper's circle experiment: N = 3, N_u = 2, Q = I, R = 0.1 I,
    u ∈ [−1, 1], Δu ∈ [−0.1, 0.1], X ∈ [−1, 1].
    """

    N: int = 3
    Nu: int = 2
    q: float = 1.0
    r: float = 0.1
    tau: float = 0.1
    u_min: tuple = -1.0
    u_max: tuple = 1.0
    du_min: tuple = -0.1
    du_max: tuple = 0.1
    x_min: tuple = -1.0
    x_max: tuple = 1.0
    prediction: str = "condensed"

    def __post_init__(self):
        if not isinstance(self.prediction, str) or self.prediction not in PREDICTIONS:
            raise ValueError(f"prediction: unknown prediction {self.prediction!r} "
                             f"(choose from {', '.join(PREDICTIONS)})")
        for name in ("N", "Nu"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < 1:
                raise ValueError(f"{name}: must be an integer ≥ 1, got {v!r}")
            object.__setattr__(self, name, int(v))
        if self.Nu > self.N:
            raise ValueError(f"Nu: control horizon {self.Nu} exceeds prediction horizon N = {self.N}")
        for name in ("q", "r", "tau"):
            v = float(getattr(self, name))
            if not np.isfinite(v) or v <= 0:
                raise ValueError(f"{name}: must be a finite number > 0, got {getattr(self, name)!r}")
            object.__setattr__(self, name, v)
        for name, size, sign in (("u_min", 2, -1), ("u_max", 2, 1), ("du_min", 2, -1),
                                 ("du_max", 2, 1), ("x_min", 3, -1), ("x_max", 3, 1)):
            object.__setattr__(self, name, _bound(name, getattr(self, name), size, sign))
        for lo, hi in (("u_min", "u_max"), ("du_min", "du_max"), ("x_min", "x_max")):
            a, b = np.array(getattr(self, lo)), np.array(getattr(self, hi))
            if np.any(a > b):
                raise ValueError(f"{lo}: exceeds {hi}")
        if any(np.isinf(self.du_min)) or any(np.isinf(self.du_max)):
            pass  # allowed: unbounded increments become ±inf limiter thresholds

    @property
    def n(self) -> int:
        """Number of decision variables, ``2 N_u``."""
        return 2 * self.Nu

    @property
    def k(self) -> int:
        """Neurons of the PDNN when every bound is finite: ``6N_u + 6N``."""
        return 6 * self.Nu + 6 * self.N

    def to_dict(self) -> dict:
        return asdict(self)


PAPER_CIRCLE = MPCConfig()
"""The paper's circle experiment (Figs. 4-6): N=3, N_u=2, Q=I, R=0.1 I."""

PAPER_LANE_CHANGE = MPCConfig(q=5.0, r=1.0)
"""The paper's lane-change experiment (Figs. 7-9): same sizes and bounds, Q=5 I, R=I."""


def error_model(v_r: float, omega_r: float, tau: float):
    """Discrete error model (7), (13): ``A = I + τ A_c``, ``B = τ B_c``.

    Parameters
    ----------
    v_r : float — reference speed, m/s
    omega_r : float — reference angular rate, rad/s
    tau : float — sampling interval, s

    Returns
    -------
    A : ndarray (3, 3), B : ndarray (3, 2)
    """
    Ac = np.array([[0.0, omega_r, 0.0], [-omega_r, 0.0, v_r], [0.0, 0.0, 0.0]])
    Bc = np.array([[1.0, 0.0], [0.0, 0.0], [0.0, 1.0]])
    return np.eye(3) + tau * Ac, tau * Bc


@dataclass(frozen=True)
class Prediction:
    """Prediction ``X = G Δu + f + g̃`` (20).

    Attributes
    ----------
    G : ndarray (3N, 2N_u) — condensed: ``G[j, i] = Σ_{l=i}^{j} A^{j−l} B`` (block rows
        j = 0..N−1, ``i ≤ min(j, N_u − 1)``); paper: ``G[j, i] = B`` there
    f : ndarray (3N,) — free response ``A^{j+1} x_e(k)``
    g : ndarray (3N,) — effect of holding ``u(k−1)``: ``Σ_{l=0}^{j} A^{j−l} B u(k−1)``
    kind : str — ``"condensed"`` or ``"paper"`` (which G)
    """

    G: np.ndarray
    f: np.ndarray
    g: np.ndarray
    kind: str = "condensed"

    def predict(self, du) -> np.ndarray:
        """Predicted errors ``X`` (3N,) for increments ``du`` (2N_u,)."""
        return self.G @ np.asarray(du, dtype=float) + self.f + self.g


def prediction(A, B, x_e, u_prev, N: int, Nu: int, kind: str = "condensed") -> Prediction:
    """Build the prediction (20) of the linear error model.

    ``x_e(k+j+1) = A x_e(k+j) + B u(k+j)``, ``u(k+j) = u(k−1) + Σ_{i≤min(j,N_u−1)} Δu(k+i)``.

    Parameters
    ----------
    A : array_like (n_x, n_x), B : array_like (n_x, n_u) — the discrete model
    x_e : array_like (n_x,) — state at sample k
    u_prev : array_like (n_u,) — input ``u(k−1)``
    N, Nu : int — prediction and control horizons
    kind : str — ``"condensed"`` (exact: blocks ``Σ A^l B``) or ``"paper"`` (the paper's
        printed G: plain ``B`` blocks); ``f`` and ``g̃`` are the same for both

    Returns
    -------
    Prediction
    """
    if kind not in PREDICTIONS:
        raise ValueError(f"prediction: unknown prediction {kind!r} (choose from {', '.join(PREDICTIONS)})")
    A = np.asarray(A, dtype=float)
    B = np.asarray(B, dtype=float)
    x_e = np.asarray(x_e, dtype=float)
    u_prev = np.asarray(u_prev, dtype=float)
    nx, nu = B.shape
    # S[j] = Σ_{l=0}^{j} A^l B : effect on x(k+j+1) of a unit input held from k to k+j
    powers = [np.eye(nx)]
    for _ in range(N):
        powers.append(A @ powers[-1])
    S = np.zeros((N, nx, nu))
    acc = np.zeros((nx, nu))
    for j in range(N):
        acc = acc + powers[j] @ B
        S[j] = acc
    # block (j, i) — x(k+j+1) from Δu(k+i), which acts on u(k+i) ... u(k+j) — is S[j − i]
    # (paper: B) for i ≤ j and zero above the diagonal; gathered in one indexing step
    lag = np.arange(N)[:, None] - np.arange(Nu)[None, :]
    blocks = (S[np.maximum(lag, 0)] if kind == "condensed" else np.broadcast_to(B, (N, Nu, nx, nu))) \
        * (lag >= 0)[:, :, None, None]
    G = np.ascontiguousarray(blocks.transpose(0, 2, 1, 3)).reshape(nx * N, nu * Nu)
    P = np.stack(powers[1:])
    f = (P @ x_e).reshape(nx * N)
    g = (S @ u_prev).reshape(nx * N)
    return Prediction(G=G, f=f, g=g, kind=kind)


@dataclass(frozen=True)
class MPCProblem:
    """One sample's MPC QP with what produced it.

    Attributes
    ----------
    qp : QP — the QP (26)-(28) in ``Δu``
    prediction : Prediction — ``G, f, g̃``
    config : MPCConfig
    x_e : ndarray (3,) — tracking error at the sample
    u_prev : ndarray (2,) — ``u_e(k−1)``
    v_r, omega_r : float — reference inputs used for ``A, B``
    state_rows : ndarray of bool — which of the 6N state-bound rows were kept
    """

    qp: QP
    prediction: Prediction
    config: MPCConfig
    x_e: np.ndarray
    u_prev: np.ndarray
    v_r: float
    omega_r: float
    state_rows: np.ndarray = field(repr=False)

    def u_sequence(self, du) -> np.ndarray:
        """Inputs ``u(k), …, u(k+N_u−1)`` (N_u, 2) implied by increments ``du``."""
        du = np.asarray(du, dtype=float).reshape(self.config.Nu, 2)
        return self.u_prev + np.cumsum(du, axis=0)


def build_qp(x_e, u_prev, v_r: float, omega_r: float, config: MPCConfig = PAPER_CIRCLE,
             *, soften_state: bool = False) -> MPCProblem:
    """Build the MPC QP (26)-(28) for one sample.

    Parameters
    ----------
    x_e : array_like (3,) — tracking error ``(x_e, y_e, θ_e)`` (m, m, rad), eq. (3)
    u_prev : array_like (2,) — previous error-model input ``u_e(k−1)``
    v_r, omega_r : float — reference speed (m/s) and angular rate (rad/s) at the sample
    config : MPCConfig — horizons, weights, bounds, τ and the prediction (condensed or paper)
    soften_state : bool
        Drop the state-bound rows ``x_min ≤ X ≤ x_max`` (the fallback for a sample whose
        state constraints cannot be met, e.g. an initial error outside the bounds).

    Returns
    -------
    MPCProblem
    """
    x_e = np.asarray(x_e, dtype=float).reshape(3)
    u_prev = np.asarray(u_prev, dtype=float).reshape(2)
    if not (np.all(np.isfinite(x_e)) and np.all(np.isfinite(u_prev))):
        raise ValueError("x_e: tracking error and previous input must be finite")
    N, Nu = config.N, config.Nu
    A, B = error_model(v_r, omega_r, config.tau)
    pred = prediction(A, B, x_e, u_prev, N, Nu, config.prediction)
    G, fg = pred.G, pred.f + pred.g
    W = 2.0 * (config.q * G.T @ G + config.r * np.eye(2 * Nu))
    c = 2.0 * config.q * G.T @ fg
    T = np.kron(np.tril(np.ones((Nu, Nu))), np.eye(2))
    U = np.tile(u_prev, Nu)
    umin, umax = np.tile(config.u_min, Nu), np.tile(config.u_max, Nu)
    xmin, xmax = np.tile(config.x_min, N), np.tile(config.x_max, N)
    E = np.vstack([-T, T, -G, G])
    b = np.concatenate([-umin + U, umax - U, -xmin + fg, xmax - fg])
    keep = np.isfinite(b)
    state_rows = keep[4 * Nu:].copy()
    if soften_state:
        keep[4 * Nu:] = False
        state_rows[:] = False
    qp = QP(W, c, E[keep], b[keep], lb=np.tile(config.du_min, Nu), ub=np.tile(config.du_max, Nu))
    return MPCProblem(qp=qp, prediction=pred, config=config, x_e=x_e, u_prev=u_prev,
                      v_r=float(v_r), omega_r=float(omega_r), state_rows=state_rows)


def structural_pattern(config: MPCConfig = PAPER_CIRCLE):
    """Which entries of the LVI matrix ``M`` can be nonzero at *some* sample.

    ``M = [[W, Eᵀ], [−E, 0]]`` changes with ``x_e``, ``u(k−1)``, ``v_r`` and ``ω_r``; its
    zero pattern depends only on the horizons and which bound rows exist, except for
    entries that vanish at special references (``ω_r = 0`` or ``v_r = 0`` zero some
    entries of ``G``). The pattern is read off the QP at generic (irrational) values,
    where every structurally possible entry is nonzero. A sparse board built with it
    serves every sample of the MPC. Returns a (k, k) boolean array.
    """
    gen = build_qp([0.1 * np.sqrt(2), -0.1 * np.sqrt(3), 0.1 * np.sqrt(5)], [0.01 * np.pi, -0.01 * np.e],
                   0.5 * np.sqrt(2), 0.1 * np.sqrt(7), config)
    return np.asarray(gen.qp.to_lvi().M != 0.0)

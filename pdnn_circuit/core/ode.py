"""Adaptive Runge-Kutta integration of autonomous circuit ODEs, batched.

Two schemes share one step-size controller:

* Dormand-Prince 5(4) (explicit) — the default;
* ARK5(4)8L[2]SA (Kennedy & Carpenter 2003, *Appl. Numer. Math.* 44, 139–181), an
  additive (IMEX) Runge-Kutta pair for ``ẏ = f_E(y) + f_I(y)``: the explicit table on
  ``f_E``, the L-stable, stiffly accurate ESDIRK table on the stiff ``f_I``. A circuit
  with summer poles splits this way (integrators explicit, the poles' lags
  ``τ ẋ = target − x`` implicit), and because the lags form a feed-forward chain at
  fixed integrator outputs, each implicit stage is solved *exactly* in chain order —
  no Newton iteration, no matrix. The explicit step would otherwise be held to
  ``h ≲ 3τ`` by the fastest pole (τ ≈ 0.005 λ on the ``typical`` board).

The circuit's inputs are held constant while it settles, so its ODE is autonomous,
``ẏ = f(y)``. States carry a leading batch axis (one row per circuit instance); all
instances share one step size (the error norm is the worst instance's). The run stops
when every instance is *quiescent* — ``q(y, f(y)) ≤ settle_tol`` — or at ``t_end``, or
when a work budget (steps, wall time) is spent, or when the state diverges.

The tables of RODAS4 (an L-stable Rosenbrock pair) and :func:`rosenbrock_step`, one step
of it, are here too: the compiled circuit core's stiff integrator
(``pdnn_circuit/native/stiff.c``) reads them through the generated ``pdnn_constants.h``.

Explicit Runge-Kutta steps keep equilibria exactly (all stages vanish where
``f = 0``), so the settled state's accuracy is set by ``settle_tol``, not by the local
error tolerances, which only shape the transient.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

__all__ = ["OdeRun", "integrate", "SplitODE", "DP_A", "DP_E", "ARK_GAMMA", "ARK_AE", "ARK_AI", "ARK_B", "ARK_E",
           "ARK_C", "STEP_SAFETY", "STEP_MAX_FACTOR", "STEP_MIN_FACTOR", "STEP_REJECT_MIN_FACTOR", "STEP_EXPONENT",
           "H0_FRACTION", "H0_NORM_FLOOR", "H0_DEFAULT", "H0_MAX", "T_END_RTOL", "H_UNDERFLOW", "ERR_NONFINITE",
           "DIVERGE_AT", "ROS_GAMMA", "ROS_A", "ROS_C", "ROS_M", "ROS_E", "ROS_STEP_EXPONENT", "STIFF_FD_STEP", "STIFF_HOLD", "STIFF_UPDATE_RANK",
           "STIFF_LU_PANEL", "STIFF_LU_TILE_ROWS", "STIFF_LU_TILE_COLS", "STIFF_KNEE_BAND",
           "STIFF_MAX_STATES", "STIFF_AUTO_STIFFNESS", "INTEGRATORS", "rosenbrock_step"]

# Dormand-Prince 5(4) tableau (Hairer, Nørsett & Wanner, Table 5.2).
_C = np.array([0.0, 1 / 5, 3 / 10, 4 / 5, 8 / 9, 1.0, 1.0])
DP_A = [
    [],
    [1 / 5],
    [3 / 40, 9 / 40],
    [44 / 45, -56 / 15, 32 / 9],
    [19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729],
    [9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656],
    [35 / 384, 0.0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84],
]
_A_ROWS = [np.array(a, dtype=float) for a in DP_A]
_B = np.array([35 / 384, 0.0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84, 0.0])
DP_E = _B - np.array([5179 / 57600, 0.0, 7571 / 16695, 393 / 640, -92097 / 339200, 187 / 2100, 1 / 40])

# ARK5(4)8L[2]SA (Kennedy & Carpenter 2003, Tables 6–7; the same rationals as SUNDIALS
# ARKODE's ARK548L2SA_ERK_8_4_5 / ARK548L2SA_DIRK_8_4_5). Explicit table AE, implicit
# ESDIRK table AI (diagonal γ = 41/200, L-stable, stiffly accurate), shared weights b
# and embedding b̂ (4th order).
ARK_GAMMA = 41 / 200
ARK_AE = [
    [],
    [41 / 100],
    [367902744464 / 2072280473677, 677623207551 / 8224143866563],
    [1268023523408 / 10340822734521, 0.0, 1029933939417 / 13636558850479],
    [14463281900351 / 6315353703477, 0.0, 66114435211212 / 5879490589093, -54053170152839 / 4284798021562],
    [14090043504691 / 34967701212078, 0.0, 15191511035443 / 11219624916014, -18461159152457 / 12425892160975,
     -281667163811 / 9011619295870],
    [19230459214898 / 13134317526959, 0.0, 21275331358303 / 2942455364971, -38145345988419 / 4862620318723,
     -1 / 8, -1 / 8],
    [-19977161125411 / 11928030595625, 0.0, -40795976796054 / 6384907823539, 177454434618887 / 12078138498510,
     782672205425 / 8267701900261, -69563011059811 / 9646580694205, 7356628210526 / 4942186776405],
]
ARK_AI = [
    [],
    [41 / 200],
    [41 / 400, -567603406766 / 11931857230679],
    [683785636431 / 9252920307686, 0.0, -110385047103 / 1367015193373],
    [3016520224154 / 10081342136671, 0.0, 30586259806659 / 12414158314087, -22760509404356 / 11113319521817],
    [218866479029 / 1489978393911, 0.0, 638256894668 / 5436446318841, -1179710474555 / 5321154724896,
     -60928119172 / 8023461067671],
    [1020004230633 / 5715676835656, 0.0, 25762820946817 / 25263940353407, -2161375909145 / 9755907335909,
     -211217309593 / 5846859502534, -4269925059573 / 7827059040749],
    [-872700587467 / 9133579230613, 0.0, 0.0, 22348218063261 / 9555858737531, -1143369518992 / 8141816002931,
     -39379526789629 / 19018526304540, 32727382324388 / 42900044865799],
]
ARK_B = np.array([-872700587467 / 9133579230613, 0.0, 0.0, 22348218063261 / 9555858737531,
                  -1143369518992 / 8141816002931, -39379526789629 / 19018526304540,
                  32727382324388 / 42900044865799, 41 / 200])
ARK_E = ARK_B - np.array([-975461918565 / 9796059967033, 0.0, 0.0, 78070527104295 / 32432590147079,
                           -548382580838 / 3424219808633, -33438840321285 / 15594753105479,
                           3629800801594 / 4656183773603, 4035322873751 / 18575991585200])
ARK_C = np.array([0.0, 41 / 100, 2935347310677 / 11292855782101, 1426016391358 / 7196633302097,
                  92 / 100, 24 / 100, 3 / 5, 1.0])
_AE_ROWS = [np.array(a, dtype=float) for a in ARK_AE]
_AI_ROWS = [np.array(a, dtype=float) for a in ARK_AI]

# RODAS4 (Hairer & Wanner, *Solving ODEs II*, 2nd ed., §IV.7, the coefficients of their
# code RODAS), in the transformed form of Rosenbrock methods: for an autonomous ODE
# ``ẏ = f(y)`` with Jacobian ``J``, stage ``s`` solves
# ``(I/(h·ROS_GAMMA) − J)·K_s = f(y + Σ_j ROS_A[s][j]·K_j) + Σ_j ROS_C[s][j]/h·K_j``
# (``j < s``), and ``y_new = y + Σ ROS_M[s]·K_s``, error ``Σ ROS_E[s]·K_s`` (= ``K_6``).
# Order 4 with an embedded order 3, L-stable and stiffly accurate: the stiff modes are damped
# to their equilibrium in one step at any step size, so the step follows the slow modes
# only. The compiled circuit core's stiff integrator (``pdnn_circuit/native/stiff.c``)
# reads these tables through ``pdnn_constants.h``.
ROS_GAMMA = 0.25
ROS_A = [
    [],
    [1.544],
    [0.9466785280815826, 0.2557011698983284],
    [3.314825187068521, 2.896124015972201, 0.9986419139977817],
    [1.221224509226641, 6.019134481288629, 12.53708332932087, -0.687886036105895],
    [1.221224509226641, 6.019134481288629, 12.53708332932087, -0.687886036105895, 1.0],
]
ROS_C = [
    [],
    [-5.6688],
    [-2.430093356833875, -0.2063599157091915],
    [-0.1073529058151375, -9.594562251023355, -20.47028614809616],
    [7.496443313967647, -10.24680431464352, -33.99990352819905, 11.7089089320616],
    [8.083246795921522, -7.981132988064893, -31.52159432874371, 16.31930543123136, -6.058818238834054],
]
ROS_M = np.array([1.221224509226641, 6.019134481288629, 12.53708332932087, -0.687886036105895, 1.0, 1.0])
ROS_E = np.array([0.0, 0.0, 0.0, 0.0, 0.0, 1.0])
ROS_STEP_EXPONENT = -0.25
"""``-1/(q + 1)`` with ``q = 3``, the order of RODAS4's embedded solution."""
STIFF_FD_STEP = 1.4901161193847656e-08
"""Forward-difference increment of the stiff integrator's Jacobian, relative to
``max(|y_j|, κ)`` (``√ε``, ε the double's machine epsilon)."""
STIFF_KNEE_BAND = 40.0
"""A soft limiter input within this many knee widths of a threshold bends the limiter's
slope (by more than ``e^-40``): the stiff integrator then renews its Jacobian every step,
elsewhere once per linear region."""
STIFF_HOLD = 2.0
"""The stiff integrator keeps its step (and its factorisation) while the controller would
grow it by no more than this factor: one factorisation per doubling instead of one per step."""
STIFF_UPDATE_RANK = 16
"""When at most this many limiters switch between two of the stiff integrator's steps (and
nothing else does), its Jacobian is updated by their rank instead of recomputed: a limiter's
slope enters the Jacobian of a hard-clip board as one outer product, found from one
finite difference along the limiter's input gradient. A fresh Jacobian is computed once the
updates since the last one add up to the number of states."""
STIFF_LU_PANEL = 24
"""Columns per panel of the compiled stiff integrator's blocked LU factorisation (the
panel is reduced column by column, then the trailing matrix updated by tiles)."""
STIFF_LU_TILE_ROWS = 8
"""Rows of a tile of that update, held in vector registers while a panel's columns pass."""
STIFF_LU_TILE_COLS = 4
"""Columns of a tile of that update. The blocking changes the speed only: every element of
the factors is the same double as in plain row-by-row elimination."""
STIFF_MAX_STATES = 1600
"""Largest number of states the compiled stiff integrator takes (its dense ``n × n``
matrices — the Jacobian, its LU factors and their upper part by rows — and the limiters'
input gradients, ``k × n``: at most 3.5 n² doubles, 72 MB, and about ``n³/3`` multiply-adds
per factorisation)."""
STIFF_AUTO_STIFFNESS = 200.0
"""``integrator = auto`` takes the stiff integrator when the stiffness bound
``σ(1 + σ)`` (:func:`pdnn_circuit.core.ideal.stiffness`, per λ) exceeds this: the explicit
step is then held to ``h ≲ 3.3/σ(1 + σ)`` by stability, not by accuracy."""
INTEGRATORS = ("auto", "explicit", "stiff")
"""The compiled core's integrator choices (its parameter ``integrator`` is the index):
``auto`` — stiff where :data:`STIFF_AUTO_STIFFNESS` says so and the board fits
(:data:`STIFF_MAX_STATES`, no per-product multiplier lags), else explicit; ``explicit`` —
DOPRI5, or ARK5(4)8L[2]SA with lags; ``stiff`` — RODAS4."""

# The step-size controller and the first-step estimate of :func:`integrate`. The compiled
# circuit core (``pdnn_circuit/native/model.c``) uses the same numbers through the generated
# header ``pdnn_constants.h`` (:mod:`pdnn_circuit.native.constants`), as it uses the tableaus
# above (DP_A, DP_E, ARK_GAMMA, ARK_AE, ARK_AI, ARK_B, ARK_E).
STEP_SAFETY = 0.9
"""Safety factor of the step-size controller, ``h·SAFETY·err^STEP_EXPONENT``."""
STEP_EXPONENT = -0.2
"""``-1/(q + 1)`` with ``q = 4``, the order of the embedded solution of both pairs."""
STEP_MAX_FACTOR = 5.0
"""Largest growth of the step after an accepted step (also the growth at ``err = 0``)."""
STEP_MIN_FACTOR = 0.2
"""Smallest factor applied to the step after an accepted step."""
STEP_REJECT_MIN_FACTOR = 0.1
"""Smallest factor applied to the step after a rejected step."""
H0_FRACTION = 0.01
"""First step ``H0_FRACTION·d0/d1`` (``d0``, ``d1``: RMS norms of ``y`` and ``f`` in units of
the error scale; Hairer, Nørsett & Wanner, II.4) ..."""
H0_NORM_FLOOR = 1e-5
"""... when both norms exceed ``H0_NORM_FLOOR``, else ``H0_DEFAULT``; never above ``H0_MAX``."""
H0_DEFAULT = 1e-6
"""First step when ``y`` or ``f`` is too small to estimate it (ODE time units)."""
H0_MAX = 0.1
"""Largest first step (ODE time units: λ for the circuit)."""
T_END_RTOL = 1e-15
"""The run has reached ``t_end`` at ``t ≥ t_end·(1 − T_END_RTOL)`` (rounding of the step sum)."""
H_UNDERFLOW = 1e-14
"""A rejected step below ``H_UNDERFLOW·max(1, t)`` ends the run (step size underflow)."""
ERR_NONFINITE = 1e10
"""Error norm given to a step whose error is not finite (the step is rejected and shrunk)."""
DIVERGE_AT = 1e12
"""Default ``diverge_at``: a state entry beyond this magnitude ends the run as diverged."""


class SplitODE:
    """Interface of an ODE split for :func:`integrate`'s ARK scheme (duck-typed).

    ``split(y) -> (f_E, f_I)``: both parts at ``y`` (shape of ``y``).
    ``solve_stage(Z, ha) -> (Y, f_E(Y), f_I(Y))``: the solution of the implicit stage
    equation ``Y = Z + ha·f_I(Y)`` (``ha = h·γ``).
    """

    def split(self, y):  # pragma: no cover - interface
        raise NotImplementedError

    def solve_stage(self, Z, ha):  # pragma: no cover - interface
        raise NotImplementedError


def _dopri5_step(fun, y, f, h):
    """One DOPRI5 step: ``(y_new, f(y_new), error vector, evaluations)``."""
    K = [f]
    ys = y
    for s in range(1, 7):
        ys = y + h * _combine(_A_ROWS[s], K)
        K.append(fun(ys))
    return ys, K[6], h * _combine(DP_E, K), 6  # stage 7 is the 5th-order solution (FSAL)


def rosenbrock_step(fun, jac_solve, y, f, h):
    """One RODAS4 step of ``ẏ = fun(y)`` from ``y`` with ``f = fun(y)``.

    ``jac_solve(b)`` solves ``(I/(h·ROS_GAMMA) − J)·x = b`` (``J``: the Jacobian at or near
    ``y``; the caller factorises it). Returns ``(y_new, error vector)``."""
    K = []
    for s in range(6):
        Y = y if s == 0 else y + _combine(ROS_A[s], K)
        F = f if s == 0 else fun(Y)
        if s:
            F = F + _combine([c / h for c in ROS_C[s]], K)
        K.append(jac_solve(F))
    return y + _combine(ROS_M, K), _combine(ROS_E, K)


def _ark_step(split, y, parts, h):
    """One ARK5(4)8L[2]SA step from ``y`` with ``parts = split(y)``:
    ``(y_new, None, error vector, evaluations)``."""
    KE, KI = [parts[0]], [parts[1]]
    ha = h * ARK_GAMMA
    for s in range(1, 8):
        Z = y + h * (_combine(_AE_ROWS[s], KE) + _combine(_AI_ROWS[s], KI))
        _, fe, fi = split.solve_stage(Z, ha)
        KE.append(fe)
        KI.append(fi)
    K = [a + b for a, b in zip(KE, KI)]
    return y + h * _combine(ARK_B, K), None, h * _combine(ARK_E, K), 7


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
    status : str — ``"settled"``, ``"t_end"``, ``"max_steps"``, ``"wall_time"``, ``"diverged"``,
        ``"unstable"`` (the ``monitor`` ended it)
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


def _log_fraction(qa, qb, tol):
    """Where ``q`` crosses ``tol`` between ``qa > tol`` and ``qb ≤ tol``, as a fraction of
    the interval, with ``log q`` linear in between (1 where that is undefined)."""
    qa, qb = np.asarray(qa, dtype=float), np.asarray(qb, dtype=float)
    ok = (qa > tol) & (qb > 0) & (qb < qa)
    with np.errstate(divide="ignore", invalid="ignore"):
        frac = np.where(ok, np.log(qa / tol) / np.log(qa / np.where(ok, qb, 1.0)), 1.0)
    return np.clip(frac, 0.0, 1.0)


def _l2(y, f):
    return np.sqrt(np.einsum("...i,...i->...", f, f))


def integrate(fun, y0, *, t_end=np.inf, settle_tol=1e-6, rtol=1e-6, atol=1e-9,
              quiet=None, h0=None, h_max=np.inf, max_steps=200_000, max_wall=np.inf,
              stop_on_settle=True, record=False, diverge_at=DIVERGE_AT, post_step=None,
              split=None, atol_q=None, err_weights=None, monitor=None) -> OdeRun:
    """Integrate ``ẏ = fun(y)`` from ``y0`` (shape (B, n)) with adaptive DOPRI5, or with
    ARK5(4)8L[2]SA when ``split`` is given.

    Parameters
    ----------
    fun : callable ``(B, n) -> (B, n)``
    y0 : ndarray (B, n)
    t_end : float — stop time (may be ``inf`` when ``stop_on_settle``)
    settle_tol : float — quiescence threshold for ``quiet(y, f)``
    rtol, atol : float or ndarray (n,) — local error tolerances (per state if arrays)
    err_weights : ndarray (n,), optional — weights of the states in the RMS error norm
        (``sqrt(Σ w e² / Σ w)``); e.g. ``1/m`` for each of ``m`` states that stand for one
        signal, so that many quiet states do not dilute the error of the others
    quiet : callable ``(y, f) -> (B,)``; default ``‖f‖₂`` per instance
    h0, h_max : float — first and largest step
    max_steps : int — step budget (accepted + rejected)
    max_wall : float — wall-time budget, s
    stop_on_settle : bool — stop when every instance is quiescent
    record : bool — keep every accepted step point
    diverge_at : float — a state entry beyond this magnitude ends the run as diverged
    post_step : callable ``y -> y`` applied after each accepted step (e.g. clamping
        a state at a rail); it must not move a state that ``fun`` holds still.
    split : SplitODE, optional — the same ODE as ``fun`` split into an explicit and a
        stiff implicit part (``fun(y) = f_E(y) + f_I(y)``): integrate with the IMEX pair.
    atol_q : ndarray (n,), optional — more absolute tolerance per state, in proportion
        to the instance's quiescence measure at the start of the step (``atol + atol_q·q``).
    monitor : callable ``(t, y, q) -> str or None``, optional — called after every accepted
        step that did not end the run (time, state (B, n), quiescence (B,)); a message ends
        the run with status ``"unstable"`` and that message (e.g. an instability watch).
        It must be cheap: it runs once per step.
    Notes
    -----
    ``settle_time`` is the first quiescent step point moved back by log-linear
    interpolation of ``q`` between it and the step point before (the decay is
    exponential, Theorem 1): without it the estimate would be up to one step late.
    """
    qfun = quiet or _l2
    y = np.array(y0, dtype=float, copy=True)
    if err_weights is not None:
        err_weights = np.asarray(err_weights, dtype=float)
        if err_weights.shape != (y.shape[-1],) or not np.all(err_weights > 0):
            raise ValueError(f"err_weights: expected {y.shape[-1]} positive weights")
        wsum = float(err_weights.sum())
    if y.ndim != 2:
        raise ValueError(f"y0: expected shape (B, n), got {y.shape}")
    t = 0.0
    if split is None:
        f = fun(y)
    else:
        parts = split.split(y)
        f = parts[0] + parts[1]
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
        h0 = H0_FRACTION * d0 / d1 if d0 > H0_NORM_FLOOR and d1 > H0_NORM_FLOOR else H0_DEFAULT
        h0 = min(h0, H0_MAX)
    h = min(h0, h_max, t_end)
    steps = rejected = 0
    wall0 = time.perf_counter()
    expo = STEP_EXPONENT
    status, message = "t_end", f"reached t_end = {t_end:g}"
    while True:
        if t >= t_end * (1 - T_END_RTOL):
            break
        if steps + rejected >= max_steps:
            status, message = "max_steps", f"step budget of {max_steps} spent at t = {t:.6g}"
            break
        if time.perf_counter() - wall0 > max_wall:
            status, message = "wall_time", f"wall-time budget of {max_wall:g} s spent at t = {t:.6g}"
            break
        h = min(h, t_end - t, h_max)
        if split is None:
            y_new, f_new, err_vec, ne = _dopri5_step(fun, y, f, h)
        else:
            y_new, f_new, err_vec, ne = _ark_step(split, y, parts, h)
        nfev += ne
        scale = atol + rtol * np.maximum(np.abs(y), np.abs(y_new))
        if atol_q is not None:
            scale = scale + atol_q * q[:, None]
        if err_weights is None:
            err = float(np.sqrt(np.max(np.mean((err_vec / scale) ** 2, axis=-1))))
        else:
            err = float(np.sqrt(np.max(((err_vec / scale) ** 2) @ err_weights) / wsum))
        if not np.isfinite(err):
            err = ERR_NONFINITE
        if err <= 1.0:
            t += h
            steps += 1
            if post_step is not None:
                y_new = post_step(y_new)
                f_new = None
            if f_new is None:
                if split is None:
                    f_new = fun(y_new)
                else:
                    parts = split.split(y_new)
                    f_new = parts[0] + parts[1]
                nfev += 1
            f = f_new
            y = y_new
            q_prev, q = q, qfun(y, f)
            newly = np.isnan(settle) & (q <= settle_tol)
            if np.any(newly):
                settle[newly] = t - h * (1.0 - _log_fraction(q_prev[newly], q[newly], settle_tol))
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
            if monitor is not None:
                why = monitor(t, y, q)
                if why:
                    status, message = "unstable", str(why)
                    break
            fac = STEP_SAFETY * err ** expo if err > 0 else STEP_MAX_FACTOR
            h *= min(STEP_MAX_FACTOR, max(STEP_MIN_FACTOR, fac))
        else:
            rejected += 1
            h *= max(STEP_REJECT_MIN_FACTOR, STEP_SAFETY * err ** expo)
            if h < H_UNDERFLOW * max(1.0, t):
                status, message = "max_steps", f"step size underflow at t = {t:.6g}"
                break
    run.t, run.y, run.f, run.quiet, run.settle_time = t, y, f, q, settle
    run.status, run.message = status, message
    run.steps, run.rejected, run.nfev = steps, rejected, nfev
    return run

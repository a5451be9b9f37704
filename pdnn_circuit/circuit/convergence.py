"""Convergence of one sample's circuit transient (the paper's Figs. 6 and 9, Theorem 1).

Theorem 1 of the paper: the network's state converges exponentially to its equilibrium,
``‖d(t) − d*‖ ≤ c·e^{−αt}``. :func:`sample_convergence` runs a recorded closed-loop sample
again on the emulator — the same board, programmed LVI, scale κ and start ``d0`` the
backend ran (:class:`~pdnn_circuit.loop.backends.base.Programmed`) — and returns

* the circuit's **dense output** ``d(t)`` on a fine uniform grid: between the ODE's accepted
  steps, the cubic Hermite interpolant of the solution and its derivative ``ḋ = f(d)/λ`` at
  both ends of the step (third-order accurate, continuous with a continuous slope);
* the reference equilibrium ``d*``: the same board settled to a tolerance 10⁴ times tighter
  than the backend's, continuing from the end of the transient;
* ``‖d(t) − d*‖₂`` and the rate α of the least-squares line through its logarithm over the
  tail (the lower half, in log scale, of its fall from the peak to a floor well above the
  error of ``d*``: see :data:`FIT_FLOOR`).

Why ``d*`` is the settled circuit and not the digital QP solution: Theorem 1 is about the
circuit's own equilibrium. On a board with offsets and gain errors that equilibrium is the
QP optimum shifted by the non-idealities (by about 4e-3 in ``u`` on the ``typical`` board
on the paper's circle), so
``‖d(t) − d_QP‖`` stops falling at that bias and shows no exponential tail to fit; and a
digital solver returns only the primal ``u`` (the multipliers, half of ``d``, may not even
be unique). The gap ``‖u* − u_digital‖∞`` to a digital solution is reported alongside, as a
check (on the ideal board about 3e-10 there, well below the settling tolerance 1e-6).

The re-run starts where the backend's run started: the integrator outputs ``d0`` and, on a
board with summer poles, the summer outputs the backend had there — at rest for the new
programming at ``d0`` for the emulator backend
(:meth:`~pdnn_circuit.circuit.emulator.CircuitModel.initial_state`), carried over from the previous
sample's programming for the FMU (``Programmed.y0``). Measured on the paper's circle: the
dense output passes through the FMU's own communication points to 7e-7 with |Δu| up to 0.1
(ideal and typical boards, ``tests/loop/test_figures.py``).
"""

from __future__ import annotations

import copy
from dataclasses import dataclass

import numpy as np

__all__ = ["SampleConvergence", "sample_convergence", "hermite_dense", "STAR_FACTOR", "RESOLUTION", "FIT_FLOOR"]

STAR_FACTOR = 1e-4
"""``d*`` is settled to ``STAR_FACTOR·tol`` (not below ``STAR_FLOOR``)."""
STAR_FLOOR = 1e-12
"""Lowest quiescence tolerance asked of the ``d*`` run, problem units (double precision)."""
RESOLUTION = 0.05
"""The re-run resolves ``‖d − d*‖`` down to a few hundredths of ``tol`` (its local error
tolerances are ``0.01·tol`` or tighter, :func:`pdnn_circuit.core.ideal.local_error_tol`, and a
board with summer poles wanders by about that much per step around its equilibrium:
measured ≈ 0.03·tol on the typical board): the figure draws it down to ``RESOLUTION·tol``."""
FIT_FLOOR = 0.1
"""The fitted tail ends where ``‖d − d*‖`` falls below ``FIT_FLOOR·tol`` (and at least 1000×
the ``d*`` tolerance) or the grid ends; it starts half-way (in log scale) from the peak of
``‖d − d*‖`` down to that end — the lower half of the decades the transient spans, where
the slowest mode dominates (after a cold start a few e-folds of faster modes come first)."""


@dataclass(eq=False)
class SampleConvergence:
    """A sample's transient run again on the emulator, with its convergence (Theorem 1).

    Attributes
    ----------
    t : ndarray (G,) — the fine grid, circuit s
    d : ndarray (G, k) — dense output at ``t``, problem units
    d_star : ndarray (k,) — reference equilibrium, problem units
    d_star_settled : bool — whether the ``d*`` run met its tolerance ``d_star_tol``
    d_star_tol : float — quiescence tolerance of the ``d*`` run, problem units
    err : ndarray (G,) — ``‖d(t) − d*‖₂``, problem units
    settle_time : float — settling time of the re-run, s (nan: not settled)
    status : str — status of the re-run to quiescence
    knots_t, knots_d, knots_ddot : ndarray (T,), (T, k), (T, k) — the re-run's accepted
        ODE steps (circuit s), ``d`` there (problem units) and ``ḋ`` (problem units/s): the
        dense output's knots (:meth:`at`)
    rate : float — fitted α of ``‖d − d*‖ ≈ c·e^{−αt}``, 1/s (nan: too few points)
    log_c : float — fitted ``log c``
    fit_window : (float, float) — circuit s of the fitted tail (nan, nan: no fit)
    quiescence_rate : float — :meth:`ModelRun.convergence_rate` of the re-run, 1/s
    lam : float — nominal integrator time constant λ, s
    tol : float — the backend's settling tolerance, problem units
    digital_gap : float — ``‖d*[:n] − u_digital‖∞`` (nan when not computed)
    digital_solver : str — the solver of ``digital_gap`` ("" when not computed)
    """

    t: np.ndarray
    d: np.ndarray
    d_star: np.ndarray
    d_star_settled: bool
    d_star_tol: float
    err: np.ndarray
    settle_time: float
    status: str
    knots_t: np.ndarray
    knots_d: np.ndarray
    knots_ddot: np.ndarray
    rate: float
    log_c: float
    fit_window: tuple
    quiescence_rate: float
    lam: float
    tol: float
    digital_gap: float = float("nan")
    digital_solver: str = ""

    @property
    def knots(self) -> int:
        """Number of accepted ODE steps of the re-run."""
        return int(self.knots_t.size)

    def at(self, t) -> np.ndarray:
        """The dense output at circuit times ``t`` (s, within the grid): (len(t), k)."""
        return hermite_dense(self.knots_t, self.knots_d, self.knots_ddot, np.atleast_1d(t))

    def fitted(self, t) -> np.ndarray:
        """The fitted bound ``c·e^{−αt}`` at circuit times ``t`` (s)."""
        return np.exp(self.log_c - self.rate * np.asarray(t, dtype=float))


def hermite_dense(ts, ys, fs, grid) -> np.ndarray:
    """Cubic Hermite interpolation of a trajectory between its step points.

    Parameters
    ----------
    ts : ndarray (T,) — increasing step times
    ys, fs : ndarray (T, n) — the solution and its time derivative at ``ts``
    grid : ndarray (G,) — times within ``[ts[0], ts[-1]]``

    Returns
    -------
    ndarray (G, n)
    """
    ts = np.asarray(ts, dtype=float)
    grid = np.clip(np.asarray(grid, dtype=float), ts[0], ts[-1])
    if ts.size == 1:
        return np.repeat(np.asarray(ys, dtype=float)[:1], grid.size, axis=0)
    i = np.clip(np.searchsorted(ts, grid, side="right") - 1, 0, ts.size - 2)
    h = (ts[i + 1] - ts[i])[:, None]
    s = (grid - ts[i])[:, None] / h
    h00 = (1 + 2 * s) * (1 - s) ** 2
    h10 = s * (1 - s) ** 2
    h01 = s * s * (3 - 2 * s)
    h11 = s * s * (s - 1)
    return h00 * ys[i] + h10 * h * fs[i] + h01 * ys[i + 1] + h11 * h * fs[i + 1]


def _fit_tail(t, err, floor):
    """Least-squares line through ``log err`` over the tail: ``(α, log c, (t0, t1))``."""
    peak = int(np.argmax(err))
    after = err[peak:]
    pos = after[after > 0]
    end = max(floor, float(np.min(pos))) if pos.size else floor
    top = np.sqrt(err[peak] * end)
    idx = np.arange(err.size)
    sel = (idx > peak) & (err <= top) & (err >= floor) & (err > 0)
    if np.count_nonzero(sel) < 4:
        return float("nan"), float("nan"), (float("nan"), float("nan"))
    slope, icpt = np.polyfit(t[sel], np.log(err[sel]), 1)
    return float(-slope), float(icpt), (float(t[sel][0]), float(t[sel][-1]))


def _digital_gap(qp, u_star):
    from pdnn_circuit.core.baselines import available, solve_digital

    solver = "osqp" if available("osqp") else "slsqp"
    res = solve_digital(qp, solver)
    if not res.solved:
        return float("nan"), solver
    return float(np.max(np.abs(u_star - res.u))), solver


def sample_convergence(programmed, *, qp=None, settle_hint=None, points: int = 1000, extend: float = 1.5,
                       t_max_lambda: float = 1e4, max_wall: float = 10.0) -> SampleConvergence:
    """Run a recorded sample again on the emulator: dense output, ``d*`` and fitted rate.

    Parameters
    ----------
    programmed : Programmed — board, LVI, κ, start and tolerance of the sample; with its
        ``T`` (a scaled programming) the dense output, ``d*`` and the error are unscaled to
        the problem's units, ``d = T d̃``
    qp : QP, optional — the sample's QP, for the check against a digital solution
    settle_hint : float, optional — the backend's settling time, s: the re-run then goes
        straight to ``extend`` × it (a first run to quiescence finds it otherwise, or when
        the re-run does not settle by then)
    points : int — size of the fine grid
    extend : float — the grid spans ``extend`` × the settling time (the budget when the
        re-run does not settle)
    t_max_lambda : float — circuit-time budget of each re-run, in λ (a sample that does not
        settle within it is drawn up to where it got)
    max_wall : float — wall-time budget of each re-run, s

    Returns
    -------
    SampleConvergence
    """
    from pdnn_circuit.circuit.emulator import program, run_model

    if not (isinstance(points, int) and points >= 2):
        raise ValueError(f"points: must be an integer ≥ 2, got {points!r}")
    if not (np.isfinite(extend) and extend >= 1):
        raise ValueError(f"extend: must be a finite number ≥ 1, got {extend!r}")
    p = programmed
    model = program(p.real, p.lvi, p.kappa)
    started = model
    if p.y0 is not None:  # the backend's start is not initial_state(d0): run_model asks for it there
        started = copy.copy(model)
        y0 = np.array(p.y0, dtype=float).reshape(1, model.n_states)
        started.initial_state = lambda d0=None: y0.copy()
    lam = p.real.spec.lam
    k = p.lvi.k

    def transient(t_end):
        t_end = t_end if t_end > 0 else 5 * lam  # a start that is already quiescent still gets a picture
        return run_model(started, tol=p.tol, t_max=t_end, d0=p.d0, record=True, stop_on_settle=False,
                         max_wall=max_wall)

    run = None
    if settle_hint is not None and np.isfinite(settle_hint) and settle_hint > 0:
        run = transient(extend * settle_hint)
        if not np.isfinite(run.settle_time[0]):
            run = None
    if run is None:
        first = run_model(started, tol=p.tol, t_max=t_max_lambda * lam, d0=p.d0, max_wall=max_wall)
        settle = float(first.settle_time[0])
        run = transient(extend * settle if np.isfinite(settle) else first.t_reached)
    settle = float(run.settle_time[0])
    Y = run.ys[:, 0, :]
    F = model.rhs(Y) / lam  # the model's rhs is λ·ẏ
    grid = np.linspace(0.0, float(run.t[-1]), points)
    T = np.ones(k) if getattr(p, "T", None) is None else np.asarray(p.T, dtype=float)
    knots_d, knots_ddot = T * Y[:, :k] / p.kappa, T * F[:, :k] / p.kappa  # the problem's units (d = T d̃)
    d = hermite_dense(run.t, knots_d, knots_ddot, grid)
    tol_star = max(STAR_FACTOR * p.tol, STAR_FLOOR)
    star = run_model(model, tol=tol_star, t_max=t_max_lambda * lam, d0=run.d[0], max_wall=max_wall)
    d_star = T * star.d[0]
    err = np.linalg.norm(d - d_star, axis=1)
    rate, log_c, window = _fit_tail(grid, err, max(FIT_FLOOR * p.tol, 1e3 * tol_star))
    gap, solver = (float("nan"), "")
    if qp is not None:
        gap, solver = _digital_gap(qp, d_star[:qp.n])
    return SampleConvergence(t=grid, d=d, d_star=d_star, d_star_settled=star.status == "settled",
                             d_star_tol=tol_star, err=err, settle_time=settle,
                             status="settled" if np.isfinite(settle) else run.status,
                             knots_t=np.asarray(run.t), knots_d=knots_d, knots_ddot=knots_ddot,
                             rate=rate, log_c=log_c, fit_window=window,
                             quiescence_rate=run.convergence_rate(0, p.tol), lam=lam, tol=p.tol,
                             digital_gap=gap, digital_solver=solver)

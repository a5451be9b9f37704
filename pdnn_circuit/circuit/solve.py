"""``solve``: run a QP on the ideal LVI-PDNN, eq. (32), or on a non-ideal board.

The ideal circuit is integrated by :mod:`pdnn_circuit.core.ideal` (or exactly,
piecewise-linearly, by :mod:`pdnn_circuit.core.pwl`), a board by
:mod:`pdnn_circuit.circuit.emulator`; both stop at quiescence ``‖λ ḋ‖₂ ≤ tol·ς`` (see
:mod:`pdnn_circuit.core.ideal` for the criterion and what it certifies). A ``tol`` below
what double precision can certify for the problem (:func:`~pdnn_circuit.core.ideal.min_tol`)
is refused.
"""

from __future__ import annotations

import time

import numpy as np

from pdnn_circuit.core.lvi import LVI
from pdnn_circuit.core.ode import integrate
from pdnn_circuit.core.qp import QP
from pdnn_circuit.core.solution import Solution
from pdnn_circuit.core.ideal import (AUTO_PWL_MAX_K, DEFAULT_LAMBDA, DEFAULT_T_MAX_LAMBDA, DEFAULT_TOL, METHODS,
                                     check_positive, check_tol, empty_solution, finish_solution, local_error_tol,
                                     pdnn_rhs, rounding_bound)

__all__ = ["solve"]

def solve(qp: QP, *, lam: float | None = None, tol: float = DEFAULT_TOL, circuit=None,
          seed=0, d0=None, t_max=None, max_steps: int = 200_000, max_wall: float = 60.0,
          check: bool = True, record: bool = False, sparse: bool = False,
          method: str = "auto", precondition=False, programming: str = "scaled", atol: float | None = None,
          rtol: float | None = None, _weights=None) -> Solution:
    """Solve a QP with the LVI-PDNN circuit.

    Parameters
    ----------
    qp : QP
        The problem.
    lam : float, optional
        Integrator time constant λ = RC, s (γ = 1/λ in eq. (32)); default: the circuit
        specification's λ (1e-6 s for every preset).
    tol : float, default 1e-6
        Settling tolerance: quiescence ``‖λ ḋ‖₂ ≤ tol`` (problem units).
    circuit : None, str or CircuitSpec
        ``None`` or ``"ideal"`` runs eq. (32) exactly; any other specification (a preset
        name such as ``"typical"``, a TOML path or a ``CircuitSpec``) runs the netlist
        emulator with that circuit's non-idealities.
    seed : int, default 0
        Which board: the per-instance component values of a non-ideal circuit are drawn
        from it (board 0 of the seed; ``None`` draws a fresh random board).
    d0 : array_like (k,), optional
        Initial integrator outputs (default 0: discharged capacitors). Passing the
        previous solution is the circuit's physical warm start.
    t_max : float, optional
        Circuit-time budget, s (default 1e5 λ).
    max_steps : int
        Integrator step budget.
    max_wall : float
        Wall-time budget, s.
    check : bool, default True
        Run the digital feasibility/boundedness pre-check first (two small LPs).
    record : bool
        Keep the trajectory ``d(t)`` in the result.
    sparse : bool
        Run the sparse netlist (structurally-zero weights pruned) in the emulator, also
        for the ideal circuit.
    method : {"auto", "dopri5", "pwl"}, default "auto"
        Integrator of the ideal circuit: adaptive Dormand–Prince 5(4) (explicit, so
        stability-limited on stiff problems), ``"pwl"`` — exact integration between
        limiter switchings (:mod:`pdnn_circuit.core.pwl`; copes with any stiffness), or
        ``"auto"``: ``"pwl"`` when ``k ≤ AUTO_PWL_MAX_K``, else ``"dopri5"``. Non-ideal
        circuits always run the netlist emulator (DOPRI5, or the IMEX pair
        ARK5(4)8L[2]SA on boards with summer poles: :mod:`pdnn_circuit.core.ode`).
    precondition : bool or "auto", default False
        Program the circuit with the Ruiz/cost-scaled problem
        (:func:`pdnn_circuit.core.precondition.precondition`) and unscale its output;
        ``"auto"`` does so when the KKT imbalance exceeds
        :data:`pdnn_circuit.core.precondition.AUTO_THRESHOLD`. Quiescence is then observed on
        the unscaled read-out ``‖T ⊙ λḋ̃‖₂ ≤ tol`` (``d = T d̃``), so ``tol`` keeps its
        meaning in problem units. The report lands in ``extra["precondition"]``.
    programming : {"scaled", "raw"}, default "scaled"
        How a board is programmed (:func:`pdnn_circuit.circuit.board.lower`): the
        equilibrated LVI, every weight within ``multiplier.range``, its output unscaled;
        or the LVI as posed (a weight beyond the range is a ``ValueError`` naming it). The
        ideal circuit has no range, so both program it as posed. ``extra`` reports the
        ``programming`` and the largest programmed weight ``max_abs_weight``.
    atol, rtol : float, optional
        The settling criterion in scipy's terms (either given: they replace ``tol``, the
        other defaults to 0): quiescent when ``‖λ ḋ‖₂ ≤ atol + rtol·S``, ``S`` the data's
        magnitude ``max(max|M_ij|, max|p_i|)`` of the problem's LVI — an absolute part in
        the problem's units and a part relative to the data (as OSQP's ``eps_abs``,
        ``eps_rel``). That is ``tol = (atol + rtol·S)/ς`` in the terms above; the result's
        ``extra["tol"]`` says which ``tol`` was used.

    Returns
    -------
    Solution

    Notes
    -----
    Eq. (32) of Li et al. (2016); convergence is exponential (Theorem 1).

    Examples
    --------
    >>> from pdnn_circuit import QP, solve
    >>> sol = solve(QP([[2.0]], [-2.0], lb=[-0.5], ub=[0.5]))
    >>> sol.status, round(float(sol.u[0]), 6)
    ('solved', 0.5)
    """
    if not isinstance(qp, QP):
        raise TypeError(f"qp: expected a QP, got {type(qp).__name__}")
    if atol is not None or rtol is not None:
        tol = _tol_from_atol_rtol(qp.to_lvi(), atol, rtol)
        sol = solve(qp, lam=lam, tol=tol, circuit=circuit, seed=seed, d0=d0, t_max=t_max, max_steps=max_steps,
                    max_wall=max_wall, check=check, record=record, sparse=sparse, method=method,
                    precondition=precondition, programming=programming)
        sol.extra["tol_from"] = {"atol": atol or 0.0, "rtol": rtol or 0.0, "tol": tol}
        return sol
    if method not in METHODS:
        raise ValueError(f"method: expected one of {', '.join(METHODS)}, got {method!r}")
    from pdnn_circuit.circuit.board import PROGRAMMINGS
    from pdnn_circuit.core.precondition import should_precondition

    if programming not in PROGRAMMINGS:
        raise ValueError(f"programming: expected one of {', '.join(PROGRAMMINGS)}, got {programming!r}")
    if should_precondition(qp, precondition):
        return _solve_preconditioned(qp, lam=lam, tol=tol, circuit=circuit, seed=seed,
                                     d0=d0, t_max=t_max, max_steps=max_steps, max_wall=max_wall,
                                     check=check, record=record, sparse=sparse, method=method,
                                     programming=programming)
    is_ideal = _is_ideal(circuit)
    if lam is None:
        from pdnn_circuit.circuit.spec import get_spec

        lam = DEFAULT_LAMBDA if is_ideal else get_spec(circuit).lam
    lam = check_positive("lam", lam)
    lvi = qp.to_lvi()
    tol = check_tol(tol, lvi)
    t_max = DEFAULT_T_MAX_LAMBDA * lam if t_max is None else check_positive("t_max", t_max)
    if not (isinstance(max_wall, (int, float)) and max_wall >= 0):  # NaN fails this too
        raise ValueError(f"max_wall: must be a number ≥ 0 (s), got {max_wall!r}")
    pre_check = _pre_check(qp, check, lam, circuit, is_ideal)
    if isinstance(pre_check, Solution):
        return pre_check
    wall0 = time.perf_counter()  # wall_time: the emulation only (not the digital pre-check)
    if not is_ideal or sparse:  # a sparse board is a netlist: emulate it
        from pdnn_circuit.circuit.emulator import solve_circuit

        sol = solve_circuit(qp, circuit, lam=lam, tol=tol, seed=seed, d0=d0, t_max=t_max,
                            max_steps=max_steps, max_wall=max_wall, record=record,
                            sparse=sparse, wall0=wall0, programming=programming)
        sol.extra.update(pre_check)
        return sol
    k = lvi.k
    if d0 is None:
        y0 = np.zeros((1, k))
    else:
        y0 = np.asarray(d0, dtype=float).reshape(1, -1)
        if y0.shape[1] != k or not np.all(np.isfinite(y0)):
            raise ValueError(f"d0: expected {k} finite values, got shape {np.shape(d0)}")
    if method == "auto":
        method = _auto_method(lvi)
    extra = dict(pre_check)
    extra.update(programming=programming, max_abs_weight=float(np.max(np.abs(lvi.M))) if k else 0.0)
    settle_tol = tol * lvi.settle_scale
    if method == "pwl":
        from pdnn_circuit.core.pwl import integrate_pwl

        run = integrate_pwl(lvi, y0[0], t_end=t_max / lam, settle_tol=settle_tol, weights=_weights,
                            max_steps=max_steps, max_wall=max_wall, record=record)
        extra.update(switches=run.switches, regions=run.regions, expms=run.expms,
                     settle_tol=run.settle_tol)
    else:
        quiet = None
        if _weights is not None:
            w = np.asarray(_weights, dtype=float)

            def quiet(y, f):
                return np.sqrt(np.sum((w * f) ** 2, axis=-1))
        etol = local_error_tol(settle_tol, lvi)
        run = integrate(pdnn_rhs(lvi), y0, t_end=t_max / lam, settle_tol=settle_tol,
                        rtol=etol, atol=etol, max_steps=max_steps,
                        max_wall=max_wall, record=record, quiet=quiet)
    extra.update(method=method, t_reached_s=run.t * lam, settle_threshold=settle_tol)
    status = "solved" if run.status == "settled" else "not_settled"
    settle = float(run.settle_time[0]) * lam if status == "solved" else np.nan
    if status == "solved":
        message = f"quiescent (‖λ ḋ‖₂ ≤ {_threshold_text(tol, lvi)}) at t/λ = {run.t:.6g}"
    else:
        message = f"{run.status}: {run.message.replace('t = ', 't/λ = ')}"
    t = np.asarray(run.ts) * lam if record else None
    traj = np.asarray(run.ys)[:, 0, :] if record else None
    sol = finish_solution(qp, run.y[0], status, message, settle, lam, wall0, steps=run.steps,
                          nfev=run.nfev, t=t, trajectory=traj, extra=extra)
    if sol.status == "solved" and _weights is None:
        # the guarantee "solved ⇒ residual ≤ tol" is checked, not assumed
        noise = rounding_bound(lvi, sol.d)
        why = None
        if not sol.residual <= tol:
            why = f"the projection residual {sol.residual:.3g} exceeds tol = {tol:g}"
        elif noise > settle_tol:
            why = (f"rounding at the settled state (up to {noise:.3g}) exceeds the threshold "
                   f"{settle_tol:.3g}")
        if why:
            sol.status = "not_settled"
            sol.settle_time = np.nan
            sol.message = f"quiescent, but {why}: not certified in double precision; raise tol"
    return sol


def _tol_from_atol_rtol(lvi: LVI, atol, rtol) -> float:
    """``tol`` of the criterion ``‖λḋ‖₂ ≤ tol·ς`` equivalent to ``‖λḋ‖₂ ≤ atol + rtol·S``."""
    vals = []
    for name, v in (("atol", atol), ("rtol", rtol)):
        if v is None:
            vals.append(0.0)
            continue
        if isinstance(v, bool) or not isinstance(v, (int, float, np.floating)) or not (np.isfinite(v) and v >= 0):
            raise ValueError(f"{name}: must be a finite number ≥ 0, got {v!r}")
        vals.append(float(v))
    a, r = vals
    if a + r * lvi.data_scale <= 0:
        raise ValueError(f"atol: atol + rtol·S must be > 0 (atol = {a:g}, rtol = {r:g}, data scale S = "
                         f"{lvi.data_scale:g})")
    return (a + r * lvi.data_scale) / lvi.settle_scale


def _is_ideal(circuit) -> bool:
    return circuit is None or (isinstance(circuit, str) and circuit == "ideal")


def _threshold_text(tol: float, lvi: LVI) -> str:
    sc = lvi.settle_scale
    return f"{tol:g}" if sc == 1.0 else f"tol·ς = {tol:g}·{sc:.3g} (data scale ς)"


def _pre_check(qp: QP, check: bool, lam, circuit, is_ideal):
    """The digital pre-check: a :class:`Solution` when the circuit must not run
    (infeasible, unbounded), else the ``extra`` entries it adds (its verdict, its time)."""
    if not check:
        return {"pre_check": "skipped"}
    t0 = time.perf_counter()
    feas = qp.check_feasibility()
    dt = time.perf_counter() - t0
    if feas.status in ("infeasible", "unbounded"):
        sol = empty_solution(qp, feas.status, feas.message, lam, t0,
                              "ideal" if is_ideal else str(getattr(circuit, "name", circuit)))
        sol.wall_time = 0.0
        sol.extra.update(pre_check=feas.status, pre_check_time_s=dt)
        return sol
    out = {"pre_check": feas.status, "pre_check_time_s": dt}
    if feas.status == "undecided":
        out["pre_check_message"] = feas.message
    return out


def _auto_method(lvi: LVI) -> str:
    return "pwl" if lvi.k <= AUTO_PWL_MAX_K else "dopri5"


def _solve_preconditioned(qp: QP, *, lam, tol, circuit, seed, d0, t_max, max_steps,
                          max_wall, check, record, sparse, method, programming) -> Solution:
    """Program the circuit with the scaled QP, run it, and unscale its output."""
    from pdnn_circuit.core.precondition import precondition as _precondition

    is_ideal = _is_ideal(circuit)
    tol = check_positive("tol", tol)
    pre_check = _pre_check(qp, check, DEFAULT_LAMBDA if lam is None else lam, circuit, is_ideal)
    if isinstance(pre_check, Solution):
        return pre_check
    wall0 = time.perf_counter()
    pre = _precondition(qp)
    T = pre.T
    d0s = None if d0 is None else pre.scale(np.asarray(d0, dtype=float).reshape(-1))
    if is_ideal and not sparse:
        sub = solve(pre.scaled, lam=lam, tol=tol, d0=d0s, t_max=t_max, max_steps=max_steps,
                    max_wall=max_wall, check=False, record=record, method=method,
                    precondition=False, programming=programming, _weights=T)
    else:
        # the netlist emulator observes quiescence on its own nets: tighten tol so that
        # the unscaled read-out moves by at most tol
        sub = solve(pre.scaled, lam=lam, tol=tol / max(1.0, float(np.max(T))), circuit=circuit,
                    seed=seed, d0=d0s, t_max=t_max, max_steps=max_steps, max_wall=max_wall,
                    check=False, record=record, sparse=sparse, precondition=False, programming=programming)
    extra = dict(sub.extra)
    extra.update(pre_check)
    extra["precondition"] = pre.to_dict()
    if not (is_ideal and not sparse):
        sub.message += (f" on the scaled board's integrators, chosen so that the unscaled read-out "
                        f"moves by at most tol = {tol:g}")
    traj = pre.unscale(sub.trajectory) if sub.trajectory is not None else None
    return finish_solution(qp, pre.unscale(sub.d), sub.status, sub.message, sub.settle_time,
                           sub.lam, wall0, circuit=sub.circuit, steps=sub.steps, nfev=sub.nfev,
                           t=sub.t, trajectory=traj, extra=extra)

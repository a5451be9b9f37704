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
from pdnn_circuit.core.budgets import (DOPRI5_STABILITY, HORIZON_FLOOR_LAMBDA, horizon, region_outlook,
                                       relative_residual, step_budget)
from pdnn_circuit.core.ideal import (AUTO_PWL_MAX_K, DEFAULT_LAMBDA, DEFAULT_T_MAX_LAMBDA, DEFAULT_TOL, METHODS,
                                     check_positive, check_tol, empty_solution, finish_solution, local_error_tol,
                                     pdnn_rhs, rounding_bound, stiffness)

__all__ = ["solve", "BOARD_MAX_STEPS"]

BOARD_MAX_STEPS = 200_000
"""Default step budget of a board's (netlist emulator's) run."""

def solve(qp: QP, *, lam: float | None = None, tol: float = DEFAULT_TOL, circuit=None,
          seed=0, d0=None, t_max=None, max_steps: int | None = None, max_wall: float = 60.0,
          check: bool = True, record: bool = False, sparse: bool = False,
          method: str = "auto", precondition=False, programming: str = "scaled", atol: float | None = None,
          rtol: float | None = None, runner=None, _weights=None) -> Solution:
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
        Circuit-time budget, s. Default on the ideal circuit: scaled to the programmed
        problem, :data:`~pdnn_circuit.core.budgets.HORIZON_SAFETY` times the settle time
        estimated from its slowest rate, within [1e5 λ, ``MAX_T_LAMBDA``]
        (:func:`pdnn_circuit.core.budgets.horizon`; with ``"pwl"`` estimated only once the
        run reaches 1e5 λ); on a board 1e5 λ.
    max_steps : int, optional
        Integrator step budget. Default on the ideal circuit: 10⁶ for ``"pwl"``, for
        ``"dopri5"`` twice the stability-bound steps over the horizon
        (:func:`pdnn_circuit.core.budgets.step_budget`); on a board 200 000.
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
        ``"auto"``: on a board, when the KKT imbalance exceeds
        :data:`pdnn_circuit.core.precondition.AUTO_THRESHOLD`; on the ideal circuit, when
        ``tol`` is below what double precision certifies for the problem as posed but not
        for the scaled one, or when the problem as posed is stiff (:data:`AUTO_STIFFNESS`)
        and scaling lowers that :data:`AUTO_STIFFNESS_GAIN`-fold. On the ideal circuit
        quiescence is then observed on the unscaled read-out, ``‖T ⊙ λḋ̃‖₂ ≤ tol·ς̃``
        (``d = T d̃``), and ``solved`` is checked on the problem as posed:
        ``extra["residual_rel"] ≤ tol``
        (:func:`pdnn_circuit.core.budgets.relative_residual`); where it is not yet met, the
        run goes on with weights ``max(T, 1)`` and a tightened threshold (at most
        :data:`REFINE_ROUNDS` times, ``extra["refinements"]``). The report lands in
        ``extra["precondition"]``, the choice and its reason in ``extra["choices"]``.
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
    runner : callable, optional
        What runs a board: a callable with
        :func:`~pdnn_circuit.circuit.emulator.run_model`'s signature; default the numpy
        model. ``pdnn_circuit.solve`` (:func:`pdnn_circuit.native.engine.solve`) takes an
        ``engine`` name instead and passes the engine here.

    Returns
    -------
    Solution
        ``extra`` states what the run chose and why (``choices``: ``precondition``,
        ``method``), the budgets it had (``budgets``: ``t_max_lambda``, ``max_steps``,
        ``max_wall_s``, each with its ``basis``) and why it stopped (``stop``: ``reason``
        ``settled``, ``t_max``, ``max_steps``, ``max_wall``, ``diverged`` or ``check``, and
        ``advice`` — what to try).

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

    if programming not in PROGRAMMINGS:
        raise ValueError(f"programming: expected one of {', '.join(PROGRAMMINGS)}, got {programming!r}")
    is_ideal = _is_ideal(circuit)
    use_pre, pre_why = _precondition_choice(qp, precondition, tol, is_ideal and not sparse)
    if use_pre:
        return _solve_preconditioned(qp, lam=lam, tol=tol, circuit=circuit, seed=seed,
                                     d0=d0, t_max=t_max, max_steps=max_steps, max_wall=max_wall,
                                     check=check, record=record, sparse=sparse, method=method,
                                     programming=programming, why=pre_why, runner=runner)
    if lam is None:
        from pdnn_circuit.circuit.spec import get_spec

        lam = DEFAULT_LAMBDA if is_ideal else get_spec(circuit).lam
    lam = check_positive("lam", lam)
    lvi = qp.to_lvi()
    tol = check_tol(tol, lvi)
    if not (isinstance(max_wall, (int, float)) and max_wall >= 0):  # NaN fails this too
        raise ValueError(f"max_wall: must be a number ≥ 0 (s), got {max_wall!r}")
    if max_steps is not None and (isinstance(max_steps, bool) or not isinstance(max_steps, (int, np.integer))
                                  or max_steps < 1):
        raise ValueError(f"max_steps: must be an integer ≥ 1, got {max_steps!r}")
    budgets = {}
    if t_max is not None:
        t_max = check_positive("t_max", t_max)
        budgets.update(t_max_lambda=t_max / lam, t_max_basis="as given")
    elif is_ideal and not sparse:
        pass  # scaled to the problem, once the integrator is chosen (below)
    else:
        t_max = DEFAULT_T_MAX_LAMBDA * lam
        budgets.update(t_max_lambda=DEFAULT_T_MAX_LAMBDA, t_max_basis="fixed (a board's default)")
    budgets.update(max_wall_s=float(max_wall))
    if max_steps is not None:
        budgets.update(max_steps=int(max_steps), max_steps_basis="as given")
    elif not is_ideal or sparse:
        max_steps = BOARD_MAX_STEPS
        budgets.update(max_steps=max_steps, max_steps_basis="fixed (a board's default)")
    choices = {"precondition": {"applied": False, "reason": pre_why}}
    pre_check = _pre_check(qp, check, lam, circuit, is_ideal)
    if isinstance(pre_check, Solution):
        return pre_check
    wall0 = time.perf_counter()  # wall_time: the emulation only (not the digital pre-check)
    if not is_ideal or sparse:  # a sparse board is a netlist: emulate it
        from pdnn_circuit.circuit.emulator import solve_circuit

        sol = solve_circuit(qp, circuit, lam=lam, tol=tol, seed=seed, d0=d0, t_max=t_max,
                            max_steps=max_steps, max_wall=max_wall, record=record,
                            sparse=sparse, wall0=wall0, programming=programming, runner=runner)
        sol.extra.update(pre_check)
        sol.extra.update(choices=choices, budgets=budgets, stop=_board_stop(sol, budgets))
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
        choices["method"] = {"name": method, "reason": (
            f"k = {k} ≤ {AUTO_PWL_MAX_K}: exact between limiter switchings, whatever the stiffness"
            if method == "pwl" else
            f"k = {k} > {AUTO_PWL_MAX_K}: the exact integrator costs O(k³) per limiter pattern")}
    else:
        choices["method"] = {"name": method, "reason": "as asked"}
    lazy = t_max is None and method == "pwl"
    if t_max is None and not lazy:
        t_max = _scaled_horizon(lvi, tol, budgets) * lam
    elif lazy:
        # pwl's cost hardly grows with the horizon, and most problems settle well within the
        # floor: run to the floor first, and estimate the problem's horizon only if it is reached
        t_max = HORIZON_FLOOR_LAMBDA * lam
        budgets.update(t_max_lambda=HORIZON_FLOOR_LAMBDA,
                       t_max_basis=(f"the floor {HORIZON_FLOOR_LAMBDA:g} λ; a longer horizon, scaled to the "
                                    "problem, is estimated only if the run reaches it"))
    stiff = stiffness(lvi) if method == "dopri5" else None
    if max_steps is None:
        max_steps, basis = step_budget(method, lvi, t_max / lam, stiff)
        budgets.update(max_steps=max_steps, max_steps_basis=basis)
    extra = dict(pre_check)
    extra.update(programming=programming, max_abs_weight=float(np.max(np.abs(lvi.M))) if k else 0.0)
    settle_tol = tol * lvi.settle_scale
    if method == "pwl":
        from pdnn_circuit.core.pwl import integrate_pwl

        run = integrate_pwl(lvi, y0[0], t_end=t_max / lam, settle_tol=settle_tol, weights=_weights,
                            max_steps=max_steps, max_wall=max_wall, record=record)
        if lazy and run.status == "t_end":
            t_full = _scaled_horizon(lvi, tol, budgets)
            if t_full > run.t:
                more = integrate_pwl(lvi, run.y[0], t_end=t_full - run.t, settle_tol=settle_tol,
                                     weights=_weights, max_steps=max(max_steps - run.steps, 1),
                                     max_wall=max(max_wall - (time.perf_counter() - wall0), 0.0), record=record)
                run = _chain(run, more, max_steps=max_steps, max_wall=max_wall)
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
    stop = _ideal_stop(run, method, budgets, lvi, settle_tol, stiff)
    if status == "solved":
        message = f"quiescent (‖λ ḋ‖₂ ≤ {_threshold_text(tol, lvi)}) at t/λ = {run.t:.6g}"
    else:
        message = f"{run.status}: {run.message.replace('t = ', 't/λ = ')}; {stop['advice']}"
    extra.update(choices=choices, budgets=budgets, stop=stop)
    t = np.asarray(run.ts) * lam if record else None
    traj = np.asarray(run.ys)[:, 0, :] if record else None
    sol = finish_solution(qp, run.y[0], status, message, settle, lam, wall0, steps=run.steps,
                          nfev=run.nfev, t=t, trajectory=traj, extra=extra)
    if sol.status == "solved" and (_weights is None or np.min(_weights) >= 1.0):
        # the guarantee "solved ⇒ residual ≤ tol" is checked, not assumed (weights ≥ 1
        # only tighten the test, so it holds for a preconditioned run's programmed problem)
        noise = rounding_bound(lvi, sol.d)
        why = None
        if not sol.residual <= tol:
            why = f"the projection residual {sol.residual:.3g} exceeds tol = {tol:g}"
        elif noise > settle_tol:
            why = (f"rounding at the settled state (up to {noise:.3g}) exceeds the threshold "
                   f"{settle_tol:.3g}")
        if why:
            _refuse(sol, f"quiescent, but {why}: not certified in double precision", "raise tol")
    if _weights is None:
        _certify(sol, qp, tol)
    return sol


def _scaled_horizon(lvi: LVI, tol: float, budgets: dict) -> float:
    """:func:`~pdnn_circuit.core.budgets.horizon` of ``lvi`` in λ, recorded in ``budgets``."""
    hz = horizon(lvi, tol)
    budgets.update(t_max_lambda=hz["t_max_lambda"], t_max_basis=hz["basis"],
                   expected_settle_lambda=hz["expected_lambda"], slow_rate_per_lambda=hz["rate"])
    return hz["t_max_lambda"]


def _chain(first, more, *, max_steps, max_wall):
    """One :class:`~pdnn_circuit.core.pwl.PwlRun` of ``first`` continued by ``more`` (which
    started where ``first`` ended, its times counted from there)."""
    t1 = first.t
    more.t = t1 + more.t
    more.settle_time = t1 + np.asarray(more.settle_time, dtype=float)
    more.steps += first.steps
    more.nfev += first.nfev
    more.switches += first.switches
    more.regions += first.regions
    more.expms += first.expms
    if first.ts is not None and more.ts is not None and len(first.ts):
        more.ts = list(first.ts) + [t1 + x for x in list(more.ts)[1:]]
        more.ys = list(first.ys) + list(more.ys)[1:]
        more.qs = list(first.qs) + list(more.qs)[1:]
    at = f"at t = {more.t:.6g}"
    more.message = {"settled": f"quiescent (≤ {more.settle_tol:g}) {at}",
                    "t_end": f"reached t_end = {more.t:g}",
                    "max_steps": f"step budget of {max_steps} spent {at}",
                    "wall_time": f"wall-time budget of {max_wall:g} s spent {at}"}.get(
                        more.status, f"{more.message} (after t = {t1:.6g})")
    return more


def _refuse(sol: Solution, why: str, advice: str) -> None:
    """Turn a ``solved`` verdict that failed its check into ``not_settled`` (reason ``check``)."""
    sol.status = "not_settled"
    sol.settle_time = np.nan
    sol.message = f"{why}; {advice}"
    sol.extra["stop"] = {"reason": "check", "text": why, "advice": advice}


def _certify(sol: Solution, qp: QP, tol: float) -> None:
    """Check a ``solved`` answer against the problem as posed: its block-relative residual
    (:func:`~pdnn_circuit.core.budgets.relative_residual`) must be ``≤ tol``."""
    rel = relative_residual(qp.to_lvi(), sol.d, qp.n, qp.m)
    sol.extra["residual_rel"] = rel
    if sol.status == "solved" and not rel <= tol:
        _refuse(sol, f"quiescent, but the answer's relative residual on the problem as posed, {rel:.3g}, "
                     f"exceeds tol = {tol:g}", "raise tol, or run with --precondition on")


AUTO_STIFFNESS = 1e6
"""``precondition="auto"`` on the ideal circuit scales a problem whose stiffness as posed
(:func:`~pdnn_circuit.core.ideal.stiffness`) exceeds this, when scaling lowers it at least
:data:`AUTO_STIFFNESS_GAIN`-fold."""

AUTO_STIFFNESS_GAIN = 10.0


def _precondition_choice(qp: QP, precondition, tol, exact: bool) -> tuple[bool, str]:
    """``(apply, reason)`` for ``precondition`` (True/False/None/"auto") on ``qp``.

    ``"auto"`` on a board (``exact`` false): the KKT imbalance rule of
    :func:`~pdnn_circuit.core.precondition.should_precondition`. On the ideal circuit
    (``exact``), which runs the LVI itself: scale when ``tol`` is below what double
    precision certifies for the problem as posed but not for the scaled one, or when the
    problem as posed is stiff (:data:`AUTO_STIFFNESS`) and scaling removes most of it;
    otherwise run it as posed (scaling can also slow a well-posed problem down)."""
    from pdnn_circuit.core.precondition import AUTO_THRESHOLD, imbalance, should_precondition

    if not isinstance(precondition, str):
        on = should_precondition(qp, precondition)
        if on:
            return True, "asked"
        return False, "not asked" if exact else "not asked (a board's programming equilibrates what it programs)"
    should_precondition(qp, precondition)  # validates the string
    if not exact:
        imb = imbalance(qp)
        if imb > AUTO_THRESHOLD:
            return True, f"auto: KKT imbalance {imb:.3g} > {AUTO_THRESHOLD:g}"
        return False, f"auto: KKT imbalance {imb:.3g} ≤ {AUTO_THRESHOLD:g}"
    from pdnn_circuit.core.ideal import min_tol
    from pdnn_circuit.core.precondition import precondition as _scaled

    lvi = qp.to_lvi()
    scaled = _scaled(qp, report=False).scaled.to_lvi()
    try:
        t = float(tol)
    except (TypeError, ValueError):
        t = float("nan")
    floor = min_tol(lvi)
    if t < floor and min_tol(scaled) <= t:
        return True, (f"auto: tol = {t:g} is below what double precision certifies for the problem "
                      f"as posed ({floor:.3g}), not for the scaled one")
    s0, s1 = stiffness(lvi), stiffness(scaled)
    if s0 > AUTO_STIFFNESS and AUTO_STIFFNESS_GAIN * s1 <= s0:
        return True, f"auto: stiffness {s0:.3g} as posed > {AUTO_STIFFNESS:g}, {s1:.3g} scaled"
    return False, f"auto: stiffness {s0:.3g} as posed, tol certifiable as posed"


_STATUS_REASON = {"settled": "settled", "t_end": "t_max", "max_steps": "max_steps", "wall_time": "max_wall",
                  "diverged": "diverged"}


def _ideal_stop(run, method: str, budgets: dict, lvi: LVI, settle_tol: float, stiff) -> dict:
    """Why an ideal run stopped: ``{"reason", "text", "advice"}`` (``advice``: what to try)."""
    from pdnn_circuit.core import limits

    reason = _STATUS_REASON.get(run.status, run.status)
    at = f"at t/λ = {run.t:.6g}"
    if reason == "settled":
        return {"reason": "settled", "text": f"quiescent {at}", "advice": ""}
    if reason == "t_max":
        T = budgets["t_max_lambda"]
        text = f"the circuit-time budget t_max = {T:.3g} λ ended it ({budgets['t_max_basis']})"
        q = float(np.ravel(run.quiet)[0]) if np.size(run.quiet) else np.inf
        look = region_outlook(lvi, np.ravel(run.y), q, settle_tol) if np.isfinite(q) else None
        cap = float(limits.get("MAX_T_LAMBDA"))
        if look is None:
            advice = f"raise t_max (--t-max, up to {cap:g} λ)"
        elif look["more_lambda"] is None:
            advice = ("its present limiter region has no decaying mode (a degenerate direction): "
                      "try --precondition on, or check the problem")
        else:
            want = 2.0 * (run.t + look["more_lambda"])
            text += (f"; in its present limiter region it decays at {look['rate']:.3g}/λ and needs about "
                     f"{look['more_lambda']:.3g} λ more")
            advice = (f"try --t-max {want:.2g}" if want <= cap else
                      f"that is beyond the limit MAX_T_LAMBDA = {cap:g} λ: try --precondition on, or raise "
                      f"the limit ({limits.env_name('MAX_T_LAMBDA')}) and --t-max {want:.2g}")
        return {"reason": reason, "text": text, "advice": advice}
    if stiff is None:
        stiff = stiffness(lvi)
    if reason == "max_steps":
        N = budgets["max_steps"]
        text = f"the step budget of {N} steps ended it {at}"
        advice = f"try --max-steps {10 * N}"
        if method == "dopri5":
            advice += (f", or --method pwl (DOPRI5's steps are bound by stability, h ≤ "
                       f"{DOPRI5_STABILITY:g}/{stiff:.3g} λ)")
        return {"reason": reason, "text": text, "advice": advice}
    if reason == "max_wall":
        W = budgets["max_wall_s"]
        text = f"the wall-time budget of {W:g} s ended it {at}"
        advice = f"try --max-wall {max(4 * W, 1):g}"
        if method == "dopri5":
            advice += f", or --method pwl (stiffness {stiff:.3g} bounds DOPRI5's steps)"
        elif stiff > AUTO_STIFFNESS:
            advice += f", or --precondition on (stiffness {stiff:.3g}: limiter switchings are located slowly)"
        return {"reason": reason, "text": text, "advice": advice}
    return {"reason": reason, "text": f"the state diverged {at}",
            "advice": "check the problem (W must be positive semidefinite for the circuit to converge)"}


def _board_stop(sol: Solution, budgets: dict) -> dict:
    """Why a board's run stopped, from its status and message (its own integrator)."""
    if sol.status == "solved":
        return {"reason": "settled", "text": sol.message, "advice": ""}
    msg = sol.message
    if sol.status == "unstable":
        return {"reason": "unstable", "text": msg, "advice": "a larger λ (pdnn-circuit design), the sparse "
                "netlist or faster parts"}
    for key, reason, advice in (("t_end", "t_max", "try --t-max with a longer horizon"),
                                ("step budget", "max_steps", "try --max-steps ×10"),
                                ("wall-time", "max_wall", "try a larger --max-wall"),
                                ("diverged", "diverged", "check the board's stability (pdnn-circuit design)")):
        if key in msg:
            return {"reason": reason, "text": msg, "advice": advice}
    return {"reason": sol.status, "text": msg, "advice": ""}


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
                          max_wall, check, record, sparse, method, programming, why="asked",
                          runner=None) -> Solution:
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
    if not (is_ideal and not sparse):
        # the netlist emulator observes quiescence on its own nets: tighten tol so that
        # the unscaled read-out moves by at most tol
        sub = solve(pre.scaled, lam=lam, tol=tol / max(1.0, float(np.max(T))), circuit=circuit,
                    seed=seed, d0=d0s, t_max=t_max, max_steps=max_steps, max_wall=max_wall,
                    check=False, record=record, sparse=sparse, precondition=False, programming=programming,
                    runner=runner)
        extra = _pre_extra(sub, pre_check, pre, why)
        sub.message += (f" on the scaled board's integrators, chosen so that the unscaled read-out "
                        f"moves by at most tol = {tol:g}")
        traj = pre.unscale(sub.trajectory) if sub.trajectory is not None else None
        return finish_solution(qp, pre.unscale(sub.d), sub.status, sub.message, sub.settle_time,
                               sub.lam, wall0, circuit=sub.circuit, steps=sub.steps, nfev=sub.nfev,
                               t=sub.t, trajectory=traj, extra=extra)
    # quiescence on the unscaled read-out: ‖T ⊙ λḋ̃‖₂ ≤ tol (d = T d̃ moves by at most tol)
    sub = solve(pre.scaled, lam=lam, tol=tol, d0=d0s, t_max=t_max, max_steps=max_steps,
                max_wall=max_wall, check=False, record=record, method=method,
                precondition=False, programming=programming, _weights=T)
    lam = sub.lam
    extra = _pre_extra(sub, pre_check, pre, why)
    runs, t_done, rounds = [sub], 0.0, []
    cur, tol_r = sub, tol
    from pdnn_circuit.core.ideal import min_tol

    floor = min_tol(pre.scaled.to_lvi())
    for _ in range(REFINE_ROUNDS):
        rel = _rel(qp, pre.unscale(cur.d))
        if cur.status != "solved" or rel <= tol:
            break
        # the read-out is quiet but the answer does not meet tol on the problem as posed
        # (a row whose scaling attenuates it is observed too weakly): go on from there with
        # quiescence weights max(T, 1) and a threshold tightened by the shortfall
        tol_r *= min(0.5, max(0.5 * tol / rel, 1e-3))
        if tol_r < floor:
            break
        t_done += cur.extra["t_reached_s"]
        b = sub.extra["budgets"]
        left_t = max(b["t_max_lambda"] - t_done / lam, 1.0)
        left_wall = max(float(max_wall) - (time.perf_counter() - wall0), 0.0)
        left_steps = max(int(b["max_steps"]) - sum(r.steps for r in runs), 1)
        cur = solve(pre.scaled, lam=lam, tol=tol_r, d0=cur.d, t_max=left_t * lam, max_steps=left_steps,
                    max_wall=left_wall, check=False, record=record, method=sub.extra.get("method", method),
                    precondition=False, programming=programming, _weights=np.maximum(T, 1.0))
        rounds.append({"from_lambda": t_done / lam, "tol": tol_r, "after": rel, "status": cur.status})
        runs.append(cur)
    status, message = cur.status, cur.message
    settle = t_done + cur.settle_time if status == "solved" else np.nan
    if rounds:
        for key in ("stop", "settle_threshold"):
            if key in cur.extra:
                extra[key] = cur.extra[key]
        extra["t_reached_s"] = t_done + cur.extra.get("t_reached_s", 0.0)
        extra["refinements"] = rounds
        if status == "solved":
            message = (f"quiescent (‖λ ḋ‖₂ ≤ {tol:g} on the read-out, then ≤ {tol_r:.3g} on the programmed "
                       f"problem) at t/λ = {settle / lam:.6g}")
        else:
            first = rounds[0]
            message = (f"the read-out was quiet at t/λ = {first['from_lambda']:.6g}, but the answer's relative "
                       f"residual on the problem as posed, {first['after']:.3g}, exceeded tol = {tol:g}; "
                       f"continued with the threshold down to {tol_r:.3g}: {cur.message}")
            if "stop" in cur.extra:
                extra["stop"] = dict(cur.extra["stop"], text=message)
    t_rec, traj = sub.t, sub.trajectory
    if record and t_rec is not None:
        offset = 0.0
        for prev, r in zip(runs, runs[1:]):
            offset += prev.extra["t_reached_s"]
            t_rec = np.concatenate([t_rec, offset + r.t[1:]])
            traj = np.concatenate([traj, r.trajectory[1:]])
    sol = finish_solution(qp, pre.unscale(cur.d), status, message, settle, lam, wall0, circuit=sub.circuit,
                          steps=sum(r.steps for r in runs), nfev=sum(r.nfev for r in runs),
                          t=t_rec, trajectory=pre.unscale(traj) if traj is not None else None, extra=extra)
    _certify(sol, qp, tol)  # the verdict is checked on the problem as posed
    return sol


REFINE_ROUNDS = 3
"""Continuations of a preconditioned ideal run whose quiet read-out does not yet meet ``tol``
on the problem as posed (each with a threshold tightened by the shortfall)."""


def _pre_extra(sub: Solution, pre_check: dict, pre, why: str) -> dict:
    extra = dict(sub.extra)
    extra.update(pre_check)
    extra["precondition"] = pre.to_dict()
    extra["choices"] = dict(extra.get("choices", {}), precondition={"applied": True, "reason": why})
    return extra


def _rel(qp: QP, d) -> float:
    return relative_residual(qp.to_lvi(), d, qp.n, qp.m)

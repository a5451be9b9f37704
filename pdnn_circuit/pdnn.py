"""The ideal LVI-PDNN, eq. (32), as a continuous-time system, and ``solve``.

    λ ḋ = (I + Mᵀ) { P_Ω(d − (M d + p)) − d },     γ = 1/λ

By Theorem 1 ``d(t)`` converges exponentially to the LVI solution ``d*`` from every
start. The integration runs in normalised time ``s = t/λ`` (so the dynamics does not
depend on λ and circuit seconds are ``t = λ s``) and stops when the integrators are
quiescent:

    ‖λ ḋ‖₂ = ‖(I + Mᵀ) e(d)‖₂ ≤ tol·ς,    ς = min(1, max(max|M_ij|, max|p_i|))

(``ς``: :attr:`LVI.settle_scale` — absolute for data of order one or more, relative for
problems whose data are all small). Since ``xᵀ(I + Mᵀ)x ≥ ‖x‖²`` (``M + Mᵀ`` is PSD) this
implies ``‖e(d)‖∞ ≤ ‖e(d)‖₂ ≤ tol·ς ≤ tol``: the projection residual is below ``tol``
whenever the ideal circuit reports ``solved`` (checked on the result). A ``tol`` below
what double precision can certify for the problem (:func:`min_tol`) is refused.
"""

from __future__ import annotations

import time

import numpy as np

from .lvi import LVI
from .ode import integrate
from .qp import QP
from .solution import Solution

__all__ = ["solve", "pdnn_rhs", "min_tol", "DEFAULT_LAMBDA", "DEFAULT_TOL", "METHODS"]

METHODS = ("dopri5", "pwl", "auto")
"""Integrators of the ideal circuit (see ``solve``)."""

AUTO_PWL_MAX_K = 400
"""``method="auto"`` runs ``"pwl"`` up to this many neurons (it costs O(k³) per limiter
pattern), ``"dopri5"`` beyond. Measured once (``solve``, this shared machine; the benchmark
suite's run in docs/performance.md differs by its load): ``pwl`` is 4–16× faster
than DOPRI5 on the paper QPs (k = 30: ~6 vs ~30 ms), random QPs (k = 16) and MPC QPs
up to k = 72, and settles the stiff MPC QPs that DOPRI5 cannot within its budgets
(k = 138: 0.34 s vs 19 s; k = 180: 1.7 s vs not settled in 30 s)."""

DEFAULT_LAMBDA = 1e-6
"""Default integrator time constant λ = RC, s (1 µs)."""

DEFAULT_TOL = 1e-6
"""Default settling tolerance (problem units)."""

DEFAULT_T_MAX_LAMBDA = 1e5
"""Default circuit-time budget, in units of λ."""

_ERR_FACTOR = 0.01
"""Local error tolerances of the integrator, relative to the settling tolerance.

Where the step size is limited by stability (the fast modes of (I + Mᵀ)M), an
error-controlled explicit method wanders by about its local tolerance per step; that
noise must stay well below ``tol`` or quiescence is never observed (measured on the
paper QP: rtol = atol = tol stalls for 2·10⁴ steps, 0.01·tol settles in ~100)."""


STIFFNESS_ITERATIONS = 20
"""Power iterations behind :func:`stiffness` (the compiled core uses the same number)."""


def stiffness(lvi: LVI) -> float:
    """``σ(1 + σ)`` with ``σ ≈ ‖M‖₂``: an estimate of the fastest rate (per λ) of eq. (32).

    ``‖(I + Mᵀ)M‖₂ ≤ (1 + ‖M‖₂)‖M‖₂``, and this tracks the spectral radius of the
    circuit's Jacobian closely (paper QP: 9.8 against 6.3; ``E = [[30]]``: 961 against
    902), where norm bounds such as ``‖M‖∞(1 + ‖M‖₁)`` overshoot 4×. σ comes from
    :data:`STIFFNESS_ITERATIONS` power iterations on ``MᵀM`` from the all-ones vector,
    times 1.05 (power iteration approaches σ from below) — the same arithmetic as the
    compiled core's ``program()``, O(k²) per iteration."""
    M = lvi.M
    k = lvi.k
    if not k or not np.any(M):
        return 0.0
    x = np.full(k, 1.0 / np.sqrt(k))
    sig2 = 0.0
    for _ in range(STIFFNESS_ITERATIONS):
        y = M.T @ (M @ x)
        sig2 = float(np.sqrt(y @ y))
        if sig2 == 0.0:
            break
        x = y / sig2
    sigma = 1.05 * np.sqrt(sig2)
    return float(sigma * (1.0 + sigma))


def local_error_tol(tol: float, lvi: LVI) -> float:
    """Local error tolerance of the explicit integrator for a settling tolerance ``tol``.

    Where the step is limited by stability, the state wanders by about the local error
    tolerance per step, and the fastest modes amplify that into ``λḋ`` by up to the
    stiffness ``‖(I + Mᵀ)M‖``; so the local tolerance is ``0.01·tol`` divided by the
    stiffness (when above 1), or quiescence ``‖λḋ‖ ≤ tol`` would never be observed.
    (Measured: ``QP([[1]], [-2], E=[[30]], b=[30])`` with ``0.01·tol`` stalls at
    ``‖λḋ‖ ≈ 3.6·tol`` for 2·10⁵ steps; divided by its stiffness 930 it settles.)
    """
    return _ERR_FACTOR * tol / max(1.0, stiffness(lvi))


TOL_ULPS = 4
"""Rounding margin of :func:`min_tol` and :func:`rounding_bound`, in units of ``√k·ε``."""


def rounding_bound(lvi: LVI, d) -> float:
    """How much rounding can move ``‖λḋ‖`` at the state ``d`` (problem units).

    Evaluating ``λḋ = (I + Mᵀ)e(d)`` sums ``k`` products per entry, each rounded by about
    ``ε = 2.2·10⁻¹⁶`` of its magnitude; rounding errors of such sums grow like ``√k``
    (the statistical bound; the worst case ``k`` is rarely approached):
    ``4·√k·ε·(‖d‖∞ + ‖|M||d|‖∞ + ‖p‖∞)``.
    """
    d = np.abs(np.asarray(d, dtype=float))
    md = float(np.max(np.abs(lvi.M) @ d)) if lvi.k else 0.0
    scale = float(np.max(d)) + md + (float(np.max(np.abs(lvi.p))) if lvi.k else 0.0)
    return TOL_ULPS * np.sqrt(max(lvi.k, 1)) * float(np.finfo(float).eps) * scale


def min_tol(lvi: LVI) -> float:
    """The smallest settling tolerance double precision can certify for this problem
    before it runs: the threshold ``tol·ς`` must exceed :func:`rounding_bound` at
    ``d = 0`` with a unit floor, so ``tol ≥ 4·√k·ε·max(1, ‖p‖∞)/ς`` (k = 30, unit data:
    4.9e-15). After settling, the verdict is checked against the rounding bound at the
    settled state."""
    p = float(np.max(np.abs(lvi.p))) if lvi.k else 0.0
    return (TOL_ULPS * np.sqrt(max(lvi.k, 1)) * float(np.finfo(float).eps) * max(1.0, p)
            / lvi.settle_scale)


def check_tol(tol, lvi: LVI, name: str = "tol") -> float:
    """``tol`` as a float, or ``ValueError`` if it is not a number > 0, is below
    :func:`min_tol` for the problem, or the problem's data are too large for its dynamics
    to be evaluated in double precision."""
    tol = _check_positive(name, tol)
    floor = min_tol(lvi)
    if tol < floor:
        raise ValueError(f"{name}: {tol:g} is below what double precision can certify for this problem "
                         f"(k = {lvi.k}, data up to {lvi.data_scale:.3g}: {name} ≥ {floor:.3g}); raise it, "
                         "or rescale the problem (precondition)")
    if not np.isfinite(stiffness(lvi)):
        raise ValueError(f"qp: its data (up to {lvi.data_scale:.3g}) are too large for the circuit's dynamics "
                         "in double precision (‖M‖² overflows); rescale the problem (precondition)")
    return tol


def ideal_transient(lvi: LVI, *, tol: float = DEFAULT_TOL, record: bool = False,
                    max_steps: int = 200_000, max_wall: float = 30.0):
    """Eq. (32) from ``d = 0`` to quiescence ``tol`` with DOPRI5, in units of λ.

    The one ideal run the other modules build on (signal scaling, cross-check horizons);
    returns the :class:`~pdnn_circuit.ode.OdeRun`.
    """
    etol = local_error_tol(tol, lvi)
    return integrate(pdnn_rhs(lvi), np.zeros((1, lvi.k)), settle_tol=tol, rtol=etol, atol=etol,
                     record=record, max_steps=max_steps, max_wall=max_wall)


def pdnn_rhs(lvi: LVI):
    """Normalised right-hand side ``s ↦ (I + Mᵀ) e(d)`` of eq. (32) for a batch (B, k)."""
    M, p, lo, hi = lvi.M, lvi.p, lvi.lo, lvi.hi
    MT = np.ascontiguousarray(M.T)

    def f(d):
        e = np.minimum(np.maximum(d - d @ MT - p, lo), hi) - d
        return e + e @ M

    return f


def _check_positive(name, value):
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: must be a number, got {value!r}") from None
    if not np.isfinite(v) or v <= 0:
        raise ValueError(f"{name}: must be a finite number > 0, got {value!r}")
    return v


def _empty_solution(qp: QP, status, message, lam, wall0, circuit):
    nan = np.full
    return Solution(status=status, u=nan(qp.n, np.nan), y=nan(qp.m, np.nan), nu=nan(qp.meq, np.nan),
                    d=nan(qp.n + qp.m + qp.meq, np.nan), residual=np.nan, objective=np.nan,
                    violation=np.nan, settle_time=np.nan, lam=lam,
                    wall_time=time.perf_counter() - wall0, message=message, circuit=circuit)


def finish_solution(qp: QP, d, status, message, settle_time, lam, wall0, *, circuit="ideal",
                    steps=0, nfev=0, t=None, trajectory=None, extra=None) -> Solution:
    """Assemble a :class:`Solution` from a final circuit state ``d`` (problem units)."""
    lvi = qp.to_lvi()
    n, m = qp.n, qp.m
    d = np.asarray(d, dtype=float)
    u = d[:n].copy()
    finite = bool(np.all(np.isfinite(d)))
    return Solution(
        status=status, u=u, y=d[n:n + m].copy(), nu=d[n + m:].copy(), d=d.copy(),
        residual=lvi.residual(d) if finite else np.nan,
        objective=qp.objective(u) if finite else np.nan,
        violation=qp.violation(u) if finite else np.nan,
        settle_time=settle_time, lam=lam, wall_time=time.perf_counter() - wall0,
        message=message, circuit=circuit, steps=steps, nfev=nfev, t=t, trajectory=trajectory,
        extra=extra or {})


def solve(qp: QP, *, lam: float | None = None, tol: float = DEFAULT_TOL, circuit=None,
          seed=0, d0=None, t_max=None, max_steps: int = 200_000, max_wall: float = 60.0,
          check: bool = True, record: bool = False, sparse: bool = False,
          method: str = "auto", precondition=False, _weights=None) -> Solution:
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
        limiter switchings (:mod:`pdnn_circuit.pwl`; copes with any stiffness), or
        ``"auto"``: ``"pwl"`` when ``k ≤ AUTO_PWL_MAX_K``, else ``"dopri5"``. Non-ideal
        circuits always run the netlist emulator (DOPRI5, or the IMEX pair
        ARK5(4)8L[2]SA on boards with summer poles: :mod:`pdnn_circuit.ode`).
    precondition : bool or "auto", default False
        Program the circuit with the Ruiz/cost-scaled problem
        (:func:`pdnn_circuit.precondition.precondition`) and unscale its output;
        ``"auto"`` does so when the KKT imbalance exceeds
        :data:`pdnn_circuit.precondition.AUTO_THRESHOLD`. Quiescence is then observed on
        the unscaled read-out ``‖T ⊙ λḋ̃‖₂ ≤ tol`` (``d = T d̃``), so ``tol`` keeps its
        meaning in problem units. The report lands in ``extra["precondition"]``.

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
    if method not in METHODS:
        raise ValueError(f"method: expected one of {', '.join(METHODS)}, got {method!r}")
    from .precondition import should_precondition

    if should_precondition(qp, precondition):
        return _solve_preconditioned(qp, lam=lam, tol=tol, circuit=circuit, seed=seed,
                                     d0=d0, t_max=t_max, max_steps=max_steps, max_wall=max_wall,
                                     check=check, record=record, sparse=sparse, method=method)
    is_ideal = _is_ideal(circuit)
    if lam is None:
        from .spec import get_spec

        lam = DEFAULT_LAMBDA if is_ideal else get_spec(circuit).lam
    lam = _check_positive("lam", lam)
    lvi = qp.to_lvi()
    tol = check_tol(tol, lvi)
    t_max = DEFAULT_T_MAX_LAMBDA * lam if t_max is None else _check_positive("t_max", t_max)
    if not (isinstance(max_wall, (int, float)) and max_wall >= 0):  # NaN fails this too
        raise ValueError(f"max_wall: must be a number ≥ 0 (s), got {max_wall!r}")
    pre_check = _pre_check(qp, check, lam, circuit, is_ideal)
    if isinstance(pre_check, Solution):
        return pre_check
    wall0 = time.perf_counter()  # wall_time: the emulation only (not the digital pre-check)
    if not is_ideal or sparse:  # a sparse board is a netlist: emulate it
        from .emulator import solve_circuit

        sol = solve_circuit(qp, circuit, lam=lam, tol=tol, seed=seed, d0=d0, t_max=t_max,
                            max_steps=max_steps, max_wall=max_wall, record=record,
                            sparse=sparse, wall0=wall0)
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
    settle_tol = tol * lvi.settle_scale
    if method == "pwl":
        from .pwl import integrate_pwl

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
        sol = _empty_solution(qp, feas.status, feas.message, lam, t0,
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
                          max_wall, check, record, sparse, method) -> Solution:
    """Program the circuit with the scaled QP, run it, and unscale its output."""
    from .precondition import precondition as _precondition

    is_ideal = _is_ideal(circuit)
    tol = _check_positive("tol", tol)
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
                    precondition=False, _weights=T)
    else:
        # the netlist emulator observes quiescence on its own nets: tighten tol so that
        # the unscaled read-out moves by at most tol
        sub = solve(pre.scaled, lam=lam, tol=tol / max(1.0, float(np.max(T))), circuit=circuit,
                    seed=seed, d0=d0s, t_max=t_max, max_steps=max_steps, max_wall=max_wall,
                    check=False, record=record, sparse=sparse, precondition=False)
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

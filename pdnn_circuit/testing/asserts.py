"""Assertions for a user's own test suite: does this board converge, in real time, and track?

Each helper raises :class:`AssertionError` with a diagnosis — the numbers, the offending
sample and a hint — and returns what it measured when the check passes, so that a test can
look further::

    from pdnn_circuit.testing import assert_converges, assert_realtime, assert_tracks, run_scenario

    def test_board_converges():
        assert_converges(my_qp, circuit="board.toml", rate_min=0.1, within=100e-6)

    def test_loop_in_real_time(pdnn_scenario):
        result = run_scenario(pdnn_scenario("circle.toml"))
        assert_realtime(result, margin=10)
        assert_tracks(result, rms_max=0.05, final_max=0.02)

The pytest plugin (:mod:`pdnn_circuit.testing.plugin`) adds the fixtures ``pdnn_scenario``
and ``pdnn_circuit_spec`` and the option ``--pdnn-circuit`` (docs/testing-helpers.md).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

__all__ = ["assert_converges", "assert_realtime", "assert_tracks", "assert_agrees", "run_scenario",
           "first_problem", "Convergence"]


@dataclass(eq=False)
class Convergence:
    """What :func:`assert_converges` measured.

    Attributes
    ----------
    solution : Solution — the solve (status, ``settle_time`` s, ``u`` …)
    rate : float — fitted α of ``‖d(t) − d*‖ ≈ c·e^{−αt}`` over the tail, 1/s (nan: not
        fitted — no ``rate_min`` asked, or too few points)
    rate_per_lambda : float — ``α·λ``, the rate in units of 1/λ
    fit_window : (float, float) — circuit s of the fitted tail
    lam : float — λ, s
    circuit : str — the circuit's name
    """

    solution: object
    rate: float = float("nan")
    rate_per_lambda: float = float("nan")
    fit_window: tuple = (float("nan"), float("nan"))
    lam: float = float("nan")
    circuit: str = ""
    convergence: object = field(default=None, repr=False)


def _fail(lines) -> None:
    raise AssertionError("\n".join(lines))


def first_problem(scenario):
    """The MPC QP of a scenario's first sample (t = 0, the initial pose, no previous input),
    with the state bounds dropped when they cannot be met there (as the closed loop does)."""
    from pdnn_circuit.loop.mpc import build_qp
    from pdnn_circuit.loop.plant import tracking_error

    ref = scenario.make_trajectory().reference(0.0)
    x_e = tracking_error(scenario.pose0, ref)
    prob = build_qp(x_e, (0.0, 0.0), ref.v, ref.omega, scenario.mpc)
    if prob.qp.check_feasibility().status == "infeasible":
        prob = build_qp(x_e, (0.0, 0.0), ref.v, ref.omega, scenario.mpc, soften_state=True)
    return prob


def _as_qp(problem):
    """``(QP, defaults)`` of a QP, an MPC problem (``.qp``) or a Scenario (its first sample)."""
    from pdnn_circuit.core.qp import QP
    from pdnn_circuit.loop.scenario import Scenario

    if isinstance(problem, QP):
        return problem, {}
    if isinstance(problem, Scenario):
        return first_problem(problem).qp, {"circuit": problem.circuit, "seed": problem.seed, "tol": problem.tol,
                                           "programming": problem.programming}
    qp = getattr(problem, "qp", None)
    if isinstance(qp, QP):
        return qp, {}
    raise TypeError(f"problem: expected a QP, an MPC problem (build_qp) or a Scenario, got {type(problem).__name__}")


def _stability_hint(sol) -> str:
    stab = sol.extra.get("pole_stability")
    if stab and not stab.get("stable", True):
        return ("hint: the board's equilibrium is unstable with its poles (a mode grows at "
                f"{stab['max_real_part_per_lambda']:.3g}/λ, {stab['frequency_Hz'] / 1e6:.3g} MHz): choose a "
                "larger λ (pdnn-circuit design) or faster parts")
    if sol.status == "saturated":
        return "hint: nets sit at the rails at rest; a smaller signal scale (signals.scale = \"auto\") or wider rails"
    if sol.status in ("infeasible", "unbounded"):
        return "hint: the QP itself has no solution; check its constraints (the circuit was not run)"
    return ("hint: the budget was spent before quiescence; a looser tol, a larger max_wall, or check the "
            "board's stability (pdnn-circuit design)")


def assert_converges(problem, circuit=None, lam=None, rate_min=None, within=None, *, tol=None, seed=None,
                     programming=None, t_max=None, max_wall: float = 60.0) -> Convergence:
    """Assert that the circuit settles on a problem, exponentially and soon enough.

    Parameters
    ----------
    problem : QP, MPC problem (``build_qp(...)``) or Scenario
        A Scenario stands for the QP of its first sample, with its circuit, seed, tolerance
        and programming as the defaults below.
    circuit : preset name, TOML path or CircuitSpec, optional — default ``"ideal"``
    lam : float, optional — λ, s (default: the circuit's)
    rate_min : float, optional
        Least exponential rate, in units of 1/λ: the tail of ``‖d(t) − d*‖`` must decay as
        ``e^{−αt}`` with ``α ≥ rate_min/λ`` (Theorem 1). ``α`` is fitted as
        :func:`pdnn_circuit.circuit.convergence.sample_convergence` does: the transient run
        again with dense output, ``d*`` the same board settled 10⁴ times tighter, a
        least-squares line through ``log ‖d − d*‖`` over the lower half of its fall.
    within : float, optional — largest settling time, s (circuit time)
    tol : float, optional — settling tolerance (default 1e-6)
    seed : int, optional — the board (default 0)
    programming : {"scaled", "raw"}, optional
    t_max : float, optional — circuit-time budget, s (default 1e5 λ)
    max_wall : float — wall-time budget of each run, s

    Returns
    -------
    Convergence

    Raises
    ------
    AssertionError
        When the circuit does not settle (status, message, a hint), when the fitted rate is
        below ``rate_min`` or cannot be fitted, or when it settles later than ``within``.
    """
    from pdnn_circuit.circuit.solve import solve
    from pdnn_circuit.circuit.spec import get_spec

    qp, defaults = _as_qp(problem)
    circuit = defaults.get("circuit", "ideal") if circuit is None else circuit
    tol = defaults.get("tol", 1e-6) if tol is None else tol
    seed = defaults.get("seed", 0) if seed is None else seed
    programming = defaults.get("programming", "scaled") if programming is None else programming
    spec = get_spec(circuit)
    name = spec.name
    if spec == get_spec("ideal"):  # exactly eq. (32): solve it so (the exact piecewise-linear path)
        circuit = "ideal"
    sol = solve(qp, lam=lam, tol=tol, circuit=circuit, seed=seed, programming=programming, t_max=t_max,
                max_wall=max_wall)
    lam_used = sol.lam
    where = f"circuit {name!r}, λ = {lam_used:g} s, seed {seed}, tol = {tol:g}, k = {qp.n + qp.m + qp.meq}"
    if sol.status in ("infeasible", "unbounded"):
        _fail([f"assert_converges: the QP is {sol.status}, so there is nothing to converge to ({where})",
               f"  {sol.message}", f"  {_stability_hint(sol)}"])
    if sol.status != "solved":
        reached = float(sol.extra.get("t_reached_s", float("nan")))
        _fail([f"assert_converges: the circuit did not settle ({sol.status}) on {where}",
               f"  {sol.message}"]
              + ([f"  circuit time reached: {reached:.4g} s = {reached / lam_used:.4g} λ"] if np.isfinite(reached) else [])
              + [f"  {_stability_hint(sol)}"])
    out = Convergence(solution=sol, lam=lam_used, circuit=name)
    if within is not None and not sol.settle_time <= within:
        _fail([f"assert_converges: settled in {sol.settle_time:.4g} s = {sol.settle_time_lambda:.4g} λ on {where}, "
               f"later than within = {within:.4g} s ({within / lam_used:.4g} λ)",
               "  hint: the settling time scales with λ: a smaller λ settles sooner in seconds, if the board's "
               "poles allow it (pdnn-circuit design says how small)"])
    if rate_min is not None:
        conv = _fit(qp, circuit, lam, seed, tol, programming, sol.settle_time, max_wall)
        out.convergence = conv
        out.rate, out.fit_window = conv.rate, conv.fit_window
        out.rate_per_lambda = conv.rate * lam_used
        if not np.isfinite(conv.rate):
            _fail([f"assert_converges: no exponential tail to fit on {where}: ‖d − d*‖ spans too few points "
                   f"between its peak and the floor (status of the re-run: {conv.status})",
                   "  hint: a transient that settles at once has no tail; start farther from the solution or "
                   "drop rate_min"])
        if out.rate_per_lambda < rate_min:
            t0, t1 = conv.fit_window
            _fail([f"assert_converges: the tail decays at α = {out.rate_per_lambda:.4g}/λ ({conv.rate:.4g} 1/s), "
                   f"below rate_min = {rate_min:g}/λ, on {where}",
                   f"  fitted ‖d(t) − d*‖ ≈ c·e^(−αt) over t = {t0:.4g} … {t1:.4g} s "
                   f"({t0 / lam_used:.4g} … {t1 / lam_used:.4g} λ); settled at {sol.settle_time_lambda:.4g} λ",
                   "  hint: the rate in 1/λ is set by the problem (its conditioning, Theorem 1) and slowed by the "
                   "board's poles; it does not grow with a smaller λ — precondition the QP or relax rate_min"])
    return out


def _fit(qp, circuit, lam, seed, tol, programming, settle_hint, max_wall):
    """The Theorem 1 fit of :func:`~pdnn_circuit.circuit.convergence.sample_convergence` on the
    board :func:`~pdnn_circuit.circuit.emulator.prepare` lowers (the solve's board)."""
    from pdnn_circuit.circuit.convergence import sample_convergence
    from pdnn_circuit.circuit.emulator import prepare
    from pdnn_circuit.loop.backends.base import Programmed

    board = prepare(qp, circuit, seed=seed, lam=lam, programming=programming)
    T = None if board.programming == "raw" else board.equilibration.T
    prog = Programmed(board.real, board.lvi, board.kappa, np.zeros(board.k), board.quiescence_tol(tol), T=T)
    return sample_convergence(prog, settle_hint=settle_hint, max_wall=max_wall)


def run_scenario(scenario, *, solver=None, duration=None, progress=False):
    """Run a scenario's closed loop (:func:`~pdnn_circuit.loop.cosim.run_closed_loop`) with its
    backend, circuit, seed and tolerance; ``solver`` and ``duration`` (s) override its own."""
    from pdnn_circuit.loop.cosim import run_closed_loop

    sc = scenario
    return run_closed_loop(sc.make_trajectory(), duration=sc.duration if duration is None else duration,
                           config=sc.mpc, pose0=sc.pose0, solver=solver or sc.solver, circuit=sc.circuit,
                           seed=sc.seed, tol=sc.tol, progress=progress, programming=sc.programming)


def _samples(result, tau):
    """``(settle times s, statuses, sampling interval s, times s)`` of a closed loop or of solutions."""
    if hasattr(result, "log") and hasattr(result, "tau"):
        log = result.log
        return (np.asarray(log["settle_time_s"], float), [str(s) for s in log["status"]], float(result.tau),
                np.asarray(log["t"], float))
    sols = [result] if hasattr(result, "settle_time") else list(result)
    if tau is None:
        raise ValueError("tau: give the sampling interval (s) when checking solutions rather than a closed loop")
    st = np.array([s.settle_time for s in sols], float)
    return st, [s.status for s in sols], float(tau), np.arange(len(sols)) * float(tau)


def assert_realtime(result, margin: float = 1.0, *, tau=None) -> float:
    """Assert that every sample settled within the sampling interval, with a margin:
    ``settle_time × margin ≤ τ`` for each.

    Parameters
    ----------
    result : CosimResult, Solution or list of Solution — a closed loop, or solves (then ``tau``)
    margin : float — safety factor ≥ 1 (10: each sample settles in a tenth of τ)
    tau : float, optional — the sampling interval, s, for solutions

    Returns
    -------
    float — the achieved margin ``τ / max settle time``
    """
    if not (isinstance(margin, (int, float)) and math.isfinite(margin) and margin > 0):
        raise ValueError(f"margin: must be a finite number > 0, got {margin!r}")
    st, status, tau, t = _samples(result, tau)
    if st.size == 0:
        _fail(["assert_realtime: the result has no samples"])
    solver = getattr(result, "solver", "")
    if not np.any(np.isfinite(st)) and all(s == "solved" for s in status):
        _fail([f"assert_realtime: no sample has a circuit settling time (solver {solver!r} is digital?); run "
               "the loop on a circuit backend (emulator or fmu)"])
    bad = np.flatnonzero(~(st * margin <= tau))
    if bad.size:
        unsettled = [int(i) for i in bad if not np.isfinite(st[i])]
        slow = [int(i) for i in bad if np.isfinite(st[i])]
        lines = [f"assert_realtime: {bad.size} of {st.size} samples miss τ/margin = {tau:g} s/{margin:g} = "
                 f"{tau / margin:.4g} s"]
        if unsettled:
            lines.append(f"  {len(unsettled)} did not settle at all (first: sample {unsettled[0]} at t = "
                         f"{t[unsettled[0]]:g} s, status {status[unsettled[0]]})")
        if slow:
            i = max(slow, key=lambda j: st[j])
            lines.append(f"  slowest: sample {i} at t = {t[i]:g} s settled in {st[i]:.4g} s "
                         f"(margin {tau / st[i]:.3g})")
        lines.append(f"  offending samples: {', '.join(str(int(i)) for i in bad[:12])}"
                     + (" …" if bad.size > 12 else ""))
        lines.append("  hint: a smaller λ settles sooner (if the board stays stable: pdnn-circuit design); "
                     "a sample that does not settle is a stability or saturation problem, not a speed one")
        _fail(lines)
    return float(tau / np.max(st))


def assert_tracks(result, rms_max=None, final_max=None, *, max_max=None, allow_failed: int = 0) -> dict:
    """Assert that a closed loop tracks its reference.

    Parameters
    ----------
    result : CosimResult
    rms_max : float, optional — largest RMS position error over the run, m
    final_max : float, optional — largest position error at the last sample, m
    max_max : float, optional — largest position error at any sample, m
    allow_failed : int — samples whose QP may fail (not settled, saturated) before the check fails

    Returns
    -------
    dict — the run's summary (``rms_position_error_m`` …)
    """
    if not hasattr(result, "position_error"):
        raise TypeError(f"result: expected a closed-loop result (run_closed_loop), got {type(result).__name__}")
    pe = result.position_error()
    t = np.asarray(result.log["t"], float)
    summary = result.summary()
    rms = summary["rms_position_error_m"]
    worst = int(np.argmax(pe))
    context = (f"  {result.steps} samples of {result.tau:g} s on {result.solver}; worst position error "
               f"{pe[worst]:.4g} m at sample {worst} (t = {t[worst]:g} s); {result.failed_steps} failed, "
               f"{result.infeasible_steps} softened samples")
    lines = []
    if rms_max is not None and not rms <= rms_max:
        lines.append(f"assert_tracks: RMS position error {rms:.4g} m exceeds rms_max = {rms_max:g} m")
    if final_max is not None and not pe[-1] <= final_max:
        lines.append(f"assert_tracks: final position error {pe[-1]:.4g} m (t = {t[-1]:g} s) exceeds "
                     f"final_max = {final_max:g} m")
    if max_max is not None and not pe[worst] <= max_max:
        lines.append(f"assert_tracks: position error {pe[worst]:.4g} m at sample {worst} exceeds max_max = "
                     f"{max_max:g} m")
    if result.failed_steps > allow_failed:
        bad = [i for i, s in enumerate(result.log["status"]) if s != "solved"]
        lines.append(f"assert_tracks: {result.failed_steps} samples' QPs failed (allowed {allow_failed}); first: "
                     f"sample {bad[0]} at t = {t[bad[0]]:g} s, status {result.log['status'][bad[0]]}")
    if lines:
        _fail(lines + [context, "  hint: compare with a digital solver (solver = \"osqp\"): if it tracks, the "
                                "circuit is at fault (pdnn-circuit design, montecarlo); if not, the MPC "
                                "weights or horizons are"])
    return summary


def _signals(result, name):
    """``(t (T,), y (T, c), labels)`` of a recorded transient or closed loop."""
    if isinstance(result, tuple) and len(result) == 2:
        t, y = (np.asarray(a, float) for a in result)
        y = y.reshape(len(t), -1)
        return t, y, [f"y[{j + 1}]" for j in range(y.shape[1])]
    if hasattr(result, "log") and hasattr(result, "position_error"):
        log = result.log
        return (np.asarray(log["t"], float), np.column_stack([log[c] for c in ("x", "y", "theta")]),
                ["x", "y", "theta"])
    if hasattr(result, "values") and hasattr(result, "names"):  # a Transient of simulate()
        return np.asarray(result.t, float), np.asarray(result.values, float), list(result.names)
    y = getattr(result, "trajectory", None)
    if y is None:
        y = getattr(result, "d", None)
    t = getattr(result, "t", None)
    if t is None or y is None or np.ndim(y) != 2:
        raise ValueError(f"{name}: no recorded transient (solve with record=True, simulate(), a closed loop, "
                         f"or a (t, y) pair), got {type(result).__name__}")
    y = np.asarray(y, float)
    return np.asarray(t, float), y, [f"d[{j + 1}]" for j in range(y.shape[1])]


def assert_agrees(result_a, result_b, tube: float, *, time_tol: float = 0.0) -> int:
    """Assert that the transient ``result_a`` stays inside a tube around ``result_b``.

    The tube (as fmpy's ``validate_signal``) at time ``t`` is ``[min, max]`` of ``result_b``
    over ``[t − time_tol, t + time_tol]`` (linearly interpolated at the ends), widened by
    ``tube``; every sample of ``result_a`` within ``result_b``'s time span must lie in it.

    Parameters
    ----------
    result_a, result_b : Solution (``record=True``), Transient (``simulate``), a closed-loop
        result (its ``x``, ``y``, ``θ``), a recorded sample, or a ``(t, y)`` pair
    tube : float — value tolerance, the signals' units
    time_tol : float — time tolerance, s (limiter switchings may come a little early or late)

    Returns
    -------
    int — samples of ``result_a`` compared
    """
    if not (isinstance(tube, (int, float)) and math.isfinite(tube) and tube >= 0):
        raise ValueError(f"tube: must be a finite number ≥ 0, got {tube!r}")
    ta, ya, labels = _signals(result_a, "result_a")
    tb, yb, _ = _signals(result_b, "result_b")
    if ya.shape[1] != yb.shape[1]:
        raise ValueError(f"result_b: {yb.shape[1]} signals, result_a has {ya.shape[1]}")
    order = np.argsort(tb, kind="stable")
    tb, yb = tb[order], yb[order]
    inside = (ta >= tb[0] - 1e-15 * max(1.0, abs(tb[0]))) & (ta <= tb[-1] * (1 + 1e-12) + 1e-300)
    idx = np.flatnonzero(inside)
    if idx.size == 0:
        _fail([f"assert_agrees: no sample of result_a lies within result_b's time span "
               f"[{tb[0]:g}, {tb[-1]:g}] s"])
    worst = None
    count = 0
    for i in idx:
        lo_t, hi_t = ta[i] - time_tol, ta[i] + time_tol
        sel = (tb >= lo_t) & (tb <= hi_t)
        ends = np.array([[np.interp(min(max(te, tb[0]), tb[-1]), tb, yb[:, j]) for j in range(yb.shape[1])]
                         for te in (lo_t, hi_t, ta[i])])
        band = np.vstack([yb[sel], ends]) if np.any(sel) else ends
        lo, hi = band.min(axis=0) - tube, band.max(axis=0) + tube
        out = np.maximum(lo - ya[i], ya[i] - hi)
        j = int(np.argmax(out))
        if out[j] > 0:
            count += 1
            if worst is None or out[j] > worst[0]:
                worst = (float(out[j]), int(i), j, float(lo[j]), float(hi[j]))
    if count:
        excess, i, j, lo, hi = worst
        _fail([f"assert_agrees: {count} of {idx.size} samples of result_a leave the tube (±{tube:g}, "
               f"±{time_tol:g} s) around result_b",
               f"  worst: {labels[j]} = {ya[i, j]:.6g} at t = {ta[i]:.6g} s, tube [{lo:.6g}, {hi:.6g}] "
               f"(outside by {excess:.3g})",
               "  hint: a time tolerance absorbs limiter switchings that come a little early or late; a "
               "persistent offset is a different equilibrium (board, tol or programming)"])
    return int(idx.size)

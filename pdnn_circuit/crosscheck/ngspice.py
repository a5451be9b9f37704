"""Run an exported SPICE deck in ngspice, and compare ngspice with the emulator.

:func:`run_ngspice` runs a deck of :func:`pdnn_circuit.export.spice.spice_deck` with
``ngspice -b`` and reads the integrator outputs it wrote; :func:`crosscheck_ngspice`
compares ngspice with the emulator in a tube (see its Notes for the tolerances).
"""

from __future__ import annotations

import os
import re
import subprocess
import tempfile
import time

import numpy as np

from pdnn_circuit.circuit import emulator
from pdnn_circuit.core.atomic import atomic_write
from pdnn_circuit.core.qp import QP
from pdnn_circuit.crosscheck import common as _cc
from pdnn_circuit.export.spice import OUTPUT_FILE, SpiceDeck, board_model, build_deck, stop_time

__all__ = ["run_ngspice", "crosscheck_ngspice", "emulator_transient", "BOUND_POINTS_PER_MAX_STEP",
           "MAX_RECORDED_VALUES"]

MAX_RECORDED_VALUES = 250_000_000
"""At most this many doubles (2 GB) in the recorded states of :func:`emulator_transient`."""

BOUND_POINTS_PER_MAX_STEP = 4
"""Recorded points per ``.tran`` maximum step of :func:`emulator_transient`'s uniform grid.
ngspice writes one point per accepted step and its steps are at most ``max_step`` long,
so it writes at least ``t_end / max_step`` points; where it shortens its steps (limiter
corners, the first λ), more — how many more is not known before it finishes. The
emulator's cost grows with the points it is asked to record, so a bound timed on this grid
assumes ngspice writes at most this many points per maximum step (the benchmark records
the density of every ngspice run that finishes, to check the assumption)."""

# ------------------------------------------------------------------------ running
def _read_wrdata(path, k):
    """Read ``wrdata`` output written with ``wr_singlescale`` and ``wr_vecnames``."""
    with open(path) as fh:
        header = fh.readline().split()
        rows = [line.split() for line in fh if line.strip()]
    if len(header) != k + 1 or header[0] != "time":
        raise RuntimeError(f"ngspice: unexpected wrdata header in {path}: {' '.join(header)[:200]}")
    data = np.array(rows, dtype=float)
    if data.ndim != 2 or data.shape[1] != k + 1:
        raise RuntimeError(f"ngspice: malformed wrdata table in {path} (shape {data.shape})")
    return data[:, 0], data[:, 1:]


_ERR = re.compile(r"(error|fatal|too small|singular|aborted|not found|no such|unknown|cannot)", re.I)


def run_ngspice(deck, workdir=None, *, timeout: float = 600.0):
    """Run a deck with ``ngspice -b`` and read the integrator outputs it wrote.

    Parameters
    ----------
    deck : str or SpiceDeck
    workdir : path, optional — where ``deck.cir``, the log and ``pdnn_spice.out`` go
        (default: a temporary directory, removed afterwards)
    timeout : float — seconds

    Returns
    -------
    (t, V) : ndarray (T,) in s and ndarray (T, k) in V (the nodes ``d_1 … d_k``; t = 0 is
        prepended with the initial state 0 when ngspice did not write it)

    Raises
    ------
    crosscheck.ToolMissing — ngspice is not on PATH
    crosscheck.Unfinished — ngspice did not finish within ``timeout``
    RuntimeError — ngspice failed (its error lines in the message)
    """
    exe = _cc.require_tool("ngspice", "apt-get install ngspice")
    text = deck.text if isinstance(deck, SpiceDeck) else str(deck)
    k = len(re.findall(r"^Vp_\d+ ", text, flags=re.M))
    if k == 0:
        raise ValueError("deck: not a pdnn-circuit deck (no Vp_i sources)")
    if workdir is None:
        with tempfile.TemporaryDirectory(prefix="pdnn_spice_") as tmp:
            return run_ngspice(text, tmp, timeout=timeout)
    workdir = os.fspath(workdir)
    os.makedirs(workdir, exist_ok=True)
    cir = os.path.join(workdir, "deck.cir")
    out = os.path.join(workdir, OUTPUT_FILE)
    if os.path.exists(out):
        os.remove(out)
    with atomic_write(cir) as fh:
        fh.write(text)
    try:
        proc = subprocess.run([exe, "-b", "deck.cir"], cwd=workdir, capture_output=True, text=True,
                              timeout=timeout)
    except subprocess.TimeoutExpired:
        raise _cc.Unfinished(f"ngspice: wall-time budget of {timeout:g} s spent on {cir}", who="ngspice") from None
    log = proc.stdout + proc.stderr
    with atomic_write(os.path.join(workdir, "ngspice.log")) as fh:
        fh.write(log)
    if proc.returncode != 0 or not os.path.exists(out):
        lines = [ln.strip() for ln in log.splitlines() if _ERR.search(ln)]
        msg = "; ".join(lines[:8]) or log.strip()[-500:] or f"exit code {proc.returncode}"
        raise RuntimeError(f"ngspice: failed on {cir} (exit {proc.returncode}): {msg}")
    t, V = _read_wrdata(out, k)
    if t.size == 0:
        raise RuntimeError(f"ngspice: wrote no time points to {out}")
    if t[0] > 0:
        t = np.concatenate([[0.0], t])
        V = np.vstack([_start(text, k), V])
    return t, V


def _start(text: str, k: int) -> np.ndarray:
    """The integrator outputs at t = 0 (V): the deck's ``.ic`` values (0 when discharged)."""
    at = {}
    for line in re.findall(r"^(?:\.ic|\+) .*$", text, flags=re.M):
        for node, val in re.findall(r"v\((?:d|c)_(\d+)\)=(\S+)", line):
            at[int(node)] = float(val)
    return np.array([[at.get(i + 1, 0.0) for i in range(k)]])


# --------------------------------------------------------------------- crosscheck
def _setup(qp, circuit, seed, sparse, programming, d0, engine):
    """The engine, the programmed board both simulators run, its model, and the start in
    the programmed board's units."""
    from pdnn_circuit.native.engine import resolve_engine

    eng = resolve_engine(engine)
    board = board_model(qp, circuit, seed, sparse, programming)
    model = emulator.program(board)
    return eng, board, model, (None if d0 is None else board.scale(d0))


def _probe_stop_time(eng, model, lam, tol, max_wall, d0, record=False):
    """The default stop time (:func:`~pdnn_circuit.export.spice.stop_time` of the
    emulator's settling time to ``tol``; λ in s) and the probe run that found it."""
    from pdnn_circuit.core.ideal import DEFAULT_T_MAX_LAMBDA

    probe = eng.run(model, tol=tol, t_max=DEFAULT_T_MAX_LAMBDA * lam, record=record, max_wall=max_wall, d0=d0)
    if probe.status != "settled":
        raise _cc.Unfinished(f"t_end: the emulator did not settle to tol = {tol:g} ({probe.message}); "
                             "give t_end (--t-end) explicitly", who="emulator")
    return stop_time(float(probe.settle_time[0]), lam), probe


_EMULATOR_MAX_STEPS = 200_000
"""Step budget of a cross-check's recorded emulator run, plus two per requested time (each
requested time ends a step of the compiled core)."""


def _emulate(eng, model, tol, t_end, stop_on_settle, max_wall, d0, t_record):
    """The emulator's recorded run of a cross-check and its wall time, s."""
    t0 = time.perf_counter()
    steps = _EMULATOR_MAX_STEPS + (0 if t_record is None else 2 * len(t_record))
    run = eng.run(model, tol=tol, t_max=t_end, record=True, stop_on_settle=stop_on_settle, max_steps=steps,
                  max_wall=max_wall, d0=d0, watch="report", t_record=t_record)
    wall = time.perf_counter() - t0
    _cc.check_finished(run, t_end)
    return run, wall


def emulator_transient(qp, *, circuit="ideal", seed=0, sparse=False, tol=1e-9, t_end=None, max_step=None,
                       points=None, max_wall: float = _cc.DEFAULT_MAX_WALL, programming="scaled", d0=None,
                       engine="auto") -> "_cc.EmulatorTransient":
    """The emulator's half of :func:`crosscheck_ngspice` alone, without ngspice.

    The same programmed board, start and stop time (default: 2 × the emulator's settling
    time to ``tol``) as the cross-check; where the cross-check records at the times
    ngspice wrote, this run records at ``points`` uniform times. It times the emulator's
    side of a transient that ngspice did not finish, so that a benchmark can still bound
    the ratio of the two (ngspice took longer than its budget).

    Parameters
    ----------
    qp, circuit, seed, sparse, tol, t_end, max_step, max_wall, programming, d0, engine :
        as for :func:`crosscheck_ngspice`
    points : int, optional — recorded times (default ``BOUND_POINTS_PER_MAX_STEP ×
        ⌈t_end / max_step⌉``, max_step the deck's, λ/10 by default); the recorded states
        may hold at most ``MAX_RECORDED_VALUES`` doubles

    Returns
    -------
    EmulatorTransient — ``wall_time_s`` of the recorded run (the probe that sets the stop
    time is not counted, as in the cross-check)

    Raises
    ------
    crosscheck.Unfinished — the emulator did not settle (stop time) or finish
    """
    from pdnn_circuit.export.spice import MAX_STEP_LAMBDA

    if t_end is not None and not (float(t_end) > 0 and np.isfinite(float(t_end))):
        raise ValueError(f"t_end: must be a finite time > 0 s, got {t_end!r}")
    if max_step is not None and not (float(max_step) > 0 and np.isfinite(float(max_step))):
        raise ValueError(f"max_step: must be a finite time > 0 s, got {max_step!r}")
    if points is not None and (isinstance(points, bool) or not isinstance(points, (int, np.integer)) or points < 1):
        raise ValueError(f"points: must be an integer ≥ 1, got {points!r}")
    eng, board, model, d0 = _setup(qp, circuit, seed, sparse, programming, d0, engine)
    if t_end is None:
        t_end, _ = _probe_stop_time(eng, model, board.lam, tol, max_wall, d0)
    t_end = float(t_end)
    step = MAX_STEP_LAMBDA * board.lam if max_step is None else float(max_step)
    if points is None:
        points = BOUND_POINTS_PER_MAX_STEP * int(np.ceil(t_end / step))
    if int(points) * model.n_states > MAX_RECORDED_VALUES:
        raise ValueError(f"points: {int(points)} recorded states of {model.n_states} values exceed "
                         f"{MAX_RECORDED_VALUES:.0e} values ({8 * MAX_RECORDED_VALUES / 2**30:.1f} GiB); "
                         "give fewer points or a longer max_step")
    grid = np.arange(1, int(points) + 1) * (t_end / int(points))
    run, wall = _emulate(eng, model, tol, t_end, False, max_wall, d0, grid if eng.name == "compiled" else None)
    return _cc.EmulatorTransient(tool="ngspice", k=model.k, t_end=t_end, points=int(np.asarray(run.t).size),
                                 steps=int(run.steps), wall_time_s=wall, status=run.status, engine=eng.name)


def crosscheck_ngspice(qp, *, circuit="ideal", seed=0, sparse=False, tol=1e-9, value_tol=None,
                       time_tol=None, final_tol=1e-6, t_end=None, max_step=None, workdir=None,
                       keep_deck=None, stop_on_settle=False,
                       max_wall: float = _cc.DEFAULT_MAX_WALL, programming="scaled", d0=None,
                       engine="auto") -> "_cc.Crosscheck":
    """Export the circuit, run it in ngspice and in the emulator, and compare.

    Parameters
    ----------
    qp : QP or LVI
    circuit, seed, sparse : as for :func:`spice_deck`
    tol : float — settling tolerance (problem units) of the emulator run, and of the
        default stop time (2 × the emulator's settling time to ``tol``)
    value_tol : float, optional — tube half-width, problem units; default
        ``1e-3 · max(peak |d|, 1e-3)`` (see Notes)
    time_tol : float, optional — tube time widening, s; default ``λ/2``
    final_tol : float — allowed ``‖d_ngspice(t_end) − d_emulator(t_end)‖∞``, problem units
    t_end, max_step : float, optional — as for :func:`spice_deck`, s
    workdir : path, optional — where ngspice runs (default: a temporary directory)
    keep_deck : path, optional — also write the deck there (``extra["deck"]``)
    stop_on_settle : bool — stop the emulator at quiescence (``‖λḋ‖₂ ≤ tol``) instead of
        running it to ``t_end``; its state is then frozen within ``tol`` and the tube is
        continued by its final value. Saves most of the emulator's time for circuits with
        summer poles (its explicit steps are stability-limited by them).
    max_wall : float — wall-time budget, s, of each simulation (ngspice's run, the
        emulator's run); one that does not reach ``t_end`` within it raises
        :class:`crosscheck.Unfinished` (an oscillating board: give a shorter ``t_end``)
    engine : {"auto", "compiled", "numpy"} — what runs the emulator's board
        (:func:`pdnn_circuit.native.engine.resolve_engine`); the compiled core records
        at ngspice's time points
    programming : {"scaled", "raw"} — how the problem is programmed
        (:func:`pdnn_circuit.circuit.board.lower`); both simulators run that board and are
        compared on its programmed state
    d0 : array (k,), optional — where both simulations start, problem units (default 0:
        discharged integrators; every lag at its value for that start)

    Returns
    -------
    crosscheck.Crosscheck — ``extra`` holds ``deck`` (path or None), ``optimum_error``
    (``max |d_ngspice − d*|`` over the primal part, ``d*`` the ideal PDNN at tol 1e-11;
    None for an LVI), ``emulator_optimum_error``, ``kappa_V_per_unit``, ``circuit``,
    ``seed``, ``sparse``, ``ngspice_points``, ``emulator_points``, ``max_step_s``.

    Notes
    -----
    Both simulators integrate the same ODE in volts; the comparison is in problem units
    (V/κ). The final states agree to the simulators' equilibrium accuracy (the emulator
    stops being quiescent at ``‖λḋ‖₂ ≤ tol``, 1e-9; ngspice's Newton iterate is exact to
    rounding on these piecewise-linear elements): measured 1e-11 … 1e-8, hence
    ``final_tol = 1e-6`` (the agreement level asked of every cross-check) with a wide margin. During the transient the
    two differ by their truncation errors (ngspice: trapezoidal rule, reltol 1e-6, steps
    ≤ λ/10; the emulator: DOPRI5 or, with summer poles, ARK5(4)8L at rtol 0.01·tol) and, at limiter and rail corners, by
    when each finds the switch. The tube therefore is ``time_tol = λ/2`` (a corner found
    up to half a time constant apart) and ``value_tol = 0.1 %`` of the peak integrator
    output (measured differences are ≤ 1e-5 of it): wide enough for both effects. The
    sharp test of the modelling is the final state: a dropped gain error (≥ 5e-4
    relative), offset (≥ 1e-4 V) or leak of the typical preset moves the equilibrium by
    far more than 1e-6.
    """
    tw0 = time.perf_counter()
    eng, board, model, d0 = _setup(qp, circuit, seed, sparse, programming, d0, engine)
    net = board.netlist
    dense = eng.name == "compiled"  # records where it is asked to: after ngspice, at its points
    lam = board.lam
    run = emu_wall = None
    if t_end is None:  # the emulator's settling time sets the stop time (and, with stop_on_settle, is the reference)
        t0 = time.perf_counter()
        t_end, probe = _probe_stop_time(eng, model, lam, tol, max_wall, d0,
                                         record=stop_on_settle and not dense)
        if stop_on_settle and not dense:
            run, emu_wall = probe, time.perf_counter() - t0
    deck = build_deck(board, t_end=float(t_end), max_step=max_step, d0=d0)
    deck_path = None
    if keep_deck is not None:
        deck_path = os.fspath(keep_deck)
        with atomic_write(deck_path) as fh:
            fh.write(deck.text)
    t0 = time.perf_counter()
    t_sp, V_sp = run_ngspice(deck, workdir, timeout=max_wall)
    tool_wall = time.perf_counter() - t0
    if run is None:
        run, emu_wall = _emulate(eng, model, tol, deck.t_end, stop_on_settle, max_wall, d0,
                                 t_sp[t_sp > 0] if dense else None)
    kap = model.kappa
    k = model.k
    d_sp = V_sp / kap
    t_em = run.t
    d_em = run.ys[:, 0, :k] / kap
    final = float(np.max(np.abs(d_sp[-1] - run.d[0])))
    peak = float(np.max(np.abs(d_em)))
    value_tol = 1e-3 * max(peak, 1e-3) if value_tol is None else float(value_tol)
    time_tol = 0.5 * lam if time_tol is None else float(time_tol)
    viol = _cc.tube_violations(t_em, d_em, t_sp, d_sp, value_tol=value_tol, time_tol=time_tol)
    opt_err = emu_opt_err = None
    n = net.n
    if isinstance(qp, QP):
        from pdnn_circuit.circuit.solve import solve

        ref = solve(qp, tol=1e-11, check=False)
        opt_err = float(np.max(np.abs(d_sp[-1, :n] - ref.d[:n])))
        emu_opt_err = float(np.max(np.abs(run.d[0, :n] - ref.d[:n])))
    extra = {"deck": deck_path, "optimum_error": opt_err, "emulator_optimum_error": emu_opt_err,
             "kappa_V_per_unit": kap, "circuit": model.real.spec.name, "seed": seed, "sparse": sparse,
             "n": n, "ngspice_points": int(t_sp.size), "emulator_points": int(t_em.size),
             "emulator_status": run.status, "max_step_s": deck.max_step,
             "d_ngspice": d_sp[-1], "d_emulator": run.d[0], "total_wall_time_s": None,
             "engine": eng.to_dict(),
             "emulator_instability": None if run.instability is None else run.instability.to_dict()}
    extra["total_wall_time_s"] = time.perf_counter() - tw0
    return _cc.Crosscheck(tool="ngspice", k=k, final_max_abs_diff=final, tube_violations=viol,
                          tool_wall_time_s=tool_wall, emulator_wall_time_s=emu_wall, final_tol=final_tol,
                          value_tol=value_tol, time_tol=time_tol, t_end=deck.t_end, extra=extra)

"""Compile and simulate a generated Modelica model with rumoca, and compare it with the emulator.

:func:`run_rumoca` runs a model of :func:`pdnn_circuit.export.modelica.modelica_model`;
:func:`crosscheck_rumoca` compares rumoca with the emulator in a tube (see its Notes).
"""

from __future__ import annotations

import math
import os
import re
import shutil
import tempfile
import time
from pathlib import Path

import numpy as np

from pdnn_circuit.core.atomic import atomic_write
from pdnn_circuit.core.qp import QP
from pdnn_circuit.crosscheck.common import (DEFAULT_MAX_WALL, Crosscheck, EmulatorTransient, ToolMissing, Unfinished,
                                           check_finished, tube_violations)
from pdnn_circuit.export.modelica import board_model, copy_package, default_name, default_t_end, export_modelica, render_model

__all__ = ["run_rumoca", "crosscheck_rumoca", "emulator_transient"]

_INSTALL_HINT = "pip install rumoca"

# ------------------------------------------------------------------ rumoca
def _rumoca():
    try:
        import rumoca
    except ImportError:
        raise ToolMissing(f"rumoca: not installed ({_INSTALL_HINT})") from None
    return rumoca


def _model_name(text: str) -> str:
    m = re.search(r"^model\s+([A-Za-z_][A-Za-z0-9_]*)", text, flags=re.M)
    if not m:
        raise ValueError("model: no 'model NAME' in the text")
    return m.group(1)


def _rumoca_message(exc) -> str:
    diags = getattr(exc, "diagnostics", None) or []
    parts = [str(exc)] + [f"{d.level}: {d.message}" + (f" (line {d.line})" if d.line else "") for d in diags]
    return "; ".join(p for p in parts if p)


def run_rumoca(model_text_or_dir, t_end: float, *, n_out: int = 1000, rtol: float = 1e-10,
               atol: float | None = None, solver: str = "rk-like", name: str | None = None,
               max_wall: float | None = None):
    """Compile and simulate a generated circuit model with rumoca.

    Parameters
    ----------
    model_text_or_dir : str or path — Modelica text of :func:`modelica_model`, or a
        directory written by :func:`export_modelica` (or the ``.mo`` file in it)
    t_end : float — circuit seconds
    n_out : int — output intervals (``dt = t_end / n_out``)
    rtol, atol : float — rumoca's error tolerances (atol default ``rtol``, volts)
    solver : str — rumoca solver id (``auto``, ``bdf``, ``rk-like``)
    name : str, optional — model name (default: read from the text)
    max_wall : float, optional — wall-time budget of the simulation, s (default: none)

    Returns
    -------
    (t, D, info) — ``t`` (T,) circuit seconds, ``D`` (T, k) integrator outputs in volts,
    ``info`` a dict with ``compile_s`` and ``simulate_s`` wall times.

    Raises
    ------
    ToolMissing — rumoca is not installed; crosscheck.Unfinished — the simulation did not
    finish within ``max_wall``; RuntimeError — rumoca failed (its message).
    """
    rm = _rumoca()
    src = Path(model_text_or_dir) if isinstance(model_text_or_dir, os.PathLike) or (
        isinstance(model_text_or_dir, str) and "\n" not in model_text_or_dir) else None
    tmp = None
    try:
        if src is None:
            tmp = tempfile.mkdtemp(prefix="pdnn_modelica_")
            copy_package(Path(tmp))
            name = name or _model_name(model_text_or_dir)
            mo = Path(tmp) / f"{name}.mo"
            mo.write_text(model_text_or_dir, encoding="utf-8")
        elif src.is_dir():
            cands = sorted(p for p in src.glob("*.mo"))
            if name:
                cands = [p for p in cands if p.stem == name]
            if len(cands) != 1:
                raise ValueError(f"{src}: expected one generated model *.mo, found {len(cands)}")
            mo = cands[0]
        else:
            mo = src
        if not mo.is_file():
            raise ValueError(f"{mo}: no such model file")
        text = mo.read_text(encoding="utf-8")
        name = name or _model_name(text)
        root = str(mo.parent)
        w0 = time.perf_counter()
        w1 = None  # the end of the compile: the budget is the simulation's
        try:
            sess = rm.Session(roots=[root])
            model = sess.load(str(mo), model=name)
            w1 = time.perf_counter()
            cfg = rm.SimConfig(solver=solver, rtol=rtol, atol=rtol if atol is None else atol,
                               dt=t_end / n_out, max_wall_seconds=max_wall)
            res = model.simulate(t=(0.0, float(t_end)), config=cfg)
        except BaseException as exc:  # the native extension raises plain errors too (pyo3 panics)
            if isinstance(exc, (KeyboardInterrupt, SystemExit)):
                raise
            msg = _rumoca_message(exc) if isinstance(exc, rm.RumocaError) else f"{type(exc).__name__}: {exc}"
            if max_wall is not None and w1 is not None and time.perf_counter() - w1 >= max_wall:
                raise Unfinished(f"rumoca: wall-time budget of {max_wall:g} s spent ({msg})", who="rumoca") from None
            raise RuntimeError(f"rumoca: {msg}") from None
        w2 = time.perf_counter()
        k = int(re.search(r"parameter Integer k = (\d+)", text).group(1))
        names = set(res.names)
        cols = []
        for i in range(1, k + 1):
            for cand in (f"d[{i}]", f"integ[{i}].y"):
                if cand in names:
                    cols.append(np.asarray(res[cand], dtype=float))
                    break
            else:
                raise RuntimeError(f"rumoca: result has no d[{i}] (variables: {', '.join(res.names[:8])}, ...)")
        t = np.asarray(res.time, dtype=float)
        D = np.column_stack(cols)
        if D.shape[0] != t.shape[0] or not np.all(np.isfinite(D)):
            raise RuntimeError(f"rumoca: trajectory not finite or of the wrong length "
                               f"(termination: {res.termination})")
        info = {"compile_s": w1 - w0, "simulate_s": w2 - w1, "termination": res.termination,
                "points": int(t.shape[0]), "model": name, "rumoca_version": rm.version()}
        return t, D, info
    finally:
        if tmp is not None:
            shutil.rmtree(tmp, ignore_errors=True)


def _setup(qp, circuit, seed, sparse, programming, d0, engine, t_end, out_step, max_points):
    """The engine, the programmed board both simulators run, its model, the start in the
    programmed board's units, the stop time (s) and rumoca's output intervals."""
    from pdnn_circuit.circuit.emulator import program
    from pdnn_circuit.native.engine import resolve_engine

    board = board_model(qp, circuit, seed, sparse, programming)
    model = program(board)
    if d0 is not None:
        d0 = board.scale(d0)
    lam = board.spec.lam
    t_end = float(default_t_end(board.lvi, lam) if t_end is None else t_end)
    if not (t_end > 0 and math.isfinite(t_end)):
        raise ValueError(f"t_end: must be a finite time > 0 s, got {t_end!r}")
    if not (float(out_step) > 0 and math.isfinite(float(out_step))):
        raise ValueError(f"out_step: must be a finite number of λ > 0, got {out_step!r}")
    if isinstance(max_points, bool) or not isinstance(max_points, (int, np.integer)) or max_points < 100:
        raise ValueError(f"max_points: must be an integer ≥ 100, got {max_points!r}")
    n_out = min(max(100, int(math.ceil(t_end / (out_step * lam)))), int(max_points))
    return resolve_engine(engine), board, model, d0, t_end, n_out


def _emulate(eng, model, tol, t_end, n_out, max_wall, d0):
    """The emulator's recorded run of a cross-check (at rumoca's output grid) and its wall time, s."""
    w0 = time.perf_counter()
    run = eng.run(model, tol=tol, t_max=t_end, record=True, stop_on_settle=False, max_steps=1_000_000,
                  max_wall=max_wall, d0=d0, t_record=np.arange(1, n_out) * (t_end / n_out))
    wall = time.perf_counter() - w0
    check_finished(run, t_end)
    return run, wall


def emulator_transient(qp, *, circuit="ideal", seed=0, sparse=False, tol=1e-9, t_end=None, out_step=0.02,
                       max_points=20_000, max_wall: float = DEFAULT_MAX_WALL, programming="scaled", d0=None,
                       engine="auto") -> EmulatorTransient:
    """The emulator's half of :func:`crosscheck_rumoca` alone, without rumoca: the same
    board, start, stop time and output grid, the same recorded run (its wall time is the
    cross-check's ``emulator_wall_time_s``). It times the emulator's side of a transient
    that rumoca did not finish, so that a benchmark can still bound the ratio of the two.

    Parameters
    ----------
    as for :func:`crosscheck_rumoca`

    Returns
    -------
    EmulatorTransient

    Raises
    ------
    crosscheck.Unfinished — the emulator did not finish within ``max_wall``
    """
    if not isinstance(qp, QP):
        raise TypeError(f"qp: expected a QP, got {type(qp).__name__}")
    eng, board, model, d0, t_end, n_out = _setup(qp, circuit, seed, sparse, programming, d0, engine, t_end,
                                                 out_step, max_points)
    run, wall = _emulate(eng, model, tol, t_end, n_out, max_wall, d0)
    return EmulatorTransient(tool="rumoca", k=model.k, t_end=t_end, points=int(np.asarray(run.t).size),
                                 steps=int(run.steps), wall_time_s=wall, status=run.status, engine=eng.name)


def crosscheck_rumoca(qp, *, circuit="ideal", seed=0, sparse=False, tol=1e-9, value_tol=None, time_tol=None,
                      final_tol=1e-6, t_end=None, rtol=1e-10, solver="rk-like", out_step=0.02,
                      max_points=20_000, keep_dir=None, max_wall: float = DEFAULT_MAX_WALL,
                      programming="scaled", d0=None, engine="auto") -> Crosscheck:
    """Export the circuit, simulate it with rumoca and with the emulator, compare.

    Both run from discharged integrators (or from ``d0``, problem units, every lag at its
    value for that start) to ``t_end`` circuit seconds (default
    :func:`default_t_end`), each within ``max_wall`` seconds of wall time (else
    :class:`~pdnn_circuit.crosscheck.common.Unfinished`: no verdict); the emulator with ``run_model(model, tol=tol, t_max=t_end,
    record=True, stop_on_settle=False)``. Compared in problem units (V/κ):

    * ``final_max_abs_diff = ‖d_rumoca(t_end) − d_emulator(t_end)‖∞ ≤ final_tol``;
    * the tube: rumoca's trajectory, read at the emulator's recorded step times, must
      lie in the emulator's band widened by ``time_tol`` and ``value_tol``
      (:func:`crosscheck.tube_violations`). rumoca writes a dense grid (every
      ``out_step`` λ) and is interpolated there, not the emulator: the emulator records
      only its adaptive steps (up to ~0.75 λ apart on the paper QP), between which a
      straight line misses the curve by up to ~1e-5 units, while rumoca's grid, 40× finer,
      misses it by ~1e-8.

    Default tolerances and why:

    * ``time_tol`` = half rumoca's output interval, ``out_step/2 · λ`` = 0.01 λ (the
      grid is coarsened to at most ``max_points`` samples for long runs, and the time
      band with it): rumoca's trajectory is known on that grid and read between grid points by linear interpolation, so half the
      grid spacing is the time resolution of the comparison. It also absorbs limiter
      switchings (kinks) that fall a little earlier or later in the other solver
      (rumoca steps over the kinks of ``min``/``max``, ``noEvent``). In the fast first
      λ of the transient the chord between grid points misses the curve by up to
      ~4e-5 units (measured on the paper QP; it falls as the grid spacing squared),
      which the time band covers.
    * ``value_tol = 1e-7`` units: both simulators hold local errors of ~1e-11
      (emulator ``0.01·tol``, rumoca ``rtol``); what remains is the interpolation of
      rumoca's grid, measured on the paper QP after the first 5 λ as 8e-8 at a grid of
      0.02 λ and 4e-9 at 0.005 λ (∝ spacing², so the solvers agree far better); 1e-7 is
      10× tighter than the 1e-6 agreement level, with the time band for the rest.
    * ``final_tol = 1e-6`` units (the agreement level of every cross-check; met by ~1e-11 on the paper QP).

    Returns
    -------
    Crosscheck — ``extra`` has the model name, κ, rumoca's compile and simulate times,
    ``max_abs_diff_at_emulator_steps``, and the optimum errors
    ``‖d(t_end) − d*‖∞`` of both against the ideal optimum (``solve(qp, tol=1e-11)``).
    """
    from pdnn_circuit.circuit.solve import solve

    if not isinstance(qp, QP):
        raise TypeError(f"qp: expected a QP, got {type(qp).__name__}")
    _rumoca()  # fail early (ToolMissing) before any work
    eng, board, model, d0, t_end, n_out = _setup(qp, circuit, seed, sparse, programming, d0, engine, t_end,
                                                 out_step, max_points)
    spec = board.spec
    lam = spec.lam
    value_tol = 1e-7 if value_tol is None else float(value_tol)
    name = default_name(spec.name, model.k, seed, sparse)
    text = render_model(board, name, t_end, d0=d0)
    if keep_dir is not None:
        res = export_modelica(qp, keep_dir, circuit=circuit, seed=seed, sparse=sparse, t_end=t_end)
        if d0 is not None:  # the model that ran: it starts at d0
            with atomic_write(res.model_path) as fh:
                fh.write(text)
    run, emu_wall = _emulate(eng, model, tol, t_end, n_out, max_wall, d0)
    time_tol = 0.5 * t_end / n_out if time_tol is None else float(time_tol)
    w0 = time.perf_counter()
    t_tool, D_tool, info = run_rumoca(text, t_end, rtol=rtol, solver=solver, name=name, n_out=n_out,
                                      max_wall=max_wall)
    tool_wall = time.perf_counter() - w0
    kap = model.kappa
    k = model.k
    t_emu = run.t
    D_emu = run.ys[:, 0, :k] / kap
    Y_tool = D_tool / kap
    # rumoca may repeat a time point (events): keep the last value of each time for np.interp
    keep = np.r_[np.diff(t_tool) > 0, True]
    tt, YY = t_tool[keep], Y_tool[keep]
    Y_at = np.column_stack([np.interp(t_emu, tt, YY[:, j]) for j in range(k)])
    final_diff = float(np.max(np.abs(Y_tool[-1] - D_emu[-1])))
    viol = tube_violations(t_emu, D_emu, t_emu, Y_at, value_tol=value_tol, time_tol=time_tol)
    ref = solve(qp, tol=1e-11)
    d_star = ref.d
    extra = {"model": name, "circuit": spec.name, "seed": seed, "sparse": sparse, "kappa_V_per_unit": kap,
             "rumoca_compile_s": info["compile_s"], "rumoca_simulate_s": info["simulate_s"],
             "rumoca_version": info["rumoca_version"], "rumoca_points": info["points"], "rumoca_solver": solver,
             "rumoca_rtol": rtol, "emulator_status": run.status, "emulator_steps": run.steps,
             "emulator_tol": tol, "engine": eng.to_dict(),
             "max_abs_diff_at_emulator_steps": float(np.max(np.abs(Y_at - D_emu))),
             "max_abs_diff_after_5_lambda": float(np.max(np.abs(Y_at - D_emu)[t_emu >= 5 * lam], initial=0.0)),
             "optimum_error": float(np.max(np.abs(Y_tool[-1] - d_star))),
             "emulator_optimum_error": float(np.max(np.abs(D_emu[-1] - d_star))),
             "reference_status": ref.status,
             "emulator_instability": None if run.instability is None else run.instability.to_dict()}
    if keep_dir is not None:
        extra["dir"] = str(keep_dir)
    return Crosscheck(tool="rumoca", k=k, final_max_abs_diff=final_diff, tube_violations=viol,
                      tool_wall_time_s=tool_wall, emulator_wall_time_s=emu_wall, final_tol=final_tol,
                      value_tol=value_tol, time_tol=time_tol, t_end=t_end, extra=extra)

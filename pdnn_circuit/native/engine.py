"""Engines that run a programmed board: the compiled core, or the numpy model.

Every command that emulates a board runs a :class:`~pdnn_circuit.circuit.emulator.CircuitModel`
through an engine and gets the same :class:`~pdnn_circuit.circuit.emulator.ModelRun`:

* ``"compiled"`` — the C circuit core of the FMUs (``model.c``, through
  :mod:`pdnn_circuit.native.kernel`), stepped from one communication point to the next;
  the core writes the state at each into arrays, which the runner puts in the numpy
  model's layout (:func:`state_index`), so the recorded ``ys`` give the nets, the headroom
  and the saturation report through the numpy model as before. The points are run in
  blocks, one C call per block and board (``pdnn_k_advance_points``): each point is
  exactly one ``pdnn_k_advance`` (the same steps as one call per point); the wall-time
  budget is checked between blocks (sized to take about 10 ms), the step
  budget before every point, and the instability watch takes a block's samples at once,
  judging at the samples it would judge one by one; a verdict that ends the run ends it at
  that sample (a recorded run's block ends at each judgement time, so that the core's
  rate points stop there too).
* ``"numpy"`` — :func:`pdnn_circuit.circuit.emulator.run_model`, the reference the compiled
  core is tested against (``tests/native/test_engine.py``).
* ``"auto"`` (the default) — ``"compiled"`` when a C compiler is found (``$CC``, else
  ``gcc``) and the board has its netlist (the core reads its structure); otherwise
  ``"numpy"``, with the reason in :attr:`Engine.reason`.

The two engines integrate the same equations with the same step controller and error
tolerances, but not the same steps: the compiled core steps each board on its own and
may take the stiff Rosenbrock pair where the numpy model takes the IMEX pair (``integrator
= "auto"``). Their results agree to the settling tolerance, not bit for bit: docs/engines.md.

Recording (``record=True``): one board without ``t_record`` is run step by step and
recorded at every accepted step of the core, as the numpy model records its own (the core
then takes exactly the steps of one uninterrupted run, recorded or not); otherwise the states at the communication points —
``t_record`` if given (circuit seconds), else :func:`record_grid` (steps of
:data:`GRID_DT0_LAMBDA` λ, then growing by :data:`GRID_GROWTH` of the time reached) — and
the last point of the run. The rate fit uses the core's accepted step points in every case
(:class:`CompiledRun`).
"""

from __future__ import annotations

import ctypes
import dataclasses
import os
import shutil
import time
from dataclasses import dataclass

import numpy as np

from pdnn_circuit.circuit.emulator import (INTEGRATORS, RATE_FIT_MIN_POINTS, RATE_FIT_TOP, ModelRun,
                                           run_model as run_numpy)
from pdnn_circuit.circuit.stability import InstabilityWatch
from pdnn_circuit.core.ode import DIVERGE_AT
from pdnn_circuit.native.constants import ADVANCE_FLAGS, ADVANCE_RETURNS, API_RETURNS, KERNEL_STATE_OUTPUTS, RATE_BUF
from pdnn_circuit.native.header import pack_inputs, parameter_values
from pdnn_circuit.native.kernel import board_draws, load_kernel

__all__ = ["solve", "ENGINES", "ENGINE_ALIASES", "Engine", "resolve_engine", "run_model", "run_compiled", "state_index",
           "record_grid", "GRID_DT0_LAMBDA", "GRID_GROWTH", "compiler"]

ENGINES = ("auto", "compiled", "numpy")
ENGINE_ALIASES = {"kernel": "compiled", "emulator": "numpy"}
"""Older names still accepted: ``kernel`` (the compiled core) and ``emulator`` (the numpy model)."""

GRID_DT0_LAMBDA = 0.05
"""First recording interval of the compiled runner, units of λ ..."""
GRID_GROWTH = 0.05
"""... and from ``t = GRID_DT0_LAMBDA / GRID_GROWTH`` on, the interval is this fraction of
the time reached (a log-spaced tail: ~47 points per decade of time, so the exponential
decay behind the rate fit keeps many points while a long run stays a few hundred)."""

QUIET_DT0_LAMBDA = 1.0
QUIET_GROWTH = 0.25
"""The communication points of a run that records nothing (the budgets and the watch are
checked there): intervals of this many λ, then this fraction of the time reached."""

_STEP_FLAG_RUN_ON = ADVANCE_FLAGS["RUN_ON"]
_STEP_FLAG_EVEN = ADVANCE_FLAGS["EVEN"]
_STEP_FLAG_ONE = ADVANCE_FLAGS["ONE_STEP"]
_ADV_ERROR = API_RETURNS["ERROR"]
_ADV_BUDGET, _ADV_SETTLED = ADVANCE_RETURNS["BUDGET"], ADVANCE_RETURNS["SETTLED"]
_BLOCK_MIN = 16
"""Points of a run's first block (one pdnn_k_advance_points call per board) ..."""
_BLOCK_WALL = 0.01
"""... and the wall time (s) the later blocks are sized to take: the wall budget and the
watch act between blocks, and the calls' overhead stays a small part of the run."""
_BLOCK_BYTES = 1 << 24  # the states kept of one block stay below this many bytes
_NEVER = np.iinfo(np.int64).max
_KS = {name: i for i, name in enumerate(KERNEL_STATE_OUTPUTS)}  # pdnn_k_state's out[]
_DP = ctypes.POINTER(ctypes.c_double)


def compiler() -> str | None:
    """The C compiler the compiled core is built with (``$CC``, else ``gcc``), or None."""
    return shutil.which(os.environ.get("CC", "gcc"))


@dataclass(frozen=True)
class Engine:
    """A resolved engine: :meth:`run` has :func:`~pdnn_circuit.circuit.emulator.run_model`'s
    signature (and the engine is callable the same way).

    Attributes
    ----------
    name : {"compiled", "numpy"} — the engine that runs
    asked : {"auto", "compiled", "numpy"} — what was asked for
    reason : str — why ``name`` (for ``auto``: the compiler found, or why not)
    """

    name: str
    asked: str
    reason: str

    def run(self, model, **kwargs) -> ModelRun:
        """Run ``model`` (a :class:`~pdnn_circuit.circuit.emulator.CircuitModel`) with this engine.

        With ``asked == "auto"`` a board the compiled core cannot take (no netlist) runs on
        the numpy model; ``t_record`` and ``watch`` are the compiled runner's (the numpy
        model records its own step points and ignores them)."""
        if self.name == "compiled":
            if model.board.netlist is None and self.asked == "auto":
                return _numpy(model, **kwargs)
            return run_compiled(model, **kwargs)
        return _numpy(model, **kwargs)

    __call__ = run

    def to_dict(self) -> dict:
        return {"name": self.name, "asked": self.asked, "reason": self.reason}


def _numpy(model, *, t_record=None, **kwargs) -> ModelRun:
    return run_numpy(model, **kwargs)


def resolve_engine(engine="auto") -> Engine:
    """The engine named ``engine`` (``"auto"``, ``"compiled"``, ``"numpy"``, the aliases of
    :data:`ENGINE_ALIASES`, or an :class:`Engine`, returned as it is).

    Raises
    ------
    ValueError — an unknown name, or ``"compiled"`` without a C compiler
    """
    if isinstance(engine, Engine):
        return engine
    name = ENGINE_ALIASES.get(engine, engine)
    if name not in ENGINES:
        raise ValueError(f"engine: expected one of {', '.join(ENGINES)}, got {engine!r}")
    cc = compiler()
    cc_name = os.environ.get("CC", "gcc")
    if name == "numpy":
        return Engine("numpy", name, "as asked")
    if name == "compiled":
        if cc is None:
            raise ValueError(f"engine: 'compiled' needs a C compiler ({cc_name} not found; set CC or use "
                             "--engine numpy)")
        return Engine("compiled", name, "as asked")
    if cc is None:
        return Engine("numpy", "auto", f"no C compiler ({cc_name} not found): the numpy model")
    return Engine("compiled", "auto", f"C compiler {cc}")


def run_model(model, *, engine="auto", **kwargs) -> ModelRun:
    """:func:`pdnn_circuit.circuit.emulator.run_model` on the engine ``engine`` (see
    :func:`resolve_engine`); the other keywords are run_model's, plus ``t_record`` and
    ``watch`` (:func:`run_compiled`)."""
    return resolve_engine(engine).run(model, **kwargs)


def state_index(model) -> np.ndarray:
    """Where each state of the compiled core sits in the numpy model's state.

    The two layouts are the same (model.h, docs/circuit-model.md "State": the integrators,
    then the summer, integrator op-amp, limiter-recovery and multiplier lags present) but
    for the multipliers with a slew limit: the numpy model holds all k² products of a bank
    (an absent one at its constant target), the core only those present, in row-major
    order of the bank's mask.

    Returns
    -------
    ndarray (n_core,) of int — numpy state index of each core state
    """
    n = model.n_states
    if not model.per_product:
        return np.arange(n)
    real = model.real
    a, b = model.block("mA"), model.block("mB")
    present = [np.arange(a.start), a.start + np.flatnonzero(np.asarray(real.maskA).reshape(-1)),
               b.start + np.flatnonzero(np.asarray(real.maskB).reshape(-1))]
    return np.concatenate(present).astype(int)


def record_grid(t_max: float, lam: float, dt0: float = GRID_DT0_LAMBDA, growth: float = GRID_GROWTH) -> np.ndarray:
    """The compiled runner's default communication points (circuit seconds) up to ``t_max``:
    intervals of ``dt0`` λ, then ``growth`` times the time reached (see :data:`GRID_GROWTH`)."""
    t0 = dt0 / growth * lam  # where the two rules meet
    n_lin = int(np.floor(t0 / (dt0 * lam) + 1e-9))
    lin = np.arange(1, n_lin + 1) * dt0 * lam
    if t_max > t0:
        n_log = int(np.ceil(np.log(t_max / t0) / np.log1p(growth)))
        log = t0 * (1 + growth) ** np.arange(1, n_log + 1)
        grid = np.concatenate([lin, log])
    else:
        grid = lin
    grid = grid[grid < t_max * (1 - 1e-12)]
    return np.append(grid, t_max)


@dataclass
class CompiledRun(ModelRun):
    """A :class:`~pdnn_circuit.circuit.emulator.ModelRun` of the compiled core, with the
    quiescence at the core's accepted step points (``step_t`` (s), ``step_q`` (problem
    units), one array per board), which the rate fit uses as the numpy model's uses its
    own step points: the recorded communication points are spaced otherwise, and a decay
    that is not one exponential fits to another slope on other points."""

    step_t: list = dataclasses.field(default_factory=list, repr=False)
    step_q: list = dataclasses.field(default_factory=list, repr=False)

    def convergence_rate(self, b: int = 0, tol: float | None = None) -> float:
        """:meth:`ModelRun.convergence_rate` on the core's accepted step points."""
        if self.qs is None:
            raise ValueError("record: the run was not recorded")
        t, q = self.step_t[b], self.step_q[b]
        top = RATE_FIT_TOP * np.max(q)
        floor = 0.0 if tol is None else tol
        sel = (q < top) & (q > floor) & (t > 0)
        if np.count_nonzero(sel) < RATE_FIT_MIN_POINTS:
            return float("nan")
        return float(-np.polyfit(t[sel], np.log(q[sel]), 1)[0])


def _status(msg: str):
    """The numpy integrator's status of a core error message."""
    if "step budget" in msg:
        return "max_steps"
    if "underflow" in msg:
        return "max_steps"
    if "diverged" in msg:
        return "diverged"
    return "error"


def run_compiled(model, *, tol: float, t_max: float, d0=None, max_steps=200_000, max_wall=60.0, record=False,
                 stop_on_settle=True, integrator="auto", t_record=None, watch=True) -> ModelRun:
    """:func:`pdnn_circuit.circuit.emulator.run_model` on the compiled core (same arguments,
    same :class:`~pdnn_circuit.circuit.emulator.ModelRun`).

    Each board runs in its own core instance and with its own step sizes; all are advanced
    together from one communication point to the next (``t_record``, circuit seconds, or
    :func:`record_grid`), where the runner reads their states and checks the budgets.
    ``integrator``: ``"auto"`` lets the core pick (it may take the stiff Rosenbrock pair),
    ``"dopri5"`` / ``"ark"`` its explicit pair (DOPRI5, or the IMEX pair with lags).
    ``max_steps`` counts step attempts per board, as the numpy integrator does.

    ``watch``: as for the numpy model — ``True`` watches a one-board run with an
    :class:`~pdnn_circuit.circuit.stability.InstabilityWatch` and ends it ``unstable`` once
    the board is judged so (``"report"``: records the verdict and runs on; ``False``: no
    watch); or an object with ``observe(t, q, d) -> Instability | None`` (``t`` circuit
    seconds, ``q`` (B,) quiescence and ``d`` (B, k) integrator outputs in problem units),
    called at every communication point. A run of several boards is not watched unless
    given such an object.

    ``nfev`` is an estimate (step attempts × stages; the core does not count its
    right-hand-side evaluations).
    """
    if integrator not in INTEGRATORS:
        raise ValueError(f"integrator: expected one of {', '.join(INTEGRATORS)}, got {integrator!r}")
    if integrator == "ark" and not model.has_lags:
        raise ValueError("integrator: 'ark' needs lags (a finite summer.gbw, integrator.gbw or "
                         "multiplier.bandwidth, or limiter.recovery > 0); this board has none, use 'auto' or 'dopri5'")
    report = watch == "report"
    if watch is not None and not isinstance(watch, (bool, str)) and model.B != 1:
        raise ValueError(f"watch: observes one board, the model has {model.B}")
    board = model.board
    spec = model.real.spec
    lam = spec.lam
    B, kappa = model.B, model.kappa
    settle_v = tol * model.lvi.settle_scale * kappa
    lib = load_kernel(board)  # a first use compiles it: not the emulation's time, nor its budget
    wall0 = time.perf_counter()
    if watch is True or report:  # its deadline is the run's own wall budget
        watch = InstabilityWatch(model, tol=tol, deadline=wall0 + max_wall) if model.B == 1 else None
    elif watch is False:
        watch = None
    L = lib.lib
    par = np.ascontiguousarray(parameter_values(spec, kappa, tol * model.lvi.settle_scale,
                                                "auto" if integrator == "auto" else "explicit"), dtype=float)
    inp = pack_inputs(model.lvi)
    xi = np.ascontiguousarray(board_draws(model.real), dtype=float)
    idx = state_index(model)
    if d0 is None and idx.size == model.n_states:  # the core's start fills every state
        Y = np.zeros((B, model.n_states))
    else:  # (B, n): the numpy layout; absent products stay at their targets
        Y = np.array(np.broadcast_to(model.initial_state(d0), (B, model.n_states)), dtype=float)
    msg = ctypes.create_string_buffer(512)
    out = np.empty(len(KERNEL_STATE_OUTPUTS))
    yc = np.empty(idx.size)
    handles = []

    def call(fn, *args, error=RuntimeError):
        if fn(*args, msg, 512) != API_RETURNS["OK"]:
            raise error(f"{fn.__name__}: {msg.value.decode(errors='replace')}")

    try:
        for b in range(B):
            h = lib.new(board)
            handles.append(h)
            call(L.pdnn_k_set_parameters, h, par.ctypes.data_as(_DP), int(max_steps), error=ValueError)
            L.pdnn_k_set_board(h, xi[b].ctypes.data_as(_DP))
            call(L.pdnn_k_set_inputs, h, inp.ctypes.data_as(_DP), error=ValueError)
            y0c = None if d0 is None else np.ascontiguousarray(Y[b, idx])
            call(L.pdnn_k_start, h, None if y0c is None else y0c.ctypes.data_as(_DP))
            L.pdnn_k_state(h, yc.ctypes.data_as(_DP), out.ctypes.data_as(_DP))
            if int(out[_KS["n_states"]]) != idx.size:
                raise RuntimeError(f"state layout: the core has {int(out[_KS['n_states']])} states, the numpy model maps "
                                   f"{idx.size}")
            Y[b, idx] = yc
        return _run(model, L, handles, Y, idx, lam, settle_v, t_max, max_steps, max_wall, record, stop_on_settle,
                    t_record, watch, report, wall0, msg, yc)
    finally:
        for h in handles:
            L.pdnn_k_free(h)


def _run(model, L, handles, Y, idx, lam, settle_v, t_max, max_steps, max_wall, record, stop_on_settle, t_record,
         watch, report, wall0, msg, yc):
    B, k, kappa = model.B, model.k, model.kappa
    stages = 8 if model.has_lags else 6
    nks = len(KERNEL_STATE_OUTPUTS)
    last = np.empty((B, nks))  # pdnn_k_state's out of each board's present state
    settle = np.full(B, np.nan)
    t_b = np.zeros(B)          # time of each board's state, s
    done = np.zeros(B, dtype=bool)
    ended = [None] * B         # (status, message) of a board that stopped in error
    beyond = np.zeros(B, dtype=bool)  # the core ran past the run's last point (another board ended earlier)
    for b in range(B):
        L.pdnn_k_state(handles[b], yc.ctypes.data_as(_DP), last[b].ctypes.data_as(_DP))
        Y[b, idx] = yc
        if last[b, _KS["settled"]]:
            settle[b] = last[b, _KS["settle_time"]]
    q = last[:, _KS["q"]].copy()
    ts, ys, qs = ([np.zeros(1)], [Y[None].copy()], [q[None] / kappa]) if record else (None, None, None)
    status, message = "t_end", f"reached t_end = {t_max / lam:g}"
    instability = None
    if stop_on_settle and np.all(~np.isnan(settle)):
        status, message = "settled", "quiescent at t = 0"
        done[:] = True
    if t_record is not None:
        grid = np.asarray(t_record, dtype=float).reshape(-1)
        if grid.size and (np.any(np.diff(grid) <= 0) or grid[0] < 0 or not np.all(np.isfinite(grid))):
            raise ValueError("t_record: expected increasing finite times ≥ 0 (s)")
        grid = grid[(grid > 0) & (grid < t_max * (1 - 1e-12))]
        grid = np.append(grid, t_max)
    elif record:
        grid = record_grid(t_max, lam)
    else:  # only the budgets and the watch look in between
        grid = record_grid(t_max, lam, QUIET_DT0_LAMBDA, QUIET_GROWTH)
    grid = np.ascontiguousarray(grid)
    # one board without requested times: step by step (recorded at every accepted step, as
    # the numpy model records; the steps are then the core's own, never cut at communication
    # points, so that a run's settle time does not depend on whether it is recorded)
    one = t_record is None and B == 1
    flags = _STEP_FLAG_EVEN | (0 if stop_on_settle else _STEP_FLAG_RUN_ON) | (_STEP_FLAG_ONE if one else 0)
    t_end_one = t_max * (1 - 1e-12)
    target = np.array([t_max])
    ny = idx.size if record else k  # the core states kept at each point (the integrators first)
    yk = idx[:ny]
    # the watch takes a block's samples at once when it can (InstabilityWatch.observe_many);
    # a block then ends at its next judgement, so that a verdict falls on a block's last point
    bulk = watch is None or (hasattr(watch, "observe_many") and hasattr(watch, "next_check"))
    # a verdict that ends a recorded run must fall on a block's last point (the core's rate
    # points past it would be kept otherwise); elsewhere a block may run past it: the states
    # at the verdict are in the block's arrays, and the run ends there
    cut_at_checks = watch is not None and bulk and B == 1 and record and stop_on_settle and not report
    cap = max(_BLOCK_MIN, _BLOCK_BYTES // (8 * B * max(ny, 1)))
    n_blk = _BLOCK_MIN if bulk else 1
    nd = ctypes.c_int()
    t = 0.0    # time of the last point (requested times: that time; one board stepping: its state's)
    pos = 0    # next requested time of grid
    while not done.all():
        if time.perf_counter() - wall0 > max_wall:
            status, message = "wall_time", f"wall-time budget of {max_wall:g} s spent at t = {t / lam:.6g}"
            break
        n = n_blk if one else min(n_blk, grid.size - pos)
        if n <= 0:
            break
        t_stop = np.inf
        if cut_at_checks and instability is None:
            t_stop = watch.next_check * (1 - 1e-9)  # a sample before it is never judged
        if one:
            t_stop = min(t_stop, t_end_one)
        tic = time.perf_counter()
        Tb = np.empty((B, n + 1))
        Yb = np.empty((B, n + 1, ny))
        Ob = np.empty((B, n + 1, nks))
        Tb[:, 0], Yb[:, 0], Ob[:, 0] = t_b, Y[:, yk], last  # row 0: the state before the block
        nb = np.zeros(B, dtype=np.int64)  # points each board did in this block
        end = np.full(B, _NEVER)  # local row at which a board became done
        halt = _NEVER  # local row after which the run stops (a board ended)
        req = target if one else grid[pos:pos + n]
        for b in [b for b in range(B) if not done[b]]:
            r = L.pdnn_k_advance_points(handles[b], req.ctypes.data_as(_DP), float(t_b[b] if one else t), n, flags,
                                        int(max_steps), float(t_stop), ny, Tb[b, 1:].ctypes.data_as(_DP),
                                        Yb[b, 1:].ctypes.data_as(_DP), Ob[b, 1:].ctypes.data_as(_DP),
                                        ctypes.byref(nd), msg, 512)
            nb[b] = nd.value
            tb = Tb[b, nb[b]] / lam
            if r == _ADV_BUDGET:  # at the next point, before advancing
                end[b] = nb[b]
                ended[b] = ("max_steps", f"step budget of {max_steps} spent at t = {tb:.6g}")
                halt = min(halt, end[b])
            elif r == _ADV_ERROR:
                end[b] = nb[b] - 1
                text = msg.value.decode(errors="replace")
                st = _status(text)
                if st == "max_steps" and "underflow" in text:
                    text = f"step size underflow at t = {tb:.6g}"
                elif st == "max_steps":
                    text = f"step budget of {max_steps} spent at t = {tb:.6g}"
                elif st == "diverged":
                    text = f"state grew beyond {DIVERGE_AT:g} at t = {tb:.6g}"
                ended[b] = (st, text)
                halt = min(halt, end[b])
            elif r == _ADV_SETTLED:
                end[b] = nb[b] - 1
        # the rows of this block: up to where a board that did not end stopped (all n, or at
        # t_stop), else up to the last end; and not past a board's end in error
        going = [int(nb[b]) for b in range(B) if not done[b] and end[b] == _NEVER]
        rows = min(going) if going else int(max(end[b] for b in range(B) if not done[b])) + 1
        rows = min(rows, halt + 1)
        was = done.copy()
        r_loc = np.arange(rows)
        # per row and board: its state's row (0: before the block, for a board already done)
        jj = np.where(was[:, None], 0, np.minimum(r_loc[None, :] + 1, nb[:, None]))
        bi = np.arange(B)[:, None]
        T_rows = Tb[bi, jj]                       # (B, rows)
        O_rows = Ob[bi, jj]                       # (B, rows, nks)
        Y_rows = Yb[bi, jj]                       # (B, rows, ny)
        q_rows = O_rows[:, :, _KS["q"]]
        done_rows = was[:, None] | (r_loc[None, :] >= end[:, None])
        all_rows = done_rows.all(axis=0)
        if stop_on_settle and all_rows.any():  # every board done (settled or ended): the run ends there
            rows = min(rows, int(np.argmax(all_rows)) + 1)
        # the watch sees the points up to a board's end in error (the run stops before it looks)
        n_watch = rows - (1 if halt < rows else 0)
        cut = None
        if watch is not None and instability is None and n_watch > 0:
            d_rows = Y_rows[:, :n_watch, :k].transpose(1, 0, 2) / kappa
            if bulk:
                got = watch.observe_many(T_rows[0, :n_watch], q_rows[:, :n_watch].T / kappa, d_rows)
            else:
                got = None
                for i in range(n_watch):
                    v = watch.observe(float(T_rows[0, i]), q_rows[:, i] / kappa, d_rows[i])
                    if v is not None:
                        got = (i, v)
                        break
            if got is not None:
                instability = got[1]
                if stop_on_settle and not report:
                    status, message = "unstable", instability.message
                    cut = got[0]
                    rows = cut + 1
        R = rows - 1
        for b in range(B):
            j = int(jj[b, R])
            if was[b]:
                continue
            t_b[b] = Tb[b, j]
            last[b] = Ob[b, j]
            if record:
                Y[b, idx] = Yb[b, j]
            else:
                Y[b, :k] = Yb[b, j, :k]
            if last[b, _KS["settled"]]:
                settle[b] = last[b, _KS["settle_time"]]
            if R >= end[b]:
                done[b] = True
            else:  # an end after the run's last point (the watch stopped it) is not this run's
                ended[b] = None
                beyond[b] = j < nb[b]
        q = last[:, _KS["q"]].copy()
        if record:
            if one:
                t_rows = T_rows[0, :rows]
            else:
                t_rows = np.where(all_rows[:rows], T_rows[:, :rows].max(axis=0), grid[pos:pos + rows])
            Yr = np.repeat(Y[None], rows, axis=0)
            for b in range(B):
                if not was[b]:
                    Yr[:, b, idx] = Y_rows[b, :rows]
            ts.append(np.asarray(t_rows, dtype=float))
            ys.append(Yr)
            qs.append(q_rows[:, :rows].T / kappa)
        pos += rows
        t = float(t_b[0]) if one else float(grid[pos - 1])
        toc = time.perf_counter() - tic
        if bulk:
            n_blk = int(min(cap, max(_BLOCK_MIN, _BLOCK_WALL * rows / max(toc, 1e-9))))
        if any(e is not None for e in ended) or cut is not None:
            break
        if stop_on_settle and done.all():
            status, message = "settled", f"quiescent (≤ {settle_v:g}) at t = {np.max(t_b) / lam:.6g}"
            break
        if one and t >= t_end_one:
            break
    errs = [e for e in ended if e is not None]
    if errs:
        order = ("diverged", "error", "max_steps")
        status, message = min(errs, key=lambda e: order.index(e[0]) if e[0] in order else 0)
    accepted = last[:, _KS["accepted"]].astype(np.int64)
    attempts = last[:, _KS["attempts"]].astype(np.int64)
    t_reached = float(np.max(t_b))
    run = CompiledRun(d=Y[:, :k] / kappa, settle_time=settle.copy(), status=status, message=message,
                      t_reached=t_reached, steps=int(accepted.max()), nfev=int(attempts.sum() * stages + B),
                      rejected=int((attempts - accepted).sum()),
                      t=np.concatenate(ts) if record else None, ys=np.concatenate(ys) if record else None,
                      qs=np.concatenate(qs) if record else None)
    if record:
        bt, bq = np.empty(RATE_BUF), np.empty(RATE_BUF)
        for b in range(B):
            n = L.pdnn_k_rate_points(handles[b], bt.ctypes.data_as(_DP), bq.ctypes.data_as(_DP), RATE_BUF)
            keep = slice(None) if not beyond[b] else bt[:n] <= t_b[b]
            run.step_t.append(bt[:n][keep].copy())
            run.step_q.append(bq[:n][keep] / kappa)
    run.instability = instability
    if isinstance(watch, InstabilityWatch):
        run.instabilities = list(watch.verdicts)
    return run


def solve(qp, *, engine="auto", **kwargs):
    """:func:`pdnn_circuit.circuit.solve.solve` with a board run by the engine ``engine``
    (``"auto"``, ``"compiled"``, ``"numpy"``: :func:`resolve_engine`); the other keywords are
    its own. ``extra["engine"]`` states the engine (:meth:`Engine.to_dict`; on the ideal
    circuit, which runs eq. (32) without a board, ``name`` is ``"ideal"``)."""
    from pdnn_circuit.circuit.solve import solve as solve_numpy

    eng = resolve_engine(engine)
    sol = solve_numpy(qp, runner=eng, **kwargs)
    circuit, sparse = kwargs.get("circuit"), kwargs.get("sparse", False)
    board = not (circuit is None or (isinstance(circuit, str) and circuit == "ideal")) or sparse
    if board:
        sol.extra["engine"] = eng.to_dict()
    else:
        sol.extra["engine"] = {"name": "ideal", "asked": eng.asked,
                               "reason": "no board: the ideal circuit's own integrator (eq. (32))"}
    return sol

"""The engine of a sweep: its cells mapped over ``dask.distributed``.

:func:`run_sweep` reads the cells already stored under ``out``
(:mod:`~pdnn_circuit.studies.sweep.store`) and maps the others over an in-process
``LocalCluster`` of ``workers`` processes of one thread each, started and stopped by the
call, or an existing cluster at ``scheduler``. Cells that share a board (backend, seed,
horizons, programming) travel together in chunks, so that on the FMU backend a worker
exports the FMU of a board once and reuses it for every cell of that board
(:mod:`~pdnn_circuit.studies.sweep.cell`). Each cell is stored as its task returns.
A cell that raises is recorded with its error (status ``error``) and the sweep goes on.

**Lost workers.** A worker lost while it runs a task (killed, out of memory, its machine
gone) costs nothing but time: the scheduler runs the task again on another worker, up to
``distributed.scheduler.allowed-failures`` times (3 by default); the client keeps only what
arrives, so the cells of a lost task are computed once, elsewhere, with the same answer.
When the scheduler gives up on a task (``KilledWorker``), the engine submits each of its
cells again alone, up to :data:`LOST_RESUBMITS` times, so that a cell that takes its worker
down does not take its chunk's other cells with it; after that the cell is recorded as an
error. A task the cluster cancels (the scheduler lost) stops the sweep, recording nothing
for its cells: a rerun computes them.
"""

from __future__ import annotations

import json
import math
import os
import sys
import time

import numpy as np

from pdnn_circuit.studies.sweep.cell import run_cells, worker_info
from pdnn_circuit.studies.sweep.plan import SweepPlan
from pdnn_circuit.studies.sweep.result import SweepResult, table_row
from pdnn_circuit.studies.sweep.store import load_cell, store_cell

__all__ = ["run_sweep", "local_cluster", "QUIET_CLUSTER", "LOST_RESUBMITS"]

LOST_RESUBMITS = 2
"""Times the engine submits a cell again, alone in its task, after the scheduler gave up on
the task that held it because every worker running it was lost (``KilledWorker``: more than
``distributed.scheduler.allowed-failures`` of them, 3 by default). A cell whose task is lost
once more is recorded as an error (``KilledWorker: ...``): it takes its worker down."""


def _group_key(cell) -> tuple:
    """Cells with the same key run on one board (so an FMU export serves them all)."""
    sc = cell.scenario
    circ = sc.get("circuit", {}) if isinstance(sc.get("circuit"), dict) else {}
    mpc = sc.get("mpc", {})
    sol = sc.get("solver", {})
    return tuple(json.dumps(v, sort_keys=True) for v in (sol.get("backend"), sol.get("programming"), circ.get("seed"),
                                                          mpc.get("N"), mpc.get("Nu")))


def _chunks(cells, size):
    groups = {}
    for c in cells:
        groups.setdefault(_group_key(c), []).append(c)
    for g in groups.values():
        for i in range(0, len(g), size):
            yield g[i:i + size]


class _Bar:
    def __init__(self, total, show):
        self.total, self.show, self.done, self.err = total, show, 0, 0
        self.t0 = time.perf_counter()

    def add(self, rows):
        self.done += len(rows)
        self.err += sum(r["status"] == "error" for r in rows)
        if self.show:
            frac = self.done / max(self.total, 1)
            el = time.perf_counter() - self.t0
            eta = el / frac - el if frac > 0 else 0.0
            sys.stderr.write(f"\r[{'#' * int(30 * frac):<30}] {self.done}/{self.total} cells"
                             f"{f', {self.err} errors' if self.err else ''}, {el:.0f} s, ~{eta:.0f} s left ")
            sys.stderr.flush()

    def close(self):
        if self.show:
            sys.stderr.write("\n")
            sys.stderr.flush()


def run_sweep(plan: SweepPlan, *, workers: int | None = None, scheduler: str | None = None, out=None,
              progress=None, retry_errors: bool = False, chunk: int | None = None, client=None,
              on_start=None, connect_timeout: float = 10.0) -> SweepResult:
    """Run every cell of a sweep not yet stored in ``out``, on ``dask.distributed``.

    Parameters
    ----------
    plan : SweepPlan
    workers : int, optional — processes of the in-process ``LocalCluster`` (one thread each;
        default ``os.cpu_count()``); not with ``scheduler`` or ``client``
    scheduler : str, optional — address of an existing scheduler (``tcp://HOST:PORT``)
    out : str, optional — the folder whose ``cells/`` holds one file per cell (keyed by
        :func:`~pdnn_circuit.studies.sweep.plan.cell_hash`): stored cells are read, not
        run; each cell computed is stored as it arrives (None: nothing stored, every cell
        runs)
    progress : bool — a progress bar of cells done on stderr
    retry_errors : bool — run again the cells stored with status ``error``
    chunk : int, optional — cells per task (default: up to 8, so that each worker gets
        several tasks); cells of one board share a task
    client : distributed.Client, optional — use this client (the caller owns it)
    on_start : callable, optional — ``on_start(client)`` once the cluster is up (e.g. to
        print the dashboard link)
    connect_timeout : float — how long to try to reach ``scheduler``, s

    Returns
    -------
    SweepResult — the rows sorted by cell number

    Raises
    ------
    ValueError — a bad argument, a scheduler that cannot be reached or has no worker, a
        worker of another package version
    RuntimeError — the cluster cancelled a task (e.g. the scheduler was lost): the cells
        received so far are stored, a rerun computes the others
    """
    if not isinstance(plan, SweepPlan):
        raise TypeError(f"plan: expected a SweepPlan, got {type(plan).__name__}")
    if scheduler is not None and (workers is not None or client is not None):
        raise ValueError("scheduler: give either a scheduler address or workers (a local cluster), not both")
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, (int, np.integer))
                                or workers < 1):
        raise ValueError(f"workers: must be an integer ≥ 1, got {workers!r}")
    if not (isinstance(connect_timeout, (int, float)) and not isinstance(connect_timeout, bool)
            and 0 < connect_timeout < np.inf):
        raise ValueError(f"connect_timeout: must be a number of seconds > 0, got {connect_timeout!r}")
    if chunk is not None and (isinstance(chunk, bool) or not isinstance(chunk, (int, np.integer)) or chunk < 1):
        raise ValueError(f"chunk: must be an integer ≥ 1, got {chunk!r}")
    t0 = time.perf_counter()
    rows, todo = {}, []
    for cell in plan.cells():
        fig = load_cell(out, cell.hash) if out is not None else None
        if fig is not None and not (retry_errors and fig.get("status") == "error"):
            rows[cell.index] = table_row(plan, cell, fig)
        else:
            todo.append(cell)
    stored = len(rows)
    res = SweepResult(plan=plan, rows=[], stored=stored)
    if todo:
        _compute(plan, todo, rows, res, workers=workers, scheduler=scheduler, out=out, progress=progress,
                 chunk=chunk, client=client, on_start=on_start, connect_timeout=connect_timeout)
    res.rows = [rows[i] for i in sorted(rows)]
    res.computed = len(res.rows) - stored
    res.wall_time = time.perf_counter() - t0
    return res


#: Dask settings of the in-process cluster: no statistical profiler, and the event loops'
#: watchdog tick, memory monitor and system monitor at 200 ms / 1 s / 2 s instead of
#: 20 ms / 100 ms / 500 ms (see local_cluster).
QUIET_CLUSTER = {"distributed.worker.profile.enabled": False, "distributed.admin.tick.interval": "200ms",
                 "distributed.worker.memory.monitor-interval": "1s",
                 "distributed.admin.system-monitor.interval": "2s"}


def local_cluster(workers: int | None = None, *, dashboard: str | None = None):
    """The in-process ``LocalCluster`` a sweep runs on when given no scheduler.

    Parameters
    ----------
    workers : int, optional — worker processes, one thread each (default: the CPU count).
    dashboard : str, optional — the dashboard's address (``":0"`` any free port; None: none).

    Returns
    -------
    distributed.LocalCluster

    Notes
    -----
    With Dask's defaults the cluster's own periodic work costs a core's share that the cells
    need when every core runs a worker: the workers' statistical profiler samples the computing
    thread's stack every 10 ms under the GIL, and the scheduler's and nannies' event loops (in
    this process) wake every 20 ms, using 9 % of a core with no task running. Measured on two
    cores (``python benchmarks/sweep_throughput.py``), two workers ran their closed loops about
    20 % slower than two plain processes. ``QUIET_CLUSTER`` switches the profiler off and slows
    the watchdog tick, memory monitor and system monitor (idle cost 2 % of a core). A remote
    cluster keeps its own configuration; the same settings in its workers' environment are
    ``DASK_DISTRIBUTED__WORKER__PROFILE__ENABLED=False`` and
    ``DASK_DISTRIBUTED__ADMIN__TICK__INTERVAL=200ms``.
    """
    import logging

    import dask
    from distributed import LocalCluster

    n = int(workers or os.cpu_count() or 1)
    if n < 1:
        raise ValueError(f"workers: must be ≥ 1, got {workers}")
    with dask.config.set(QUIET_CLUSTER):
        return LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=dashboard,
                            silence_logs=logging.ERROR)


def _compute(plan, todo, rows, res, *, workers, scheduler, out, progress, chunk, client, on_start,
             connect_timeout):
    from concurrent.futures import CancelledError

    from distributed import Client, KilledWorker, as_completed

    from pdnn_circuit.studies.loop_montecarlo import error_outcome

    cluster = None
    own = client is None
    if own:
        if scheduler is not None:
            try:
                client = Client(scheduler, timeout=f"{float(connect_timeout)}s")
            except (OSError, TimeoutError) as exc:
                raise ValueError(f"scheduler: cannot connect to {scheduler} ({exc})") from None
            res.engine = scheduler
        else:
            cluster = local_cluster(workers, dashboard=":0" if progress and _has_bokeh() else None)
            client = Client(cluster)
            res.engine = "local"
    else:
        res.engine = str(getattr(client.scheduler, "address", "client"))
    bar = None
    try:
        if scheduler is not None:
            try:
                client.wait_for_workers(1, timeout=60)
            except TimeoutError:
                raise ValueError(f"scheduler: no worker joined {scheduler} within 60 s (start one with "
                                 f"`dask worker {scheduler}`)") from None
        threads = sum(client.nthreads().values()) or 1
        res.workers = threads
        _check_workers(client)
        if _has_bokeh():
            res.dashboard = client.dashboard_link
        if on_start is not None:
            on_start(client)
        size = chunk or max(1, min(8, math.ceil(len(todo) / (4 * threads))))
        chunks = _chunks(todo, size)
        bar = _Bar(len(todo), bool(progress))
        window = max(4 * threads, 8)
        pending = {}
        again = []  # cells of a lost task, each to be submitted alone
        lost = {}  # cell index → times submitted again
        ac = as_completed()

        def submit():
            while len(pending) < window:
                if again:
                    part = [again.pop(0)]
                else:
                    part = next(chunks, None)
                    if part is None:
                        return
                fut = client.submit(run_cells, [c.scenario for c in part], pure=False)
                pending[fut.key] = part
                ac.add(fut)

        submit()
        for fut in ac:
            part = pending.pop(fut.key)
            try:
                figs = fut.result()
            except (KeyboardInterrupt, MemoryError):
                raise
            except KilledWorker as exc:  # the workers that ran it were lost, again and again
                retry = [c for c in part if lost.get(c.index, 0) < LOST_RESUBMITS]
                for c in retry:
                    lost[c.index] = lost.get(c.index, 0) + 1
                again.extend(retry)
                part = [c for c in part if c.index not in {r.index for r in retry}]
                figs = [dict(error_outcome(exc, 0.0)) for _ in part]
            except CancelledError:  # not the cell's doing: nothing to record
                raise RuntimeError(f"sweep: the cluster cancelled the task of cells {[c.index for c in part]} "
                                   f"(scheduler lost?); the cells computed so far are stored: run the sweep "
                                   f"again to compute the others") from None
            except Exception as exc:  # the task itself failed (e.g. it could not be unpickled)
                figs = [dict(error_outcome(exc, 0.0)) for _ in part]
            done = []
            for cell, fig in zip(part, figs):
                if out is not None:
                    store_cell(out, cell, fig)
                rows[cell.index] = table_row(plan, cell, fig)
                done.append(rows[cell.index])
            bar.add(done)
            fut.release()
            submit()
    finally:
        if bar is not None:
            bar.close()
        if own:
            client.close()
            if cluster is not None:
                cluster.close()


def _has_bokeh() -> bool:
    import importlib.util

    return importlib.util.find_spec("bokeh") is not None


def _check_workers(client) -> None:
    """The workers must run this package's version (else a cell's answer could differ)."""
    here = worker_info()
    try:
        seen = client.run(worker_info)
    except Exception as exc:  # e.g. the workers cannot import pdnn_circuit
        raise ValueError(f"scheduler: the workers cannot run pdnn_circuit ({type(exc).__name__}: {exc}); "
                         f"install it on every worker: pip install 'pdnn-circuit[sweep]'") from None
    bad = {w: v for w, v in seen.items() if v.get("pdnn_circuit") != here["pdnn_circuit"]}
    if bad:
        w, v = next(iter(bad.items()))
        raise ValueError(f"scheduler: worker {w} runs pdnn_circuit {v.get('pdnn_circuit')}, this client "
                         f"{here['pdnn_circuit']} (the same version everywhere gives the same answers)")

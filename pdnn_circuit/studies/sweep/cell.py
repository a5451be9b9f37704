"""A cell of a sweep, as a worker runs it: one closed loop, with the worker's FMU cache.

:func:`run_cells` is the engine's task (:mod:`~pdnn_circuit.studies.sweep.engine`): the
cells of a chunk, one after the other. On the FMU backend a worker keeps the FMUs it
exported (:class:`~pdnn_circuit.loop.backends.fmu.FMUCache`: an FMU compiles in the
board's structure and seed; tolerances, λ, bandwidths and rails are its parameters) and
reuses them for every cell of the same board. :func:`worker_info` is what the client
checks on each worker.
"""

from __future__ import annotations

import sys
import threading
import time
import traceback

from pdnn_circuit.studies.sweep.plan import scenario_of

__all__ = ["run_cell", "run_cells", "worker_info"]


_CACHE = {"fmu": None}
_CACHE_LOCK = threading.Lock()


def _fmu_cache():
    from pdnn_circuit.loop.backends.fmu import FMUCache

    with _CACHE_LOCK:
        if _CACHE["fmu"] is None:
            _CACHE["fmu"] = FMUCache()
        return _CACHE["fmu"]


def run_cell(scenario: dict) -> dict:
    """Run one cell: the closed loop of a scenario mapping; its figures and status.

    On the FMU backend the FMU comes from this process's
    :class:`~pdnn_circuit.loop.backends.fmu.FMUCache` (one export per board structure and
    seed). A run that raises gives status ``error`` with the reason (``Type: message``)
    and the traceback's last lines under ``"traceback"``.

    Parameters
    ----------
    scenario : dict — a cell's scenario (TOML mapping, :attr:`~pdnn_circuit.studies.sweep.plan.Cell.scenario`)

    Returns
    -------
    dict — the columns of :data:`~pdnn_circuit.studies.sweep.plan.FIGURE_COLUMNS` but
    ``meets_target`` (and ``traceback`` for an error)
    """
    from pdnn_circuit.studies.loop_montecarlo import error_outcome, run_outcome

    t0 = time.perf_counter()
    try:
        from pdnn_circuit.loop.backends import make_backend
        from pdnn_circuit.loop.cosim import run_closed_loop

        sc = scenario_of(scenario, "sweep cell")
        opts = {"cache": _fmu_cache()} if sc.solver == "fmu" else {}
        backend = make_backend(sc.solver, circuit=sc.circuit, seed=sc.seed, tol=sc.tol, record=False,
                               programming=sc.programming, engine=sc.engine, **opts) if sc.solver in ("fmu", "emulator") \
            else make_backend(sc.solver)
        try:
            res = run_closed_loop(sc.make_trajectory(), duration=sc.duration, config=sc.mpc, pose0=sc.pose0,
                                  backend=backend, tol=sc.tol, keep_transients=1)
        finally:
            backend.close()
        return run_outcome(res)
    except (KeyboardInterrupt, MemoryError):
        raise
    except Exception as exc:  # the cell could not be judged: recorded, never dropped
        row = error_outcome(exc, time.perf_counter() - t0)
        row["traceback"] = "".join(traceback.format_exception(exc)[-6:])
        return row


def run_cells(scenarios: list) -> list:
    """:func:`run_cell` of each scenario mapping, in order (one task of the engine)."""
    return [run_cell(s) for s in scenarios]


def worker_info() -> dict:
    """What a worker runs — the package version and Python (the version is checked against
    the client's) — and its FMU cache's counters: ``fmu_builds`` exports, ``fmu_hits``
    instances served from a kept FMU."""
    from pdnn_circuit._version import __version__

    cache = _CACHE["fmu"]
    return {"pdnn_circuit": __version__, "python": sys.version.split()[0],
            "fmu_builds": cache.builds if cache is not None else 0,
            "fmu_hits": cache.hits if cache is not None else 0}

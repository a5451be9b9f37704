"""Design sweeps: a scenario's closed loop over a grid and random draws of its parameters, on Dask.

A **sweep file** (TOML) names a base scenario, optional overrides, the axes of a full
factorial grid and optional random draws (Monte Carlo)::

    scenario = "paper_circle"              # a built-in name, or a scenario file (relative to this file)
    duration = 3.0                         # any scenario key overrides the scenario's
    [solver]                               # (tables merge key by key)
    backend = "fmu"

    [axes]                                 # dotted keys into the scenario and its [circuit]
    "circuit.preset" = ["typical", "analog-multiplier"]
    "circuit.multiplier.gain_tol" = [0.0, 0.004, 0.02]

    [random]                               # n draws, crossed with every grid point
    n = 20
    seed = 0
    "circuit.seed" = {draw = 0}            # the boards 0, 1, …, n−1 (one per draw)
    "circuit.integrator.lam_tol" = {uniform = [0.0, 0.02]}

    [yield]                                # optional: what a board must meet
    metric = "rms"                         # rms | max | final position error
    target = 0.35                          # m
    x = "circuit.multiplier.gain_tol"      # the yield curve's axis (default: the first numeric axis)
    heatmap = ["circuit.preset", "circuit.multiplier.gain_tol"]

A **cell** is one closed-loop run (:func:`~pdnn_circuit.loop.cosim.run_closed_loop`) of
the scenario with one grid point and one draw applied. Cells are numbered grid point
by grid point (the last axis fastest), draw fastest: ``cell = grid_index × n + draw``.
The random distributions, and why draw ``i`` of a key is the same at every grid point, are
described in :mod:`pdnn_circuit.studies.sweep.draws`.

**Same answers anywhere.** A cell's *specification* is its whole scenario (base,
overrides, grid point and drawn values, as a TOML mapping) and the package version;
everything random in a run is in it (the board is ``circuit.seed``), so a cell's result
depends only on its specification, never on the worker, the order or the number of
workers. Results are stored per cell under ``DIR/cells/`` keyed by the SHA-256 of the
specification (:func:`cell_hash`); a rerun computes only the cells not stored (and,
with ``retry_errors``, those stored as errors). The table's rows are sorted by cell
number; every column but ``wall_time_s`` (the computer's time) is bit-identical between
runs on one worker, many workers or a remote cluster.

**Engine.** :func:`run_sweep` maps the cells over ``dask.distributed``: an in-process
``LocalCluster`` of ``workers`` processes of one thread each, started and stopped by the
call, or an existing cluster at ``scheduler``. Cells that share a board (backend, seed,
horizons, programming) travel together in chunks, so that on the FMU backend a worker
exports the FMU of a board once (:class:`~pdnn_circuit.loop.backends.fmu.FMUCache`: an
FMU compiles in the board's structure and seed; tolerances, λ, bandwidths and rails are
its parameters) and reuses it for every cell of that board. A cell that raises is
recorded with its error (status ``error``) and the sweep goes on; a worker lost mid-sweep
has its cells rerun (:mod:`~pdnn_circuit.studies.sweep.engine`).

The modules, one concept each: :mod:`~pdnn_circuit.studies.sweep.plan` (the sweep file,
its plan and cells), :mod:`~pdnn_circuit.studies.sweep.draws` (the random draws),
:mod:`~pdnn_circuit.studies.sweep.cell` (one cell on a worker),
:mod:`~pdnn_circuit.studies.sweep.store` (the cell store),
:mod:`~pdnn_circuit.studies.sweep.engine` (the cells on Dask) and
:mod:`~pdnn_circuit.studies.sweep.result` (the table, the yields, the figures). Their
public names are importable from here.
"""

from __future__ import annotations

from pdnn_circuit.studies.sweep.cell import run_cell, run_cells, worker_info
from pdnn_circuit.studies.sweep.draws import DISTRIBUTIONS
from pdnn_circuit.studies.sweep.engine import LOST_RESUBMITS, run_sweep
from pdnn_circuit.studies.sweep.plan import (ENGINE_COLUMNS, FIGURE_COLUMNS, MAX_CELLS, SCENARIO_KEYS, SWEEP_KEYS,
                                             Cell, SweepPlan, cell_hash, load_sweep, sweep_from_mapping)
from pdnn_circuit.studies.sweep.result import SweepResult

__all__ = ["SweepPlan", "Cell", "SweepResult", "load_sweep", "sweep_from_mapping", "run_sweep", "run_cell",
           "run_cells", "worker_info", "cell_hash", "DISTRIBUTIONS", "FIGURE_COLUMNS", "ENGINE_COLUMNS", "SWEEP_KEYS",
           "SCENARIO_KEYS", "MAX_CELLS", "LOST_RESUBMITS"]

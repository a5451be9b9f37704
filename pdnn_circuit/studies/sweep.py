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
Random distributions: ``{uniform = [lo, hi]}``, ``{loguniform = [lo, hi]}``,
``{normal = [mean, std]}``, ``{integers = [lo, hi]}`` (``lo ≤ x < hi``),
``{choice = [a, b, …]}`` and ``{draw = start}`` (``start + draw``: e.g. one board per
draw). Draw ``i`` of key ``K`` comes from its own generator
``default_rng([seed, crc32(K), i])``, so it does not depend on ``n``, on the other keys
or on the grid: every grid point sees the same draws (common random numbers), and a
study extended from 100 to 1000 draws keeps its first 100 cells.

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
has its cells rerun by the scheduler.
"""

from __future__ import annotations

import copy
import csv
import hashlib
import json
import math
import os
import sys
import threading
import time
import traceback
import zlib
from dataclasses import dataclass, field

import numpy as np

from pdnn_circuit.studies.loop_montecarlo import INTERVALS, METRICS, meets, yield_interval

__all__ = ["SweepPlan", "Cell", "SweepResult", "load_sweep", "sweep_from_mapping", "run_sweep", "run_cell",
           "run_cells", "worker_info", "cell_hash", "DISTRIBUTIONS", "FIGURE_COLUMNS", "ENGINE_COLUMNS", "SWEEP_KEYS",
           "SCENARIO_KEYS", "MAX_CELLS"]

SWEEP_KEYS = ("scenario", "axes", "random", "yield")
"""Top-level keys of a sweep file that are not scenario keys."""
SCENARIO_KEYS = ("name", "description", "duration", "trajectory", "initial_pose", "mpc", "solver", "circuit")
"""Scenario keys a sweep file may override (:mod:`pdnn_circuit.loop.scenario`)."""
DISTRIBUTIONS = ("uniform", "loguniform", "normal", "integers", "choice", "draw")
"""The ``[random]`` distributions (see the module docstring)."""
ENGINE_COLUMNS = ("cell", "cell_hash", "draw")
"""The first columns of the table: cell number, SHA-256 of its specification, draw (−1: no draws)."""
FIGURE_COLUMNS = ("status", "meets_target", "rms_position_error_m", "max_position_error_m",
                  "final_position_error_m", "max_abs_heading_error_rad", "max_settle_time_s", "realtime_margin",
                  "steps", "failed_steps", "not_settled_steps", "saturated_steps", "infeasible_steps",
                  "wall_time_s", "reason")
"""The run's columns, after the axis columns (metres, seconds; ``status`` as in
:mod:`~pdnn_circuit.studies.loop_montecarlo`: ok, failed, error)."""
MAX_CELLS = 10_000_000
"""Largest number of cells a sweep file may describe."""

_FORMAT = 1  # of the stored cell files


# ---------------------------------------------------------------------------------- the plan
def cell_hash(scenario: dict) -> str:
    """SHA-256 (hex) of a cell's specification: its scenario mapping and the package version."""
    from pdnn_circuit._version import __version__

    text = json.dumps({"scenario": scenario, "pdnn_circuit": __version__, "format": _FORMAT},
                      sort_keys=True, separators=(",", ":"), allow_nan=True)
    return hashlib.sha256(text.encode()).hexdigest()


@dataclass(frozen=True)
class Cell:
    """One closed-loop run of a sweep.

    Attributes
    ----------
    index : int — the cell number (``grid_index × n + draw``)
    draw : int — the draw (−1 without ``[random]``)
    values : dict — dotted key → value, the grid point's then the draw's
    scenario : dict — the cell's whole scenario (TOML mapping)
    hash : str — :func:`cell_hash` of ``scenario``
    """

    index: int
    draw: int
    values: dict
    scenario: dict
    hash: str


def _set(mapping: dict, key: str, value) -> None:
    parts = key.split(".")
    node = mapping
    for i, part in enumerate(parts[:-1]):
        nxt = node.get(part)
        if nxt is None:
            nxt = node[part] = {}
        elif not isinstance(nxt, dict):
            raise ValueError(f"{'.'.join(parts[:i + 1])} is {nxt!r}, not a table")
        node = nxt
    node[parts[-1]] = value


def _merge(base: dict, over: dict) -> dict:
    out = dict(base)
    for k, v in over.items():
        out[k] = _merge(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else copy.deepcopy(v)
    return out


def _normalise(data: dict, base_dir: str) -> dict:
    """A scenario mapping with no file references relative to its file: a circuit named by
    preset or file becomes a [circuit] table, a csv trajectory's file an absolute path."""
    from pdnn_circuit.circuit.spec import PRESETS, read_toml

    data = copy.deepcopy(data)
    circ = data.get("circuit")
    if isinstance(circ, str):
        if circ in PRESETS:
            data["circuit"] = {"preset": circ}
        else:
            path = os.path.join(base_dir, circ)
            table = read_toml(path, "circuit file")
            table.setdefault("name", os.path.splitext(os.path.basename(path))[0])
            data["circuit"] = table
    tr = data.get("trajectory")
    if isinstance(tr, dict) and isinstance(tr.get("file"), str):
        tr["file"] = os.path.abspath(os.path.join(base_dir, tr["file"]))
    return data


def _scenario(mapping: dict, source: str):
    from pdnn_circuit.loop.scenario import scenario_from_mapping

    return scenario_from_mapping(copy.deepcopy(mapping), source=source)


def _check_value(where: str, key: str, base: dict, value, source: str) -> None:
    m = copy.deepcopy(base)
    try:
        _set(m, key, value)
        _scenario(m, source)
    except ValueError as exc:
        msg = str(exc)
        raise ValueError(f"{where} = {value!r}: {msg}") from None


def _dotted(where: str, key) -> str:
    if not isinstance(key, str) or not key or any(not p for p in key.split(".")):
        raise ValueError(f"{where}: a key must be a dotted name such as \"circuit.multiplier.gain_tol\", got {key!r}")
    top = key.split(".")[0]
    if top not in SCENARIO_KEYS:
        raise ValueError(f"{where}.\"{key}\": unknown scenario key {top!r} (allowed: {', '.join(SCENARIO_KEYS)})")
    return key


def _number(where, v, *, integer=False, positive=False):
    if isinstance(v, bool) or not isinstance(v, (int, float)) or (integer and not isinstance(v, int)):
        raise ValueError(f"{where}: must be {'an integer' if integer else 'a number'}, got {v!r}")
    if not math.isfinite(v):
        raise ValueError(f"{where}: must be finite, got {v!r}")
    if positive and not v > 0:
        raise ValueError(f"{where}: must be > 0, got {v!r}")
    return v


def _distribution(where: str, spec):
    if not isinstance(spec, dict) or len(spec) != 1:
        raise ValueError(f"{where}: expected one distribution as an inline table, e.g. {{uniform = [0.0, 0.02]}} "
                         f"(one of {', '.join(DISTRIBUTIONS)}), got {spec!r}")
    (name, args), = spec.items()
    if name not in DISTRIBUTIONS:
        raise ValueError(f"{where}: unknown distribution {name!r} (choose from {', '.join(DISTRIBUTIONS)})")
    if name == "draw":
        _number(f"{where}.draw", args, integer=True)
        if args < 0:
            raise ValueError(f"{where}.draw: the first value must be ≥ 0, got {args!r}")
        return name, args
    if name == "choice":
        if not isinstance(args, list) or not args:
            raise ValueError(f"{where}.choice: must be a non-empty list of values, got {args!r}")
        return name, list(args)
    if not isinstance(args, list) or len(args) != 2:
        raise ValueError(f"{where}.{name}: must be a list of two numbers, got {args!r}")
    a, b = (_number(f"{where}.{name}", x, integer=name == "integers") for x in args)
    if name == "normal":
        if not b > 0:
            raise ValueError(f"{where}.normal: the standard deviation must be > 0, got {b!r}")
    elif not a < b:
        raise ValueError(f"{where}.{name}: need low < high, got [{a!r}, {b!r}]")
    if name == "loguniform" and not a > 0:
        raise ValueError(f"{where}.loguniform: the bounds must be > 0, got [{a!r}, {b!r}]")
    return name, [a, b]


def _draw(seed: int, key: str, i: int, dist):
    name, args = dist
    if name == "draw":
        return int(args) + i
    rng = np.random.default_rng([int(seed), zlib.crc32(key.encode()), int(i)])
    if name == "uniform":
        return float(rng.uniform(args[0], args[1]))
    if name == "loguniform":
        return float(math.exp(rng.uniform(math.log(args[0]), math.log(args[1]))))
    if name == "normal":
        return float(rng.normal(args[0], args[1]))
    if name == "integers":
        return int(rng.integers(args[0], args[1]))
    return copy.deepcopy(args[int(rng.integers(len(args)))])  # choice


@dataclass
class SweepPlan:
    """A sweep file, validated: the base scenario, the grid axes, the random draws, the yield.

    Attributes
    ----------
    source : str — the sweep file (or ``<mapping>``)
    name : str — the sweep's name (the file name without ``.toml``)
    scenario_source : str — the base scenario's file
    base : dict — the base scenario with the overrides (TOML mapping)
    axes : dict — dotted key → list of values (the full factorial, in file order)
    random : dict — dotted key → (distribution, arguments)
    n : int — draws per grid point (1 without ``[random]``)
    seed : int — seed of the draws
    metric : str — key of :data:`~pdnn_circuit.studies.loop_montecarlo.METRICS`
    target : float or None — tracking-error target, m
    confidence : float; interval : str — of the yields' binomial intervals
    x : str or None — the yield curve's axis; heatmap : tuple or None — two axes
    """

    source: str
    name: str
    scenario_source: str
    base: dict
    axes: dict = field(default_factory=dict)
    random: dict = field(default_factory=dict)
    n: int = 1
    seed: int = 0
    metric: str = "rms"
    target: float | None = None
    confidence: float = 0.95
    interval: str = "clopper-pearson"
    x: str | None = None
    heatmap: tuple | None = None

    @property
    def grid_size(self) -> int:
        return int(np.prod([len(v) for v in self.axes.values()])) if self.axes else 1

    @property
    def n_cells(self) -> int:
        return self.grid_size * self.n

    @property
    def keys(self) -> list:
        """The swept keys: the axes', then the random ones (the table's axis columns)."""
        return list(self.axes) + list(self.random)

    @property
    def columns(self) -> list:
        """The table's columns, in order."""
        return list(ENGINE_COLUMNS) + self.keys + list(FIGURE_COLUMNS)

    def cell(self, index: int) -> Cell:
        """Cell number ``index`` (0 ≤ index < :attr:`n_cells`)."""
        if isinstance(index, bool) or not isinstance(index, (int, np.integer)) or not 0 <= index < self.n_cells:
            raise ValueError(f"index: must be an integer in [0, {self.n_cells}), got {index!r}")
        g, i = divmod(int(index), self.n)
        values = {}
        sizes = [len(v) for v in self.axes.values()]
        pos = []
        for s in reversed(sizes):
            g, r = divmod(g, s)
            pos.append(r)
        for (key, vals), p in zip(self.axes.items(), reversed(pos)):
            values[key] = copy.deepcopy(vals[p])
        for key, dist in self.random.items():
            values[key] = _draw(self.seed, key, i, dist)
        m = copy.deepcopy(self.base)
        for key, v in values.items():
            _set(m, key, v)
        return Cell(index=int(index), draw=i if self.random else -1, values=values, scenario=m, hash=cell_hash(m))

    def cells(self):
        """Every cell, in order (a generator)."""
        for index in range(self.n_cells):
            yield self.cell(index)

    def validate(self, limit: int = 10_000) -> int:
        """Validate the whole scenario of each of the first ``limit`` cells (each axis value
        and draw was validated alone on loading; this finds the combinations that are not
        valid, e.g. ``multiplier.bits`` with an unbounded range). Returns the cells checked.

        Raises
        ------
        ValueError — naming the cell, its swept values and the key
        """
        n = min(self.n_cells, int(limit))
        for index in range(n):
            c = self.cell(index)
            try:
                _scenario(c.scenario, "sweep cell")
            except ValueError as exc:
                vals = ", ".join(f"{k} = {v!r}" for k, v in c.values.items())
                raise ValueError(f"cell {index} ({vals}): {exc}") from None
        return n

    def to_dict(self) -> dict:
        return {"source": self.source, "name": self.name, "scenario": self.scenario_source,
                "axes": self.axes, "random": {k: {d: a} for k, (d, a) in self.random.items()},
                "draws": self.n if self.random else 0, "seed": self.seed, "cells": self.n_cells,
                "metric": self.metric, "metric_column": METRICS[self.metric], "target_m": self.target,
                "confidence": self.confidence, "interval": self.interval, "x": self.x,
                "heatmap": list(self.heatmap) if self.heatmap else None}


def sweep_from_mapping(data: dict, *, source: str = "<mapping>", base_dir: str = ".") -> SweepPlan:
    """Validate a sweep file's mapping (see the module docstring); ``ValueError`` names the key."""
    from pdnn_circuit.circuit.spec import read_toml
    from pdnn_circuit.loop.scenario import default_scenario_path

    if not isinstance(data, dict):
        raise ValueError(f"{source}: expected a TOML table")
    unknown = sorted(set(data) - set(SWEEP_KEYS) - set(SCENARIO_KEYS))
    if unknown:
        raise ValueError(f"{unknown[0]}: unknown key in {source} (allowed: {', '.join(SWEEP_KEYS)} and the "
                         f"scenario's keys {', '.join(SCENARIO_KEYS)})")
    if "scenario" not in data:
        raise ValueError(f"scenario: missing in {source} (a built-in scenario name or a scenario file)")
    ref = data["scenario"]
    if not isinstance(ref, str) or not ref:
        raise ValueError(f"scenario: must be a scenario name or file, got {ref!r}")
    path = os.path.join(base_dir, ref)
    if not os.path.isfile(path):
        if os.sep in ref or ref.endswith(".toml"):
            raise ValueError(f"scenario: {path}: no such file")
        try:
            path = default_scenario_path(ref)
        except ValueError as exc:
            raise ValueError(f"scenario: {ref} is neither a file nor a built-in scenario "
                             f"({str(exc).split('(', 1)[-1].rstrip(')')})") from None
    base = _normalise(read_toml(path, "scenario file"), os.path.dirname(os.path.abspath(path)))
    overrides = _normalise({k: v for k, v in data.items() if k in SCENARIO_KEYS}, base_dir)
    base = _merge(base, overrides)
    base.setdefault("name", os.path.splitext(os.path.basename(path))[0])
    try:
        _scenario(base, f"{source} (scenario {ref} with its overrides)")
    except ValueError as exc:
        raise ValueError(str(exc)) from None

    axes = data.get("axes", {})
    if not isinstance(axes, dict):
        raise ValueError(f"axes: expected an [axes] table in {source}")
    for key, vals in axes.items():
        _dotted("axes", key)
        where = f"axes.\"{key}\""
        if not isinstance(vals, list) or not vals:
            raise ValueError(f"{where}: must be a non-empty list of values, got {vals!r}")
        if key == "trajectory.file":
            vals = axes[key] = [os.path.abspath(os.path.join(base_dir, v)) if isinstance(v, str) else v
                                for v in vals]
        for j, v in enumerate(vals):
            _check_value(f"{where}[{j}]", key, base, v, source)

    rnd = data.get("random", {})
    if not isinstance(rnd, dict):
        raise ValueError(f"random: expected a [random] table in {source}")
    n, seed, dists = 1, 0, {}
    if rnd:
        if "n" not in rnd:
            raise ValueError(f"random.n: missing in {source} (the number of draws per grid point)")
        n = _number("random.n", rnd["n"], integer=True, positive=True)
        seed = _number("random.seed", rnd.get("seed", 0), integer=True)
        if seed < 0:
            raise ValueError(f"random.seed: must be ≥ 0, got {seed!r}")
        for key, spec in rnd.items():
            if key in ("n", "seed"):
                continue
            _dotted("random", key)
            where = f"random.\"{key}\""
            if key in axes:
                raise ValueError(f"{where}: also an axis (a key is either swept or drawn)")
            dists[key] = _distribution(where, spec)
            for i in range(min(n, 3)):
                _check_value(f"{where} (draw {i})", key, base, _draw(seed, key, i, dists[key]), source)
        if not dists:
            raise ValueError(f"random: no key to draw in {source} (add e.g. \"circuit.seed\" = {{draw = 0}})")

    y = data.get("yield", {})
    if not isinstance(y, dict):
        raise ValueError(f"yield: expected a [yield] table in {source}")
    extra = sorted(set(y) - {"metric", "target", "confidence", "interval", "x", "heatmap"})
    if extra:
        raise ValueError(f"yield.{extra[0]}: unknown key (allowed: metric, target, confidence, interval, x, heatmap)")
    metric = y.get("metric", "rms")
    if metric not in METRICS:
        raise ValueError(f"yield.metric: must be one of {', '.join(METRICS)}, got {metric!r}")
    target = y.get("target")
    if target is not None:
        target = float(_number("yield.target", target, positive=True))
    confidence = y.get("confidence", 0.95)
    _number("yield.confidence", confidence)
    interval = y.get("interval", "clopper-pearson")
    if interval not in INTERVALS:
        raise ValueError(f"yield.interval: must be one of {', '.join(INTERVALS)}, got {interval!r}")
    try:
        yield_interval(0, 1, confidence, interval)
    except ValueError as exc:
        raise ValueError(f"yield.{exc}") from None
    numeric = [k for k, v in axes.items()
               if len(v) > 1 and all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in v)]
    x = y.get("x", numeric[0] if numeric else None)
    if x is not None and (x not in axes or x not in numeric):
        raise ValueError(f"yield.x: must be a numeric axis with two or more values "
                         f"({', '.join(numeric) or 'there is none'}), got {x!r}")
    multi = [k for k, v in axes.items() if len(v) > 1]
    hm = y.get("heatmap", tuple(multi[:2]) if len(multi) >= 2 else None)
    if hm is not None:
        if not isinstance(hm, (list, tuple)) or len(hm) != 2 or hm[0] == hm[1] or any(h not in axes for h in hm):
            raise ValueError(f"yield.heatmap: must name two different axes, got {hm!r}")
        hm = tuple(hm)
    plan = SweepPlan(source=source, name=os.path.splitext(os.path.basename(source))[0]
                     if source[0] != "<" else "sweep", scenario_source=path, base=base, axes=dict(axes),
                     random=dists, n=int(n), seed=int(seed), metric=metric, target=target,
                     confidence=float(confidence), interval=interval, x=x, heatmap=hm)
    if plan.n_cells > MAX_CELLS:
        raise ValueError(f"axes: {plan.grid_size} grid points × {plan.n} draws = {plan.n_cells} cells, more than "
                         f"MAX_CELLS = {MAX_CELLS}")
    return plan


def load_sweep(path) -> SweepPlan:
    """Read and validate a sweep file (see the module docstring)."""
    from pdnn_circuit.circuit.spec import read_toml

    path = os.fspath(path)
    data = read_toml(path, "sweep file")
    return sweep_from_mapping(data, source=path, base_dir=os.path.dirname(os.path.abspath(path)))


# ---------------------------------------------------------------------------------- a cell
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
    scenario : dict — a cell's scenario (TOML mapping, :attr:`Cell.scenario`)

    Returns
    -------
    dict — the columns of :data:`FIGURE_COLUMNS` but ``meets_target`` (and ``traceback``
    for an error)
    """
    from pdnn_circuit.studies.loop_montecarlo import error_outcome, run_outcome

    t0 = time.perf_counter()
    try:
        from pdnn_circuit.loop.backends import make_backend
        from pdnn_circuit.loop.cosim import run_closed_loop

        sc = _scenario(scenario, "sweep cell")
        opts = {"cache": _fmu_cache()} if sc.solver == "fmu" else {}
        backend = make_backend(sc.solver, circuit=sc.circuit, seed=sc.seed, tol=sc.tol, record=False,
                               programming=sc.programming, **opts) if sc.solver in ("fmu", "emulator") \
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


# ---------------------------------------------------------------------------------- storage
def _cell_path(out, h) -> str:
    return os.path.join(out, "cells", h[:2], f"{h}.json")


def _load_stored(out, h):
    path = _cell_path(out, h)
    try:
        with open(path, encoding="utf-8") as fh:
            data = json.load(fh)
    except (OSError, ValueError):
        return None
    if not isinstance(data, dict) or data.get("hash") != h or not isinstance(data.get("row"), dict):
        return None
    return data["row"]


def _store(out, cell, row) -> None:
    from pdnn_circuit.core.atomic import atomic_write

    path = _cell_path(out, cell.hash)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with atomic_write(path) as fh:
        json.dump({"hash": cell.hash, "format": _FORMAT, "scenario": cell.scenario, "row": row}, fh,
                  allow_nan=True, sort_keys=True)


# ---------------------------------------------------------------------------------- the result
@dataclass
class SweepResult:
    """The cells of a sweep, one row each (sorted by cell number).

    Attributes
    ----------
    plan : SweepPlan
    rows : list of dict — keys :attr:`SweepPlan.columns`
    computed, stored : int — cells run by this call, and read back from ``out``
    workers : int — threads of the cluster that ran them (0: none needed)
    engine : str — ``"local"``, the scheduler's address, or ``"none"``
    wall_time : float — s, this call on this computer
    dashboard : str or None — the cluster's dashboard link
    """

    plan: SweepPlan
    rows: list
    computed: int = 0
    stored: int = 0
    workers: int = 0
    engine: str = "none"
    wall_time: float = 0.0
    dashboard: str | None = None

    def count(self, status) -> int:
        return sum(r["status"] == status for r in self.rows)

    def errors(self) -> list:
        """``(cell, reason)`` of every cell that could not be judged."""
        return [(r["cell"], r["reason"]) for r in self.rows if r["status"] == "error"]

    def column(self, name) -> list:
        return [r[name] for r in self.rows]

    def groups(self, keys) -> dict:
        """Rows grouped by the values of ``keys`` (axis names): value tuple → rows, in grid order."""
        out = {}
        for r in self.rows:
            out.setdefault(tuple(_hashable(r[k]) for k in keys), []).append(r)
        return out

    def yields(self, keys=None) -> list:
        """Per grid point of ``keys`` (default every axis): the boards (rows), passes, yield
        and its interval (None without a target), and the metric's median over ok rows."""
        p = self.plan
        keys = list(p.axes) if keys is None else list(keys)
        col = METRICS[p.metric]
        out = []
        for vals, rows in self.groups(keys).items():
            ok = [r[col] for r in rows if r["status"] == "ok"]
            d = {"values": dict(zip(keys, vals)), "cells": len(rows), "ok": len(ok),
                 "failed": sum(r["status"] == "failed" for r in rows),
                 "errors": sum(r["status"] == "error" for r in rows),
                 f"median_{col}": float(np.median(ok)) if ok else None}
            if p.target is not None:
                k = sum(bool(r["meets_target"]) for r in rows)
                lo, hi = yield_interval(k, len(rows), p.confidence, p.interval)
                d.update(passes=k, yield_=k / len(rows), low=lo, high=hi)
            out.append(d)
        return out

    def to_dict(self) -> dict:
        from pdnn_circuit.core.solution import jsonable

        ys = []
        for y in self.yields():
            y = dict(y)
            if "yield_" in y:
                y["yield"] = y.pop("yield_")
            ys.append(y)
        return jsonable({"sweep": self.plan.to_dict(), "cells": len(self.rows), "computed": self.computed,
                         "stored": self.stored, "ok_count": self.count("ok"), "failed_count": self.count("failed"),
                         "error_count": self.count("error"), "errors": [{"cell": c, "reason": w}
                                                                        for c, w in self.errors()],
                         "grid": ys, "engine": self.engine, "workers": self.workers,
                         "wall_time_s": self.wall_time, "rows": self.rows})

    # ------------------------------------------------------------------ tables
    def to_arrow(self):
        """The rows as a ``pyarrow.Table`` (columns :attr:`SweepPlan.columns`)."""
        import pyarrow as pa

        cols = {}
        for c in self.plan.columns:
            vals = [r[c] for r in self.rows]
            if c in ("cell", "draw", "steps", "failed_steps", "not_settled_steps", "saturated_steps",
                     "infeasible_steps"):
                cols[c] = pa.array(vals, type=pa.int64())
            elif c == "meets_target":
                cols[c] = pa.array(vals, type=pa.bool_())
            elif c in ("cell_hash", "status", "reason"):
                cols[c] = pa.array(vals, type=pa.string())
            elif c in FIGURE_COLUMNS:
                cols[c] = pa.array([float(v) for v in vals], type=pa.float64())
            else:  # an axis: its values' type (numbers: float64 if any is a float)
                cols[c] = _axis_array(vals)
        return pa.table(cols)

    def write_parquet(self, path) -> None:
        """The table as Parquet (atomic write)."""
        import pyarrow.parquet as pq

        from pdnn_circuit.core.atomic import atomic_write

        table = self.to_arrow()
        with atomic_write(path, "wb") as fh:
            pq.write_table(table, fh)

    def to_csv(self, path) -> None:
        """The table as CSV (floats as their shortest exact text; atomic write)."""
        from pdnn_circuit.core.atomic import atomic_write

        cols = self.plan.columns
        with atomic_write(path, newline="") as fh:
            w = csv.writer(fh)
            w.writerow(cols)
            for r in self.rows:
                w.writerow([_csv_value(r[c]) for c in cols])

    # ------------------------------------------------------------------ figures
    def plot_yield(self, path) -> bool:
        """Yield curve: fraction of boards meeting the target against the axis
        :attr:`SweepPlan.x`, one line per value of the other axes, with the binomial
        intervals (PNG). Without a target: the median metric instead. False (nothing
        written) when the plan has no numeric axis."""
        p = self.plan
        if p.x is None:
            return False
        plt, fig, ax = _figure((6.4, 4.2))
        from pdnn_circuit.core.atomic import atomic_savefig

        others = [k for k in p.axes if k != p.x]
        col = METRICS[p.metric]
        for i, (vals, rows) in enumerate(_split(self.rows, others).items()):
            label = ", ".join(f"{k.split('.')[-1] if k != 'circuit.preset' else 'preset'} = {_short(v)}"
                              for k, v in zip(others, vals)) or None
            xs, ys, lo, hi = [], [], [], []
            for x, rs in sorted(_split(rows, [p.x]).items()):
                xs.append(x[0])
                if p.target is not None:
                    k = sum(bool(r["meets_target"]) for r in rs)
                    a, b = yield_interval(k, len(rs), p.confidence, p.interval)
                    ys.append(k / len(rs))
                    lo.append(ys[-1] - a)
                    hi.append(b - ys[-1])
                else:
                    ok = [r[col] for r in rs if r["status"] == "ok"]
                    ys.append(float(np.median(ok)) if ok else np.nan)
            if p.target is not None:
                ax.errorbar(xs, ys, yerr=[lo, hi], fmt="o-", capsize=3, color=f"C{i % 10}", label=label)
            else:
                ax.plot(xs, ys, "o-", color=f"C{i % 10}", label=label)
        ax.set_xlabel(p.x)
        if p.target is not None:
            ax.set_ylim(-0.03, 1.03)
            ax.set_ylabel(f"yield: boards with {p.metric} error ≤ {p.target:g} m")
            ax.set_title(f"{p.name}: yield over {p.n} draws per point "
                         f"({100 * p.confidence:g} % {p.interval} intervals)", fontsize=9)
        else:
            ax.set_ylabel(f"median {p.metric} position error, m (ok cells)")
            ax.set_title(f"{p.name}: median tracking error over {p.n} draws per point", fontsize=9)
        if others:
            ax.legend(fontsize=8, loc="best")
        ax.grid(True, alpha=0.3)
        fig.tight_layout()
        atomic_savefig(fig, path, dpi=100)
        plt.close(fig)
        return True

    def plot_heatmap(self, path) -> bool:
        """Heatmap over the two axes :attr:`SweepPlan.heatmap` of the yield (or, without a
        target, the median metric), pooling the draws and the other axes (PNG). False
        (nothing written) when the plan has fewer than two axes with several values."""
        p = self.plan
        if not p.heatmap:
            return False
        a, b = p.heatmap
        col = METRICS[p.metric]
        ya = [_hashable(v) for v in p.axes[a]]
        xb = [_hashable(v) for v in p.axes[b]]
        Z = np.full((len(ya), len(xb)), np.nan)
        for (va, vb), rows in _split(self.rows, [a, b]).items():
            i, j = ya.index(va), xb.index(vb)
            if p.target is not None:
                Z[i, j] = sum(bool(r["meets_target"]) for r in rows) / len(rows)
            else:
                ok = [r[col] for r in rows if r["status"] == "ok"]
                Z[i, j] = float(np.median(ok)) if ok else np.nan
        plt, fig, ax = _figure((1.6 + 1.1 * len(xb), 1.4 + 0.7 * len(ya)))
        from pdnn_circuit.core.atomic import atomic_savefig

        im = ax.imshow(Z, aspect="auto", origin="lower", cmap="viridis",
                       vmin=0.0 if p.target is not None else None, vmax=1.0 if p.target is not None else None)
        for i in range(len(ya)):
            for j in range(len(xb)):
                txt = "n/a" if not np.isfinite(Z[i, j]) else (f"{100 * Z[i, j]:.0f} %" if p.target is not None
                                                             else f"{Z[i, j]:.3g}")
                ax.text(j, i, txt, ha="center", va="center", fontsize=8, color="w")
        ax.set_xticks(range(len(xb)), [_short(v) for v in xb], fontsize=8)
        ax.set_yticks(range(len(ya)), [_short(v) for v in ya], fontsize=8)
        ax.set_xlabel(b)
        ax.set_ylabel(a)
        what = f"yield ({p.metric} error ≤ {p.target:g} m)" if p.target is not None else f"median {p.metric} error, m"
        fig.colorbar(im, ax=ax, label=what)
        ax.set_title(f"{p.name}: {what}", fontsize=9)
        fig.tight_layout()
        atomic_savefig(fig, path, dpi=100)
        plt.close(fig)
        return True

    def to_text(self) -> str:
        p = self.plan
        lines = [f"sweep        {p.name}: {len(self.rows)} cells ({p.grid_size} grid points × {p.n} draws) of "
                 f"{os.path.basename(p.scenario_source)}; {self.count('ok')} ok, {self.count('failed')} failed, "
                 f"{self.count('error')} could not be judged",
                 f"engine       {self.engine}, {self.workers} worker threads: {self.computed} cells computed, "
                 f"{self.stored} read from storage, {self.wall_time:.4g} s"]
        col = METRICS[p.metric]
        for y in self.yields():
            where = ", ".join(f"{k} = {_short(v)}" for k, v in y["values"].items()) or "all cells"
            med = y[f"median_{col}"]
            txt = f"  {where}: median {p.metric} {'n/a' if med is None else f'{med:.4g} m'}"
            if "yield_" in y:
                txt += (f", yield {y['passes']}/{y['cells']} = {100 * y['yield_']:.0f} % "
                        f"[{100 * y['low']:.0f}, {100 * y['high']:.0f}] %")
            if y["failed"] or y["errors"]:
                txt += f" ({y['failed']} failed, {y['errors']} errors)"
            lines.append(txt)
            if len(lines) > 42:
                lines.append("  ... (every grid point in the JSON's grid and the table)")
                break
        for c, why in self.errors()[:5]:
            lines.append(f"cell {c:<7} {why}")
        return "\n".join(lines)


def _hashable(v):
    return json.dumps(v, sort_keys=True) if isinstance(v, (list, dict)) else v


def _short(v) -> str:
    return f"{v:g}" if isinstance(v, float) else str(v)


def _split(rows, keys) -> dict:
    out = {}
    for r in rows:
        out.setdefault(tuple(_hashable(r[k]) for k in keys), []).append(r)
    return out


def _figure(size):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=size)
    return plt, fig, ax


def _axis_array(vals):
    import pyarrow as pa

    if all(isinstance(v, bool) for v in vals):
        return pa.array(vals, type=pa.bool_())
    if all(isinstance(v, int) and not isinstance(v, bool) for v in vals):
        return pa.array(vals, type=pa.int64())
    if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in vals):
        return pa.array([float(v) for v in vals], type=pa.float64())
    if all(isinstance(v, str) for v in vals):
        return pa.array(vals, type=pa.string())
    return pa.array([json.dumps(v, sort_keys=True) for v in vals], type=pa.string())


def _csv_value(v):
    if isinstance(v, float):
        return repr(v) if math.isfinite(v) else ("nan" if v != v else ("inf" if v > 0 else "-inf"))
    if isinstance(v, (list, dict)):
        return json.dumps(v, sort_keys=True)
    return v


# ---------------------------------------------------------------------------------- the engine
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


def _row(plan, cell, fig) -> dict:
    row = {"cell": cell.index, "cell_hash": cell.hash, "draw": cell.draw}
    row.update({k: cell.values[k] for k in plan.keys})
    for c in FIGURE_COLUMNS:
        if c != "meets_target":
            row[c] = fig.get(c, math.nan)
    row["meets_target"] = meets(row, plan.metric, plan.target)
    return {c: row[c] for c in plan.columns}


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
              on_start=None) -> SweepResult:
    """Run every cell of a sweep not yet stored in ``out``, on ``dask.distributed``.

    Parameters
    ----------
    plan : SweepPlan
    workers : int, optional — processes of the in-process ``LocalCluster`` (one thread each;
        default ``os.cpu_count()``); not with ``scheduler`` or ``client``
    scheduler : str, optional — address of an existing scheduler (``tcp://HOST:PORT``)
    out : str, optional — the folder whose ``cells/`` holds one file per cell (keyed by
        :func:`cell_hash`): stored cells are read, not run; each cell computed is stored
        as it arrives (None: nothing stored, every cell runs)
    progress : bool — a progress bar of cells done on stderr
    retry_errors : bool — run again the cells stored with status ``error``
    chunk : int, optional — cells per task (default: up to 8, so that each worker gets
        several tasks); cells of one board share a task
    client : distributed.Client, optional — use this client (the caller owns it)
    on_start : callable, optional — ``on_start(client)`` once the cluster is up (e.g. to
        print the dashboard link)

    Returns
    -------
    SweepResult — the rows sorted by cell number
    """
    if not isinstance(plan, SweepPlan):
        raise TypeError(f"plan: expected a SweepPlan, got {type(plan).__name__}")
    if scheduler is not None and (workers is not None or client is not None):
        raise ValueError("scheduler: give either a scheduler address or workers (a local cluster), not both")
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, (int, np.integer))
                                or workers < 1):
        raise ValueError(f"workers: must be an integer ≥ 1, got {workers!r}")
    if chunk is not None and (isinstance(chunk, bool) or not isinstance(chunk, (int, np.integer)) or chunk < 1):
        raise ValueError(f"chunk: must be an integer ≥ 1, got {chunk!r}")
    t0 = time.perf_counter()
    rows, todo = {}, []
    for cell in plan.cells():
        fig = _load_stored(out, cell.hash) if out is not None else None
        if fig is not None and not (retry_errors and fig.get("status") == "error"):
            rows[cell.index] = _row(plan, cell, fig)
        else:
            todo.append(cell)
    stored = len(rows)
    res = SweepResult(plan=plan, rows=[], stored=stored)
    if todo:
        _compute(plan, todo, rows, res, workers=workers, scheduler=scheduler, out=out, progress=progress,
                 chunk=chunk, client=client, on_start=on_start)
    res.rows = [rows[i] for i in sorted(rows)]
    res.computed = len(res.rows) - stored
    res.wall_time = time.perf_counter() - t0
    return res


def _compute(plan, todo, rows, res, *, workers, scheduler, out, progress, chunk, client, on_start):
    from distributed import Client, LocalCluster, as_completed

    cluster = None
    own = client is None
    if own:
        if scheduler is not None:
            try:
                client = Client(scheduler, timeout="10s")
            except (OSError, TimeoutError) as exc:
                raise ValueError(f"scheduler: cannot connect to {scheduler} ({exc})") from None
            res.engine = scheduler
        else:
            import logging

            dash = ":0" if progress and _has_bokeh() else None
            cluster = LocalCluster(n_workers=int(workers or os.cpu_count() or 1), threads_per_worker=1,
                                   processes=True, dashboard_address=dash, silence_logs=logging.ERROR)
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
        ac = as_completed()

        def submit():
            for part in chunks:
                fut = client.submit(run_cells, [c.scenario for c in part], pure=False)
                pending[fut.key] = part
                ac.add(fut)
                if len(pending) >= window:
                    return

        submit()
        for fut in ac:
            part = pending.pop(fut.key)
            try:
                figs = fut.result()
            except (KeyboardInterrupt, MemoryError):
                raise
            except Exception as exc:  # the task itself failed (e.g. its worker was lost too often)
                from pdnn_circuit.studies.loop_montecarlo import error_outcome

                figs = [dict(error_outcome(exc, 0.0)) for _ in part]
            done = []
            for cell, fig in zip(part, figs):
                if out is not None:
                    _store(out, cell, fig)
                rows[cell.index] = _row(plan, cell, fig)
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

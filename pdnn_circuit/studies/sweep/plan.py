"""The sweep file: its validation, the plan it describes and the cells it enumerates.

A sweep file names a base scenario, overrides, the ``[axes]`` of a full factorial grid,
optional ``[random]`` draws (:mod:`~pdnn_circuit.studies.sweep.draws`) and an optional
``[yield]`` target (the file format: :mod:`pdnn_circuit.studies.sweep`).
:func:`load_sweep` reads and validates one into a :class:`SweepPlan`; ``plan.cell(i)`` is
cell ``i`` (a :class:`Cell`: its swept values, its whole scenario and the hash of its
specification, :func:`cell_hash`). Cells are numbered grid point by grid point (the last
axis fastest), draw fastest: ``cell = grid_index × n + draw``.
"""

from __future__ import annotations

import copy
import hashlib
import json
import os
from dataclasses import dataclass, field

import numpy as np

from pdnn_circuit.studies.loop_montecarlo import INTERVALS, METRICS, yield_interval
from pdnn_circuit.studies.sweep.draws import draw_value, number, parse_distribution

__all__ = ["SweepPlan", "Cell", "sweep_from_mapping", "load_sweep", "cell_hash", "scenario_of", "SWEEP_KEYS",
           "SCENARIO_KEYS", "ENGINE_COLUMNS", "FIGURE_COLUMNS", "MAX_CELLS", "FORMAT"]

SWEEP_KEYS = ("scenario", "axes", "random", "yield")
"""Top-level keys of a sweep file that are not scenario keys."""
SCENARIO_KEYS = ("name", "description", "duration", "trajectory", "initial_pose", "mpc", "solver", "circuit")
"""Scenario keys a sweep file may override (:mod:`pdnn_circuit.loop.scenario`)."""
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

FORMAT = 1
"""Version of a cell's specification (in :func:`cell_hash`) and of the stored cell files."""


def cell_hash(scenario: dict) -> str:
    """SHA-256 (hex) of a cell's specification: its scenario mapping and the package version."""
    from pdnn_circuit._version import __version__

    text = json.dumps({"scenario": scenario, "pdnn_circuit": __version__, "format": FORMAT},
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


def scenario_of(mapping: dict, source: str):
    """The :class:`~pdnn_circuit.loop.scenario.Scenario` of a scenario mapping (a copy is
    validated; ``ValueError`` names the key, ``source`` the file)."""
    from pdnn_circuit.loop.scenario import scenario_from_mapping

    return scenario_from_mapping(copy.deepcopy(mapping), source=source)


def _check_value(where: str, key: str, base: dict, value, source: str) -> None:
    m = copy.deepcopy(base)
    try:
        _set(m, key, value)
        scenario_of(m, source)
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
            values[key] = draw_value(self.seed, key, i, dist)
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
                scenario_of(c.scenario, "sweep cell")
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
        scenario_of(base, f"{source} (scenario {ref} with its overrides)")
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
        n = number("random.n", rnd["n"], integer=True, positive=True)
        seed = number("random.seed", rnd.get("seed", 0), integer=True)
        if seed < 0:
            raise ValueError(f"random.seed: must be ≥ 0, got {seed!r}")
        for key, spec in rnd.items():
            if key in ("n", "seed"):
                continue
            _dotted("random", key)
            where = f"random.\"{key}\""
            if key in axes:
                raise ValueError(f"{where}: also an axis (a key is either swept or drawn)")
            dists[key] = parse_distribution(where, spec)
            for i in range(min(n, 3)):
                _check_value(f"{where} (draw {i})", key, base, draw_value(seed, key, i, dists[key]), source)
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
        target = float(number("yield.target", target, positive=True))
    confidence = y.get("confidence", 0.95)
    number("yield.confidence", confidence)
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

"""The result of a sweep: its table (Parquet, CSV, JSON), the yields, and the figures.

:class:`SweepResult` holds one row per cell (:func:`table_row`), sorted by cell number;
every column but ``wall_time_s`` depends only on the cell's specification. The yield of
a grid point is the fraction of its cells (draws) that are ``ok`` and within the target,
with a binomial interval; :meth:`SweepResult.plot_yield` draws it against one axis,
:meth:`SweepResult.plot_heatmap` over two.
"""

from __future__ import annotations

import csv
import json
import math
import os
from dataclasses import dataclass

import numpy as np

from pdnn_circuit.studies.loop_montecarlo import METRICS, meets, yield_interval
from pdnn_circuit.studies.sweep.plan import FIGURE_COLUMNS, SweepPlan

__all__ = ["SweepResult", "table_row"]


def table_row(plan, cell, fig: dict) -> dict:
    """The table's row of ``cell`` of ``plan`` from its run's figures ``fig`` (a stored or
    computed :func:`~pdnn_circuit.studies.sweep.cell.run_cell` result): the columns
    :attr:`~pdnn_circuit.studies.sweep.plan.SweepPlan.columns`, ``meets_target`` judged
    against the plan's target."""
    row = {"cell": cell.index, "cell_hash": cell.hash, "draw": cell.draw}
    row.update({k: cell.values[k] for k in plan.keys})
    for c in FIGURE_COLUMNS:
        if c != "meets_target":
            row[c] = fig.get(c, math.nan)
    row["meets_target"] = meets(row, plan.metric, plan.target)
    return {c: row[c] for c in plan.columns}


@dataclass
class SweepResult:
    """The cells of a sweep, one row each (sorted by cell number).

    Attributes
    ----------
    plan : SweepPlan
    rows : list of dict — keys :attr:`~pdnn_circuit.studies.sweep.plan.SweepPlan.columns`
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
        """The rows as a ``pyarrow.Table`` (columns :attr:`~pdnn_circuit.studies.sweep.plan.SweepPlan.columns`)."""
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

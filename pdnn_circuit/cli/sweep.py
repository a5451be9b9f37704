"""CLI command ``sweep``: design-space and yield studies on Dask (:mod:`pdnn_circuit.studies.sweep`).

Exit codes: 0 every cell was judged (a cell with a failed sample is a result: it counts
against the yield); 2 invalid input (one line naming the key or flag, before any cell
runs); 3 some cell could not be judged (its run raised, or its tracking error is not
finite) — how many and why on stderr, in the table's ``reason`` column and in the JSON
``errors``. A yield below a target is the study's answer, not an error: exit 0.
"""

from __future__ import annotations

import argparse
import os
import sys

from pdnn_circuit.cli import common

__all__ = ["register"]

_EPILOG = """\
A sweep file names a base scenario, overrides, [axes] (dotted keys into the scenario and
its circuit, each a list: the full factorial), optional [random] draws (n per grid point,
seeded: Monte Carlo) and an optional [yield] target (docs/sweep.md):

  scenario = "paper_circle"
  duration = 3.0
  [axes]
  "circuit.preset" = ["typical", "analog-multiplier"]
  "circuit.multiplier.gain_tol" = [0.0, 0.01, 0.02]
  [random]
  n = 8
  "circuit.seed" = {draw = 0}
  [yield]
  target = 0.35

Each cell is one closed loop (the scenario's backend, FMU by default), run on an
in-process dask LocalCluster (--workers, one thread each; default the CPU count) or on
an existing cluster (--scheduler tcp://HOST:PORT, started with `dask scheduler` and
`dask worker`; every worker needs `pip install 'pdnn-circuit[sweep]'`, same version).
Results are stored per cell in --out/cells/ under the hash of the cell's whole
specification, so a rerun computes only the missing cells. Outputs in --out (default
results/sweep_<name>/): sweep.parquet and sweep.csv (one row per cell, sorted by cell;
every column but wall_time_s is the same on any number of workers), yield.png (yield
curve over [yield] x), heatmap.png (over two axes), summary.md (written last).

  pdnn-circuit sweep docs/sweeps/yield_presets.toml --workers 2 --out results/yield_presets
  pdnn-circuit sweep my_sweep.toml --scheduler tcp://10.0.0.5:8786 --out results/big --json

exit codes: 0 every cell judged, 2 invalid input, 3 some cell could not be judged
"""


def _summary_md(res, paths) -> str:
    p = res.plan
    lines = [f"# Sweep — {p.name}", "",
             f"Base scenario `{os.path.basename(p.scenario_source)}`; {p.grid_size} grid points "
             f"({', '.join(f'`{k}`' for k in p.axes) or 'no axes'}) × {p.n} draws"
             + (f" ({', '.join(f'`{k}`' for k in p.random)}, seed {p.seed})" if p.random else "")
             + f" = {len(res.rows)} cells.", "", "```", res.to_text(), "```", "",
             f"Table: [{os.path.basename(paths['parquet'])}]({os.path.basename(paths['parquet'])}), "
             f"[{os.path.basename(paths['csv'])}]({os.path.basename(paths['csv'])}).", ""]
    for key in ("yield", "heatmap"):
        if key in paths:
            lines += [f"![{key}]({os.path.basename(paths[key])})", ""]
    return "\n".join(lines)


def _cmd_sweep(args) -> int:
    from pdnn_circuit.cli.common import EXIT_OK, EXIT_TOLERANCE, UsageError, emit_json, log, want_progress
    from pdnn_circuit.core.atomic import atomic_write, discard, out_dir

    try:
        import distributed  # noqa: F401
        import pyarrow  # noqa: F401
    except ImportError as exc:
        raise UsageError(f"sweep: needs dask.distributed and pyarrow ({exc}); "
                         f"pip install 'pdnn-circuit[sweep]'") from None
    from pdnn_circuit.studies.sweep import load_sweep, run_sweep

    if not os.path.isfile(args.sweep):
        raise UsageError(f"SWEEP.toml: {args.sweep}: no such file")
    plan = load_sweep(args.sweep)  # a ValueError names the key; main() prints it (exit 2)
    plan.validate()  # the combinations too (the first 10 000 cells; later ones that are not valid are errors)
    out = (out_dir(args.out, "--out") if args.out is not None
           else os.path.join("results", f"sweep_{plan.name}"))
    os.makedirs(out, exist_ok=True)
    show = want_progress(args)
    terminal = _terminal()

    def on_start(client):
        if not terminal or getattr(args, "quiet", False):
            return
        link = None
        try:
            import importlib.util

            if importlib.util.find_spec("bokeh") is not None:
                link = client.dashboard_link
        except Exception:  # a dashboard is a convenience
            link = None
        sys.stderr.write(f"sweep: dashboard {link}\n" if link else
                         "sweep: no dashboard (pip install bokeh for the dask dashboard)\n")
        sys.stderr.flush()

    if show:
        sys.stderr.write(f"sweep: {plan.n_cells} cells of {plan.name} ({plan.grid_size} grid points × "
                         f"{plan.n} draws) ...\n")
    res = run_sweep(plan, workers=args.workers, scheduler=args.scheduler, out=out, progress=show,
                    retry_errors=args.retry_errors, chunk=args.chunk, on_start=on_start)
    paths = {"cells": os.path.join(out, "cells"), "parquet": os.path.join(out, "sweep.parquet"),
             "csv": os.path.join(out, "sweep.csv"), "summary": os.path.join(out, "summary.md")}
    discard(paths["summary"])  # a folder with a summary.md holds one complete table
    res.write_parquet(paths["parquet"])
    res.to_csv(paths["csv"])
    if not args.no_figures:
        for key, fn in (("yield", res.plot_yield), ("heatmap", res.plot_heatmap)):
            path = os.path.join(out, f"{key}.png")
            if fn(path):
                paths[key] = path
    with atomic_write(paths["summary"]) as fh:
        fh.write(_summary_md(res, paths))
    errors = res.errors()
    code = EXIT_TOLERANCE if errors else EXIT_OK
    if errors:
        why = "; ".join(f"cell {c}: {w}" for c, w in errors[:20])
        log.warning("%d of %d cells could not be judged: %s", len(errors), len(res.rows), why[:2000])
    if args.json:
        emit_json(dict(res.to_dict(), outputs=paths))
        return code
    print(res.to_text())
    print(f"outputs      {out}/ ({', '.join(os.path.basename(p) for p in paths.values())})")
    return code


def _terminal() -> bool:
    try:
        return sys.stderr.isatty()
    except (AttributeError, ValueError):
        return False


def register(sub, circuit_args=common.circuit_args) -> None:
    """Add the ``sweep`` subcommand to the subparsers ``sub``."""
    p = sub.add_parser("sweep", help="design-space and yield studies: closed loops over a grid and random "
                       "draws, on dask.distributed", epilog=_EPILOG,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("sweep", metavar="SWEEP.toml", help="the sweep file (docs/sweep.md)")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--workers", type=common.pos_int, default=None, metavar="N",
                   help="processes of the local cluster, one thread each (default: the CPU count)")
    g.add_argument("--scheduler", metavar="ADDRESS", default=None,
                   help="submit to an existing dask cluster, e.g. tcp://HOST:8786 (see `dask scheduler`)")
    p.add_argument("--out", metavar="DIR", default=None,
                   help="output folder and cell store (default results/sweep_<name>/; its parent must exist)")
    p.add_argument("--retry-errors", action="store_true",
                   help="run again the cells stored as errors (default: a stored cell is a result)")
    p.add_argument("--chunk", type=common.pos_int, default=None, metavar="CELLS",
                   help="cells per task (default: up to 8, several tasks per worker; cells of one board "
                        "share a task)")
    p.add_argument("--no-figures", action="store_true", help="skip yield.png and heatmap.png")
    p.add_argument("--json", action="store_true", help="print one JSON object (rows included)")
    common.output_args(p)
    p.set_defaults(func=_cmd_sweep)

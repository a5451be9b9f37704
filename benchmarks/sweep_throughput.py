"""Sweep throughput: cells per minute on 1 and 2 Dask workers, and the engine's per-cell overhead.

The same cells — closed loops of the paper's circle on the typical board through the FMU,
over a grid of multiplier and summer tolerances on one board (so each worker exports its
FMU once, in a warm-up that is not timed) — are run three ways, interleaved ``--repeats``
times so that a change of the machine's load hits all three alike:

* a plain loop in this process (``run_cell`` one after the other, no Dask);
* ``run_sweep`` on a LocalCluster of 1 worker process (one thread);
* ``run_sweep`` on a LocalCluster of 2 worker processes;
* two plain loops at once in two separate processes, half the cells each, no Dask: what
  two cores of this machine give two independent jobs, the ceiling any engine can reach.

It prints the medians: cells per minute, the speed-up of 2 workers over 1, and the
overhead of the engine per cell, ``wall(1 worker) / wall(plain loop) − 1``. On a machine
shared with other jobs a worker process's closed loops themselves may run slower or faster
than the plain loop's (the CPU share of a process); so it also prints the time per cell
spent *outside* the closed loops (``wall − Σ wall_time_s`` of the rows: the backend's
set-up, scheduling, serialisation, the cell file) in both, and the engine's own overhead
as their difference relative to a plain cell. The figures depend on the machine and its
load: say what else ran when you quote them.

    python benchmarks/sweep_throughput.py [--cells 24] [--duration 2] [--repeats 2] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import tempfile
import time


def _plan(cells: int, duration: float):
    from pdnn_circuit.studies.sweep import sweep_from_mapping

    half = max(1, cells // 2)
    return sweep_from_mapping({
        "scenario": "paper_circle_typical", "duration": duration,
        "solver": {"backend": "fmu"},
        "axes": {"circuit.multiplier.gain_tol": [round(0.001 * (i + 1), 6) for i in range(half)],
                 "circuit.summer.gain_tol": [0.001, 0.002] if cells > 1 else [0.001]},
    })


def _warm(scenario) -> None:
    from pdnn_circuit.studies.sweep import run_cell

    run_cell(scenario)  # this process's FMU, exported before the timed runs


def _plain_share(scenarios) -> float:
    """Run cells one after the other in this process; the sum of their closed loops' wall time."""
    from pdnn_circuit.studies.sweep import run_cell

    loops = 0.0
    for sc in scenarios:
        row = run_cell(sc)
        if row["status"] == "error":
            raise RuntimeError(row["reason"])
        loops += row["wall_time_s"]
    return loops


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cells", type=int, default=24, help="cells per run (even)")
    ap.add_argument("--duration", type=float, default=2.0, help="closed-loop duration of a cell, s")
    ap.add_argument("--repeats", type=int, default=2, help="interleaved repetitions of the three runs")
    ap.add_argument("--json", metavar="FILE", help="also write the figures as JSON")
    args = ap.parse_args(argv)

    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    from distributed import Client

    from pdnn_circuit.studies.sweep import run_cell, run_sweep
    from pdnn_circuit.studies.sweep.engine import local_cluster

    plan = _plan(args.cells, args.duration)
    cells = list(plan.cells())
    warm = cells[0].scenario
    print(f"{len(cells)} cells: {plan.base['name']}, {args.duration:g} s closed loops, FMU backend, one board; "
          f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs", flush=True)
    run_cell(warm)  # this process's FMU, exported once
    clusters = {}
    for n in (1, 2):
        cl = local_cluster(n)  # the cluster the sweep command starts
        c = Client(cl)
        c.run(run_cell, warm)  # every worker exports its FMU before the timed runs
        clusters[n] = (cl, c)
    pair = ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("spawn"), initializer=_warm,
                               initargs=(warm,))
    halves = [[c.scenario for c in cells[0::2]], [c.scenario for c in cells[1::2]]]
    list(pair.map(_plain_share, [halves[0][:1], halves[1][:1]]))  # both processes started and warm
    times = {"plain": [], 1: [], 2: [], "pair": []}
    inside = {"plain": [], 1: [], 2: [], "pair": []}  # Σ of the rows' wall_time_s (the closed loops themselves)
    try:
        for r in range(args.repeats):
            t0 = time.perf_counter()
            loops = 0.0
            for cell in cells:
                row = run_cell(cell.scenario)
                if row["status"] == "error":
                    raise RuntimeError(f"cell {cell.index}: {row['reason']}")
                loops += row["wall_time_s"]
            times["plain"].append(time.perf_counter() - t0)
            inside["plain"].append(loops)
            for n in (1, 2):
                with tempfile.TemporaryDirectory() as out:  # stored as the command stores them
                    t0 = time.perf_counter()
                    res = run_sweep(plan, client=clusters[n][1], out=out)
                    times[n].append(time.perf_counter() - t0)
                    assert res.computed == len(cells) and not res.errors()
                    inside[n].append(sum(r["wall_time_s"] for r in res.rows))
            t0 = time.perf_counter()
            inside["pair"].append(sum(pair.map(_plain_share, halves)))
            times["pair"].append(time.perf_counter() - t0)
            print(f"repeat {r + 1}: plain {times['plain'][-1]:.2f} s, 1 worker {times[1][-1]:.2f} s, "
                  f"2 workers {times[2][-1]:.2f} s, two plain processes {times['pair'][-1]:.2f} s "
                  f"(load {os.getloadavg()[0]:.1f})", flush=True)
    finally:
        pair.shutdown()
        # closed in reverse: each cluster restores, on closing, the log levels it found, and
        # the first one found Dask's own (INFO), which would print the second one's shutdown
        for cl, c in reversed(list(clusters.values())):
            c.close()
            cl.close()
    med = {k: statistics.median(v) for k, v in times.items()}
    loops = {k: statistics.median(v) for k, v in inside.items()}
    outside = {"plain": (med["plain"] - loops["plain"]) / len(cells), 1: (med[1] - loops[1]) / len(cells)}
    per_min = {k: 60.0 * len(cells) / v for k, v in med.items()}
    out = {"cells": len(cells), "duration_s": args.duration, "repeats": args.repeats,
           "median_wall_s": {str(k): v for k, v in med.items()},
           "cells_per_minute": {str(k): v for k, v in per_min.items()},
           "speedup_2_over_1": med[1] / med[2],
           "speedup_two_plain_processes": med["plain"] / med["pair"],
           "fraction_of_ceiling": (med[1] / med[2]) / (med["plain"] / med["pair"]),
           "engine_overhead_per_cell": med[1] / med["plain"] - 1.0,
           "plain_s_per_cell": med["plain"] / len(cells),
           "closed_loop_s_per_cell": {str(k): v / len(cells) for k, v in loops.items()},
           "outside_loop_s_per_cell": {str(k): v for k, v in outside.items()},
           "engine_own_overhead_per_cell": (outside[1] - outside["plain"]) / (med["plain"] / len(cells)),
           "times": {str(k): v for k, v in times.items()},
           "load_average_1min": os.getloadavg()[0], "cpus": os.cpu_count()}
    print(f"cells per minute: plain loop {per_min['plain']:.1f}, 1 worker {per_min[1]:.1f}, "
          f"2 workers {per_min[2]:.1f}")
    print(f"speed-up 2 workers / 1 worker: {out['speedup_2_over_1']:.2f} (target ≥ 1.8 on 2 free cores)")
    print(f"two plain processes at once, no Dask: speed-up {out['speedup_two_plain_processes']:.2f} over the plain "
          f"loop (this machine's ceiling for two jobs); the engine reaches "
          f"{100 * out['fraction_of_ceiling']:.0f} % of it")
    print(f"engine overhead per cell (1 worker vs plain loop): {100 * out['engine_overhead_per_cell']:+.1f} % "
          f"(target ≤ 5 %), plain loop {out['plain_s_per_cell']:.3f} s per cell")
    print(f"closed loops per cell: plain {loops['plain'] / len(cells):.3f} s, 1 worker {loops[1] / len(cells):.3f} s; "
          f"outside them per cell: plain {outside['plain']:.4f} s, 1 worker {outside[1]:.4f} s: the engine's own "
          f"overhead {100 * out['engine_own_overhead_per_cell']:+.1f} % of a plain cell")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(out, fh, indent=1)
    return 0


if __name__ == "__main__":  # the guard the worker processes (spawned) need
    sys.exit(main())

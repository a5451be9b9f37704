"""The emulator against ngspice (and rumoca) on the same transient, and ``solve`` against SLSQP.

For each board preset (``ideal``, ``typical``, ``analog-multiplier``) and problem (the paper's
circle and lane-change QPs, three random QPs of k = 11, 30 and 90), one cross-check
(:func:`pdnn_circuit.crosscheck.ngspice.crosscheck_ngspice`, and with ``--rumoca`` also
:func:`~pdnn_circuit.crosscheck.rumoca.crosscheck_rumoca`) simulates the same transient — from
discharged integrators to the same stop time — in the tool and in the emulator (``--engine``,
default the compiled core), and compares them in a tube. The table gives both wall times, their
ratio (target ≤ 0.1) and whether they agree. A last row times ``solve(qp, circuit="typical")``
on the paper QP against SciPy's SLSQP (medians of ``--repeats`` calls; target ≤ 1.0).

Each cross-check runs in a child process with a hard wall of ``3 × max_wall + 120`` s (rumoca's
compile is outside its own budget). A tool that does not finish gives no comparison, and its
row a bound instead of a ratio: the emulator's half alone
(:func:`~pdnn_circuit.crosscheck.ngspice.emulator_transient`: the same board and stop time,
recorded at the tool's output grid — rumoca's exactly, for ngspice a uniform grid
``BOUND_POINTS_PER_MAX_STEP`` times denser than ngspice's maximum step) is timed, and the
ratio is below ``emulator / t`` for the time ``t`` the tool ran at least (its budget, which it
spent, or from its start to the hard wall's kill). A bound for ngspice ("met*") assumes that
ngspice writes at most that many points per maximum step: each finished ngspice row records
its density (``points_per_max_step``) to check it.

    python benchmarks/engine_vs_spice.py [--presets ideal typical analog-multiplier]
        [--problems paper-circle paper-lane-change random11 random30 random90] [--rumoca]
        [--tools ngspice rumoca] [--engine compiled] [--max-wall 600] [--repeats 5] [--no-solve]
        [--json out.json]

The figures depend on the machine and its load: both sides of a measured ratio run in the
same process, one after the other, so a change of load between them shows as noise.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import signal
import statistics
import subprocess
import sys
import time

import numpy as np

PRESETS = ("ideal", "typical", "analog-multiplier")
PROBLEMS = ("paper-circle", "paper-lane-change", "random11", "random30", "random90")
RANDOM_SIZES = {"random11": (4, 7), "random30": (10, 20), "random90": (30, 60)}


def random_qp(n: int, m: int, seed: int):
    """A random strictly convex QP with ``m`` inequality rows and a box, feasible by construction
    (``x0`` inside the box and a third of the rows passing through it), weights of order one."""
    from pdnn_circuit import QP

    rng = np.random.default_rng(seed)
    Q, _ = np.linalg.qr(rng.standard_normal((n, n)))
    W = (Q * rng.uniform(0.2, 2.0, n)) @ Q.T
    E = rng.standard_normal((m, n))
    E /= np.linalg.norm(E, 2)
    x0 = rng.uniform(-0.5, 0.5, n)
    slack = np.where(rng.random(m) < 1 / 3, 0.0, rng.uniform(0.05, 0.5, m))
    return QP(W=0.5 * (W + W.T), c=rng.standard_normal(n), E=E, b=E @ x0 + slack, lb=-np.ones(n), ub=np.ones(n))


def problem(name: str):
    from pdnn_circuit.loop.examples import example_problem

    if name in RANDOM_SIZES:
        n, m = RANDOM_SIZES[name]
        return random_qp(n, m, seed=n + m)
    return example_problem(name)


def _crosscheck(tool: str, qp, preset: str, engine: str, max_wall: float) -> dict:
    """One cross-check (both simulators, the comparison), timed: the measured row."""
    from pdnn_circuit.crosscheck.common import Unfinished
    from pdnn_circuit.crosscheck.ngspice import crosscheck_ngspice
    from pdnn_circuit.crosscheck.rumoca import crosscheck_rumoca

    fn = crosscheck_ngspice if tool == "ngspice" else crosscheck_rumoca
    t0 = time.perf_counter()
    try:
        res = fn(qp, circuit=preset, engine=engine, max_wall=max_wall)
    except (Unfinished, RuntimeError, ValueError) as exc:
        return {"error": f"{type(exc).__name__}: {str(exc).splitlines()[0][:160]}",
                "tool_budget_spent": isinstance(exc, Unfinished) and exc.who == tool,
                "wall_s": time.perf_counter() - t0}
    row = {"k": res.k, "tool_s": res.tool_wall_time_s, "emulator_s": res.emulator_wall_time_s,
           "ratio": res.emulator_wall_time_s / res.tool_wall_time_s, "agrees": res.agrees,
           "t_end_s": res.t_end, "engine": res.extra.get("engine", engine)}
    if tool == "ngspice":  # how dense ngspice's output was, against the bound's grid
        row["tool_points"] = res.extra["ngspice_points"]
        row["points_per_max_step"] = res.extra["ngspice_points"] / (res.t_end / res.extra["max_step_s"])
    else:
        row["tool_points"] = res.extra["rumoca_points"]
    return row


def _emulator_side(tool: str, qp, preset: str, engine: str, max_wall: float) -> dict:
    """The emulator's half alone (``emulator_transient``), for a row whose tool did not finish."""
    from pdnn_circuit.crosscheck import ngspice, rumoca
    from pdnn_circuit.crosscheck.common import Unfinished

    fn = ngspice.emulator_transient if tool == "ngspice" else rumoca.emulator_transient
    try:
        et = fn(qp, circuit=preset, engine=engine, max_wall=max_wall)
    except (Unfinished, RuntimeError, ValueError) as exc:
        return {"emulator_error": f"{type(exc).__name__}: {str(exc).splitlines()[0][:160]}"}
    return {"k": et.k, "emulator_alone_s": et.wall_time_s, "emulator_points": et.points, "t_end_s": et.t_end}


def _announce_tool_runs() -> None:
    """In a row's child process: print ``{"tool_start": t}`` and ``{"tool_end": t}`` lines
    (``time.monotonic()``, one clock for every process of the machine) around each run of
    the tool, so that the parent knows, when it kills the child, whether the tool was running
    and for how long."""
    from pdnn_circuit.crosscheck import ngspice, rumoca

    for mod, name in ((ngspice, "run_ngspice"), (rumoca, "run_rumoca")):
        def announced(*args, _run=getattr(mod, name), **kwargs):
            print(json.dumps({"tool_start": time.monotonic()}), flush=True)
            try:
                return _run(*args, **kwargs)
            finally:
                print(json.dumps({"tool_end": time.monotonic()}), flush=True)

        setattr(mod, name, announced)


def row_outcome(tool: str, lines: list, returncode, killed_at, max_wall: float) -> dict:
    """What a row's child process says: the measured row, or why there is none.

    Parameters
    ----------
    tool : str — the row's tool
    lines : list of str — the child's stdout lines (``tool_start`` / ``tool_end`` events,
        then the row as one JSON object, unless it was killed)
    returncode : int or None — the child's exit code
    killed_at : float or None — ``time.monotonic()`` when the parent killed it
    max_wall : float — the tool's own budget, s

    Returns
    -------
    dict — the child's row; where the tool did not finish, ``tool_at_least_s``: how long the
    tool ran at least (its own budget, which it spent; or, killed while it ran, from its start
    to the kill). Nothing else earns a bound: a probe or emulator that did not finish, a
    failure, a kill before the tool started or after it ended.
    """
    events = [json.loads(x) for x in lines if x.startswith('{"tool_')]
    starts = [e["tool_start"] for e in events if "tool_start" in e]
    ends = [e["tool_end"] for e in events if "tool_end" in e]
    if killed_at is not None:
        if starts and len(ends) < len(starts):
            return {"error": f"{tool} still ran when its row's hard wall ended it", "killed": True,
                    "tool_at_least_s": killed_at - starts[0]}
        where = "after the tool ended" if starts else "before the tool started"
        return {"error": f"the row's hard wall ended it {where}", "killed": True}
    rows = [x for x in lines if x.startswith("{") and not x.startswith('{"tool_')]
    if returncode != 0 or not rows:
        return {"error": f"the row's process failed (exit {returncode})"}
    row = json.loads(rows[-1])
    if row.pop("tool_budget_spent", False):
        row["tool_at_least_s"] = max_wall
    return row


def one(tool: str, name: str, preset: str, engine: str, max_wall: float) -> dict:
    """One row: the cross-check in a child process (its own process group, so that a kill ends the
    tool too) with a hard wall of ``3 max_wall + 120`` s — the probe, the tool's run and the
    recorded run each have ``max_wall``; rumoca's compile is outside its own budget. When
    the tool did not finish (:func:`row_outcome`), the emulator's half alone is timed here
    (``emulator_alone_s``) and the row gives the bound ``ratio_below = emulator_alone_s /
    tool_at_least_s``."""
    hard = 3 * max_wall + 120
    cmd = [sys.executable, os.path.abspath(__file__), "--row", tool, preset, name, "--engine", engine,
           "--max-wall", repr(max_wall)]
    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, text=True, start_new_session=True)
    killed_at = None
    try:
        out, _ = proc.communicate(timeout=hard)
    except subprocess.TimeoutExpired:
        killed_at = time.monotonic()
        os.killpg(proc.pid, signal.SIGKILL)
        out, _ = proc.communicate()
    row = row_outcome(tool, (out or "").strip().splitlines(), proc.returncode, killed_at, max_wall)
    row["row_wall_s"] = time.perf_counter() - t0
    if row.get("tool_at_least_s", 0) > 0:
        row.update(_emulator_side(tool, problem(name), preset, engine, max_wall))
        if "emulator_alone_s" in row:
            row["ratio_below"] = row["emulator_alone_s"] / row["tool_at_least_s"]
    return row


def solve_row(repeats: int, engine: str) -> dict:
    from pdnn_circuit import solve
    from pdnn_circuit.core.baselines import solve_slsqp
    from pdnn_circuit.loop.examples import example_problem

    qp = example_problem("paper-circle")

    def med(f):
        ts = []
        for _ in range(repeats):
            t = time.perf_counter()
            out = f()
            ts.append(time.perf_counter() - t)
        return statistics.median(ts), out

    t_pdnn, sol = med(lambda: solve(qp, circuit="typical", engine=engine))
    t_slsqp, _ = med(lambda: solve_slsqp(qp))
    return {"solve_typical_s": t_pdnn, "slsqp_s": t_slsqp, "ratio": t_pdnn / t_slsqp, "status": sol.status}


def _print_row(r: dict) -> None:
    tool, preset, name = r["tool"], r["preset"], r["problem"]
    if "ratio" in r:
        print(f"{tool:8s} {preset:18s} {name:18s} {r['k']:4d} {r['tool_s']:9.2f} {r['emulator_s']:10.3f} "
              f"{r['ratio']:7.3f}  {'met' if r['ratio'] <= 0.1 else 'MISSED':12s} {r['agrees']}", flush=True)
    elif "ratio_below" in r:
        met = r["ratio_below"] <= 0.1
        verdict = ("met*" if tool == "ngspice" else "met") if met else "unknown"
        print(f"{tool:8s} {preset:18s} {name:18s} {r['k']:4d} {'> ' + format(r['tool_at_least_s'], '.0f'):>9s} "
              f"{r['emulator_alone_s']:10.3f} {'< ' + format(r['ratio_below'], '.3f'):>7s}  "
              f"{verdict:12s} not compared ({r['error']})", flush=True)
    else:
        print(f"{tool:8s} {preset:18s} {name:18s} {'':>4s} not compared: {r['error']}"
              + (f"; emulator: {r['emulator_error']}" if "emulator_error" in r else ""), flush=True)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--presets", nargs="+", default=list(PRESETS), choices=PRESETS)
    ap.add_argument("--problems", nargs="+", default=list(PROBLEMS), choices=PROBLEMS)
    ap.add_argument("--rumoca", action="store_true", help="also cross-check with rumoca")
    ap.add_argument("--tools", nargs="+", choices=("ngspice", "rumoca"),
                    help="the tools to run (default ngspice, and rumoca with --rumoca)")
    ap.add_argument("--engine", default="compiled", choices=("compiled", "numpy", "auto"))
    ap.add_argument("--max-wall", type=float, default=600.0, help="wall-time budget of each simulation, s")
    ap.add_argument("--repeats", type=int, default=5, help="calls per median of the solve row")
    ap.add_argument("--no-solve", action="store_true", help="leave out the solve row")
    ap.add_argument("--json", metavar="FILE", help="also write the rows as JSON")
    ap.add_argument("--row", nargs=3, metavar=("TOOL", "PRESET", "PROBLEM"), help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if not (args.max_wall > 0 and math.isfinite(args.max_wall)):
        ap.error(f"--max-wall: must be a finite number of seconds > 0, got {args.max_wall!r}")
    if args.repeats < 1:
        ap.error(f"--repeats: must be ≥ 1, got {args.repeats}")
    if args.row:  # one cross-check in this (child) process: its tool's runs announced, the row as one JSON line
        tool, preset, name = args.row
        if tool not in ("ngspice", "rumoca") or preset not in PRESETS or name not in PROBLEMS:
            ap.error(f"--row: unknown tool, preset or problem {args.row!r}")
        _announce_tool_runs()
        print(json.dumps(_crosscheck(tool, problem(name), preset, args.engine, args.max_wall)), flush=True)
        return 0
    tools = args.tools or (["ngspice"] + (["rumoca"] if args.rumoca else []))
    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs; engine {args.engine}", flush=True)
    print(f"{'tool':8s} {'preset':18s} {'problem':18s} {'k':>4s} {'tool s':>9s} {'emulator s':>10s} "
          f"{'ratio':>7s}  target ≤ 0.1  agrees", flush=True)
    rows = []
    for tool in tools:
        for preset in args.presets:
            for name in args.problems:
                r = {"tool": tool, "preset": preset, "problem": name, "max_wall": args.max_wall,
                     "load_average_1min": os.getloadavg()[0], **one(tool, name, preset, args.engine, args.max_wall)}
                rows.append(r)
                _print_row(r)
    if any("ratio_below" in r and r["tool"] == "ngspice" for r in rows):
        from pdnn_circuit.crosscheck.ngspice import BOUND_POINTS_PER_MAX_STEP

        dens = [r["points_per_max_step"] for r in rows if "points_per_max_step" in r]
        seen = f"the ngspice runs that finished here wrote {min(dens):.2f}–{max(dens):.2f}" if dens else \
            "no ngspice run finished here"
        print(f"* a bound with ngspice's output times assumed: at most {BOUND_POINTS_PER_MAX_STEP} points per "
              f"maximum step ({seen})", flush=True)
    s = None
    if not args.no_solve:
        s = solve_row(args.repeats, args.engine)
        print(f"solve --circuit typical, paper QP: {1e3 * s['solve_typical_s']:.1f} ms, SLSQP "
              f"{1e3 * s['slsqp_s']:.2f} ms: ratio {s['ratio']:.1f} (target ≤ 1.0; {s['status']})")
    if args.json:
        from pdnn_circuit.core.atomic import atomic_write

        with atomic_write(args.json) as fh:
            json.dump({"rows": rows, "solve": s, "load_average_1min": os.getloadavg()[0]}, fh, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())

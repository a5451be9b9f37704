"""CLI commands of the closed loop: ``cosim`` and ``reproduce``."""

from __future__ import annotations

import argparse
import math
import os
import sys

from pdnn_circuit.cli import common

__all__ = ["register", "run_scenario", "write_outputs"]

_EPILOG_COSIM = """\
Flags override the scenario file; with no arguments the built-in sim/paper_circle.toml
runs. Outputs go to --out (default results/<scenario>/): log.csv (one row per sample),
path.png, errors.png, inputs.png, convergence.png (circuit backends; none with
--no-figures), summary.md (names the QP solver that produced the run). Each file is
replaced atomically and summary.md is written last (an old one is removed first), so a
folder with a summary.md holds one complete run.

A CSV reference (--trajectory-csv, or kind = "csv" in the scenario) is never
extrapolated: the duration defaults to the data's span (its last t), a longer
--duration is an error unless --hold-last (scenario key trajectory.hold_last = true)
holds the last point (the reference stands still there). The data must start at t <= 0.

examples:
  pdnn-circuit cosim
  pdnn-circuit cosim sim/paper_lane_change.toml --solver emulator --json
  pdnn-circuit cosim --trajectory figure_eight --N 10 --Nu 3 --duration 45
  pdnn-circuit cosim --trajectory-csv path.csv --x0 0 --y0 0 --theta0 0 --solver osqp

exit codes: 0 every sample solved; 2 invalid input; 3 some sample's QP did not settle
"""

_EPILOG_REPRO = """\
Runs the paper's two experiments (circle, lane change) with the PDNN circuit and with
SQP (scipy SLSQP), and OSQP as the exact digital reference, plus the circle with the
typical non-ideal circuit, and the circle and lane change on the analog-multiplier
board at the λ that `pdnn-circuit design` chooses for each; then the circle at the
longer horizons N = 10 (N_u = 5) and N = 20 (N_u = 10) beside the paper's N = 3, with
the circuit and OSQP (--no-horizons skips them). Writes every figure (the paper's
Figs. 4-15 equivalents, and horizons.png: the three horizons' paths and position
errors) and summary.md with tracking errors, worst settling time, real-time margin,
cost per QP and, per horizon, how far the circuit's loop drove from OSQP's.

example:
  pdnn-circuit reproduce --out results/reproduce
"""


def _scenario_from_args(args):
    from dataclasses import replace

    from pdnn_circuit.core import limits
    from pdnn_circuit.cli.common import UsageError, check_mpc_size, log
    from pdnn_circuit.loop.mpc import MPCConfig
    from pdnn_circuit.loop.scenario import default_scenario_path, load_scenario
    from pdnn_circuit.circuit.spec import get_spec

    sc = load_scenario(args.scenario or default_scenario_path("paper_circle"))
    log.info("scenario %s from %s", sc.name, args.scenario or "the built-in paper_circle")
    ch = {}
    if args.trajectory and args.trajectory_csv:
        raise UsageError("give either --trajectory or --trajectory-csv, not both")
    if args.trajectory:
        ch.update(trajectory=args.trajectory,
                  trajectory_params=sc.trajectory_params if args.trajectory == sc.trajectory else {})
    if args.trajectory_csv:
        ch.update(trajectory="csv", trajectory_params={"file": args.trajectory_csv})
    if args.hold_last:
        if ch.get("trajectory", sc.trajectory) != "csv":
            raise UsageError("--hold-last: only for a CSV reference (--trajectory-csv FILE or kind = \"csv\")")
        ch["trajectory_params"] = dict(ch.get("trajectory_params", sc.trajectory_params), hold_last=True)
    pose = list(sc.pose0)
    traj = replace(sc, **ch).make_trajectory() if ch else None
    if ch.get("trajectory", sc.trajectory) != sc.trajectory or args.trajectory_csv:
        # another reference than the scenario's: its initial pose belongs to that
        # scenario, so start on the new reference (at t = 0) unless --x0/--y0/--theta0
        # say otherwise, and name the run after the trajectory (its own results folder)
        ref = traj.reference(0.0) if getattr(traj, "covers", lambda a, b: "")(0.0, 0.0) == "" else None
        if ref is not None:
            pose = [ref.x, ref.y, ref.theta]
        ch["name"] = f"cosim_{ch['trajectory']}"
        ch["description"] = f"{ch['trajectory']} reference, started on the reference at t = 0"
    for i, name in enumerate(("x0", "y0", "theta0")):
        v = getattr(args, name)
        if v is not None:
            pose[i] = v
    ch["pose0"] = tuple(pose)
    if args.duration is not None:
        ch["duration"] = args.duration
    elif args.trajectory_csv:  # the CSV's own span, not the replaced scenario's duration
        if not traj.span > 0:
            raise UsageError(f"--trajectory-csv: the data of {traj.source} end at t = {traj.span:g} s; "
                             f"give --duration")
        ch["duration"] = traj.span
    mpc = {}
    for name in ("N", "Nu", "q", "r", "prediction"):
        v = getattr(args, name, None)
        if v is not None:
            mpc[name] = v
    if mpc.keys() - {"prediction"}:
        N, Nu = mpc.get("N", sc.mpc.N), mpc.get("Nu", sc.mpc.Nu)
        if Nu > N:
            flag = "--Nu" if "Nu" in mpc else "--N"
            raise UsageError(f"{flag}: control horizon Nu = {Nu} exceeds the prediction horizon N = {N}")
        check_mpc_size(N, Nu, f"--N {N} --Nu {Nu}")
    if mpc:
        ch["mpc"] = replace(sc.mpc, **mpc)
    if args.solver:
        ch["solver"] = args.solver
    if args.circuit:
        ch["circuit"] = get_spec(args.circuit)
    if args.seed is not None:
        ch["seed"] = args.seed
    if args.tol is not None:
        ch["tol"] = args.tol
    if args.programming is not None:
        ch["programming"] = args.programming
    if getattr(args, "engine", None) is not None:
        ch["engine"] = args.engine
    sc = replace(sc, **ch) if ch else sc
    dflag = (f"--duration {sc.duration:g} s" if args.duration is not None else
             f"the duration {sc.duration:g} s (the data's span)" if args.trajectory_csv else
             f"the scenario's duration {sc.duration:g} s")
    limits.check("MAX_COSIM_SAMPLES", sc.duration / sc.mpc.tau,
                 f"{dflag} at τ = {sc.mpc.tau:g} s: {sc.duration / sc.mpc.tau:.3g} samples, which")
    traj = traj or sc.make_trajectory()
    covers = getattr(traj, "covers", None)
    if covers is not None:
        if covers(0.0, 0.0):
            raise UsageError(f"{covers(0.0, 0.0)}: the run starts at t = 0, so the data must start at t ≤ 0 "
                             f"(no extrapolation)")
        steps = max(1, int(round(sc.duration / sc.mpc.tau)))
        why = covers(0.0, (steps - 1) * sc.mpc.tau)
        if why:
            raise UsageError(f"{dflag}: {why}; shorten --duration, or hold the last point "
                             f"with --hold-last (scenario key trajectory.hold_last = true)")
    _check_first_qp(sc, traj, args)
    return sc, MPCConfig


def _check_first_qp(sc, traj, args):
    """Build the first sample's MPC QP before any backend starts, so that weights or a pose
    whose QP is not finite are refused naming the flags that set them."""
    import numpy as np

    from pdnn_circuit.cli.common import UsageError
    from pdnn_circuit.loop.mpc import build_qp
    from pdnn_circuit.loop.plant import tracking_error

    with np.errstate(all="ignore"):
        try:
            ref = traj.reference(0.0)
            build_qp(tracking_error(np.asarray(sc.pose0, dtype=float), ref), np.zeros(2), ref.v, ref.omega, sc.mpc)
        except ValueError as exc:
            given = [flag for flag, name in (("--q", "q"), ("--r", "r"), ("--x0", "x0"), ("--y0", "y0"),
                                             ("--theta0", "theta0")) if getattr(args, name) is not None]
            hint = f" (check {', '.join(given)})" if given else ""
            raise UsageError(f"the MPC QP of the first sample is not valid: {exc}{hint}") from None


def run_scenario(sc, *, solver=None, progress=False):
    """Run a :class:`~pdnn_circuit.loop.scenario.Scenario` with its (or another) backend."""
    from pdnn_circuit.loop.cosim import run_closed_loop

    return run_closed_loop(sc.make_trajectory(), duration=sc.duration, config=sc.mpc, pose0=sc.pose0,
                           solver=solver or sc.solver, circuit=sc.circuit, seed=sc.seed, tol=sc.tol,
                           progress=progress, programming=sc.programming, engine=sc.engine)


SOLVER_TEXT = {
    "fmu": "the PDNN circuit, compiled as an FMU (generated C, run through fmpy)",
    "emulator": "the PDNN circuit, in the Python netlist emulator",
    "slsqp": "SQP (scipy SLSQP), a digital solver: no circuit",
    "osqp": "OSQP, a digital solver (the exact reference): no circuit",
}
"""What produced a run, per backend name (named in summary.md and the printed summary)."""

CIRCUIT_BACKENDS = ("fmu", "emulator")

PREDICTION_TEXT = {
    "condensed": "the exact prediction of the linear error model (G of stacked A^i B products)",
    "paper": "the paper's printed G (plain g = τB blocks; its lateral-error rows are zero, "
             "so the MPC does not correct a lateral offset)",
}
"""What each ``--prediction`` means (``pdnn_circuit.loop.mpc``)."""


def write_outputs(result, sc, out_dir, *, figures=True) -> dict:
    """log.csv, figures and summary.md of one run; returns the paths.

    Each file is written atomically, and ``summary.md`` last: the folder's old
    ``summary.md`` is removed before the first new file is written, so a folder with a
    ``summary.md`` holds one complete run (an interrupted run leaves no summary).
    """
    from pdnn_circuit.core.atomic import atomic_write, discard
    from pdnn_circuit.loop.figures import closed_loop_figures

    os.makedirs(out_dir, exist_ok=True)
    discard(os.path.join(out_dir, "summary.md"))
    paths = {"log": os.path.join(out_dir, "log.csv")}
    result.to_csv(paths["log"])
    if figures:
        paths.update(closed_loop_figures(result, out_dir))
    s = result.summary()
    circuit = (f"circuit `{sc.circuit.name}` (seed {sc.seed}, settling tolerance {sc.tol:g}, "
               f"programming {sc.programming})"
               if result.solver in CIRCUIT_BACKENDS else "no circuit")
    lines = [f"# {sc.name} — {result.solver}", "", sc.description or "", "",
             f"QP solver: `{result.solver}`, {SOLVER_TEXT.get(result.solver, result.solver)}.", "",
             f"trajectory `{sc.trajectory}`, initial pose {tuple(round(v, 4) for v in sc.pose0)}, "
             f"N = {sc.mpc.N}, N_u = {sc.mpc.Nu}, q = {sc.mpc.q:g}, r = {sc.mpc.r:g}, τ = {sc.mpc.tau:g} s, "
             f"{sc.mpc.prediction} prediction, "
             f"{circuit}, duration {sc.duration:g} s", "",
             "| quantity | value |", "|---|---|"]
    for k, v in s.items():
        lines.append(f"| {k} | {v:.6g} |" if isinstance(v, float) else f"| {k} | {v} |")
    figs = [f"![{name}]({os.path.basename(p)})" for name, p in paths.items() if p.endswith(".png")]
    if figs:
        lines += [""] + figs
    paths["summary"] = os.path.join(out_dir, "summary.md")
    with atomic_write(paths["summary"]) as fh:
        fh.write("\n".join(lines) + "\n")
    return paths


def _out_folder(given, default) -> str:
    """The ``--out`` folder: a given one must have an existing parent (only its last level
    is created); the default one is created with its parents."""
    from pdnn_circuit.core.atomic import out_dir

    if given is not None:
        return out_dir(given, "--out")
    os.makedirs(default, exist_ok=True)
    return default


def _cmd_cosim(args) -> int:
    from pdnn_circuit.cli.common import EXIT_OK, EXIT_TOLERANCE, emit_json

    from pdnn_circuit.cli.common import log, want_progress

    sc, _ = _scenario_from_args(args)
    out = _out_folder(args.out, os.path.join("results", sc.name))
    log.info("cosim: %s reference, %g s, solver %s, circuit %s (seed %d)", sc.trajectory, sc.duration,
             sc.solver, sc.circuit.name, sc.seed)
    res = run_scenario(sc, progress=want_progress(args))
    paths = write_outputs(res, sc, out, figures=not args.no_figures)
    log.info("cosim: wrote %s", ", ".join(paths.values()))
    s = res.summary()
    code = EXIT_OK if res.failed_steps == 0 else EXIT_TOLERANCE
    from pdnn_circuit.cli.design import first_sample_warnings

    warnings = first_sample_warnings(res, sc.circuit)
    if args.json:
        emit_json(dict(s, scenario=sc.to_dict(), outputs=paths, warnings=warnings))
        return code
    print(f"scenario     {sc.name} ({sc.trajectory}, {res.steps} samples of {res.tau:g} s)")
    print(f"solver       {res.solver}: {SOLVER_TEXT.get(res.solver, res.solver)}")
    if sc.mpc.prediction != "condensed":
        print(f"prediction   {sc.mpc.prediction}: {PREDICTION_TEXT[sc.mpc.prediction]}")
    print(f"tracking     rms {s['rms_position_error_m']:.4g} m, max {s['max_position_error_m']:.4g} m, "
          f"final {s['final_position_error_m']:.4g} m, max |θ_e| {s['max_abs_heading_error_rad']:.4g} rad")
    print(f"QPs          infeasible (softened) {s['infeasible_steps']}, failed {s['failed_steps']} "
          f"(of which saturated {s['saturated_steps']}), max violation {s['max_constraint_violation']:.3g}")
    if math.isfinite(s["max_settle_time_s"]):
        margin = (f"{s['realtime_margin']:.4g}×" if math.isfinite(s["realtime_margin"])
                  else f"not established ({s['failed_steps']} samples did not settle cleanly)")
        print(f"circuit      max settle {s['max_settle_time_s']:.4g} s (settled samples), real-time margin "
              f"{margin}, min convergence rate {s['min_convergence_rate_per_s']:.4g} 1/s")
    print(f"wall time    {s['wall_time_s']:.3g} s ({s['wall_per_step_s'] * 1e3:.3g} ms per sample)")
    print(f"outputs      {out}/ ({', '.join(os.path.basename(p) for p in paths.values())})")
    return code


def _cmd_reproduce(args) -> int:
    from dataclasses import replace

    import numpy as np

    from pdnn_circuit.core.atomic import atomic_write, discard
    from pdnn_circuit.cli.common import EXIT_OK, EXIT_TOLERANCE, emit_json, log, want_progress
    from pdnn_circuit.loop.scenario import default_scenario_path, load_scenario

    show = want_progress(args)
    out = _out_folder(args.out, os.path.join("results", "reproduce"))
    rows, all_paths, code = [], {}, EXIT_OK
    results = {}  # (scenario, backend) -> (Scenario, CosimResult), for the horizons' table
    from pdnn_circuit.core.baselines import available

    cb = args.circuit_backend
    digital = ["slsqp"] + (["osqp"] if available("osqp") else [])
    skipped = [] if available("osqp") else ["osqp (not installed: pip install 'pdnn-circuit[test]')"]
    runs = [("paper_circle", "circle", [cb] + digital),
            ("paper_lane_change", "lane change", [cb] + digital)]
    if not args.no_horizons:  # the circle at longer horizons, beside the paper's N = 3
        runs += [(scen, HORIZON_LABEL.format(N=N, Nu=Nu), [cb] + digital[1:]) for scen, N, Nu in HORIZONS[1:]]
    if not args.no_typical:
        runs.append(("paper_circle_typical", "circle, typical circuit", [cb]))
    if not (args.no_typical or args.no_analog_multiplier):  # at the λ that `design` chooses
        runs += [("paper_circle", DESIGNED_LABEL.format("circle"), [cb]),
                 ("paper_lane_change", DESIGNED_LABEL.format("lane change"), [cb])]
    total = sum(len(b) for _, _, b in runs)
    done = 0
    for scen, label, backends in runs:
        sc = load_scenario(default_scenario_path(scen)).with_(programming=args.programming)
        if args.prediction is not None:
            sc = sc.with_(mpc=replace(sc.mpc, prediction=args.prediction))
        if label.endswith(DESIGNED_LABEL.format("")):
            sc, row = _designed(sc, label, show)
            if sc is None:
                rows.append(row)
                code = EXIT_TOLERANCE
                done += len(backends)
                continue
            label = row
            scen = sc.name
        for backend in backends:
            if show:
                sys.stderr.write(f"[{done + 1}/{total}] {label} with {backend}\n")
            log.info("reproduce: %s with %s", label, backend)
            res = run_scenario(sc, solver=backend, progress=show)
            results[(scen, backend)] = (sc, res)
            done += 1
            d = os.path.join(out, f"{scen}_{backend}")
            discard(os.path.join(out, "summary.md"))  # it would describe the runs now being replaced
            all_paths[f"{scen}/{backend}"] = write_outputs(res, sc, d)
            s = res.summary()
            if res.failed_steps:
                code = EXIT_TOLERANCE
            st = res.log["settle_time_s"]
            rows.append({
                "experiment": label, "solver": backend, "prediction": sc.mpc.prediction,
                "programming": sc.programming if backend in CIRCUIT_BACKENDS else None,
                "rms_position_error_m": s["rms_position_error_m"],
                "max_position_error_m": s["max_position_error_m"],
                "final_position_error_m": s["final_position_error_m"],
                "max_abs_heading_error_rad": s["max_abs_heading_error_rad"],
                "median_settle_time_s": float(np.nanmedian(st)) if np.any(np.isfinite(st)) else float("nan"),
                "max_settle_time_s": s["max_settle_time_s"],
                "realtime_margin": s["realtime_margin"],
                "wall_per_qp_s": s["wall_per_step_s"],
                "failed_steps": s["failed_steps"],
                "lambda_s": sc.circuit.lam if backend in CIRCUIT_BACKENDS else None,
            })
    md = ["# Reproduction of Li et al. (2016), Figs. 4-15", "",
          "Cost per QP: the circuit's settling time is physical circuit time (λ = 1 µs); "
          "wall time is what one closed-loop sample costs on this computer (QP build + solve + plant). "
          "The paper reports 0.038 s per QP for the PDNN and 0.3 s for SQP on a 2010 PC, "
          "against a 0.1 s sampling interval. The analog-multiplier rows run at the λ that "
          "`pdnn-circuit design` chooses for that scenario (margin 1), named in the row.", "",
          "| experiment | solver | rms pos. err (m) | max pos. err (m) | final pos. err (m) | max abs θ_e (rad) "
          "| median settle (s) | max settle (s) | real-time margin | wall per sample (s) |",
          "|---|---|---|---|---|---|---|---|---|---|"]

    def f(v):
        return "—" if not (isinstance(v, float) and math.isfinite(v)) else f"{v:.4g}"

    for r in rows:
        md.append(f"| {r['experiment']} | {r['solver']} | {f(r['rms_position_error_m'])} | "
                  f"{f(r['max_position_error_m'])} | {f(r['final_position_error_m'])} | "
                  f"{f(r['max_abs_heading_error_rad'])} | {f(r['median_settle_time_s'])} | "
                  f"{f(r['max_settle_time_s'])} | {f(r['realtime_margin'])} | {f(r['wall_per_qp_s'])} |")
    md.append("")
    horizons = [] if args.no_horizons else _horizon_rows(results, cb)
    if len(horizons) > 1:
        md += horizon_table(horizons, cb)
        from pdnn_circuit.loop.figures import horizon_figure

        runs_by_label = {f"N = {h['N']}": results[(h["scenario"], cb)][1] for h in horizons}
        all_paths["horizons"] = {"horizons": horizon_figure(runs_by_label, os.path.join(out, "horizons.png"))}
    if skipped:
        md += [f"Not run: {', '.join(skipped)}.", ""]
    for key, paths in all_paths.items():
        md.append(f"## {key}")
        md += [f"![{n}]({os.path.relpath(p, out)})" for n, p in paths.items() if p.endswith(".png")]
        md.append("")
    with atomic_write(os.path.join(out, "summary.md")) as fh:  # last: the folder is complete
        fh.write("\n".join(md) + "\n")
    if args.json:
        emit_json({"rows": rows, "horizons": horizons, "summary": os.path.join(out, "summary.md")})
    else:
        print("\n".join(md[:6 + len(rows)]))
        if len(horizons) > 1:
            print("\n" + "\n".join(horizon_table(horizons, cb)[:-1]))
        print(f"\nfigures and summary in {out}/")
    return code


HORIZONS = (("paper_circle", 3, 2), ("circle_N10", 10, 5), ("circle_N20", 20, 10))
"""The circle at the paper's horizon and two longer ones: (built-in scenario, N, N_u)."""

HORIZON_LABEL = "circle, N = {N}, N_u = {Nu}"
"""Label of the reproduction's runs of the circle at a longer horizon."""


def _horizon_rows(results, cb) -> list:
    """One row per horizon of :data:`HORIZONS` whose circuit run is in ``results``: the
    circuit's tracking, failed samples, worst settle and real-time margin, and
    ``max_k ‖p_circuit(k) − p_OSQP(k)‖₂`` where OSQP ran it too (else None)."""
    from pdnn_circuit.loop.cosim import position_difference

    rows = []
    for scen, _, _ in HORIZONS:
        if (scen, cb) not in results:
            continue
        sc, res = results[(scen, cb)]
        s = res.summary()
        ref = results.get((scen, "osqp"))
        rows.append({
            "scenario": scen, "N": sc.mpc.N, "Nu": sc.mpc.Nu, "k": 6 * sc.mpc.N + 6 * sc.mpc.Nu,
            "solver": cb, "rms_position_error_m": s["rms_position_error_m"],
            "max_position_error_m": s["max_position_error_m"],
            "final_position_error_m": s["final_position_error_m"],
            "failed_steps": s["failed_steps"], "max_settle_time_s": s["max_settle_time_s"],
            "realtime_margin": s["realtime_margin"], "wall_per_qp_s": s["wall_per_step_s"],
            "max_position_difference_to_osqp_m": (position_difference(res, ref[1]) if ref is not None
                                                  else None),
        })
    return rows


def horizon_table(horizons, cb) -> list:
    """The markdown lines of the horizons' table (a trailing empty line)."""
    def f(v):
        return "—" if not (isinstance(v, float) and math.isfinite(v)) else f"{v:.4g}"

    md = [f"Horizons (circle, ideal circuit through `{cb}`; the last column is "
          "max over samples of |p_circuit − p_OSQP|, the robot's positions driven by the circuit "
          "and by OSQP):", "",
          "| N | N_u | k | rms pos. err (m) | max pos. err (m) | final pos. err (m) | failed samples "
          "| max settle (s) | real-time margin | max \\|p − p_OSQP\\| (m) | wall per sample (s) |",
          "|---|---|---|---|---|---|---|---|---|---|---|"]
    for h in horizons:
        diff = h["max_position_difference_to_osqp_m"]
        md.append(f"| {h['N']} | {h['Nu']} | {h['k']} | {f(h['rms_position_error_m'])} | "
                  f"{f(h['max_position_error_m'])} | {f(h['final_position_error_m'])} | {h['failed_steps']} | "
                  f"{f(h['max_settle_time_s'])} | {f(h['realtime_margin'])} | "
                  f"{'—' if diff is None else f(diff)} | {f(h['wall_per_qp_s'])} |")
    return md + [""]


DESIGNED_LABEL = "{}, analog-multiplier"
"""Label of the reproduction's runs on the analog-multiplier board at its designed λ."""


def _designed(sc, label, show):
    """``(scenario at its designed λ, its label)``, or ``(None, a failed row)``."""
    from pdnn_circuit.cli.common import log
    from pdnn_circuit.studies.design import designed_scenario

    if show:
        sys.stderr.write(f"designing λ for {label}\n")
    out, res = designed_scenario(sc, "analog-multiplier", progress=show)
    if out is None:
        log.warning("reproduce: %s: no λ designed: %s", label, res.reason)
        nan = float("nan")
        return None, {"experiment": f"{label}: no λ designed ({res.reason})", "solver": "—",
                      **{k: nan for k in ("rms_position_error_m", "max_position_error_m", "final_position_error_m",
                                          "max_abs_heading_error_rad", "median_settle_time_s", "max_settle_time_s",
                                          "realtime_margin", "wall_per_qp_s")},
                      "failed_steps": None, "lambda_s": None}
    fails = f" ({len(res.unsolved)} sample(s) fail at any λ)" if res.unsolved else ""
    return out, f"{label} at designed λ = {res.lambda_s:.3g} s{fails}"


def register(sub, circuit_args=common.circuit_args) -> None:
    """Add ``cosim`` and ``reproduce`` to the subparsers ``sub``."""
    from pdnn_circuit.circuit.board import PROGRAMMINGS
    from pdnn_circuit.loop.backends import BACKENDS
    from pdnn_circuit.cli.common import finite_float, nonneg_int, output_args, pos_float, pos_int, prediction_arg
    from pdnn_circuit.loop.trajectory import TRAJECTORIES

    p = sub.add_parser("cosim", help="closed-loop co-simulation of robot, MPC and circuit",
                       epilog=_EPILOG_COSIM, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("scenario", nargs="?", metavar="SCENARIO.toml", help="scenario file (default sim/paper_circle.toml)")
    p.add_argument("--trajectory", choices=sorted(TRAJECTORIES), help="reference trajectory")
    p.add_argument("--trajectory-csv", metavar="FILE", help="reference from a CSV with header t,x,y")
    p.add_argument("--hold-last", action="store_true",
                   help="with a CSV reference: hold its last point after the data (else running past it is an error)")
    p.add_argument("--x0", type=finite_float, help="initial x, m")
    p.add_argument("--y0", type=finite_float, help="initial y, m")
    p.add_argument("--theta0", type=finite_float, help="initial heading, rad")
    p.add_argument("--duration", type=pos_float, metavar="S",
                   help="simulated time, s (default: the scenario's; with --trajectory-csv the CSV's span)")
    p.add_argument("--solver", choices=BACKENDS, help="QP solver backend")
    p.add_argument("--N", type=pos_int, help="prediction horizon")
    p.add_argument("--Nu", type=pos_int, help="control horizon")
    p.add_argument("--q", type=pos_float, help="state weight (Q = q I)")
    p.add_argument("--r", type=pos_float, help="increment weight (R = r I)")
    prediction_arg(p, "the scenario's mpc.prediction, condensed unless it sets one")
    p.add_argument("--circuit", metavar="ideal|typical|analog-multiplier|FILE.toml", help="circuit specification")
    p.add_argument("--seed", type=nonneg_int, help="board seed")
    p.add_argument("--tol", type=pos_float, help="circuit settling tolerance (every backend checks it)")
    p.add_argument("--programming", choices=PROGRAMMINGS, default=None,
                   help="scaled: program the equilibrated QP, every weight within multiplier.range, and unscale "
                        "the output; raw: the QP as posed (default: the scenario's solver.programming, scaled)")
    from pdnn_circuit.native.engine import ENGINE_ALIASES, ENGINES

    p.add_argument("--engine", choices=ENGINES + tuple(ENGINE_ALIASES), default=None, metavar="{auto,compiled,numpy}",
                   help="what runs the board of --solver emulator: auto the compiled circuit core when a C compiler "
                        "is found, else the numpy model; compiled; numpy (default: the scenario's solver.engine, auto)")
    p.add_argument("--out", metavar="DIR", help="output folder (default results/<scenario>/; created if missing, "
                   "its parent must exist)")
    p.add_argument("--no-figures", action="store_true", help="skip the PNG figures")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    output_args(p)
    p.set_defaults(func=_cmd_cosim)

    p = sub.add_parser("reproduce", help="reproduce the paper's experiments (Figs. 4-15)",
                       epilog=_EPILOG_REPRO, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", metavar="DIR", help="output folder (default results/reproduce/; created if missing, "
                   "its parent must exist)")
    p.add_argument("--circuit-backend", choices=("fmu", "emulator"), default="fmu",
                   help="how to run the circuit (default fmu)")
    p.add_argument("--no-typical", action="store_true",
                   help="skip the runs on non-ideal boards: the circle with the typical circuit and the "
                        "analog-multiplier runs (the slowest)")
    p.add_argument("--no-horizons", action="store_true",
                   help="skip the circle at the longer horizons N = 10 and N = 20 (with the circuit and OSQP)")
    p.add_argument("--no-analog-multiplier", action="store_true",
                   help="skip the circle and lane change on the analog-multiplier board at its designed λ "
                        "(each needs a `design` run first)")
    prediction_arg(p, "condensed")
    common.programming_args(p)
    p.add_argument("--json", action="store_true", help="print one JSON object")
    output_args(p)
    p.set_defaults(func=_cmd_reproduce)

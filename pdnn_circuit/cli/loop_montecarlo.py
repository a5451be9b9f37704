"""``pdnn-circuit montecarlo --scenario``: the closed-loop mode of ``montecarlo``.

:func:`add_args` adds the mode's flags to the ``montecarlo`` parser of
:mod:`pdnn_circuit.cli.circuit`; :func:`run` runs it when ``--scenario`` is given
(:func:`pdnn_circuit.studies.loop_montecarlo.loop_monte_carlo`).

Exit codes: 0 every board was judged (ok, or failed: a failing board is a result and
counts against the yield); 2 invalid input (one line naming the flag); 3 some board's run
could not be judged (it raised, or its tracking error is not finite) — how many and why
is said on stderr and in the JSON ``failures``.
"""

from __future__ import annotations

import argparse
import os
import sys

from pdnn_circuit.cli import common as cli

__all__ = ["add_args", "run", "resolve_qp_defaults", "EPILOG", "QP_ONLY", "LOOP_ONLY", "QP_DEFAULTS"]

EPILOG = """\
closed-loop mode (--scenario): runs the scenario's closed loop once per board on the
emulator backend (board b of --seed drawn from (seed, b); board 0 is the board
`cosim --solver emulator --seed S` runs) and records the rms / max / final position
error, the worst settling time and the failed samples of each. The yield is the fraction
of all boards that ran with every sample solved and whose --metric error is at most
--target, with a binomial confidence interval (Clopper-Pearson unless --interval wilson).
A board with a sample that did not settle or came to rest saturated is "failed": counted,
reported and never within the target. --circuit, --seed and --tol default to the
scenario's, --prediction overrides its [mpc] prediction. Outputs in --out (default results/montecarlo_<scenario>/): boards.csv (one
row per board), tracking_error.png (histogram and empirical CDF with the target and the
yield), summary.md (written last). One progress line per board on stderr.

  pdnn-circuit montecarlo --scenario paper_circle --circuit typical --boards 20 \\
      --duration 5 --target 0.3 --out results/mc_circle
  pdnn-circuit montecarlo --scenario my_run.toml --boards 200 --metric final --target 0.05 --json

closed-loop exit codes: 0 every board judged, 2 invalid input, 3 some board could not
be judged (its run raised, or its tracking error is not finite)
"""

QP_ONLY = {"qp": "QP.npz", "qp_file": "--qp", "example": "--example", "N": "--N", "Nu": "--Nu",
           "samples": "--samples", "chunk": "--chunk", "engine": "--engine", "plot": "--plot"}
"""Flags of the QP mode (dest → flag), refused with ``--scenario``."""
LOOP_ONLY = {"boards": "--boards", "target": "--target", "metric": "--metric", "confidence": "--confidence",
             "interval": "--interval", "duration": "--duration", "out": "--out"}
"""Flags of the closed-loop mode (dest → flag), refused without ``--scenario``."""
QP_DEFAULTS = {"circuit": "typical", "seed": 0, "tol": 1e-6, "samples": 1000, "chunk": 100, "engine": "auto"}
"""The QP mode's defaults of the flags whose parser default is None (so that the closed-loop
mode can tell a given flag from a default one)."""

DEFAULT_BOARDS = 20


def _confidence(text):
    v = cli.pos_float(text)
    if not v < 1:
        raise argparse.ArgumentTypeError(f"expected a number in (0, 1), got {text!r}")
    return v


def add_args(p) -> None:
    """Add the closed-loop flags to the ``montecarlo`` parser ``p``."""
    from pdnn_circuit.core import limits
    from pdnn_circuit.studies.loop_montecarlo import INTERVALS, METRICS

    g = p.add_argument_group("closed-loop mode (tracking-error yield over boards)")
    g.add_argument("--scenario", metavar="FILE.toml|NAME",
                   help="run this scenario's closed loop on every board (a TOML file or a built-in name such "
                        "as paper_circle): the closed-loop mode")
    g.add_argument("--boards", type=cli.pos_int, default=None,
                   help=f"boards 0..N-1 of --seed (default {DEFAULT_BOARDS}, at most MAX_BOARDS = "
                        f"{limits.get('MAX_BOARDS')})")
    g.add_argument("--target", type=cli.pos_float, default=None, metavar="METRES",
                   help="tracking-error target, m: the yield is the fraction of boards within it "
                        "(default: no yield, the distribution only)")
    g.add_argument("--metric", choices=tuple(METRICS), default=None,
                   help="tracking error compared with --target: rms, max or final position error (default rms)")
    g.add_argument("--confidence", type=_confidence, default=None,
                   help="confidence level of the yield's interval (default 0.95)")
    g.add_argument("--interval", choices=INTERVALS, default=None,
                   help="binomial interval of the yield (default clopper-pearson, exact)")
    g.add_argument("--duration", type=cli.pos_float, default=None, metavar="SECONDS",
                   help="closed-loop duration, s (default: the scenario's)")
    g.add_argument("--out", metavar="DIR", default=None,
                   help="output folder (default results/montecarlo_<scenario>/)")
    g.add_argument("--no-reference", dest="reference", action="store_false",
                   help="skip the one run with an exact digital QP solver (the MPC's own tracking error)")


def resolve_qp_defaults(args) -> None:
    """QP mode: refuse the closed-loop flags and fill the defaults of :data:`QP_DEFAULTS`."""
    for dest, flag in LOOP_ONLY.items():
        if getattr(args, dest, None) is not None:
            raise cli.UsageError(f"{flag}: only in the closed-loop mode (give --scenario FILE.toml)")
    if getattr(args, "reference", True) is False:
        raise cli.UsageError("--no-reference: only in the closed-loop mode (give --scenario FILE.toml)")
    for dest, v in QP_DEFAULTS.items():
        if getattr(args, dest, None) is None:
            setattr(args, dest, v)


def _scenario(text):
    from pdnn_circuit.loop.scenario import default_scenario_path, load_scenario

    if os.path.isfile(text):
        return load_scenario(text), text
    if os.sep not in text and not text.endswith(".toml"):
        try:
            return load_scenario(default_scenario_path(text)), text
        except ValueError as exc:
            raise cli.UsageError(f"--scenario: {text} is neither a file nor a built-in scenario "
                                 f"({str(exc).split('(', 1)[-1].rstrip(')')})") from None
    raise cli.UsageError(f"--scenario: {text}: no such file")


def _summary_md(res, paths) -> str:
    d = res.to_dict()
    sc = d["scenario"]
    lines = [f"# Closed-loop Monte Carlo — {sc['name']}", "",
             f"Circuit `{sc['circuit']}`, boards 0–{res.boards - 1} of seed {res.seed} (board b drawn from "
             f"(seed, b)), each a fresh board on the emulator; trajectory `{sc['trajectory']}`, "
             f"N = {sc['mpc']['N']}, N_u = {sc['mpc']['Nu']}, τ = {sc['mpc']['tau']:g} s, duration "
             f"{sc['duration']:g} s, settling tolerance {sc['tol']:g}.", "",
             "```", res.to_text(), "```", "",
             f"Per-board rows: [{os.path.basename(paths['boards'])}]({os.path.basename(paths['boards'])}).", "",
             f"![tracking error over boards]({os.path.basename(paths['plot'])})", ""]
    return "\n".join(lines)


def run(args) -> int:
    """The closed-loop mode of ``montecarlo`` (``--scenario`` given)."""
    from pdnn_circuit.core import limits
    from pdnn_circuit.core.atomic import atomic_write, discard, out_dir
    from pdnn_circuit.studies.loop_montecarlo import loop_monte_carlo

    for dest, flag in QP_ONLY.items():
        if getattr(args, dest, None) is not None:
            raise cli.UsageError(f"{flag}: only in the QP mode; the closed-loop mode (--scenario) "
                                 f"runs the scenario's MPC QPs")
    if getattr(args, "sparse", False):
        raise cli.UsageError("--sparse: only in the QP mode; the closed-loop mode (--scenario) runs dense boards")
    boards = DEFAULT_BOARDS if args.boards is None else args.boards
    limits.check("MAX_BOARDS", boards, f"--boards {boards}")
    sc, label = _scenario(args.scenario)
    if getattr(args, "prediction", None):  # --prediction sets the scenario's MPC prediction
        from dataclasses import replace

        sc = sc.with_(mpc=replace(sc.mpc, prediction=args.prediction))
    if args.duration is not None:
        limits.check("MAX_COSIM_SAMPLES", args.duration / sc.mpc.tau,
                     f"--duration {args.duration:g} s at τ = {sc.mpc.tau:g} s: "
                     f"{args.duration / sc.mpc.tau:.3g} samples, which")
    out = (out_dir(args.out, "--out") if args.out is not None
           else os.path.join("results", f"montecarlo_{sc.name}"))
    show = cli.want_progress(args)
    if show:
        sys.stderr.write(f"montecarlo: {boards} boards of {label} ...\n")
    # a ValueError before the first board names its parameter; main() names the flag
    res = loop_monte_carlo(sc, boards, seed=args.seed, circuit=args.circuit, tol=args.tol,
                           duration=args.duration, target=args.target, metric=args.metric or "rms",
                           confidence=args.confidence or 0.95, interval=args.interval or "clopper-pearson",
                           reference=args.reference, progress=show)
    os.makedirs(out, exist_ok=True)
    paths = {"boards": os.path.join(out, "boards.csv"), "plot": os.path.join(out, "tracking_error.png"),
             "summary": os.path.join(out, "summary.md")}
    discard(paths["summary"])  # a folder with a summary.md holds one complete run
    res.to_csv(paths["boards"])
    res.plot(paths["plot"])
    with atomic_write(paths["summary"]) as fh:
        fh.write(_summary_md(res, paths))
    unjudged = res.count("error")
    code = cli.EXIT_TOLERANCE if unjudged else cli.EXIT_OK
    if unjudged:
        why = "; ".join(f"board {r['board']}: {r['reason']}" for r in res.rows if r["status"] == "error")
        cli.log.warning("%d of %d boards could not be judged: %s", unjudged, res.boards, why[:2000])
    if args.json:
        cli.emit_json(dict(res.to_dict(), source=label, outputs=paths))
        return code
    s = res.scenario
    src = "" if label == s["name"] else f" ({label})"
    print(f"scenario     {s['name']}{src}: {s['trajectory']}, {s['duration']:g} s, circuit {s['circuit']}")
    print(res.to_text())
    print(f"outputs      {out}/ (boards.csv, tracking_error.png, summary.md)")
    return code

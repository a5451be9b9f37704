"""Compiled kernel on MPC QPs of growing size: explicit vs stiff integrator.

Usage::

    python benchmarks/stiff_kernel.py [--k 30 60 90 138 180 240 360] [--tol 1e-6 1e-9]
                                      [--max-steps 20000] [--repeat 3] [--profile]

For each size ``k = 6N + 6N_u`` (the paper-circle MPC at horizons ``(N, N_u)``: 30 (3, 2),
60 (5, 5), 90 (10, 5), 138 (20, 3), 180 (20, 10), 240 (20, 20), 360 (30, 30)), the ideal
circuit with the default (scaled) programming is solved from ``d = 0`` by
:class:`pdnn_circuit.native.kernel.CircuitKernel` with ``integrator="explicit"`` (DOPRI5)
and ``integrator="stiff"`` (RODAS4), one doStep of at most ``--max-steps`` ODE steps.
Prints a Markdown table: the stiffness bound, CPU time per QP (median of ``--repeat``
runs; the kernel call only, ``time.process_time``: on a loaded machine the wall time is
longer, by the share of the CPU the process gets), ODE steps, settling time in λ, and ``max |d_stiff − d_explicit|``
where both settled; then the growth exponent of the stiff path's time over the sizes that
settled (least squares of log time on log k).
Time per ODE step: ``steps`` counts step attempts (rejected ones too).

With ``--profile``, the stiff path is run once more per row on the profiling build of the
kernel (``CircuitKernel(..., profile=True)``, one more compiler run per k, cached) and a
second table gives what its parts did and their shares of its CPU time: full Jacobians and
rank updates (their rhs evaluations included), LU factorisations, stage solves, the other
rhs evaluations, the rest (the stiff steps' bookkeeping and anything outside the stiff
integrator), and the profiled call's CPU time beside the normal build's (the clock readings'
cost).
"""

from __future__ import annotations

import argparse
import time
from dataclasses import replace

import numpy as np

from pdnn_circuit.bench.suite import profile_growth_text
from pdnn_circuit.circuit.emulator import prepare
from pdnn_circuit.core.ideal import stiffness
from pdnn_circuit.loop.examples import mpc_example
from pdnn_circuit.loop.mpc import PAPER_CIRCLE
from pdnn_circuit.native.kernel import CircuitKernel

HORIZONS = {30: (3, 2), 60: (5, 5), 90: (10, 5), 138: (20, 3), 180: (20, 10), 240: (20, 20), 360: (30, 30)}


def qp_of_size(k: int):
    N, Nu = HORIZONS[k]
    return mpc_example("paper-circle", replace(PAPER_CIRCLE, N=N, Nu=Nu)).qp


def run(qp, integrator: str, tol: float, max_steps: int, repeat: int):
    ker = CircuitKernel(qp, "ideal", tol=tol, max_steps=max_steps, integrator=integrator)
    times, out = [], None
    for _ in range(repeat):
        t0 = time.process_time()
        steps0 = ker.outputs().steps
        try:
            out = ker.solve(ker.lowered.lvi, h=1e5 * ker.spec.lam, cold=True)
        except RuntimeError as exc:
            dt = time.process_time() - t0
            return {"time": dt, "steps": ker.outputs().steps - steps0, "settled": False, "settle": float("nan"),
                    "d": None, "why": "step budget" if "budget" in str(exc) else str(exc)[:40]}
        times.append(time.process_time() - t0)
        steps = out.steps - steps0
    return {"time": float(np.median(times)), "steps": steps, "settled": out.settled,
            "settle": out.settle_time / ker.spec.lam, "d": out.d, "why": ""}


def profile_row(qp, tol: float, max_steps: int):
    """The :class:`~pdnn_circuit.native.kernel.KernelProfile` of one cold stiff solve, or
    None when it does not settle within the step budget."""
    ker = CircuitKernel(qp, "ideal", tol=tol, max_steps=max_steps, integrator="stiff", profile=True)
    try:
        out = ker.solve(ker.lowered.lvi, h=1e5 * ker.spec.lam, cold=True)
        return ker.profile() if out.settled else None
    except RuntimeError:
        return None
    finally:
        ker.close()


def profile_table(rows) -> list:
    """Markdown lines of the profiles ``rows``: (k, tol, KernelProfile or None, normal CPU s)."""
    out = ["| k | tol | n | stiff steps | full Jac. | rank upd. (rank) | LUs | solves | rhs (in Jac.) "
           "| Jac. % | LU % | solves % | rhs % | rest % | profiled CPU ms | normal CPU ms |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for k, tol, p, t_normal in rows:
        if p is None:
            out.append(f"| {k} | {tol:g} | — | not settled | | | | | | | | | | | {1e3 * t_normal:.4g} |")
            continue
        c, sh = p.counts, p.shares("cpu")
        pct = lambda *names: f"{100 * sum(sh[n] for n in names):.1f}"  # noqa: E731
        out.append(f"| {k} | {tol:g} | {p.n_states} | {c['stiff']} | {c['jacobian']} | {c['update']} "
                   f"({c['update_rank']}) | {c['lu']} | {c['solve']} | {c['rhs']} ({c['rhs_jacobian']}) "
                   f"| {pct('jacobian', 'update')} | {pct('lu')} | {pct('solve')} | {pct('rhs')} "
                   f"| {pct('stiff_other', 'outside')} | {1e3 * p.call_cpu:.4g} | {1e3 * t_normal:.4g} |")
    return out


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--k", type=int, nargs="*", default=list(HORIZONS))
    ap.add_argument("--tol", type=float, nargs="*", default=[1e-6, 1e-9])
    ap.add_argument("--max-steps", type=int, default=20_000)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--profile", action="store_true",
                    help="also profile the stiff path in C (a profiling build per k) and print its breakdown")
    args = ap.parse_args(argv)
    for k in args.k:
        if k not in HORIZONS:
            ap.error(f"--k {k}: not one of {', '.join(map(str, HORIZONS))}")
    print("| k | (N, Nu) | stiffness | tol | explicit CPU ms | steps | t/λ | stiff CPU ms | steps | t/λ "
          "| max\\|Δd\\| |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    fits = {tol: [] for tol in args.tol}
    profiles = []
    for k in args.k:
        qp = qp_of_size(k)
        sig = stiffness(prepare(qp, "ideal").lvi)
        for tol in args.tol:
            rep = args.repeat if k <= 138 else 1
            e = run(qp, "explicit", tol, args.max_steps, rep)
            s = run(qp, "stiff", tol, args.max_steps, rep)
            dd = (f"{np.max(np.abs(s['d'] - e['d'])):.2g}" if e["settled"] and s["settled"] else "—")

            def cell(r):
                t = f"{1e3 * r['time']:.4g}"
                return (f"{t} | {r['steps']} | {r['settle']:.5g}" if r["settled"]
                        else f"{t} ({r['why'] or 'not settled'}) | {r['steps']} | —")

            print(f"| {k} | {HORIZONS[k]} | {sig:.3g} | {tol:g} | {cell(e)} | {cell(s)} | {dd} |", flush=True)
            if s["settled"]:
                fits[tol].append((k, s["time"]))
            if args.profile:
                profiles.append((k, tol, profile_row(qp, tol, args.max_steps), s["time"]))
    for tol, pts in fits.items():
        if len(pts) >= 2:
            lk, lt = np.log([p[0] for p in pts]), np.log([p[1] for p in pts])
            slope = np.polyfit(lk, lt, 1)[0]
            print(f"\nstiff, tol {tol:g}: time ∝ k^{slope:.2f} over k = {pts[0][0]}…{pts[-1][0]}")
    if profiles:
        print("\nProfile of the stiff path (C, shares of the profiled call's CPU time; Jacobians with their rhs):\n")
        print("\n".join(profile_table(profiles)))
        for tol in args.tol:
            got = {k: p for k, t, p, _ in profiles if t == tol and p is not None}
            if len(got) >= 2:
                print(f"\ntol {tol:g}: " + profile_growth_text(got))


if __name__ == "__main__":
    main()

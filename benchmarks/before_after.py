"""Same-window before/after timing of two source trees of pdnn-circuit.

Usage::

    git worktree add /tmp/before <commit>
    python benchmarks/before_after.py /tmp/before .  [--rounds 2]

Each tree runs the same measurements in its own subprocess (``PYTHONPATH`` set to the
tree), alternately, ``--rounds`` times each, on the same machine in the same minutes; the
table shows the median of the rounds per tree and the ratio before/after. The
measurements (paper QP, k = 30, the benchmark suite's six robot states):

* ``solve`` in numpy, ideal circuit (median over the six QPs) and typical board (QP 0);
* the ctypes kernel, ideal and typical, the six QPs in sequence (each warm from the last);
* the FMU (FMI 2, fmpy), typical, the same sequence;
* 1000 Monte Carlo boards of the typical circuit, kernel engine.

Both trees need the package's dependencies (numpy, scipy, fmpy) in this interpreter.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys

_MEASURE = r"""
import json, statistics, tempfile, time
from pdnn_circuit.bench.suite import fmu_runner, kernel_runner, paper_states, sequence_time
from pdnn_circuit.studies.montecarlo import monte_carlo
from pdnn_circuit.circuit.solve import solve

qps = [p.qp for p in paper_states(6)]
out = {}

def med(f, reps):
    ts = []
    for _ in range(reps):
        t = time.perf_counter(); f(); ts.append(time.perf_counter() - t)
    return statistics.median(ts)

out["emulator_ideal_ms"] = 1e3 * statistics.median(med(lambda q=q: solve(q, check=False), 5) for q in qps)
out["emulator_typical_ms"] = 1e3 * med(lambda: solve(qps[0], circuit="typical", check=False), 2)
for circ in ("ideal", "typical"):
    ker, run, _ = kernel_runner(qps[0], circ)
    out[f"kernel_{circ}_ms"] = 1e3 * sequence_time(run, qps, 5)[0]
    ker.close()
inst, run, _ = fmu_runner(qps[0], "typical", tempfile.mkdtemp())
out["fmu_typical_ms"] = 1e3 * sequence_time(run, qps, 3)[0]
inst.close()
monte_carlo(qps[0], circuit="typical", samples=2, seed=0, engine="kernel", progress=False)
t = time.perf_counter()
monte_carlo(qps[0], circuit="typical", samples=1000, seed=0, chunk=250, progress=False, engine="kernel")
out["mc_1000_kernel_s"] = time.perf_counter() - t
print(json.dumps(out))
"""

_LABELS = {
    "emulator_ideal_ms": "Python emulator, ideal, paper QP (ms)",
    "emulator_typical_ms": "Python emulator, typical, paper QP (ms)",
    "kernel_ideal_ms": "kernel, ideal, paper QP sequence (ms)",
    "kernel_typical_ms": "kernel, typical, paper QP sequence (ms)",
    "fmu_typical_ms": "FMU, typical, paper QP sequence (ms)",
    "mc_1000_kernel_s": "1000 Monte Carlo boards, typical, kernel (s)",
}


def _run(tree: str) -> dict:
    env = dict(os.environ, PYTHONPATH=os.path.abspath(tree))
    res = subprocess.run([sys.executable, "-c", _MEASURE], env=env, capture_output=True, text=True,
                         cwd=os.path.abspath(tree))
    if res.returncode != 0:
        raise SystemExit(f"{tree}: the measurement failed:\n{res.stderr[-2000:]}")
    return json.loads(res.stdout.strip().splitlines()[-1])


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("before", help="source tree of the earlier version")
    ap.add_argument("after", help="source tree of the later version")
    ap.add_argument("--rounds", type=int, default=2, help="alternating runs per tree (default 2)")
    args = ap.parse_args(argv)
    if args.rounds < 1:
        ap.error("--rounds: must be ≥ 1")
    for tree in (args.before, args.after):
        if not os.path.isdir(os.path.join(tree, "pdnn_circuit")):
            ap.error(f"{tree}: no pdnn_circuit package in this directory")
    runs = {"before": [], "after": []}
    for r in range(args.rounds):
        for name, tree in (("before", args.before), ("after", args.after)):
            sys.stderr.write(f"round {r + 1}/{args.rounds}: {name} ({tree})\n")
            runs[name].append(_run(tree))
    print(f"| measurement | before | after | before / after |\n|---|---|---|---|")
    for key, label in _LABELS.items():
        b = statistics.median(x[key] for x in runs["before"])
        a = statistics.median(x[key] for x in runs["after"])
        print(f"| {label} | {b:.3g} | {a:.3g} | {b / a:.2f} × |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

#!/usr/bin/env python
"""Wall time of one paper-QP solve: the PDNN emulator next to OSQP, DAQP and SLSQP, same run.

Usage: ``python benchmarks/paper_qp_solvers.py`` (medians of 15 calls; needs the test extra)."""

import time, statistics, numpy as np
from pdnn_circuit import solve
from pdnn_circuit.loop.examples import example_problem
from pdnn_circuit.core.baselines import solve_osqp, solve_daqp, solve_slsqp
qp = example_problem("paper-circle")
def med(f, r=15):
    ts=[]
    for _ in range(r):
        t=time.perf_counter(); out=f(); ts.append(time.perf_counter()-t)
    return statistics.median(ts), out
rows = [("pdnn solve (ideal, with pre-check)", lambda: solve(qp)),
        ("pdnn solve (ideal, check=False)", lambda: solve(qp, check=False)),
        ("pdnn solve (typical, check=False)", lambda: solve(qp, circuit="typical", check=False)),
        ("osqp (eps 1e-10, polish)", lambda: solve_osqp(qp)),
        ("daqp", lambda: solve_daqp(qp)),
        ("slsqp", lambda: solve_slsqp(qp))]
ref = solve_daqp(qp).u
for name, f in rows:
    t, out = med(f, 3 if "typical" in name else 15)
    print(f"{name:38s} {t*1e3:9.3f} ms   |u - u_daqp|inf = {np.max(np.abs(out.u-ref)):.2e}")

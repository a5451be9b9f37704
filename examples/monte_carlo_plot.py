"""Tolerance study: the paper's circle QP on 50 sampled boards of real parts, with a histogram.

    python examples/monte_carlo_plot.py [OUT.png]
"""

import sys

import numpy as np

from pdnn_circuit import monte_carlo
from pdnn_circuit.loop.examples import example_problem

out = sys.argv[1] if len(sys.argv) > 1 else "monte_carlo.png"
qp = example_problem("paper-circle")
mc = monte_carlo(qp, circuit="typical", samples=50, seed=0, chunk=50, progress=False)
err = mc.errors[mc.settled]
print(f"{mc.samples} boards: {100 * mc.settled_fraction:.1f} % settled; ‖u − u*‖∞ median {np.median(err):.2e}, "
      f"95th percentile {np.percentile(err, 95):.2e}; settling time median "
      f"{np.nanmedian(mc.settle_times) * 1e6:.1f} µs")
mc.plot(out)
print(f"histograms in {out}")
assert mc.settled_fraction > 0.9

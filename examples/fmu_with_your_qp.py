"""Export the circuit as an FMU, then program it with your own QPs and step it through fmpy.

    python examples/fmu_with_your_qp.py        (needs gcc; about half a minute)

The FMU's size (k = n + m + meq neurons) is fixed at export; any QP of that size can then be
programmed into it. FMUSolver programs the equilibrated problem as the export does, steps the FMU
until it reports `settled`, and unscales its `d` outputs into a Solution.
"""

import os
import tempfile

import numpy as np

from pdnn_circuit import QP, solve
from pdnn_circuit.export.fmu import FMUSolver, export_fmu

rng = np.random.default_rng(1)
n, m = 4, 3


def random_qp():
    R = rng.normal(size=(n, n))
    E = rng.normal(size=(m, n))
    return QP(R @ R.T + n * np.eye(n), rng.normal(size=n), E=E, b=np.abs(rng.normal(size=m)),
              lb=-np.ones(n), ub=np.ones(n))


folder = tempfile.mkdtemp(prefix="pdnn_example_")
first = random_qp()
export = export_fmu(first, os.path.join(folder, "my_qp.fmu"), circuit="typical", seed=0)
print(f"exported {export.path}: k = {export.k}, n = {export.n}, programming {export.board.programming}")

with FMUSolver(export, tol=1e-6) as fmu:          # one instance; each solve starts from the last state
    for i, qp in enumerate([first, random_qp(), random_qp()]):
        sol = fmu.solve(qp)
        ref = solve(qp, circuit="typical", seed=0)  # the Python emulator of the same board
        print(f"QP {i}: {sol.status}, x = {np.round(sol.x, 5)}, settled in {sol.settle_time * 1e6:.1f} µs, "
              f"rate {sol.extra['convergence_rate']:.3g}/s, |x - emulator| = {np.max(np.abs(sol.x - ref.x)):.1e}")
        assert sol.success and np.max(np.abs(sol.x - ref.x)) < 1e-4

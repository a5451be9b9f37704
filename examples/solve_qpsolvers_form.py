"""Solve a QP you already have in qpsolvers' (or OSQP's) form on the PDNN circuit.

    python examples/solve_qpsolvers_form.py

min ½xᵀPx + qᵀx  s.t.  Gx ≤ h, Ax = b, lb ≤ x ≤ ub — with sparse matrices, as qpsolvers takes them.
"""

import numpy as np
import scipy.sparse as sp

from pdnn_circuit import QP, solve

P = sp.csc_matrix([[4.0, 1.0, 0.0], [1.0, 2.0, 0.0], [0.0, 0.0, 1.0]])
q = np.array([1.0, 1.0, -1.0])
G = sp.csr_matrix([[1.0, 1.0, 1.0]])
h = np.array([1.0])
A = sp.csr_matrix([[1.0, -1.0, 0.0]])
b = np.array([0.0])
qp = QP.from_qpsolvers(P, q, G, h, A, b, lb=-np.ones(3), ub=np.ones(3))

# the ideal circuit, eq. (32), with scipy's tolerances mapped onto its settling criterion
sol = solve(qp, atol=1e-9, rtol=1e-9)
print(f"ideal:   success={sol.success} x={np.round(sol.x, 6)} fun={sol.fun:.8f} nit={sol.nit} "
      f"settled in {sol.settle_time * 1e6:.1f} µs")

# one sampled board of real parts (14-bit multiplying DACs, 65 MHz op-amps)
board = solve(qp, circuit="typical", seed=0)
print(f"typical: {board.status} x={np.round(board.x, 6)} |x - x_ideal| = {np.max(np.abs(board.x - sol.x)):.2e}")

# the same problem in OSQP's form: l ≤ Ax ≤ u (l = u for the equality), P's upper triangle
osqp_qp = QP.from_osqp(sp.triu(P), q, sp.vstack([G, A]), l=[-np.inf, 0.0], u=[1.0, 0.0])
same = solve(osqp_qp, atol=1e-9, rtol=1e-9, check=True)
print(f"OSQP form: x={np.round(same.x, 6)}")
assert sol.success and board.success and np.allclose(same.x, sol.x, atol=1e-6)

"""The equilibration's scaling cache (pdnn_circuit.core.precondition)."""

import numpy as np

from pdnn_circuit.core import precondition
from pdnn_circuit.core.lvi import LVI
from pdnn_circuit.core.precondition import equilibrate
from pdnn_circuit.core.qp import QP


def test_equilibrate_reuses_the_last_scaling_only_for_the_same_weights():
    lvi = QP([[8.0, 1.0], [1.0, 0.5]], [1.0, -1.0], E=[[3.0, 1.0]], b=[1.0]).to_lvi()
    first = equilibrate(lvi, 1.0)
    other_p = LVI(M=lvi.M.copy(), p=lvi.p + 0.5, lo=lvi.lo, hi=lvi.hi, n=lvi.n)
    again = equilibrate(other_p, 1.0)  # the same weights: the cached scaling
    precondition._EQ_LAST.clear()
    fresh = equilibrate(other_p, 1.0)
    for a, b in ((again, fresh),):
        np.testing.assert_array_equal(a.T, b.T)
        assert (a.c, a.sweeps) == (b.c, b.sweeps)
        np.testing.assert_array_equal(a.lvi.M, b.lvi.M)
        np.testing.assert_array_equal(a.lvi.p, b.lvi.p)
    np.testing.assert_array_equal(first.T, fresh.T)
    again.T[0] = 0.123  # a caller's change of its result does not reach the cache
    M2 = lvi.M.copy()
    M2[0, 0] = 30.0  # other weights: a new scaling
    changed = equilibrate(LVI(M=M2, p=lvi.p, lo=lvi.lo, hi=lvi.hi, n=lvi.n), 1.0)
    assert changed.T[0] < first.T[0]
    np.testing.assert_array_equal(equilibrate(lvi, 1.0).T, first.T)

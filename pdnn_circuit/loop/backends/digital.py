"""Digital QP solvers as the closed loop's QP solver (backends ``slsqp`` and ``osqp``)."""

from __future__ import annotations

import time

import numpy as np

from pdnn_circuit.loop.backends.base import Backend, SampleResult
from pdnn_circuit.loop.mpc import MPCProblem

__all__ = ["DigitalBackend"]


class DigitalBackend(Backend):
    """A digital QP solver (``slsqp``, the paper's SQP comparison, or ``osqp``, exact
    reference), warm-started from the previous sample's solution."""

    is_circuit = False

    def __init__(self, solver="osqp"):
        from pdnn_circuit.core.baselines import BASELINES

        if solver not in BASELINES:
            raise ValueError(f"solver: unknown digital solver {solver!r}")
        self.name = solver
        self._fn = BASELINES[solver]
        self._prev = None

    def solve(self, problem: MPCProblem, record=None) -> SampleResult:
        t0 = time.perf_counter()
        kw = {}
        if self._prev is not None and self._prev.shape == (problem.qp.n,):
            kw = {"x0": self._prev} if self.name == "slsqp" else ({"warm": self._prev} if self.name == "osqp" else {})
        try:
            res = self._fn(problem.qp, **kw)
        except MemoryError:
            raise
        except Exception as exc:  # the solver gave up on this sample (e.g. OSQP's setup on huge data)
            self._prev = None
            return SampleResult(du=np.full(problem.qp.n, np.nan), status=f"failed ({type(exc).__name__})",
                                wall_time=time.perf_counter() - t0, residual=np.nan)
        self._prev = res.u.copy()
        return SampleResult(du=res.u.copy(), status=res.status, wall_time=time.perf_counter() - t0,
                            residual=np.nan)

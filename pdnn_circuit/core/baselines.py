"""Digital QP solvers used as references and baselines: OSQP, DAQP, scipy SLSQP.

OSQP and DAQP are optional (``pip install pdnn-circuit[test]``); SLSQP comes with scipy.
Each returns a :class:`DigitalResult`.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from pdnn_circuit.core.qp import QP

__all__ = ["DigitalResult", "solve_osqp", "solve_daqp", "solve_slsqp", "BASELINES", "solve_digital",
           "MissingDependency", "available", "quiet_stdout", "stack_constraints"]


@dataclass
class DigitalResult:
    """Result of a digital QP solve.

    Attributes
    ----------
    solver : str
    status : str — ``"solved"`` or the solver's own failure status
    u : ndarray (n,) — primal solution
    objective : float
    wall_time : float — s
    iterations : int
    """

    solver: str
    status: str
    u: np.ndarray
    objective: float
    wall_time: float
    iterations: int = 0

    @property
    def solved(self) -> bool:
        return self.status == "solved"

    def to_dict(self) -> dict:
        from pdnn_circuit.core.solution import jsonable

        return jsonable(dict(solver=self.solver, status=self.status, u=self.u,
                              objective=self.objective, wall_time_s=self.wall_time,
                              iterations=self.iterations))


class MissingDependency(RuntimeError):
    """An optional Python package (osqp, daqp) is not installed."""


def available(solver: str) -> bool:
    """Whether a digital solver can run here (SLSQP always; OSQP, DAQP if installed)."""
    import importlib.util

    return solver == "slsqp" or importlib.util.find_spec(solver) is not None


def _need(module):
    import importlib

    try:
        return importlib.import_module(module)
    except ImportError:
        raise MissingDependency(f"{module}: not installed (pip install 'pdnn-circuit[test]')") from None


class quiet_stdout:
    """Silence a solver's writes to stdout, both through Python's ``sys.stdout`` and at
    the C level (OSQP 1.x prints polishing notes even when not verbose — through
    ``sys.stdout`` — which would break the CLI's one-JSON-object contract)."""

    def __enter__(self):
        import io
        import os
        import sys

        sys.stdout.flush()
        self._py = sys.stdout
        sys.stdout = io.StringIO()
        try:
            self._saved = os.dup(1)
            self._null = os.open(os.devnull, os.O_WRONLY)
            os.dup2(self._null, 1)
        except OSError:  # no file descriptor 1 (embedded interpreters)
            self._saved = None
        return self

    def __exit__(self, *exc):
        import os
        import sys

        sys.stdout = self._py
        if self._saved is not None:
            os.dup2(self._saved, 1)
            os.close(self._saved)
            os.close(self._null)
        return False


def stack_constraints(qp: QP):
    """All constraints of ``qp`` as rows ``lo ≤ A u ≤ hi``: the bounds, E, Aeq.

    Returns
    -------
    A : ndarray (n + m + meq, n)
    lo, hi : ndarray (n + m + meq,) — problem units; ±inf where a side is unbounded
    """
    n = qp.n
    A = [np.eye(n), qp.E, qp.Aeq]
    lo = [qp.lb, np.full(qp.m, -np.inf), qp.beq]
    hi = [qp.ub, qp.b, qp.beq]
    return np.vstack(A), np.concatenate(lo), np.concatenate(hi)


def solve_osqp(qp: QP, *, eps: float = 1e-10, polish: bool = True, max_iter: int = 200_000,
               warm=None) -> DigitalResult:
    """OSQP (ADMM) at tight tolerances with solution polishing (reference quality).

    ``eps`` sets both the absolute and relative tolerances. ``warm`` may be a previous
    primal solution to start from.
    """
    osqp = _need("osqp")
    import scipy.sparse as sp

    A, lo, hi = stack_constraints(qp)
    big = 1e30
    lo = np.where(np.isfinite(lo), lo, -big)
    hi = np.where(np.isfinite(hi), hi, big)
    t0 = time.perf_counter()
    solver = osqp.OSQP()
    v1 = int(str(getattr(osqp, "__version__", "0")).split(".")[0]) >= 1
    opts = {"polishing" if v1 else "polish": polish}
    solver.setup(sp.csc_matrix(np.triu(qp.W)), qp.c, sp.csc_matrix(A), lo, hi, eps_abs=eps,
                 eps_rel=eps, max_iter=max_iter, verbose=False, **opts)
    if warm is not None:
        solver.warm_start(x=np.asarray(warm, dtype=float))
    with quiet_stdout():
        res = solver.solve(raise_error=False) if v1 else solver.solve()
    wall = time.perf_counter() - t0
    st = str(res.info.status).lower()
    status = "solved" if st.startswith("solved") and "inaccurate" not in st else st
    u = np.asarray(res.x, dtype=float)
    return DigitalResult("osqp", status, u, qp.objective(u) if np.all(np.isfinite(u)) else np.nan,
                         wall, int(res.info.iter))


def solve_daqp(qp: QP) -> DigitalResult:
    """DAQP (dual active set; exact on small dense QPs; W singular handled by its
    proximal-point iterations)."""
    daqp = _need("daqp")
    n = qp.n
    A = np.vstack([qp.E, qp.Aeq]) if (qp.m or qp.meq) else np.zeros((0, n))
    bu = np.concatenate([qp.ub, qp.b, qp.beq])
    bl = np.concatenate([qp.lb, np.full(qp.m, -1e30), qp.beq])
    bu = np.where(np.isfinite(bu), bu, 1e30)
    bl = np.where(np.isfinite(bl), bl, -1e30)
    sense = np.zeros(n + qp.m + qp.meq, dtype=np.int32)
    sense[n + qp.m:] = 5  # equality
    t0 = time.perf_counter()
    x, fval, flag, info = daqp.solve(np.array(qp.W, order="C"), np.array(qp.c),
                                     np.array(A, order="C"), np.array(bu),
                                     np.array(bl), sense)
    wall = time.perf_counter() - t0
    status = "solved" if flag in (1, 2) else f"daqp_exitflag_{flag}"
    u = np.asarray(x, dtype=float)
    return DigitalResult("daqp", status, u, qp.objective(u), wall, int(info.get("iterations", 0)))


def solve_slsqp(qp: QP, *, x0=None, ftol: float = 1e-12, maxiter: int = 1000) -> DigitalResult:
    """scipy's SLSQP (the sequential-QP method the paper compares against)."""
    from scipy.optimize import minimize

    W, c = qp.W, qp.c
    cons = []
    if qp.m:
        cons.append({"type": "ineq", "fun": lambda u: qp.b - qp.E @ u, "jac": lambda u: -qp.E})
    if qp.meq:
        cons.append({"type": "eq", "fun": lambda u: qp.Aeq @ u - qp.beq, "jac": lambda u: qp.Aeq})
    bounds = [(None if not np.isfinite(a) else a, None if not np.isfinite(b) else b)
              for a, b in zip(qp.lb, qp.ub)]
    x0 = np.clip(np.zeros(qp.n) if x0 is None else np.asarray(x0, float),
                 np.where(np.isfinite(qp.lb), qp.lb, -1e300), np.where(np.isfinite(qp.ub), qp.ub, 1e300))
    t0 = time.perf_counter()
    res = minimize(lambda u: 0.5 * u @ W @ u + c @ u, x0, jac=lambda u: W @ u + c, method="SLSQP",
                   bounds=bounds, constraints=cons, options={"ftol": ftol, "maxiter": maxiter})
    wall = time.perf_counter() - t0
    status = "solved" if res.success else f"slsqp_failed: {res.message}"
    return DigitalResult("slsqp", status, np.asarray(res.x, float), float(res.fun), wall, int(res.nit))


BASELINES = {"osqp": solve_osqp, "daqp": solve_daqp, "slsqp": solve_slsqp}


def solve_digital(qp: QP, solver: str, **kwargs) -> DigitalResult:
    """Dispatch to a digital solver by name (``osqp``, ``daqp``, ``slsqp``)."""
    if solver not in BASELINES:
        raise ValueError(f"solver: unknown digital solver {solver!r} (choose from {', '.join(BASELINES)})")
    return BASELINES[solver](qp, **kwargs)

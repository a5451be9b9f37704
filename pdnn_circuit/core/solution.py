"""The result object of a circuit solve."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

__all__ = ["Solution", "STATUSES", "jsonable"]

STATUSES = ("solved", "not_settled", "saturated", "unstable", "infeasible", "unbounded")
"""Possible values of :attr:`Solution.status`."""


def jsonable(v):
    """``v`` with numpy values made plain JSON values, recursively.

    Arrays become (nested) lists, numpy scalars Python ``float``/``int``/``bool``, tuples
    lists; a non-finite float (NaN, ±inf) becomes ``None`` (JSON ``null``). Dictionaries
    keep their keys; anything else is returned as it is.
    """
    if isinstance(v, np.ndarray):
        return [jsonable(x) for x in v.tolist()] if v.ndim else jsonable(v.item())
    if isinstance(v, (list, tuple)):
        return [jsonable(x) for x in v]
    if isinstance(v, dict):
        return {k: jsonable(x) for k, x in v.items()}
    if isinstance(v, (float, np.floating)):
        v = float(v)
        return v if np.isfinite(v) else None
    if isinstance(v, np.integer):
        return int(v)
    if isinstance(v, np.bool_):
        return bool(v)
    return v


@dataclass
class Solution:
    """Outcome of running the PDNN circuit on a QP.

    Attributes
    ----------
    status : str
        ``"solved"`` (the circuit settled: its integrators are quiescent to ``tol·ς``,
        see :mod:`pdnn_circuit.circuit.solve`, and no net is held at the rails),
        ``"not_settled"`` (budget spent or diverged; see ``message``), ``"saturated"``
        (it settled, but with nets held at the rails: the rest point of a clipped circuit,
        not the QP's solution; ``extra["clipped_at_rest"]`` names them), ``"infeasible"``
        or ``"unbounded"`` (found by the digital pre-check; the circuit is not run).
    u : ndarray (n,) — primal solution (first n entries of d), problem units
    y : ndarray (m,) — multipliers of ``Eu ≤ b``
    nu : ndarray (p,) — multipliers of ``Aeq u = beq``
    d : ndarray (k,) — the integrator outputs ``[u; y; ν]``
    residual : float — projection residual ``‖P_Ω(d − (Md + p)) − d‖∞`` of the nominal LVI
    objective : float — ``½uᵀWu + cᵀu`` at ``u``
    violation : float — largest constraint violation of ``u``
    settle_time : float — circuit time to quiescence, s (physical seconds, not wall time)
    lam : float — nominal integrator time constant λ, s
    wall_time : float — wall-clock seconds the emulation took on this computer (the
        digital pre-check's time is ``extra["pre_check_time_s"]``)
    message : str
    circuit : str — name of the circuit specification used
    steps, nfev : int — integrator work counters
    t, trajectory : ndarray — recorded circuit times (s) and states ``d(t)`` (if asked)

    The names of :class:`scipy.optimize.OptimizeResult` are there too: ``x`` (``u``),
    ``success`` (``status == "solved"``), ``fun`` (``objective``) and ``nit`` (``steps``,
    the integrator's accepted steps: the work counter of a circuit run); ``message`` and
    ``nfev`` are the same in both.
    """

    status: str
    u: np.ndarray
    y: np.ndarray
    nu: np.ndarray
    d: np.ndarray
    residual: float
    objective: float
    violation: float
    settle_time: float
    lam: float
    wall_time: float
    message: str = ""
    circuit: str = "ideal"
    steps: int = 0
    nfev: int = 0
    t: np.ndarray | None = field(default=None, repr=False)
    trajectory: np.ndarray | None = field(default=None, repr=False)
    extra: dict = field(default_factory=dict, repr=False)

    @property
    def solved(self) -> bool:
        return self.status == "solved"

    # the names of scipy.optimize.OptimizeResult
    @property
    def x(self) -> np.ndarray:
        """The primal solution ``u`` (scipy's name)."""
        return self.u

    @property
    def success(self) -> bool:
        """``status == "solved"`` (scipy's name)."""
        return self.status == "solved"

    @property
    def fun(self) -> float:
        """The objective at ``u`` (scipy's name)."""
        return self.objective

    @property
    def nit(self) -> int:
        """Accepted integrator steps, the work counter (scipy's name for iterations)."""
        return self.steps

    @property
    def settle_time_lambda(self) -> float:
        """Settling time in units of the time constant λ."""
        return self.settle_time / self.lam

    def to_dict(self) -> dict:
        """JSON-ready dictionary (NaN and inf rendered as ``None``)."""
        out = {
            "status": self.status,
            "message": self.message,
            "u": self.u,
            "y": self.y,
            "nu": self.nu,
            "d": self.d,
            "residual": self.residual,
            "objective": self.objective,
            "violation": self.violation,
            "settle_time_s": self.settle_time,
            "settle_time_lambda": self.settle_time_lambda,
            "lambda_s": self.lam,
            "wall_time_s": self.wall_time,
            "circuit": self.circuit,
            "steps": self.steps,
            "nfev": self.nfev,
        }
        out.update(self.extra)
        return jsonable(out)

"""The exported FMU as the closed loop's QP solver (backend ``fmu``).

One FMU per LVI size is exported (generated C, compiled with gcc) on first use and
instantiated once; every sample re-programs its inputs and advances it by the sampling
interval. The circuit keeps its state between samples (the physical warm start), and
once settled the FMU fast-forwards, so a 0.1 s step costs only the transient.

To check exponential convergence the sample is advanced first in sub-steps of
``sub_step`` λ, reading the projection residual at each communication point, until the
FMU reports ``settled``; the rest of the sampling interval follows in one step.
"""

from __future__ import annotations

import os
import shutil
import tempfile
import time

import numpy as np

from ..backends import Backend, SampleResult, closed_loop_kappa
from ..mpc import MPCProblem

__all__ = ["FMUBackend"]


class FMUBackend(Backend):
    """Run each sample's QP on the exported FMU of the circuit.

    Parameters
    ----------
    circuit : preset name, TOML path or CircuitSpec
    seed : int — the board (fixed in the FMU)
    tol : float — settling tolerance (FMU parameter ``tol``)
    record : bool — keep the sub-step residuals (for the convergence fit)
    tau : float — the sampling interval the FMU is advanced by, s (default: the problem's)
    sub_step : float — sub-step for the convergence check, in units of λ
    max_sub_steps : int — sub-steps per sample before one large step finishes it
    """

    name = "fmu"
    is_circuit = True

    def __init__(self, circuit="ideal", *, seed=0, tol=1e-6, record=True, lam=None, sub_step=2.0,
                 max_sub_steps=100, **_ignored):
        from ..spec import get_spec

        self.spec = get_spec(circuit)
        if lam is not None:
            self.spec = self.spec.with_(lam=float(lam))
        self.seed, self.tol, self.record = int(seed), float(tol), record
        self.sub_step, self.max_sub = float(sub_step), int(max_sub_steps)
        self._tmp = tempfile.mkdtemp(prefix="pdnn_fmu_backend_")
        self._inst = {}

    def _instance(self, lvi):
        from .export import export_fmu
        from .runner import FMUInstance

        key = (lvi.k, lvi.n)
        if key not in self._inst:
            path = os.path.join(self._tmp, f"pdnn_k{lvi.k}.fmu")
            export_fmu(lvi, path, circuit=self.spec, seed=self.seed, tol=self.tol)
            kappa = closed_loop_kappa(self.spec, lvi)
            self._inst[key] = FMUInstance(path, params={"tol": self.tol, "kappa": kappa},
                                          name=f"pdnn_k{lvi.k}")
        return self._inst[key]

    def solve(self, problem: MPCProblem) -> SampleResult:
        t0 = time.perf_counter()
        lvi = problem.qp.to_lvi()
        fmu = self._instance(lvi)
        fmu.program(lvi)
        lam, tau = self.spec.lam, problem.config.tau
        h = self.sub_step * lam
        ts, rs, ds, used = [0.0], [np.nan], [fmu.d], 0.0
        for _ in range(self.max_sub):
            if used + h >= tau:
                break
            fmu.step(h)
            used += h
            ts.append(used)
            rs.append(fmu.real("residual"))
            if self.record:
                ds.append(fmu.d)
            if fmu.settled:
                break
        fmu.step(tau - used)
        d = fmu.d
        settled = fmu.settled
        settle = fmu.real("settle_time") if settled else np.nan
        rate = _fit_rate(np.asarray(ts[1:]), np.asarray(rs[1:]), self.tol)
        return SampleResult(du=d[:problem.qp.n].copy(), status="solved" if settled else "not_settled",
                            settle_time=settle, residual=lvi.residual(d), rate=rate,
                            wall_time=time.perf_counter() - t0,
                            t=np.asarray(ts) if self.record else None,
                            d=np.asarray(ds) if self.record else None)

    def close(self) -> None:
        for inst in self._inst.values():
            inst.close()
        self._inst.clear()
        shutil.rmtree(self._tmp, ignore_errors=True)


def _fit_rate(t, r, tol):
    """Exponential decay rate (1/s) of the residual samples above the floor ``tol``."""
    if t.size < 3:
        return float("nan")
    sel = (r > tol) & (r < 0.5 * np.max(r)) & np.isfinite(r)
    if np.count_nonzero(sel) < 3:
        sel = (r > tol) & np.isfinite(r)
    if np.count_nonzero(sel) < 3:
        return float("nan")
    return float(-np.polyfit(t[sel], np.log(r[sel]), 1)[0])

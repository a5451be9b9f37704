"""The exported FMU as the closed loop's QP solver (backend ``fmu``).

One FMU per LVI size is exported (generated C, compiled with gcc) on first use and
instantiated once; every sample re-programs its inputs and advances it by the sampling
interval in **one** ``doStep``. The circuit keeps its state between samples (the
physical warm start), and once settled the FMU fast-forwards, so a 0.1 s step costs only
the transient. The FMU itself reports the settling time and the exponential convergence
rate (its ``convergence_rate`` output: the decay rate of the quiescence fitted over the
sample's accepted ODE steps, as :meth:`pdnn_circuit.circuit.emulator.ModelRun.convergence_rate`
does).

Only a sample whose transient is asked for (``solve(..., record=True)``; the closed loop
asks for the few samples of its convergence figure) is advanced in sub-steps of
``sub_step`` λ, reading ``d`` at each communication point, until the FMU reports
``settled``; the rest of the sampling interval follows in one step. Such a sample also
returns what was programmed (:class:`~pdnn_circuit.loop.backends.base.Programmed`: the FMU's board,
the LVI, κ and the integrator outputs at the start), so that the figure can run it again
on the emulator and draw its dense output.
"""

from __future__ import annotations

import os
import shutil
import tempfile
import time

import numpy as np

from pdnn_circuit.loop.backends.base import Backend, Programmed, SampleResult, closed_loop_kappa, rest_status
from pdnn_circuit.loop.mpc import MPCProblem

__all__ = ["FMUBackend"]


class FMUBackend(Backend):
    """Run each sample's QP on the exported FMU of the circuit.

    Parameters
    ----------
    circuit : preset name, TOML path or CircuitSpec
    seed : int — the board (fixed in the FMU)
    tol : float — settling tolerance (FMU parameter ``tol``)
    record : bool — default of ``solve``'s ``record``: return every sample's transient
    sub_step : float — communication sub-step of a recorded transient, in units of λ
    max_sub_steps : int — sub-steps per recorded sample before one large step finishes it
    """

    name = "fmu"
    is_circuit = True

    def __init__(self, circuit="ideal", *, seed=0, tol=1e-6, record=True, lam=None, sub_step=2.0,
                 max_sub_steps=100):
        from pdnn_circuit.circuit.spec import get_spec

        self.spec = get_spec(circuit)
        if lam is not None:
            self.spec = self.spec.with_(lam=float(lam))
        self.seed, self.tol, self.record = int(seed), float(tol), record
        self.sub_step, self.max_sub = float(sub_step), int(max_sub_steps)
        self._tmp = tempfile.mkdtemp(prefix="pdnn_fmu_backend_")
        self._inst = {}
        self._boards = {}  # (k, n) -> [LVI exported, kappa, Realization or None, LVI programmed last]

    def instance(self, lvi):
        """The FMU instance for this LVI's size: exported, compiled and instantiated on first
        use (so a caller can pay the one-time build before its timed loop)."""
        from pdnn_circuit.export.fmu.writer import export_fmu
        from pdnn_circuit.export.fmu.runner import FMUInstance

        key = (lvi.k, lvi.n)
        if key not in self._inst:
            path = os.path.join(self._tmp, f"pdnn_k{lvi.k}.fmu")
            export_fmu(lvi, path, circuit=self.spec, seed=self.seed, tol=self.tol)
            kappa = closed_loop_kappa(self.spec, lvi)
            self._boards[key] = [lvi, kappa, None, None]
            self._inst[key] = FMUInstance(path, params={"tol": self.tol, "kappa": kappa},
                                          name=f"pdnn_k{lvi.k}")
        return self._inst[key]

    def _real(self, lvi):
        """The FMU's board as the numpy model draws it (the realisation its export drew:
        same LVI size, spec and seed)."""
        from pdnn_circuit.circuit.emulator import prepare

        board = self._boards[(lvi.k, lvi.n)]
        if board[2] is None:
            board[2] = prepare(board[0], self.spec.with_(scale=1.0), seed=self.seed).real
        return board[2]

    def _model(self, lvi):
        """The FMU's board programmed with this sample's LVI: used to check for nets at the rails."""
        from pdnn_circuit.circuit.emulator import program

        return program(self._real(lvi), lvi, self._boards[(lvi.k, lvi.n)][1])

    def solve(self, problem: MPCProblem, record=None) -> SampleResult:
        t0 = time.perf_counter()
        rec = self.record if record is None else bool(record)
        lvi = problem.qp.to_lvi()
        fmu = self.instance(lvi)
        fmu.program(lvi)
        tau = problem.config.tau
        ts = ds = programmed = None
        used = 0.0
        if rec:  # sub-steps for the figure: d at every communication point until settled
            h = self.sub_step * self.spec.lam
            ts, ds = [0.0], [fmu.d]
            programmed = self._programmed(lvi, ds[0])
            for _ in range(self.max_sub):
                if used + h >= tau:
                    break
                fmu.step(h)
                used += h
                d, _, _, _, settled = fmu.outputs()
                ts.append(used)
                ds.append(d)
                if settled:
                    break
        fmu.step(tau - used)
        self._boards[(lvi.k, lvi.n)][3] = lvi
        d, residual, settle, rate, settled = fmu.outputs()
        if np.isfinite(self.spec.rail):  # nets can sit at the rails only where there are rails
            status, clipped = rest_status(self._model(lvi), d, bool(settled))
        else:
            status, clipped = ("solved" if settled else "not_settled"), []
        return SampleResult(du=d[:problem.qp.n].copy(), status=status, clipped=clipped,
                            settle_time=settle if settled else np.nan, residual=residual, rate=rate,
                            wall_time=time.perf_counter() - t0,
                            t=np.asarray(ts) if rec else None,
                            d=np.asarray(ds) if rec else None, programmed=programmed)

    def _programmed(self, lvi, d0) -> Programmed:
        """The FMU's board (the realisation its export drew: same LVI size, spec and seed),
        this sample's LVI, κ and start ``d0`` (problem units) — and, with summer poles, the
        summer outputs the FMU carries over: at rest for the previous programming at ``d0``."""
        from pdnn_circuit.circuit.emulator import program

        board = self._boards[(lvi.k, lvi.n)]
        real, kappa, prev = self._real(lvi), board[1], board[3]
        d0 = np.array(d0, dtype=float)
        y0 = None
        if real.has_bandwidth and prev is not None:
            y0 = program(real, prev, kappa).initial_state(d0)[0]
        return Programmed(real, lvi, kappa, d0, self.tol, y0)

    def close(self) -> None:
        for inst in self._inst.values():
            inst.close()
        self._inst.clear()
        shutil.rmtree(self._tmp, ignore_errors=True)

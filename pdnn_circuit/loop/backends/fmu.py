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

The FMU's inputs are the programmed values: with ``programming="scaled"`` (the default)
each sample's LVI is equilibrated as the export's board programs it
(:meth:`pdnn_circuit.circuit.board.Board.programmed`), those ``M̃, p̃, lõ, hĩ`` are set, and
the FMU's ``d`` is unscaled to the problem's (docs/fmu.md, "Programming").
"""

from __future__ import annotations

import os
import shutil
import tempfile
import time

import numpy as np

from pdnn_circuit.loop.backends.base import Backend, Programmed, SampleResult, closed_loop_kappa, rest_status
from pdnn_circuit.loop.mpc import MPCProblem

__all__ = ["FMUBackend", "FMUCache"]


class FMUCache:
    """Exported FMUs kept for reuse by every :class:`FMUBackend` given it (one per process).

    An FMU compiles in its board's structure (the netlist: k, n, which multipliers and
    summers exist) and the unit draws ξ of its seed; every component value is computed
    from ξ and the FMU's parameters (tolerances, λ, bandwidths, rails, κ, tol). So one
    compiled FMU serves every circuit spec of that structure and seed, with all its
    parameters set at instantiation: a backend given this cache exports (runs gcc) only
    for a (structure, seed) it has not seen, and its results are those of a freshly
    exported FMU, bit for bit.

    Parameters
    ----------
    folder : str, optional — where the FMUs are kept (default: a fresh temporary folder,
        removed by :meth:`close`)

    Attributes
    ----------
    builds, hits : int — exports done, and instances served from a kept FMU
    """

    def __init__(self, folder=None):
        self._own = folder is None
        self.folder = tempfile.mkdtemp(prefix="pdnn_fmu_cache_") if folder is None else os.fspath(folder)
        self._paths = {}
        self.builds = 0
        self.hits = 0

    @staticmethod
    def key(board) -> str:
        """What the FMU of a lowered board holds besides its parameters: the structure
        (:func:`~pdnn_circuit.native.header.structure_arrays`), the seed and the programming
        (SHA-256, hex)."""
        import hashlib

        from pdnn_circuit.native.header import structure_arrays

        h = hashlib.sha256()
        for name, value in sorted(structure_arrays(board).items()):
            h.update(f"\0{name}=".encode())
            h.update(value.tobytes() if hasattr(value, "tobytes") else repr(value).encode())
        h.update(f"\0seed={int(board.seed)}\0programming={board.programming}".encode())
        return h.hexdigest()

    def fmu(self, lvi, board, tol, fmi_version: int = 3) -> str:
        """The path of the FMU of ``board`` (lowered from ``lvi`` with its spec, seed and
        programming), FMI ``fmi_version``, exported on first use."""
        from pdnn_circuit.export.fmu.writer import export_fmu

        digest = self.key(board)
        key = (digest, int(fmi_version))
        path = self._paths.get(key)
        if path is not None and os.path.isfile(path):
            self.hits += 1
            return path
        path = os.path.join(self.folder, f"pdnn_{digest[:24]}_fmi{int(fmi_version)}.fmu")
        export_fmu(lvi, path, fmi_version=fmi_version, circuit=board.spec, seed=int(board.seed), tol=tol,
                   programming=board.programming)
        self._paths[key] = path
        self.builds += 1
        return path

    def close(self) -> None:
        """Forget the kept FMUs (and remove the folder if this cache made it)."""
        self._paths.clear()
        if self._own:
            shutil.rmtree(self.folder, ignore_errors=True)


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
    programming : {"scaled", "raw"} — how each sample's QP is programmed into the FMU's inputs
    cache : FMUCache, optional — take the FMU from this cache (exported once per structure
        and seed, every parameter set at instantiation) instead of exporting one per backend
    fmi_version : {3, 2} — the FMU's FMI version: both give the same doubles; FMI 3's array
        variables keep its modelDescription small (fmpy reads it in well under a second at
        any k, FMI 2's k² + 5k + 31 scalars take seconds from k ≈ 240 on)
    """

    name = "fmu"
    is_circuit = True

    def __init__(self, circuit="ideal", *, seed=0, tol=1e-6, record=True, lam=None, sub_step=2.0,
                 max_sub_steps=100, programming="scaled", cache=None, fmi_version=3):
        from pdnn_circuit.circuit.board import PROGRAMMINGS
        from pdnn_circuit.circuit.spec import get_spec

        if programming not in PROGRAMMINGS:
            raise ValueError(f"programming: expected one of {', '.join(PROGRAMMINGS)}, got {programming!r}")
        self.programming = programming

        self.spec = get_spec(circuit)
        if lam is not None:
            self.spec = self.spec.with_(lam=float(lam))
        self.seed, self.tol, self.record = int(seed), float(tol), record
        self.sub_step, self.max_sub = float(sub_step), int(max_sub_steps)
        if cache is not None and not isinstance(cache, FMUCache):
            raise TypeError(f"cache: expected an FMUCache, got {type(cache).__name__}")
        self.cache = cache
        if isinstance(fmi_version, bool) or fmi_version not in (2, 3):
            raise ValueError(f"fmi_version: must be 2 or 3, got {fmi_version!r}")
        self.fmi_version = int(fmi_version)
        self._tmp = tempfile.mkdtemp(prefix="pdnn_fmu_backend_")
        self._inst = {}
        self._boards = {}  # (k, n) -> [the export's Board, kappa, the FMU's tol, LVI programmed last]

    def instance(self, lvi):
        """The FMU instance for this LVI's size: exported, compiled and instantiated on first
        use (so a caller can pay the one-time build before its timed loop)."""
        from pdnn_circuit.export.fmu.writer import export_fmu
        from pdnn_circuit.export.fmu.runner import FMUInstance

        key = (lvi.k, lvi.n)
        if key not in self._inst:
            if self.cache is None:
                path = os.path.join(self._tmp, f"pdnn_k{lvi.k}.fmu")
                board = export_fmu(lvi, path, fmi_version=self.fmi_version, circuit=self.spec, seed=self.seed,
                                   tol=self.tol, programming=self.programming).board
            else:
                from pdnn_circuit.circuit.emulator import prepare

                board = prepare(lvi, self.spec, seed=self.seed, programming=self.programming)
                path = self.cache.fmu(lvi, board, self.tol, self.fmi_version)
            kappa = closed_loop_kappa(self.spec, board.lvi)
            # the FMU's quiescence test is on its programmed state (fixed at instantiation)
            tol = board.quiescence_tol(self.tol)
            self._boards[key] = [board, kappa, tol, None]
            params = {"tol": tol, "kappa": kappa}
            if self.cache is not None:  # a kept FMU: every parameter from this backend's spec
                from pdnn_circuit.native.header import PARAMETERS, parameter_values

                params = {p[0]: v for p, v in zip(PARAMETERS, parameter_values(board.spec, kappa, tol))}
            self._inst[key] = FMUInstance(path, params=params, name=f"pdnn_k{lvi.k}")
        return self._inst[key]

    def programmed(self, lvi):
        """The FMU's board programmed with a sample's LVI (problem units) as its export
        programs: ``.lvi`` the FMU's inputs, ``.unscale`` its read-out."""
        self.instance(lvi)
        base, kappa = self._boards[(lvi.k, lvi.n)][:2]
        return base.programmed(lvi, kappa)

    def solve(self, problem: MPCProblem, record=None) -> SampleResult:
        from pdnn_circuit.circuit.emulator import program

        t0 = time.perf_counter()
        rec = self.record if record is None else bool(record)
        lvi = problem.qp.to_lvi()
        fmu = self.instance(lvi)
        board = self.programmed(lvi)
        fmu.program(board.lvi)
        tau = problem.config.tau
        ts = ds = programmed = None
        used = 0.0
        if rec:  # sub-steps for the figure: d at every communication point until settled
            programmed = self._programmed(board, fmu.d)
            ts, ds, used = fmu.step_recording(self.sub_step * self.spec.lam, tau, self.max_sub)
        fmu.step(tau - used)
        self._boards[(lvi.k, lvi.n)][3] = board.lvi
        dt, residual, settle, rate, settled = fmu.outputs()
        if np.isfinite(self.spec.rail):  # nets can sit at the rails only where there are rails
            status, clipped = rest_status(program(board), dt, bool(settled))
        else:
            status, clipped = ("solved" if settled else "not_settled"), []
        d = board.unscale(dt)
        if board.lvi is not lvi:  # the FMU's residual is the programmed LVI's: the problem's here
            residual = lvi.residual(d)
        return SampleResult(du=d[:problem.qp.n].copy(), status=status, clipped=clipped,
                            settle_time=settle if settled else np.nan, residual=residual, rate=rate,
                            wall_time=time.perf_counter() - t0,
                            t=np.asarray(ts) if rec else None,
                            d=board.unscale(np.asarray(ds)) if rec else None, programmed=programmed)

    def _programmed(self, board, d0) -> Programmed:
        """The FMU's board (the realisation its export drew: same LVI size, spec and seed),
        this sample's LVI, κ and start ``d0`` (problem units) — and, with summer poles, the
        summer outputs the FMU carries over: at rest for the previous programming at ``d0``."""
        from pdnn_circuit.circuit.emulator import program

        _, kappa, tol, prev = self._boards[(board.k, board.n)]
        real = board.real
        d0 = np.array(d0, dtype=float)
        y0 = None
        if real.has_bandwidth and prev is not None:
            y0 = program(real, prev, kappa).initial_state(d0)[0]
        T = None if board.programming == "raw" else board.equilibration.T
        return Programmed(real, board.lvi, kappa, d0, tol, y0, T=T)

    def close(self) -> None:
        for inst in self._inst.values():
            inst.close()
        self._inst.clear()
        shutil.rmtree(self._tmp, ignore_errors=True)

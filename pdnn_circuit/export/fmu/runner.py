"""Run an exported PDNN FMU (FMI 2 co-simulation) through fmpy by variable name.

:class:`FMUInstance` is the one place where this package calls an FMU: it resolves
names (``M[i,j]``, ``p[i]``, ``d[i]``, ``settle_time`` …) to value references once,
collects the FMU's log messages, and turns an FMI error status into a ``RuntimeError``
that carries them.
"""

from __future__ import annotations

import ctypes
import shutil

import numpy as np

__all__ = ["FMUInstance", "fmi2_callbacks", "pack_inputs"]

from pdnn_circuit.native.header import pack_inputs

def fmi2_callbacks(logger):
    """FMI 2 callback functions: ``logger(env, instance, status, category, message)`` and
    libc's ``calloc``/``free`` for memory. Keep the returned object alive as long as the
    instance (it holds the ctypes function pointers)."""
    from fmpy.fmi2 import (fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                           fmi2CallbackFunctions, fmi2CallbackLoggerTYPE)

    cb = fmi2CallbackFunctions()
    cb._keep = fmi2CallbackLoggerTYPE(logger)
    cb.logger = cb._keep
    libc = ctypes.CDLL(None)
    libc.calloc.restype = ctypes.c_void_p
    libc.calloc.argtypes = [ctypes.c_size_t, ctypes.c_size_t]
    libc.free.argtypes = [ctypes.c_void_p]
    cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(libc.calloc)
    cb.freeMemory = fmi2CallbackFreeMemoryTYPE(libc.free)
    return cb


class FMUInstance:
    """An instantiated, initialised PDNN FMU.

    Parameters
    ----------
    path : str — the ``.fmu``
    params : dict — parameter values to set during initialisation (``tol``, ``kappa`` …)
    name : str — instance name
    """

    def __init__(self, path, params=None, name="pdnn"):
        from fmpy import extract, read_model_description
        from fmpy.fmi2 import FMU2Slave

        self.md = read_model_description(str(path))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.k = next(int(v.start) for v in self.md.modelVariables if v.name == "k")
        self._dir = extract(str(path))
        self.messages = []

        def logger(env, inst, status, cat, msg):
            self.messages.append(msg.decode(errors="replace"))

        self._cb = cb = fmi2_callbacks(logger)
        self._slave = FMU2Slave(guid=self.md.guid, unzipDirectory=self._dir,
                                modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=name)
        self._slave.instantiate(callbacks=cb)
        self.t = 0.0
        k = self.k
        self._vr_M = [self.vr[f"M[{i + 1},{j + 1}]"] for i in range(k) for j in range(k)]
        self._vr = {fam: [self.vr[f"{fam}[{i + 1}]"] for i in range(k)] for fam in ("p", "lo", "hi", "d")}
        # the per-sample calls go straight to the C functions with ctypes arrays built once
        # (fmpy's setReal/getReal convert Python lists element by element)
        from fmpy.fmi2 import fmi2Boolean, fmi2Real, fmi2ValueReference

        vin = self._vr_M + self._vr["p"] + self._vr["lo"] + self._vr["hi"]
        self._in_vr = (fmi2ValueReference * len(vin))(*vin)
        self._in = np.empty(len(vin))
        self._in_ptr = self._in.ctypes.data_as(ctypes.POINTER(fmi2Real))
        vout = self._vr["d"] + [self.vr[n] for n in ("residual", "settle_time", "convergence_rate")]
        self._out_vr = (fmi2ValueReference * len(vout))(*vout)
        self._out = np.empty(len(vout))
        self._out_ptr = self._out.ctypes.data_as(ctypes.POINTER(fmi2Real))
        self._settled_vr = (fmi2ValueReference * 1)(self.vr["settled"])
        self._settled = (fmi2Boolean * 1)()
        self._call(self._slave.setupExperiment, startTime=0.0)
        self._call(self._slave.enterInitializationMode)
        for key, val in (params or {}).items():
            self._call(self._slave.setReal, [self.vr[key]], [float(val)])
        self._call(self._slave.exitInitializationMode)

    def _call(self, fn, *args, **kw):
        try:
            return fn(*args, **kw)
        except Exception as exc:  # fmpy raises on fmi2Error/fmi2Fatal
            detail = "; ".join(self.messages[-3:])
            raise RuntimeError(f"FMU call {getattr(fn, '__name__', fn)} failed: {exc}"
                               + (f" ({detail})" if detail else "")) from None

    def program(self, lvi) -> None:
        """Set the inputs ``M, p, lo, hi`` from an LVI (±inf thresholds as ±1e30), in one call."""
        buf = pack_inputs(lvi, self._in)
        s = self._slave
        self._call(s.fmi2SetReal, s.component, self._in_vr, len(buf), self._in_ptr)

    def outputs(self):
        """``(d, residual, settle_time, convergence_rate, settled)`` in two calls."""
        s = self._slave
        self._call(s.fmi2GetReal, s.component, self._out_vr, len(self._out), self._out_ptr)
        self._call(s.fmi2GetBoolean, s.component, self._settled_vr, 1, self._settled)
        o = self._out
        k = self.k
        return o[:k].copy(), float(o[k]), float(o[k + 1]), float(o[k + 2]), bool(self._settled[0])

    def step(self, h: float) -> None:
        """One communication step of ``h`` seconds."""
        self._call(self._slave.doStep, self.t, h)
        self.t += h

    def step_recording(self, h: float, horizon: float, max_steps: int):
        """Communication steps of ``h`` seconds, recording ``d`` at each point, until settled,
        until the next step would reach ``horizon`` seconds, or ``max_steps`` steps.

        Returns ``(ts, ds, used)``: the times (s, from the start of this call, 0 first), the
        outputs ``d`` there (problem units) and the time used (s).
        """
        ts, ds, used = [0.0], [self.d], 0.0
        for _ in range(int(max_steps)):
            if used + h >= horizon:
                break
            self.step(h)
            used += h
            d, _, _, _, settled = self.outputs()
            ts.append(used)
            ds.append(d)
            if settled:
                break
        return ts, ds, used

    @property
    def d(self) -> np.ndarray:
        return self.outputs()[0]

    def real(self, name: str) -> float:
        return float(self._slave.getReal([self.vr[name]])[0])

    def integer(self, name: str) -> int:
        """An Integer variable (``steps``, ``k`` …) by name."""
        return int(self._call(self._slave.getInteger, [self.vr[name]])[0])

    @property
    def settled(self) -> bool:
        return bool(self._slave.getBoolean([self.vr["settled"]])[0])

    def close(self) -> None:
        try:
            self._slave.terminate()
            self._slave.freeInstance()
        finally:
            shutil.rmtree(self._dir, ignore_errors=True)

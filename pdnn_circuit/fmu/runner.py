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

__all__ = ["FMUInstance"]

_BIG = 1e30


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
        from fmpy.fmi2 import (FMU2Slave, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                               fmi2CallbackFunctions, fmi2CallbackLoggerTYPE)

        self.md = read_model_description(str(path))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.k = next(int(v.start) for v in self.md.modelVariables if v.name == "k")
        self._dir = extract(str(path))
        self.messages = []

        def logger(env, inst, status, cat, msg):
            self.messages.append(msg.decode(errors="replace"))

        cb = fmi2CallbackFunctions()
        self._logger = fmi2CallbackLoggerTYPE(logger)
        cb.logger = self._logger
        libc = ctypes.CDLL(None)
        libc.calloc.restype = ctypes.c_void_p
        libc.calloc.argtypes = [ctypes.c_size_t, ctypes.c_size_t]
        libc.free.argtypes = [ctypes.c_void_p]
        cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(libc.calloc)
        cb.freeMemory = fmi2CallbackFreeMemoryTYPE(libc.free)
        self._cb = cb
        self._slave = FMU2Slave(guid=self.md.guid, unzipDirectory=self._dir,
                                modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=name)
        self._slave.instantiate(callbacks=cb)
        self.t = 0.0
        k = self.k
        self._vr_M = [self.vr[f"M[{i + 1},{j + 1}]"] for i in range(k) for j in range(k)]
        self._vr = {fam: [self.vr[f"{fam}[{i + 1}]"] for i in range(k)] for fam in ("p", "lo", "hi", "d")}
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
        """Set the inputs ``M, p, lo, hi`` from an LVI (±inf thresholds as ±1e30)."""
        s = self._slave
        self._call(s.setReal, self._vr_M, list(np.asarray(lvi.M, float).reshape(-1)))
        self._call(s.setReal, self._vr["p"], list(np.asarray(lvi.p, float)))
        self._call(s.setReal, self._vr["lo"], list(np.maximum(lvi.lo, -_BIG)))
        self._call(s.setReal, self._vr["hi"], list(np.minimum(lvi.hi, _BIG)))

    def step(self, h: float) -> None:
        """One communication step of ``h`` seconds."""
        self._call(self._slave.doStep, self.t, h)
        self.t += h

    @property
    def d(self) -> np.ndarray:
        return np.array(self._slave.getReal(self._vr["d"]))

    def real(self, name: str) -> float:
        return float(self._slave.getReal([self.vr[name]])[0])

    @property
    def settled(self) -> bool:
        return bool(self._slave.getBoolean([self.vr["settled"]])[0])

    def close(self) -> None:
        try:
            self._slave.terminate()
            self._slave.freeInstance()
        finally:
            shutil.rmtree(self._dir, ignore_errors=True)

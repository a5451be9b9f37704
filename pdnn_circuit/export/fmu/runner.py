"""Run an exported PDNN FMU (FMI 2 or FMI 3 co-simulation) through fmpy by variable name.

:class:`FMUInstance` is the one place where this package calls an FMU: it resolves
names (FMI 2: ``M[i,j]``, ``p[i]``, ``d[i]``; FMI 3: the arrays ``M``, ``p``, ``d``; and
``settle_time`` …) to value references once, collects the FMU's log messages, and turns an
FMI error status into a ``RuntimeError`` that carries them.
"""

from __future__ import annotations

import ctypes
import re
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
    """An instantiated, initialised PDNN FMU, FMI 2 or FMI 3 (read from its modelDescription).

    Both versions are driven alike: all ``k² + 3k`` inputs set in one call, ``d`` and the
    scalar outputs read in one call. FMI 3 is the one to use at large k: its
    modelDescription has 38 variables whatever k, while FMI 2's has k² + 5k + 31, which
    fmpy's ``read_model_description`` takes seconds to read at k ≥ 240 (docs/fmu.md, "Large k").

    Parameters
    ----------
    path : str — the ``.fmu``
    params : dict — parameter values to set during initialisation (``tol``, ``kappa`` …)
    name : str — instance name
    model_description : fmpy ModelDescription, optional — of ``path``, when the caller has
        read it already (at large k reading an FMI 2 description takes seconds)

    Attributes
    ----------
    md : fmpy ModelDescription; fmi_version : int — 2 or 3; k : int — neurons
    vr : dict — variable name → value reference
    messages : list of str — what the FMU logged
    """

    def __init__(self, path, params=None, name="pdnn", model_description=None):
        from fmpy import extract, read_model_description

        self.md = read_model_description(str(path)) if model_description is None else model_description
        self.fmi_version = 3 if str(self.md.fmiVersion).startswith("3") else 2
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self._type = {v.name: v.type for v in self.md.modelVariables}
        self.k = k = next(int(v.start) for v in self.md.modelVariables if v.name == "k")
        self._dir = extract(str(path))
        self.messages = []
        self.t = 0.0
        kw = dict(guid=self.md.guid, unzipDirectory=self._dir, modelIdentifier=self.md.coSimulation.modelIdentifier,
                  instanceName=name)
        # the per-sample calls go straight to the C functions with ctypes arrays built once
        # (fmpy's setReal/getReal convert Python lists element by element)
        if self.fmi_version == 3:
            from fmpy.fmi3 import FMU3Slave, fmi3Boolean, fmi3Float64, fmi3ValueReference

            def log3(env, status, cat, msg):
                self.messages.append(msg.decode(errors="replace"))

            self._slave = FMU3Slave(**kw)
            self._instantiate(logMessage=log3)
            vin = [self.vr[a] for a in ("M", "p", "lo", "hi")]
            vout = [self.vr[a] for a in ("d", "residual", "settle_time", "convergence_rate")]
            real, boolean, vref = fmi3Float64, fmi3Boolean, fmi3ValueReference
            self._set, self._get, self._get_bool = (self._slave.fmi3SetFloat64, self._slave.fmi3GetFloat64,
                                                    self._slave.fmi3GetBoolean)
        else:
            from fmpy.fmi2 import FMU2Slave, fmi2Boolean, fmi2Real, fmi2ValueReference

            def logger(env, inst, status, cat, msg):
                self.messages.append(msg.decode(errors="replace"))

            self._cb = cb = fmi2_callbacks(logger)
            self._slave = FMU2Slave(**kw)
            self._instantiate(callbacks=cb)
            vin = [self.vr[f"M[{i + 1},{j + 1}]"] for i in range(k) for j in range(k)]
            vin += [self.vr[f"{fam}[{i + 1}]"] for fam in ("p", "lo", "hi") for i in range(k)]
            vout = [self.vr[f"d[{i + 1}]"] for i in range(k)]
            vout += [self.vr[n] for n in ("residual", "settle_time", "convergence_rate")]
            real, boolean, vref = fmi2Real, fmi2Boolean, fmi2ValueReference
            self._set, self._get, self._get_bool = (self._slave.fmi2SetReal, self._slave.fmi2GetReal,
                                                    self._slave.fmi2GetBoolean)
        self._in_vr = (vref * len(vin))(*vin)
        self._in = np.empty(k * k + 3 * k)
        self._in_ptr = self._in.ctypes.data_as(ctypes.POINTER(real))
        self._out_vr = (vref * len(vout))(*vout)
        self._out = np.empty(k + 3)
        self._out_ptr = self._out.ctypes.data_as(ctypes.POINTER(real))
        self._settled_vr = (vref * 1)(self.vr["settled"])
        self._settled = (boolean * 1)()
        if self.fmi_version == 3:
            self._call(self._slave.enterInitializationMode, startTime=0.0)
        else:
            self._call(self._slave.setupExperiment, startTime=0.0)
            self._call(self._slave.enterInitializationMode)
        for key, val in (params or {}).items():
            self.set_parameter(key, val)
        self._call(self._slave.exitInitializationMode)

    def _instantiate(self, **kw):
        try:
            self._call(self._slave.instantiate, **kw)
        except RuntimeError:  # refused (a foreign board resource, a wrong token …): nothing to free but the library
            self._slave.freeLibrary()
            shutil.rmtree(self._dir, ignore_errors=True)
            raise

    def set_parameter(self, name: str, value) -> None:
        """Set a parameter (``tol``, ``kappa``, ``max_steps`` …) by name: during
        initialisation only (all the FMU's parameters are ``fixed``)."""
        if name not in self.vr:
            raise ValueError(f"params: the FMU has no variable {name!r}")
        s, vr, typ = self._slave, [self.vr[name]], self._type[name]
        if self.fmi_version == 3:
            if typ == "Float64":
                self._call(s.setFloat64, vr, [float(value)])
            else:
                self._call(s.setInt32, vr, [int(value)])
        elif typ == "Real":
            self._call(s.setReal, vr, [float(value)])
        else:
            self._call(s.setInteger, vr, [int(value)])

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
        c = self._slave.component
        if self.fmi_version == 3:  # four array variables, k² + 3k values
            self._call(self._set, c, self._in_vr, len(self._in_vr), self._in_ptr, len(buf))
        else:
            self._call(self._set, c, self._in_vr, len(buf), self._in_ptr)

    def outputs(self):
        """``(d, residual, settle_time, convergence_rate, settled)`` in two calls."""
        c = self._slave.component
        if self.fmi_version == 3:
            self._call(self._get, c, self._out_vr, len(self._out_vr), self._out_ptr, len(self._out))
            self._call(self._get_bool, c, self._settled_vr, 1, self._settled, 1)
        else:
            self._call(self._get, c, self._out_vr, len(self._out), self._out_ptr)
            self._call(self._get_bool, c, self._settled_vr, 1, self._settled)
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
        """A Real (FMI 3: Float64) value by name: a scalar variable (``rail``, ``tol`` …) or,
        in either version, an element by its FMI 2 name (``M[i,j]``, ``p[i]``, ``d[i]``, 1-based;
        FMI 3 reads the array variable and picks the element)."""
        if self.fmi_version == 2:
            return float(self._call(self._slave.getReal, [self.vr[name]])[0])
        if name in self.vr:
            return float(self._call(self._slave.getFloat64, [self.vr[name]])[0])
        m = re.fullmatch(r"(M)\[(\d+),(\d+)\]|(p|lo|hi|d)\[(\d+)\]", name)
        if m is None:
            raise KeyError(name)
        k = self.k
        base = m.group(1) or m.group(4)
        i, j = (int(m.group(2)), int(m.group(3))) if m.group(1) else (int(m.group(5)), 1)
        if not (1 <= i <= k and 1 <= j <= (k if m.group(1) else 1)):
            raise KeyError(name)
        size = k * k if m.group(1) else k
        values = self._call(self._slave.getFloat64, [self.vr[base]], nValues=size)
        return float(values[(i - 1) * k + j - 1] if m.group(1) else values[i - 1])

    def integer(self, name: str) -> int:
        """An integer variable (``steps``, ``k`` …) by name."""
        s = self._slave
        if self.fmi_version == 3:
            get = s.getInt64 if self._type[name] == "Int64" else s.getInt32
        else:
            get = s.getInteger
        return int(self._call(get, [self.vr[name]])[0])

    @property
    def settled(self) -> bool:
        return bool(self._call(self._slave.getBoolean, [self.vr["settled"]])[0])

    def close(self) -> None:
        """Terminate and free the instance and remove its unpacked folder."""
        try:
            self._slave.terminate()
            self._slave.freeInstance()
        finally:
            shutil.rmtree(self._dir, ignore_errors=True)

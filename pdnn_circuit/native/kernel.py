"""The compiled circuit core through ctypes: the FMUs' ``model.c``, without FMI.

The FMUs compile the circuit core (``pdnn_circuit/native/model.c``) and read one board's
structure and unit draws ξ from their binary resource. Here the same ``model.c`` is compiled
with a small C API (``native/kernel_api.c``), and the structure (sizes, multiplier masks),
the boards' ξ, the parameters and the inputs are passed at run time. So one shared library
serves every netlist structure of a size k, circuit spec, seed and QP; it is cached on disk under the content hash of its sources (in the
per-user cache folder, see :func:`kernel_cache_dir`; loaded only after its owner,
permissions and SHA-256 are checked) and built with the
FMUs' flags (``-O3 -Wall -Wextra -Werror -std=c99``) plus ``-march=native
-ffp-contract=off``: this library never leaves the machine (the CPU's identity is part of
its hash), so it may use the CPU's vector units, and with contraction off it computes
the same doubles as the portable FMU binary (``tests/native/test_kernel.py`` checks bit for bit).
Set ``PDNN_KERNEL_PORTABLE=1`` for the FMUs' flags alone.

* :class:`CircuitKernel` — one board, programmed and stepped like an FMU instance
  (``program``, ``step``, ``outputs``), without the FMI calls' overhead.
* :func:`run_boards` — ``B`` boards (e.g. a Monte Carlo batch from
  :func:`~pdnn_circuit.circuit.realization.realize`) with one problem, in one C call per thread.
  Each board is integrated on its own (its own step sizes), from ``d = 0``, until quiescent.
* ``CircuitKernel(..., profile=True)`` — the profiling build (``-DPDNN_PROFILE``, cached
  apart, the same results): :meth:`CircuitKernel.profile` gives a :class:`KernelProfile`,
  the counts and times of the stiff integrator's parts measured in C (docs/kernel.md).

Example
-------
>>> from pdnn_circuit.examples import example_problem
>>> from pdnn_circuit.kernel import CircuitKernel
>>> ker = CircuitKernel(example_problem("paper-circle"), circuit="typical", seed=0)
>>> out = ker.solve(example_problem("paper-circle").to_lvi())
>>> out.settled, out.d[:2]                                       # doctest: +SKIP
"""

from __future__ import annotations

import ctypes
import hashlib
import os
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import numpy as np

from pdnn_circuit.native.cache import (CACHE_ENV, UnsafeCache, cache_dir, cached_build, cached_object, compiler_identity,
                                       find_compiler, user_cache_dir)
from pdnn_circuit.native.constants import (API_RETURNS, HEADER_NAME, KERNEL_OUTPUTS, KERNEL_STATE_OUTPUTS,
                                           PROFILE_COUNTERS, PROFILE_FIELDS, PROFILE_HEADER_NAME, SHARED_SOURCE,
                                           constants_header, profile_header, shared_source_inputs)
from pdnn_circuit.native.header import CFLAGS, pack_inputs, parameter_values, size_defines, source, structure_arrays

__all__ = ["CircuitKernel", "KernelOutputs", "KernelProfile", "KernelLibrary", "load_kernel", "board_draws",
           "run_boards", "kernel_cache_dir", "user_cache_dir", "UnsafeCache", "CACHE_ENV"]

_SOURCES = ("model.h", "stiff.h", "model.c", "stiff.c", "kernel_api.c")
_C_FILES = ("model.c", "stiff.c", "kernel_api.c")
_PROFILE_SOURCES = ("profile.c", "profile.h")
_PROFILE_C_FILES = ("model.c", "profile.c", "kernel_api.c")  # profile.c includes stiff_profiled.c
_PROFILE_FLAG = "-DPDNN_PROFILE"
_PROFILE_ANCHOR = "\ndouble pdnn_stiff_step("
_NATIVE_FLAGS = ("-march=native", "-ffp-contract=off")


def _cpu_identity() -> str:
    """What ``-march=native`` depends on: the CPU's model and feature flags."""
    import platform

    ident = platform.machine() + " " + platform.processor()
    try:
        with open("/proc/cpuinfo") as fh:
            for line in fh:
                if line.startswith(("model name", "flags", "Features")):
                    ident += "\n" + line.strip()
                    if line.startswith(("flags", "Features")):
                        break
    except OSError:
        pass
    return ident


def _kernel_flags() -> tuple:
    if os.environ.get("PDNN_KERNEL_PORTABLE"):
        return tuple(CFLAGS)
    return tuple(CFLAGS) + _NATIVE_FLAGS
_LOCK = threading.Lock()
_LIBS: dict = {}
_KEYS: dict = {}  # (compiler flags, compiler) -> cache key of the library built with them
_DP = ctypes.POINTER(ctypes.c_double)


KERNEL_CACHE = "kernels"
"""The cache sub-folder of the compiled kernels (:func:`pdnn_circuit.native.cache.cached_build`)."""


def kernel_cache_dir() -> str:
    """Where compiled kernels are kept: ``kernels/`` in :func:`user_cache_dir`.

    :func:`load_kernel` uses it only when it and the folders it creates (the cache folder
    and ``kernels/``, mode 0700) are owned by the user and not writable by group or
    others, and no folder above them is writable by others (unless sticky, as ``/tmp``)
    or owned by another user than root; otherwise it warns and uses a private temporary
    folder for the process.
    """
    return cache_dir(KERNEL_CACHE)


def _ptr(a: np.ndarray):
    return a.ctypes.data_as(_DP)


def _profiled_stiff(text: str) -> str:
    """``stiff.c`` for the profiling build: ``profile.h`` (the timed wrappers of its static
    functions) included just before ``pdnn_stiff_step``, whose calls then go through them."""
    if text.count(_PROFILE_ANCHOR) != 1:
        raise RuntimeError("stiff.c: the profiling build needs exactly one definition line "
                           f"{_PROFILE_ANCHOR.strip()!r}...) to place its wrappers before")
    at = text.index(_PROFILE_ANCHOR) + 1
    return (text[:at] + '#include "profile.h" /* the profiling build: timed wrappers of the functions above */\n'
            + text[at:])


class KernelLibrary:
    """The compiled core for one netlist structure (see :func:`load_kernel`); ``profile``:
    the profiling build (``pdnn_profile_read``, ``pdnn_profile_reset``)."""

    def __init__(self, path: str, k: int, n: int, profile: bool = False):
        lib = ctypes.CDLL(path)
        vp, ci, cd, cc = ctypes.c_void_p, ctypes.c_int, ctypes.c_double, ctypes.c_char_p
        ip = ctypes.POINTER(ctypes.c_int)
        up = ctypes.c_char_p
        lib.pdnn_k_info.argtypes = [ip, ip, ip]
        lib.pdnn_k_info.restype = ci
        lib.pdnn_k_new.restype = vp
        lib.pdnn_k_new.argtypes = [ci, ci, up, up, up, up, _DP, cc, ci]
        lib.pdnn_k_free.argtypes = [vp]
        lib.pdnn_k_free.restype = None
        lib.pdnn_k_set_parameters.argtypes = [vp, _DP, ci, cc, ci]
        lib.pdnn_k_set_parameters.restype = ci
        lib.pdnn_k_set_board.argtypes = [vp, _DP]
        lib.pdnn_k_set_board.restype = None
        lib.pdnn_k_set_inputs.argtypes = [vp, _DP, cc, ci]
        lib.pdnn_k_set_inputs.restype = ci
        lib.pdnn_k_discharge.argtypes = [vp]
        lib.pdnn_k_discharge.restype = None
        lib.pdnn_k_step.argtypes = [vp, cd, cc, ci]
        lib.pdnn_k_step.restype = ci
        lib.pdnn_k_outputs.argtypes = [vp, _DP, _DP]
        lib.pdnn_k_outputs.restype = None
        lib.pdnn_k_batch.argtypes = [vp, _DP, ci, _DP, _DP, ci, ci, cd, _DP, _DP, _DP, ip, cc, ci]
        lib.pdnn_k_batch.restype = ci
        lib.pdnn_k_start.argtypes = [vp, _DP, cc, ci]
        lib.pdnn_k_start.restype = ci
        lib.pdnn_k_advance.argtypes = [vp, cd, ci, ci, _DP, cc, ci]
        lib.pdnn_k_advance.restype = ci
        lib.pdnn_k_advance_points.argtypes = [vp, _DP, cd, ci, ci, ci, cd, ci, _DP, _DP, _DP, ip, cc, ci]
        lib.pdnn_k_advance_points.restype = ci
        lib.pdnn_k_state.argtypes = [vp, _DP, _DP]
        lib.pdnn_k_state.restype = None
        lib.pdnn_k_rate_points.argtypes = [vp, _DP, _DP, ci]
        lib.pdnn_k_rate_points.restype = ci
        if profile:
            lib.pdnn_profile_read.argtypes = [_DP, ci]
            lib.pdnn_profile_read.restype = ci
            lib.pdnn_profile_reset.argtypes = []
            lib.pdnn_profile_reset.restype = None
        self.profile = bool(profile)
        a, b, npar = ci(), ci(), ci()
        lib.pdnn_k_info(ctypes.byref(a), ctypes.byref(b), ctypes.byref(npar))
        nxi = a.value * k * k + b.value * k
        self.nxi_coefficients = (a.value, b.value)
        self.lib, self.path, self.k, self.n, self.nxi, self.npar = lib, path, k, n, nxi, npar.value

    def sized(self, k: int, n: int) -> "KernelLibrary":
        """This library with the sizes ``k``, ``n`` of a structure (the same shared library)."""
        if (k, n) == (self.k, self.n):
            return self
        out = object.__new__(KernelLibrary)
        out.__dict__.update(self.__dict__)
        a, b = self.nxi_coefficients
        out.k, out.n, out.nxi = k, n, a * k * k + b * k
        return out

    def new(self, board):
        """A C kernel handle of the board's structure (free it with ``lib.pdnn_k_free``)."""
        st = structure_arrays(board)
        msg = ctypes.create_string_buffer(512)
        h = self.lib.pdnn_k_new(int(st["k"]), int(st["n"]), st["maskA"].tobytes(), st["maskB"].tobytes(),
                                st["hasMd"].tobytes(), st["hasMTe"].tobytes(), _ptr(st["n_inputs"]), msg, 512)
        if not h:
            raise MemoryError(f"pdnn_k_new: {msg.value.decode(errors='replace')}")
        return h


def load_kernel(board, cc=None, profile: bool = False) -> KernelLibrary:
    """The compiled kernel for a board's number of neurons k (a lowered
    :class:`~pdnn_circuit.circuit.board.Board`; the library serves every structure, board
    and spec of that k: they are passed at run time, :meth:`KernelLibrary.new`; it is
    specialised for k up to :data:`~pdnn_circuit.native.header.FIXED_K_MAX`,
    ``-DPDNN_FIXED_K``, so that the compiler knows the short loops' trip counts; one library
    serves every larger k), built on first use and cached on
    disk (content hash of ``pdnn_constants.h``, the C sources and the flags) and in memory.

    The disk cache is :func:`kernel_cache_dir` (checked as described there). A cached
    library is loaded only when it is a regular file of this user, not writable by group
    or others, and its SHA-256 equals the one written beside it (``.so.sha256``) when it
    was built; otherwise it is rebuilt, with a warning.

    ``profile=True``: the profiling build (``-DPDNN_PROFILE``; its own cache key), whose
    stiff integrator counts and times its parts (:class:`KernelProfile`); it computes the
    same doubles as the normal build, which it leaves unchanged (``profile.c`` beside this
    module compiles a copy of ``stiff.c`` with timed wrappers of its parts)."""
    if not isinstance(profile, bool):
        raise ValueError(f"profile: must be True or False, got {profile!r}")
    net = board.structure()
    base = _kernel_flags() + ((_PROFILE_FLAG,) if profile else ())
    flags = base + size_defines(net.k)  # a build per small size: constant trip counts
    exe = find_compiler(cc, "use the compiled kernel")
    with _LOCK:  # the sources do not change while the process runs: hash them once per flags and compiler
        key = _KEYS.get((flags, exe))
        if key is not None and key in _LIBS:
            return _LIBS[key].sized(net.k, net.n)
    sources = {name: source(name) for name in _SOURCES}
    sources[HEADER_NAME] = constants_header()
    if profile:
        sources.update({name: source(name) for name in _PROFILE_SOURCES})
        sources[PROFILE_HEADER_NAME] = profile_header()
        sources["stiff_profiled.c"] = _profiled_stiff(sources["stiff.c"])
    digest = hashlib.sha256(" ".join(flags).encode() + b"\0" + compiler_identity(exe).encode())
    if _NATIVE_FLAGS[0] in flags:
        digest.update(_cpu_identity().encode())
    for name in sorted(sources):
        digest.update(name.encode() + b"\0" + sources[name].encode() + b"\0")
    key = digest.hexdigest()[:24]
    with _LOCK:
        _KEYS[(flags, exe)] = key
        if key in _LIBS:
            return _LIBS[key].sized(net.k, net.n)
        files = _PROFILE_C_FILES if profile else _C_FILES
        so = cached_build(KERNEL_CACHE, f"pdnn_kernel_{key}.so", lambda tmp: _build(sources, flags, tmp, exe, files, base),
                          "kernel")
        # the folder is private (checked by cached_build), so the checked file is the one dlopen maps
        lib = KernelLibrary(so, net.k, net.n, profile=profile)
        _LIBS[key] = lib
        return lib.sized(net.k, net.n)


def _build(sources: dict, flags: tuple, tmp: str, exe: str, files=_C_FILES, base_flags=None) -> str:
    """Compile the kernel with the compiler ``exe`` in the private folder ``tmp``; the library's path. The size-independent
    source :data:`SHARED_SOURCE` is linked as the object cached for ``base_flags`` (the flags
    without the size define; :func:`~pdnn_circuit.native.cache.cached_object`)."""
    import subprocess

    for name, text in sources.items():
        with open(os.path.join(tmp, name), "w") as fh:
            fh.write(text)
    out = os.path.join(tmp, "kernel.so")

    def attempt(flags, base_flags):
        inputs = [os.path.join(tmp, f) for f in files]
        if base_flags is not None and SHARED_SOURCE in files:  # -march=native: the object is this CPU's too
            cpu = _cpu_identity() if _NATIVE_FLAGS[0] in base_flags else ""
            inputs[files.index(SHARED_SOURCE)] = cached_object(KERNEL_CACHE, exe, base_flags, SHARED_SOURCE,
                                                               shared_source_inputs(sources), extra_key=cpu)
        cmd = [exe, *flags, "-I", tmp, "-o", out, *inputs, "-lm"]
        return subprocess.run(cmd, capture_output=True, text=True), cmd

    try:
        res, cmd = attempt(flags, base_flags)
    except RuntimeError:  # the shared object did not compile
        if _NATIVE_FLAGS[0] not in flags:
            raise
        res = cmd = None
    if (res is None or res.returncode != 0) and _NATIVE_FLAGS[0] in flags:  # a compiler without -march=native
        def portable(fl):
            return None if fl is None else tuple(f for f in fl if f not in _NATIVE_FLAGS)
        res, cmd = attempt(portable(flags), portable(base_flags))
    if res.returncode != 0:
        raise RuntimeError(f"compiling the kernel failed:\n{' '.join(cmd)}\n{res.stderr}")
    return out


def board_draws(real) -> np.ndarray:
    """The unit draws ξ of every board of a realisation, ``(B, 6k² + 16k)``, in the order of
    the C struct ``PdnnXi`` (that of :func:`~pdnn_circuit.circuit.realization.realize`)."""
    return real.draws()


def _inputs(lvi) -> np.ndarray:
    return pack_inputs(lvi)


def _parameters(spec, kappa, tol, integrator="auto") -> np.ndarray:
    return np.ascontiguousarray(parameter_values(spec, kappa, tol, integrator), dtype=float)


@dataclass
class KernelOutputs:
    """What the kernel reports after a step (the FMU's outputs).

    d : ndarray (k,) — integrator outputs, problem units; residual : float — projection
    residual of the programmed LVI; settle_time : float — s (time since the inputs changed
    while not settled); settled : bool; convergence_rate : float — 1/s (nan: too few
    points); steps : int — ODE steps since creation; t : float — kernel time, s
    """

    d: np.ndarray
    residual: float
    settle_time: float
    settled: bool
    convergence_rate: float
    steps: int
    t: float


@dataclass
class KernelProfile:
    """What the profiling build's stiff integrator did in the profiled calls of a
    :class:`CircuitKernel` (``profile=True``; :meth:`CircuitKernel.profile`).

    Attributes
    ----------
    k : int — neurons; n_states : int — states, the order of the LU
    counts : dict — per counter of :data:`pdnn_circuit.native.constants.PROFILE_COUNTERS`:
        ``stiff`` steps (attempts), full ``jacobian`` s, rank ``update`` s (``update_rank``: the
        ranks they added), ``lu`` factorisations, stage ``solve`` s, ``rhs`` evaluations in
        the stiff integrator (``rhs_jacobian``: those in Jacobians and updates)
    cpu, wall : dict — the counters' thread CPU and monotonic seconds (inclusive: a
        Jacobian's rhs evaluations count in ``jacobian`` and in ``rhs``; none for ``update_rank``)
    calls : int — profiled kernel calls (:meth:`CircuitKernel.step`)
    call_cpu, call_wall : float — their thread CPU and wall seconds, s (measured around the C call)
    steps : int — ODE step attempts in them, explicit and stiff
    """

    k: int
    n_states: int
    counts: dict
    cpu: dict
    wall: dict
    calls: int
    call_cpu: float
    call_wall: float
    steps: int

    @property
    def explicit_steps(self) -> int:
        """ODE step attempts of the explicit integrators (the profiled calls' steps not stiff)."""
        return self.steps - self.counts["stiff"]

    def seconds(self, clock: str = "cpu") -> dict:
        """Exclusive seconds of the profiled calls by part: ``jacobian``, ``update`` (rhs
        included), ``lu``, ``solve``, ``rhs`` (the evaluations outside Jacobians and updates:
        stages, region checks), ``stiff_other`` (the rest of the stiff steps: stage sums,
        error norm, regions) and ``outside`` (the calls' time outside the stiff integrator:
        explicit steps, the quiescence test, programming). They add up to the calls' time
        (or to the stiff integrator's, if longer by the clocks' granularity).

        Parameters
        ----------
        clock : {"cpu", "wall"} — thread CPU time or monotonic time
        """
        if clock not in ("cpu", "wall"):
            raise ValueError(f"clock: must be 'cpu' or 'wall', got {clock!r}")
        t = self.cpu if clock == "cpu" else self.wall
        call = self.call_cpu if clock == "cpu" else self.call_wall
        out = {"jacobian": t["jacobian"], "update": t["update"], "lu": t["lu"], "solve": t["solve"],
               "rhs": max(0.0, t["rhs"] - t["rhs_jacobian"])}
        out["stiff_other"] = max(0.0, t["stiff"] - sum(out.values()))
        out["outside"] = max(0.0, call - t["stiff"])
        return out

    def shares(self, clock: str = "cpu") -> dict:
        """:meth:`seconds` as fractions of their sum (≤ 1 each, sum 1; NaN without time)."""
        sec = self.seconds(clock)
        tot = sum(sec.values())
        return {name: (v / tot if tot > 0 else float("nan")) for name, v in sec.items()}

    def text(self, clock: str = "cpu") -> str:
        """One line: the parts' counts and shares of the profiled calls' time, e.g.
        ``1 full Jacobian + 59 rank updates 31 %, 131 LUs (n = 361) 45 %, …``."""
        sh, c = self.shares(clock), self.counts
        if c["stiff"] == 0:
            return f"the explicit integrators only ({self.explicit_steps} steps; no stiff step)"

        def pct(*names):
            return f"{100.0 * sum(sh[n] for n in names):.0f} %"

        def many(v, word):
            return f"{v} {word}" + ("" if v == 1 else "s")

        parts = [f"{many(c['jacobian'], 'full Jacobian')} + {many(c['update'], 'rank update')} "
                 f"{pct('jacobian', 'update')}",
                 f"{many(c['lu'], 'LU')} (n = {self.n_states}) {pct('lu')}",
                 f"{many(c['solve'], 'stage solve')} {pct('solve')}",
                 f"{c['rhs'] - c['rhs_jacobian']} other rhs {pct('rhs')}",
                 f"rest of {c['stiff']} stiff steps {pct('stiff_other')}"]
        if self.explicit_steps or sh["outside"] >= 0.005:
            parts.append(f"outside the stiff integrator ({self.explicit_steps} explicit steps) {pct('outside')}")
        return ", ".join(parts)

    def to_dict(self) -> dict:
        """Plain numbers (JSON): counts, seconds by counter and by part, shares."""
        return {"k": self.k, "n_states": self.n_states, "counts": dict(self.counts), "cpu_s": dict(self.cpu),
                "wall_s": dict(self.wall), "calls": self.calls, "call_cpu_s": self.call_cpu,
                "call_wall_s": self.call_wall, "steps": self.steps, "explicit_steps": self.explicit_steps,
                "parts_cpu_s": self.seconds("cpu"), "shares_cpu": self.shares("cpu")}


class CircuitKernel:
    """One board of a circuit in the compiled core, programmed and stepped like an FMU.

    Parameters
    ----------
    qp_or_lvi : QP or LVI — fixes the structure (k, sparse mask) and the default scale
    circuit : preset name, TOML path or CircuitSpec
    seed : int — the board (board ``board`` of ``realize(net, spec, seed)``)
    tol : float — settling tolerance, problem units
    kappa : float, optional — signal scale, V/unit (default: the one ``emulator.prepare`` picks)
    sparse : bool — the sparse netlist
    lam : float, optional — λ override, s
    max_steps : int — ODE step budget of one ``step``
    board : int — which board of the seed
    programming : {"scaled", "raw"} — how ``qp_or_lvi`` is programmed
        (:func:`pdnn_circuit.circuit.board.lower`); :attr:`lowered` is that board:
        ``lowered.programmed(lvi).lvi`` are another problem's inputs for :meth:`program`,
        ``lowered.unscale`` maps the kernel's ``d`` back. ``tol`` is in the problem's units
        (the kernel's parameter is its equivalent on the programmed state).
    integrator : {"auto", "explicit", "stiff"} — the ODE integrator (the FMU parameter
        ``integrator``): ``explicit`` is DOPRI5 (IMEX ARK5(4)8L[2]SA with lags), ``stiff``
        the L-stable Rosenbrock pair RODAS4 with a dense LU, ``auto`` stiff where the
        stiffness bound holds explicit steps to stability
        (:data:`pdnn_circuit.core.ode.STIFF_AUTO_STIFFNESS`) and the board fits
        (:data:`pdnn_circuit.core.ode.STIFF_MAX_STATES` states, no per-product multiplier lags)
    profile : bool — the profiling build of the core (its own compiled library, the same
        results): :meth:`profile` then tells what the stiff integrator's parts cost in the
        calls of :meth:`step` (:class:`KernelProfile`)
    """

    def __init__(self, qp_or_lvi, circuit="ideal", *, seed=0, tol=1e-6, kappa=None, sparse=False, lam=None,
                 max_steps=1_000_000, board=0, programming="scaled", integrator="auto", profile=False):
        from pdnn_circuit.circuit.emulator import prepare
        from pdnn_circuit.circuit.realization import realize

        lowered = prepare(qp_or_lvi, circuit, seed=seed, sparse=sparse, lam=lam, programming=programming)
        net = lowered.netlist
        if board:
            lowered = lowered.with_boards(realize(net, lowered.spec, seed=seed, batch=1, start=int(board)))
        real = lowered.real
        self.net, self.spec, self.lowered = net, lowered.spec, lowered
        self.kappa = float(lowered.kappa if kappa is None else kappa)
        self.tol = lowered.quiescence_tol(float(tol))
        if not isinstance(profile, bool):
            raise ValueError(f"profile: must be True or False, got {profile!r}")
        self._lib = load_kernel(lowered, profile=profile)
        self._prof = None
        L = self._lib.lib
        self._h = self._lib.new(lowered)
        self._msg = ctypes.create_string_buffer(512)
        self._xi = board_draws(real)[0].copy()
        self.integrator = integrator
        self._call(L.pdnn_k_set_parameters, _ptr(_parameters(self.spec, self.kappa, self.tol, integrator)),
                   int(max_steps),
                   error=ValueError)
        L.pdnn_k_set_board(self._h, _ptr(self._xi))
        k = net.k
        self._d = np.empty(k)
        self._out = np.empty(len(KERNEL_OUTPUTS))
        self._in = np.empty(k * k + 3 * k)
        self.t = 0.0
        if profile:
            self.reset_profile()
        self.program(net.lvi)

    @property
    def k(self) -> int:
        return self.net.k

    def _call(self, fn, *args, error=RuntimeError):
        if fn(self._h, *args, self._msg, len(self._msg)) != API_RETURNS["OK"]:
            raise error(f"{fn.__name__}: {self._msg.value.decode(errors='replace')}")

    def program(self, lvi) -> None:
        """Set the inputs ``M, p, lo, hi`` (they take effect at the next step).

        Raises
        ------
        ValueError — naming the input (``M[i,j]``, ``p[i]``, ``lo[i]``, ``hi[i]``, 1-based)
            that is NaN, infinite where it must be finite, or a weight beyond the
            multipliers' range (``|M[i,j]| > mul_range``)
        """
        k = self.k
        if lvi.k != k:
            raise ValueError(f"lvi: has k = {lvi.k}, the kernel has {k}")
        buf = pack_inputs(lvi, self._in)
        self._call(self._lib.lib.pdnn_k_set_inputs, _ptr(buf), error=ValueError)

    def discharge(self) -> None:
        """Start the next step from ``d = 0`` (as a fresh FMU), not from the present charge."""
        self._lib.lib.pdnn_k_discharge(self._h)

    def step(self, h: float) -> None:
        """Advance ``h`` seconds of circuit time (stops integrating once quiescent)."""
        if self._prof is None:
            self._call(self._lib.lib.pdnn_k_step, float(h))
        else:
            self._profiled_step(float(h))
        self.t += h

    def _steps(self) -> int:
        self._lib.lib.pdnn_k_outputs(self._h, _ptr(self._d), _ptr(self._out))
        return int(self._out[KERNEL_OUTPUTS.index("steps")])

    def _profiled_step(self, h: float) -> None:
        L, p = self._lib.lib, self._prof
        steps0 = self._steps()
        L.pdnn_profile_reset()  # the counters are the thread's: read them in this thread, around this call
        c0, w0 = time.thread_time(), time.perf_counter()
        try:
            self._call(L.pdnn_k_step, h)
        finally:  # the call's own error, if any, is the one raised
            c1, w1 = time.thread_time(), time.perf_counter()
            buf = np.zeros(len(PROFILE_COUNTERS) * len(PROFILE_FIELDS))
            got = L.pdnn_profile_read(_ptr(buf), buf.size)
            if got == buf.size:
                p["counters"] += buf.reshape(len(PROFILE_COUNTERS), len(PROFILE_FIELDS))
                p["calls"] += 1
                p["call_cpu"] += c1 - c0
                p["call_wall"] += w1 - w0
                p["steps"] += self._steps() - steps0
        if got != buf.size:
            raise RuntimeError("pdnn_profile_read: the library's counters are not pdnn_profile.h's")

    def reset_profile(self) -> None:
        """Start :meth:`profile`'s sums afresh (a profiling kernel, ``profile=True``)."""
        self._require_profile()
        self._prof = {"counters": np.zeros((len(PROFILE_COUNTERS), len(PROFILE_FIELDS))), "calls": 0,
                      "call_cpu": 0.0, "call_wall": 0.0, "steps": 0}

    def _require_profile(self):
        if not self._lib.profile:
            raise RuntimeError("profile: this kernel is the normal build, which has no profiling counters; "
                               "create it with CircuitKernel(..., profile=True)")

    def profile(self) -> KernelProfile:
        """What the stiff integrator's parts did and cost in the calls of :meth:`step` since
        the kernel was made or :meth:`reset_profile` (a profiling kernel, ``profile=True``).

        Raises
        ------
        RuntimeError — the kernel is the normal build (``profile=False``)
        """
        self._require_profile()
        p = self._prof
        ctr = p["counters"]
        names = [n for n, _ in PROFILE_COUNTERS]
        fc, fu, fw = (PROFILE_FIELDS.index(f) for f in ("count", "cpu", "wall"))
        st = np.empty(len(KERNEL_STATE_OUTPUTS))
        self._lib.lib.pdnn_k_state(self._h, None, _ptr(st))
        return KernelProfile(k=self.k, n_states=int(st[KERNEL_STATE_OUTPUTS.index("n_states")]),
                             counts={n: int(round(ctr[i, fc])) for i, n in enumerate(names)},
                             cpu={n: float(ctr[i, fu]) for i, n in enumerate(names)},
                             wall={n: float(ctr[i, fw]) for i, n in enumerate(names)}, calls=p["calls"],
                             call_cpu=p["call_cpu"], call_wall=p["call_wall"], steps=p["steps"])

    def outputs(self) -> KernelOutputs:
        self._lib.lib.pdnn_k_outputs(self._h, _ptr(self._d), _ptr(self._out))
        o = dict(zip(KERNEL_OUTPUTS, self._out.tolist()))
        return KernelOutputs(d=self._d.copy(), residual=o["residual"], settle_time=o["settle_time"],
                             settled=bool(o["settled"]), convergence_rate=o["convergence_rate"], steps=int(o["steps"]),
                             t=o["t"])

    def solve(self, lvi, h: float = 0.1, cold: bool = False) -> KernelOutputs:
        """Program ``lvi``, advance ``h`` seconds (from ``d = 0`` if ``cold``), return the outputs."""
        self.program(lvi)
        if cold:
            self.discharge()
        self.step(h)
        return self.outputs()

    def close(self) -> None:
        if getattr(self, "_h", None):
            self._lib.lib.pdnn_k_free(self._h)
            self._h = None

    def __del__(self):
        self.close()


def run_boards(board, *, tol=1e-6, t_max=None, max_steps=200_000, threads=None, integrator="auto"):
    """Run every board of a lowered board batch from ``d = 0`` until quiescent (or ``t_max``).

    Parameters
    ----------
    board : Board — the structure (``netlist``), ``B`` drawn boards (``real``), the
        programmed problem (``lvi``) and the signal scale (``kappa``, V/unit)
    tol : float — settling tolerance, problem units
    t_max : float — circuit-time budget per board, s (default 1e5 λ, as ``solve``)
    max_steps : int — ODE step budget per board
    threads : int — C calls run in parallel (ctypes releases the GIL); default: the CPU count, ≤ 4
    integrator : {"auto", "explicit", "stiff"} — the ODE integrator (see :class:`CircuitKernel`)

    Returns
    -------
    d : (B, k) problem units; settle_time : (B,) s (nan: not settled); steps : (B,);
    status : (B,) int (0: ran, 1: error, e.g. a spent step budget); message : str (last error)

    Raises
    ------
    ValueError — an input the core refuses, named (e.g. ``M[i,j]`` beyond ``mul_range``),
        or an invalid parameter
    """
    from pdnn_circuit.core.ideal import DEFAULT_T_MAX_LAMBDA

    spec, real = board.spec, board.real
    lib = load_kernel(board)
    B, k = board.B, board.k
    t_max = DEFAULT_T_MAX_LAMBDA * spec.lam if t_max is None else float(t_max)
    xi = board_draws(real)
    par = _parameters(spec, board.kappa, float(tol), integrator)
    inp = _inputs(board.lvi)
    d = np.empty((B, k))
    settle = np.empty(B)
    steps = np.empty(B)
    status = np.zeros(B, dtype=np.intc)
    threads = min(4, os.cpu_count() or 1) if threads is None else max(1, int(threads))
    threads = min(threads, B)
    bounds = np.linspace(0, B, threads + 1).astype(int)
    msgs = [ctypes.create_string_buffer(512) for _ in range(threads)]
    ip = status.ctypes.data_as(ctypes.POINTER(ctypes.c_int))

    handle = lib.new(board)

    def work(i):
        lo, hi = int(bounds[i]), int(bounds[i + 1])
        r = lib.lib.pdnn_k_batch(handle, _ptr(par), int(max_steps), _ptr(inp), _ptr(xi), lo, hi - lo, t_max * 1.0,
                                 _ptr(d), _ptr(settle), _ptr(steps), ip, msgs[i], 512)
        if r < 0:  # -2: parameters or inputs refused (invalid), -1: out of memory
            raise (ValueError if r == -2 else RuntimeError)(f"pdnn_k_batch: {msgs[i].value.decode(errors='replace')}")
        return r

    try:
        if threads == 1:
            work(0)
        else:
            with ThreadPoolExecutor(threads) as ex:
                list(ex.map(work, range(threads)))
    finally:
        lib.lib.pdnn_k_free(handle)
    message = next((m.value.decode(errors="replace") for m in msgs if m.value), "")
    return d, settle, steps, status, message

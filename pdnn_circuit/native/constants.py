"""The numbers and formulas the C circuit core shares with Python, rendered into ``pdnn_constants.h``.

Every constant the compiled core (``model.c``, ``model.h``, ``kernel_api.c`` beside this
module, and the FMU layers ``fmi2.c``, ``fmi3.c`` of :mod:`pdnn_circuit.export.fmu`) has in
common with the Python code is defined once, in the module that uses it in Python, and
read from there:

====================================  =========================================================
where it lives                        what the C core gets
====================================  =========================================================
:mod:`pdnn_circuit.core.ideal`        ``ERR_FACTOR``, ``STIFFNESS_ITERATIONS``, ``STIFFNESS_MARGIN``
                                      (the stiffness bound and the local error tolerance)
:mod:`pdnn_circuit.core.ode`          the Dormand-Prince and ARK5(4)8L[2]SA tableaus, the
                                      step-size controller and first-step constants, ``DIVERGE_AT``
:mod:`pdnn_circuit.circuit.emulator`  ``POLE_ATOL_FRACTION``, ``POLE_ATOL_MOTION`` (summer outputs'
                                      error scale), ``RATE_FIT_TOP``, ``RATE_FIT_MIN_POINTS``
                                      (the convergence-rate fit)
:mod:`pdnn_circuit.circuit.realization`  ``XI_ORDER``, ``XI_SHAPES`` (the struct ``PdnnXi``),
                                      the summer pole ``τ = (1 + n_in)/(2π·GBW)/λ``
:mod:`pdnn_circuit.circuit.netlist`   ``SUMMER_ROLES`` (the role enum, the order of the nets)
:mod:`pdnn_circuit.circuit.spec`      ``MAX_BITS`` (the largest finite weight resolution)
:mod:`pdnn_circuit.native.header`     ``BIG`` (the FMU's ∞), ``PARAMETERS`` (the parameter enum)
====================================  =========================================================

:func:`constants_header` renders them as ``#define PDNN_...`` (integers as written, doubles
as their ``repr``, which C reads back to the same double), enums generated from the Python
tuples, tables, and the shared formulas as ``static inline`` functions written with the
same operations in the same order as the Python expressions, so the C core computes the
same doubles. The FMU writer and the ctypes kernel (:func:`pdnn_circuit.native.kernel.load_kernel`)
ship this header with the sources (it is part of the FMU's GUID and of the kernel's cache
key); the hand-written C sources carry no copy of any of these numbers (checked by the tests).
The profiling build of the kernel has a second generated header, ``pdnn_profile.h``
(:func:`profile_header`, the counters :data:`PROFILE_COUNTERS`), which no other build
ships, so that ``pdnn_constants.h`` is the same with or without it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pdnn_circuit.circuit import emulator, netlist, realization, spec
from pdnn_circuit.core import ideal, ode
from pdnn_circuit.native import formats, header

__all__ = ["HEADER_NAME", "SHARED_SOURCE", "SHARED_SOURCE_HEADERS", "shared_source_inputs", "Constant", "SCALARS", "TABLES", "STIFF_TABLES", "FMI_VARIABLES", "KERNEL_OUTPUTS", "KERNEL_STATE_OUTPUTS", "ADVANCE_FLAGS",
           "ADVANCE_RETURNS", "PROFILE_COUNTERS", "PROFILE_FIELDS", "PROFILE_HEADER_NAME", "constants_header",
           "profile_header",
           "shared_values"]

HEADER_NAME = "pdnn_constants.h"
"""File name of the generated header (``#include``d by ``model.h``)."""

SHARED_SOURCE = "stiff.c"
"""The C core's source that does not depend on the board's size: its object is compiled once per
compiler and flags and linked into the builds of every k (:func:`shared_source_inputs`)."""
SHARED_SOURCE_HEADERS = ("stiff.h", "model.h")
"""The static headers :data:`SHARED_SOURCE` includes (directly or through each other), besides
the generated ``pdnn_constants.h``."""


def shared_source_inputs(sources: dict) -> dict:
    """Of a build's sources (name → text), those :data:`SHARED_SOURCE`'s object is compiled from:
    itself and the headers it includes (:data:`SHARED_SOURCE_HEADERS` and the constants header)."""
    names = (SHARED_SOURCE, *SHARED_SOURCE_HEADERS, HEADER_NAME)
    missing = [name for name in names if name not in sources]
    if missing:
        raise ValueError(f"sources: {', '.join(missing)} not among them")
    return {name: sources[name] for name in names}


@dataclass(frozen=True)
class Constant:
    """One shared constant: the C macro ``c_name`` renders ``getattr(module, name)``.

    Attributes
    ----------
    c_name : str — the C name (macro or table)
    module : module — the Python module that defines it
    name : str — its name there
    doc : str — what it is (a C comment in the header)
    """

    c_name: str
    module: object
    name: str
    doc: str

    @property
    def owner(self) -> str:
        """``module.NAME`` of the Python definition."""
        return f"{self.module.__name__}.{self.name}"

    @property
    def value(self):
        return getattr(self.module, self.name)


SCALARS = (
    Constant("PDNN_STATE_MAGIC", formats, "STATE_MAGIC", "first word of an FMU state (\"PDNS\")"),
    Constant("PDNN_STATE_VERSION", formats, "STATE_VERSION", "version of the FMU state's layout"),
    Constant("PDNN_BOARD_MAGIC", formats, "BOARD_MAGIC", "first word of the board resource (\"PDNB\")"),
    Constant("PDNN_BOARD_VERSION", formats, "BOARD_VERSION", "version of the board resource's layout"),
    Constant("PDNN_BOARD_HEADER_BYTES", formats, "BOARD_HEADER_BYTES", "bytes of the board resource's header"),
    Constant("PDNN_CRC32_POLY", formats, "CRC32_POLY", "reflected CRC-32 polynomial of the board resource"),
    Constant("PDNN_MAX_STEPS0", header, "DEFAULT_MAX_STEPS", "start value of the step budget of one doStep"),
    Constant("PDNN_BIG", header, "BIG", "|x| >= PDNN_BIG means infinite (thresholds, ideal parameters)"),
    Constant("PDNN_STIFFNESS_ITERATIONS", ideal, "STIFFNESS_ITERATIONS", "power iterations of the stiffness bound"),
    Constant("PDNN_STIFFNESS_MARGIN", ideal, "STIFFNESS_MARGIN", "factor on the power-iteration estimate of ||M||_2"),
    Constant("PDNN_ERR_FACTOR", ideal, "ERR_FACTOR", "local error tolerance / settling tolerance"),
    Constant("PDNN_POLE_ATOL_FRACTION", emulator, "POLE_ATOL_FRACTION",
             "summer outputs' error scale: this fraction of the quiescence threshold ..."),
    Constant("PDNN_POLE_ATOL_MOTION", emulator, "POLE_ATOL_MOTION", "... plus this fraction of the quiescence"),
    Constant("PDNN_RATE_FIT_TOP", emulator, "RATE_FIT_TOP",
             "convergence-rate fit: points below this fraction of the peak quiescence ..."),
    Constant("PDNN_RATE_FIT_MIN_POINTS", emulator, "RATE_FIT_MIN_POINTS", "... and at least this many (else NaN)"),
    Constant("PDNN_STEP_SAFETY", ode, "STEP_SAFETY", "step-size controller: safety factor"),
    Constant("PDNN_STEP_EXPONENT", ode, "STEP_EXPONENT", "step-size controller: -1/(order of the embedding + 1)"),
    Constant("PDNN_STEP_MAX_FACTOR", ode, "STEP_MAX_FACTOR", "largest step growth after an accepted step"),
    Constant("PDNN_STEP_MIN_FACTOR", ode, "STEP_MIN_FACTOR", "smallest step factor after an accepted step"),
    Constant("PDNN_STEP_REJECT_MIN_FACTOR", ode, "STEP_REJECT_MIN_FACTOR", "smallest step factor after a rejection"),
    Constant("PDNN_H0_FRACTION", ode, "H0_FRACTION", "first step: this fraction of d0/d1 ..."),
    Constant("PDNN_H0_NORM_FLOOR", ode, "H0_NORM_FLOOR", "... when both norms exceed this ..."),
    Constant("PDNN_H0_DEFAULT", ode, "H0_DEFAULT", "... else this (units of lambda) ..."),
    Constant("PDNN_H0_MAX", ode, "H0_MAX", "... and never above this (units of lambda)"),
    Constant("PDNN_T_END_RTOL", ode, "T_END_RTOL", "the end of a step is reached at t >= t_end (1 - this)"),
    Constant("PDNN_H_UNDERFLOW", ode, "H_UNDERFLOW", "a rejected step below this times max(1, t) is an underflow"),
    Constant("PDNN_ERR_NONFINITE", ode, "ERR_NONFINITE", "error norm of a step whose error is not finite"),
    Constant("PDNN_DIVERGE_AT", ode, "DIVERGE_AT", "a state entry beyond this magnitude (V) is divergence"),
    Constant("PDNN_ARK_GAMMA", ode, "ARK_GAMMA", "ARK5(4)8L[2]SA: the diagonal of the implicit table"),
    Constant("PDNN_ROS_GAMMA", ode, "ROS_GAMMA", "RODAS4: the diagonal gamma"),
    Constant("PDNN_ROS_STEP_EXPONENT", ode, "ROS_STEP_EXPONENT", "RODAS4 step-size controller: -1/(3 + 1)"),
    Constant("PDNN_STIFF_FD_STEP", ode, "STIFF_FD_STEP", "stiff Jacobian: forward-difference increment / max(|y|, kappa)"),
    Constant("PDNN_STIFF_HOLD", ode, "STIFF_HOLD", "stiff integrator: keep the step while it would grow by <= this"),
    Constant("PDNN_STIFF_UPDATE_RANK", ode, "STIFF_UPDATE_RANK",
             "stiff Jacobian: updated by rank when at most this many limiters switched"),
    Constant("PDNN_STIFF_LU_PANEL", ode, "STIFF_LU_PANEL", "stiff LU: columns per panel"),
    Constant("PDNN_STIFF_LU_TILE_ROWS", ode, "STIFF_LU_TILE_ROWS", "stiff LU: rows of a trailing-update tile"),
    Constant("PDNN_STIFF_LU_TILE_COLS", ode, "STIFF_LU_TILE_COLS", "stiff LU: columns of a trailing-update tile"),
    Constant("PDNN_STIFF_KNEE_BAND", ode, "STIFF_KNEE_BAND",
             "stiff integrator: a limiter input within this many knees of a threshold: no linear region"),
    Constant("PDNN_STIFF_MAX_STATES", ode, "STIFF_MAX_STATES", "the stiff integrator takes at most this many states"),
    Constant("PDNN_STIFF_AUTO_STIFFNESS", ode, "STIFF_AUTO_STIFFNESS",
             "integrator auto: stiff above this stiffness bound (per lambda)"),
    Constant("PDNN_STIFF_ERR_FACTOR", ideal, "STIFF_ERR_FACTOR", "stiff integrator: local error tolerance / tol"),
    Constant("PDNN_MUL_MAX_BITS", spec, "MAX_BITS", "largest finite mul_bits (weight resolution, bits)"),
)
"""The scalar constants, in the order of the header."""

TABLES = (
    Constant("PDNN_DP_A", ode, "DP_A", "Dormand-Prince 5(4): stage coefficients (row s: stage s)"),
    Constant("PDNN_DP_E", ode, "DP_E", "Dormand-Prince 5(4): error weights b - b_hat"),
    Constant("PDNN_ARK_AE", ode, "ARK_AE", "ARK5(4)8L[2]SA: explicit table"),
    Constant("PDNN_ARK_AI", ode, "ARK_AI", "ARK5(4)8L[2]SA: implicit (ESDIRK) table, without its diagonal"),
    Constant("PDNN_ARK_B", ode, "ARK_B", "ARK5(4)8L[2]SA: weights b"),
    Constant("PDNN_ARK_E", ode, "ARK_E", "ARK5(4)8L[2]SA: error weights b - b_hat"),
)
"""The tables (Butcher tableaus), rendered inside ``#ifdef PDNN_MODEL_TABLES`` (``model.c``)."""

STIFF_TABLES = (
    Constant("PDNN_ROS_A", ode, "ROS_A", "RODAS4: stage arguments y + sum_j a_sj K_j"),
    Constant("PDNN_ROS_C", ode, "ROS_C", "RODAS4: stage right-hand sides f + sum_j c_sj / h K_j"),
    Constant("PDNN_ROS_M", ode, "ROS_M", "RODAS4: y_new = y + sum_s m_s K_s"),
    Constant("PDNN_ROS_E", ode, "ROS_E", "RODAS4: error estimate sum_s e_s K_s"),
)
"""The stiff integrator's tables, rendered inside ``#ifdef PDNN_STIFF_TABLES`` (``stiff.c``)."""


FMI_VARIABLES = (("M", "kk"), ("p", "k"), ("lo", "k"), ("hi", "k"), ("d", "k"), ("residual", 1),
                 ("settle_time", 1), ("parameters", "npar"), ("settled", 1), ("max_steps", 1), ("seed", 1),
                 ("k", 1), ("n", 1), ("steps", 1), ("convergence_rate", 1))
"""The FMU's variables in the order of their value references, with their number of
elements (``"kk"``: k × k, row-major; ``"k"``; ``"npar"``: the block of
:data:`~pdnn_circuit.native.header.PARAMETERS`). FMI 2 gives every element its own
reference; FMI 3 starts with ``time`` and gives each array one reference (each parameter
still its own). ``convergence_rate`` comes last so that the earlier references stay put.
Read by :func:`pdnn_circuit.export.fmu.writer.variable_names` and rendered as the
``VR_*`` (FMI 2) and ``VR3_*`` (FMI 3) macros of ``pdnn_constants.h``."""

_VR_NAMES = {"M": "M", "p": "P", "lo": "LO", "hi": "HI", "d": "D", "residual": "RESIDUAL",
             "settle_time": "SETTLE_TIME", "parameters": "PAR", "settled": "SETTLED", "max_steps": "MAX_STEPS",
             "seed": "SEED", "k": "KCONST", "n": "NCONST", "steps": "STEPS", "convergence_rate": "RATE"}

KERNEL_OUTPUTS = ("residual", "settle_time", "settled", "convergence_rate", "steps", "t")
"""The scalar outputs the ctypes kernel's ``pdnn_k_outputs`` writes, in this order (read by
:meth:`pdnn_circuit.native.kernel.CircuitKernel.outputs`; ``PDNN_KOUT_*`` in C)."""
KERNEL_STATE_OUTPUTS = ("n_states", "q", "accepted", "attempts", "settled", "settle_time")
"""The scalars the ctypes kernel's ``pdnn_k_state`` writes beside the state, in this order
(read by :mod:`pdnn_circuit.native.engine`; ``PDNN_KSTATE_*`` in C): the number of states,
the quiescence measure (V), accepted steps of the transient, step attempts since creation,
settled (0/1), settle time (s; NaN when not settled)."""

ADVANCE_FLAGS = {"RUN_ON": 1, "EVEN": 2, "ONE_STEP": 4}
"""Bits of the ``flags`` of ``pdnn_advance`` / ``pdnn_k_advance`` / ``pdnn_k_advance_points``
(``PDNN_ADVANCE_*`` in C): ``RUN_ON`` integrates the whole interval although the circuit
became quiescent; ``EVEN`` ends an interval with two equal steps rather than a step and a
sliver; ``ONE_STEP`` returns after one accepted step."""

API_RETURNS = {"OK": 0, "ERROR": 1}
"""Returns of the C core's calls (``PDNN_OK``, ``PDNN_ERROR`` in C): every ``pdnn_*`` and
``pdnn_k_*`` call that can fail returns ``ERROR`` with a message, else ``OK``."""

RATE_BUF = 2048
"""Recorded (t, quiescence) points of one transient for the convergence-rate fit
(``PDNN_RATE_BUF`` in C: the model's buffers, and at most this many points from
``pdnn_k_rate_points``)."""

ADVANCE_RETURNS = {"BUDGET": 2, "SETTLED": 3, "REACHED": 4}
"""Returns of ``pdnn_k_advance_points`` beside ``PDNN_OK`` (0) and ``PDNN_ERROR`` (1)
(``PDNN_K_*`` in C): the step budget was spent before the next point; quiescent at the last
point done; the last point done reached the stop time."""

PROFILE_COUNTERS = (
    ("stiff", "stiff integrator steps (pdnn_stiff_step), everything in them"),
    ("jacobian", "full Jacobians by finite differences of every state (their rhs evaluations included)"),
    ("update", "Jacobians by a rank update from the switched limiters (their rhs evaluations included)"),
    ("update_rank", "the ranks the updates added (a count only)"),
    ("lu", "LU factorisations of I/(h gamma) - J"),
    ("solve", "stage solves with the LU factors"),
    ("rhs", "right-hand-side evaluations in the stiff integrator, all of them"),
    ("rhs_jacobian", "those of them in full Jacobians and rank updates"),
)
"""The counters of the profiling build of the ctypes kernel (``CircuitKernel(...,
profile=True)``), in the order ``pdnn_profile_read`` writes them (``PDNN_PROF_*`` in the
generated ``pdnn_profile.h``, read by :class:`pdnn_circuit.native.kernel.KernelProfile`):
(name, what it counts)."""

PROFILE_FIELDS = ("count", "cpu", "wall")
"""Per counter of :data:`PROFILE_COUNTERS`: the count, thread CPU seconds and monotonic
seconds (``PDNN_PROF_FIELD_*``)."""

PROFILE_HEADER_NAME = "pdnn_profile.h"
"""File name of the profiling build's generated header (:func:`profile_header`); normal
builds and the FMUs do not have it."""


def _c_double(x) -> str:
    x = float(x)
    if not np.isfinite(x):
        raise ValueError(f"cannot render {x!r} as a C constant")
    return repr(x)


def _c_value(v) -> str:
    """A macro's replacement text: the integer, or the double's ``repr``; negative values in
    parentheses (so that ``a - PDNN_X`` cannot become ``a--0.2``)."""
    if isinstance(v, (bool, np.bool_)):
        raise ValueError(f"cannot render the flag {v!r} as a C constant")
    text = str(int(v)) if isinstance(v, (int, np.integer)) else _c_double(v)
    return f"({text})" if text.startswith("-") else text


def _is_vector(value) -> bool:
    return isinstance(value, np.ndarray) and value.ndim == 1


def _rows(value) -> list:
    """A table as a list of rows of floats, ragged rows padded with 0.0 (a vector: one row)."""
    if _is_vector(value):
        return [[float(x) for x in value]]
    rows = [[float(x) for x in np.asarray(r, float).reshape(-1)] for r in value]
    width = max(len(r) for r in rows)
    return [r + [0.0] * (width - len(r)) for r in rows]


def _table(c: Constant) -> list:
    rows = _rows(c.value)
    flat = _is_vector(c.value)
    lines = [f"/* {c.owner}: {c.doc} */"]
    if flat:
        items = [_c_double(x) for x in rows[0]]
        lines.append(f"static const double {c.c_name}[{len(items)}] = {{")
        lines += ["    " + ", ".join(items[i:i + 4]) + "," for i in range(0, len(items), 4)]
        lines.append("};")
    else:
        lines.append(f"static const double {c.c_name}[{len(rows)}][{len(rows[0])}] = {{")
        lines += ["    {" + ", ".join(_c_double(x) for x in r) + "}," for r in rows]
        lines.append("};")
    return lines


def _xi_size(name: str) -> str:
    """The C expression of one board's number of draws ``name`` (``XI_SHAPES``)."""
    dims = realization.XI_SHAPES.get(name, ("k",))
    if tuple(dims) == ("k", "k"):
        return "(k) * (k)"
    if tuple(dims) == ("k",):
        return "(k)"
    if len(dims) == 2 and dims[0] == "k" and isinstance(dims[1], int):
        return f"({dims[1]} * (k))"
    raise ValueError(f"XI_SHAPES[{name!r}] = {dims!r}: not k, k x k or k x c")


def _enum(prefix: str, names) -> str:
    items = [f"{prefix}{n.upper()}" + (" = 0" if i == 0 else "") for i, n in enumerate(names)]
    out, line = [], "   "
    for it in items:
        if len(line) + len(it) + 2 > 110:
            out.append(line.rstrip())
            line = "   "
        line += f" {it},"
    out.append(line.rstrip(","))
    return "enum {\n" + "\n".join(out) + "\n};"


_FORMULAS = """\
/* noise gain 1 + n_in of a unit-weight summer with n_in inputs (realization.realize) */
static inline double pdnn_noise_gain(double n_in) { return 1.0 + n_in; }

/* summer output pole tau = noise_gain / (2 pi GBW) / lambda, units of lambda
 * (pdnn_circuit.circuit.realization.summer_poles, the same operations) */
static inline double pdnn_summer_pole(double noise_gain, double gbw, double lam)
{
    return noise_gain / (2.0 * PDNN_PI * gbw) / lam;
}

/* a first-order lag of bandwidth f (Hz): tau = 1/(2 pi f)/lambda, units of lambda (the
 * multipliers' output poles and the integrators' op-amp poles; the same operations as the
 * numpy model) */
static inline double pdnn_lag_pole(double f, double lam) { return 1.0 / (2.0 * PDNN_PI * f) / lam; }

/* the step of a weight quantised to bits (with the sign) over +-range: range / 2^(bits - 1)
 * (a power-of-two scaling, exact) */
static inline double pdnn_weight_step(double range, double bits) { return ldexp(range, 1 - (int)bits); }

/* sigma (1 + sigma), sigma = PDNN_STIFFNESS_MARGIN sqrt(sig2), sig2 ~ ||M^T M||_2 after
 * PDNN_STIFFNESS_ITERATIONS power iterations (pdnn_circuit.core.ideal.stiffness) */
static inline double pdnn_stiffness(double sig2)
{
    double sigma = PDNN_STIFFNESS_MARGIN * sqrt(sig2);
    return sigma * (1.0 + sigma);
}

/* relative local error tolerance for a settling tolerance tol (pdnn_circuit.core.ideal.local_error_tol) */
static inline double pdnn_local_error_tol(double tol, double stiff) { return PDNN_ERR_FACTOR * tol / fmax(1.0, stiff); }

/* error scale (V) of a summer output in an ARK step: settle_v = the quiescence threshold,
 * q = the quiescence at the start of the step (pdnn_circuit.circuit.emulator.run_model) */
static inline double pdnn_pole_atol(double settle_v, double q)
{
    return PDNN_POLE_ATOL_FRACTION * settle_v + PDNN_POLE_ATOL_MOTION * q;
}

/* first step from the RMS norms d0 = |y/sc|, d1 = |f/sc| (pdnn_circuit.core.ode.integrate) */
static inline double pdnn_first_step(double d0, double d1)
{
    double h0 = (d0 > PDNN_H0_NORM_FLOOR && d1 > PDNN_H0_NORM_FLOOR) ? PDNN_H0_FRACTION * d0 / d1 : PDNN_H0_DEFAULT;
    return fmin(h0, PDNN_H0_MAX);
}

/* step factor after an accepted step of error norm err <= 1 (pdnn_circuit.core.ode.integrate) */
static inline double pdnn_step_grow(double err)
{
    double fac = err > 0 ? PDNN_STEP_SAFETY * pow(err, PDNN_STEP_EXPONENT) : PDNN_STEP_MAX_FACTOR;
    return fmin(PDNN_STEP_MAX_FACTOR, fmax(PDNN_STEP_MIN_FACTOR, fac));
}

/* the stiff integrator's (RODAS4) step factors after an accepted (err <= 1) or rejected step:
 * the same controller with the exponent of its order-3 embedding */
static inline double pdnn_stiff_grow(double err)
{
    double fac = err > 0 ? PDNN_STEP_SAFETY * pow(err, PDNN_ROS_STEP_EXPONENT) : PDNN_STEP_MAX_FACTOR;
    return fmin(PDNN_STEP_MAX_FACTOR, fmax(PDNN_STEP_MIN_FACTOR, fac));
}
static inline double pdnn_stiff_shrink(double err)
{
    return fmax(PDNN_STEP_REJECT_MIN_FACTOR, PDNN_STEP_SAFETY * pow(err, PDNN_ROS_STEP_EXPONENT));
}

/* relative local error tolerance of the stiff integrator (pdnn_circuit.core.ideal.STIFF_ERR_FACTOR) */
static inline double pdnn_stiff_error_tol(double tol) { return PDNN_STIFF_ERR_FACTOR * tol; }

/* step factor after a rejected step of error norm err > 1 (pdnn_circuit.core.ode.integrate) */
static inline double pdnn_step_shrink(double err)
{
    return fmax(PDNN_STEP_REJECT_MIN_FACTOR, PDNN_STEP_SAFETY * pow(err, PDNN_STEP_EXPONENT));
}
"""


def _value_references() -> list:
    """``VR_*`` (FMI 2, one per element) and ``VR3_*`` (FMI 3, one per array) of :data:`FMI_VARIABLES`."""
    size2 = {"kk": "(unsigned)(k) * (unsigned)(k)", "k": "(unsigned)(k)", "npar": "P_NPAR", 1: "1u"}
    size3 = {"kk": "1u", "k": "1u", "npar": "P_NPAR", 1: "1u"}
    out = ["/* FMI 2 value references (pdnn_circuit.native.constants.FMI_VARIABLES, the layout of",
           " * modelDescription.xml): one per element, so each a function of k.  The inputs' references",
           " * VR_M(k) ... VR_D(k) - 1 double as the core's flat input index (M row-major, then p, lo, hi) */"]
    prev = None
    for name, size in FMI_VARIABLES + (("count", None),):
        c = "VR_" + _VR_NAMES.get(name, name.upper())
        out.append(f"#define {c}(k) " + ("0u" if prev is None else f"({prev[0]}(k) + {size2[prev[1]]})"))
        prev = (c, size)
    out.append("/* FMI 3 value references: time, then one per variable (arrays: M k x k row-major; p, lo,")
    out.append(" * hi, d: k), one per parameter */")
    prev = ("VR3_TIME", 1)
    out.append("#define VR3_TIME 0u")
    for name, size in FMI_VARIABLES + (("count", None),):
        c = "VR3_" + _VR_NAMES.get(name, name.upper())
        out.append(f"#define {c} ({prev[0]} + {size3[prev[1]]})")
        prev = (c, size)
    out.append("")
    return out


_CTYPES = {"I": "uint32_t", "i": "int32_t", "Q": "uint64_t", "f8": "double", "u1": "unsigned char"}


def _board_format() -> list:
    """The board resource's layout (:mod:`pdnn_circuit.native.formats`) as X-macros."""
    out = ["/* the board resource (pdnn_circuit.native.formats): its header's fields in file order,",
           " * X(name, C type), little-endian, then its arrays X(name, C type, count) in file order, the",
           " * counts from k and the header's nroles, npar, nxi; then the CRC-32 (uint32, 4 zero bytes) */",
           f'#define PDNN_BOARD_NAME "{formats.BOARD_NAME}"',
           "#define PDNN_BOARD_HEADER_FIELDS(X) \\"]
    out += [f"    X({name}, {_CTYPES[code]}) \\" for name, code in formats.BOARD_HEADER]
    out.append("    /* end */")
    out.append("#define PDNN_BOARD_FIELDS(X, k, nroles, npar, nxi) \\")
    for name, dtype, expr in formats.BOARD_FIELDS:
        count = " * ".join(f"(size_t)({f})" for f in expr.split("*"))
        out.append(f"    X({name}, {_CTYPES[dtype]}, {count}) \\")
    out.append("    /* end */")
    out.append("")
    return out


def constants_header() -> str:
    """The text of ``pdnn_constants.h``: the shared constants, enums, tables and formulas.

    It does not depend on the board or the problem: the macros whose value depends on the
    number of neurons take it as an argument (``VR_P(k)``, ``PDNN_XI_FIELDS(X, k)``,
    ``PDNN_NXI(k)``), the C core passing its run-time ``k``."""
    out = ["/* Generated by pdnn-circuit (pdnn_circuit.native.constants) from the Python definitions",
           " * named beside each constant.  Do not edit: change the Python definition. */",
           "#ifndef PDNN_CONSTANTS_H", "#define PDNN_CONSTANTS_H", "", "#include <math.h>", ""]
    for c in SCALARS:
        out.append(f"/* {c.owner}: {c.doc} */")
        out.append(f"#define {c.c_name} {_c_value(c.value)}")
    out.append("/* numpy.pi: pi of the summer poles */")
    out.append(f"#define PDNN_PI {_c_double(np.pi)}")
    out.append("")
    for c in TABLES + STIFF_TABLES:  # the sizes of the tables, for loops and buffers
        rows = _rows(c.value)
        if _is_vector(c.value):
            out.append(f"#define {c.c_name}_LEN {len(rows[0])} /* {c.owner}: number of weights */")
    out.append(f"#define PDNN_DP_STAGES {len(ode.DP_A)} /* pdnn_circuit.core.ode.DP_A: stages of DOPRI5 */")
    out.append(f"#define PDNN_ARK_STAGES {len(ode.ARK_AE)} /* pdnn_circuit.core.ode.ARK_AE: stages of ARK5(4)8L */")
    out.append(f"#define PDNN_ROS_STAGES {len(ode.ROS_A)} /* pdnn_circuit.core.ode.ROS_A: stages of RODAS4 */")
    out.append("/* the values of the parameter integrator (pdnn_circuit.core.ode.INTEGRATORS) */")
    out.append(_enum("PDNN_INTEGRATOR_", ode.INTEGRATORS))
    out.append("")
    names = [p[0] for p in header.PARAMETERS]
    out.append("/* parameters, in the order of pdnn_circuit.native.header.PARAMETERS */")
    out.append(_enum("P_", names))
    out.append(f"#define P_NPAR {len(names)}")
    out.append("#define PDNN_PARAMETER_NAMES { \\")
    line = "   "
    for n in names:
        if len(line) + len(n) + 4 > 108:
            out.append(line + " \\")
            line = "   "
        line += f' "{n}",'
    out.append(line + " \\")
    out.append("}")
    out.append("")
    out += _value_references()
    out.append("/* the scalar outputs of the ctypes kernel (pdnn_circuit.native.constants.KERNEL_OUTPUTS) */")
    out.append(_enum("PDNN_KOUT_", KERNEL_OUTPUTS))
    out.append(f"#define PDNN_KOUT_COUNT {len(KERNEL_OUTPUTS)}")
    out.append("/* the scalars beside the ctypes kernel's state (pdnn_circuit.native.constants.KERNEL_STATE_OUTPUTS) */")
    out.append(_enum("PDNN_KSTATE_", KERNEL_STATE_OUTPUTS))
    out.append(f"#define PDNN_KSTATE_COUNT {len(KERNEL_STATE_OUTPUTS)}")
    out.append("/* the flags of pdnn_advance and the ctypes kernel's advance calls "
               "(pdnn_circuit.native.constants.ADVANCE_FLAGS) */")
    out += [f"#define PDNN_ADVANCE_{n} {v}" for n, v in ADVANCE_FLAGS.items()]
    out.append("/* returns of the C core's calls (pdnn_circuit.native.constants.API_RETURNS) */")
    out.append("enum { " + ", ".join(f"PDNN_{n} = {v}" for n, v in API_RETURNS.items()) + " };")
    out.append("/* recorded points of one transient for the rate fit (pdnn_circuit.native.constants.RATE_BUF) */")
    out.append(f"#define PDNN_RATE_BUF {int(RATE_BUF)}")
    out.append("/* returns of pdnn_k_advance_points beside PDNN_OK and PDNN_ERROR "
               "(pdnn_circuit.native.constants.ADVANCE_RETURNS) */")
    out += [f"#define PDNN_K_{n} {v}" for n, v in ADVANCE_RETURNS.items()]
    out.append("/* the FMU token's groups of hexadecimal digits (pdnn_circuit.native.formats.TOKEN_GROUPS), between")
    out.append(" * braces and separated by dashes: the board resource's CRC-32, the build id (two groups), a hash */")
    out.append("#define PDNN_TOKEN_GROUP_DIGITS {" + ", ".join(str(g) for g in formats.TOKEN_GROUPS) + "}")
    out.append(f"#define PDNN_TOKEN_NGROUPS {len(formats.TOKEN_GROUPS)}")
    out.append(f"#define PDNN_TOKEN_CRC_GROUP {formats.TOKEN_CRC_GROUP}")
    out.append(f"#define PDNN_TOKEN_BUILD_GROUP {formats.TOKEN_BUILD_GROUPS[0]}")
    out.append(f"#define PDNN_TOKEN_BUILD_GROUPS {len(formats.TOKEN_BUILD_GROUPS)}")
    out.append("")
    out.append("/* the summers of a neuron, in the order of pdnn_circuit.circuit.netlist.SUMMER_ROLES: the rows of")
    out.append(" * pdnn_n_inputs and tau, the nets and the pole states */")
    out.append(_enum("PDNN_ROLE_", netlist.SUMMER_ROLES))
    out.append(f"#define PDNN_NROLES {len(netlist.SUMMER_ROLES)}")
    out.append("")
    out.append("/* the unit draws xi of a board, in the order of pdnn_circuit.circuit.realization.XI_ORDER, with")
    out.append(" * their number per board of k neurons (XI_SHAPES): X(name, count) for each */")
    out.append("#define PDNN_XI_FIELDS(X, k) \\")
    out += [f"    X({n}, {_xi_size(n)}) \\" for n in realization.XI_ORDER]
    out.append("    /* end */")
    for n in realization.XI_ORDER:
        dims = realization.XI_SHAPES.get(n, ("k",))
        if len(dims) == 2 and isinstance(dims[1], int):
            out.append(f"#define PDNN_XI_COLS_{n.upper()} {dims[1]} /* columns of {n}: k x {dims[1]} */")
    n_kk = n_k = 0
    for n in realization.XI_ORDER:
        dims = tuple(realization.XI_SHAPES.get(n, ("k",)))
        if dims == ("k", "k"):
            n_kk += 1
        else:
            n_k += 1 if dims == ("k",) else dims[1]
    out.append(f"#define PDNN_NXI(k) ({n_kk} * (k) * (k) + {n_k} * (k)) /* draws per board of k neurons */")
    out.append("")
    out += _board_format()
    out.append(_FORMULAS)
    out.append("#ifdef PDNN_MODEL_TABLES /* the tables only in model.c */")
    for c in TABLES:
        out += _table(c)
    out.append("#endif /* PDNN_MODEL_TABLES */")
    out.append("#ifdef PDNN_STIFF_TABLES /* the stiff integrator's tables only in stiff.c */")
    for c in STIFF_TABLES:
        out += _table(c)
    out.append("#endif /* PDNN_STIFF_TABLES */")
    out.append("#endif")
    return "\n".join(out) + "\n"


def shared_values() -> dict:
    """``{owner: value}`` of every shared number (scalars and every table entry), for the
    check that no C source repeats one as a literal."""
    vals = {c.owner: float(c.value) for c in SCALARS}
    vals["numpy.pi"] = float(np.pi)
    for c in TABLES + STIFF_TABLES:
        for i, row in enumerate(_rows(c.value)):
            for j, x in enumerate(row):
                vals[f"{c.owner}[{i}][{j}]"] = x
    return vals


def profile_header() -> str:
    """The text of ``pdnn_profile.h``: the counters of the profiling build
    (:data:`PROFILE_COUNTERS`, :data:`PROFILE_FIELDS`). Only the profiling build of the
    ctypes kernel ships it, so ``pdnn_constants.h`` and the FMUs do not change with it."""
    out = ["/* Generated by pdnn-circuit (pdnn_circuit.native.constants.PROFILE_COUNTERS): the counters of the",
           " * profiling build.  Do not edit: change the Python definition. */",
           "#ifndef PDNN_PROFILE_COUNTERS_H", "#define PDNN_PROFILE_COUNTERS_H", ""]
    for name, doc in PROFILE_COUNTERS:
        out.append(f"/* {name}: {doc} */")
    out.append(_enum("PDNN_PROF_", [n for n, _ in PROFILE_COUNTERS]))
    out.append(f"#define PDNN_PROF_COUNT {len(PROFILE_COUNTERS)}")
    out.append("/* per counter: " + ", ".join(PROFILE_FIELDS) + " */")
    out.append(_enum("PDNN_PROF_FIELD_", PROFILE_FIELDS))
    out.append(f"#define PDNN_PROF_FIELDS {len(PROFILE_FIELDS)}")
    out.append("")
    out.append("#endif")
    return "\n".join(out) + "\n"

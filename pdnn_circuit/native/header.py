"""The C core's per-board data and the constants it shares with Python.

The static C sources of the circuit core (``model.c``, ``model.h``, ``board.c``,
``kernel_api.c``) live beside this module and are the same for every board; the board's
sizes, structure, draws and start values travel as data: :func:`board_resource` writes the
FMU's binary resource (:mod:`pdnn_circuit.native.formats`), :func:`structure_arrays` gives
the structure the ctypes kernel (:mod:`pdnn_circuit.native.kernel`) passes at run time.
"""

from __future__ import annotations

from importlib import resources

import numpy as np

from pdnn_circuit.circuit.realization import XI_ORDER
from pdnn_circuit.circuit.roles import SUMMER_ROLES
from pdnn_circuit.core.infinity import BIG, clip_big, render_number, render_numbers_c

__all__ = ["BIG", "PARAMETERS", "CFLAGS", "FIXED_K_MAX", "size_defines", "DEFAULT_MAX_STEPS", "c_number",
           "c_array", "parameter_values", "board_resource", "structure_arrays", "source", "pack_inputs"]

# (FMU name, CircuitSpec field or None, unit, description) — the order of the C core's parameter
# enum P_LAMBDA ... P_TOL, generated from this tuple into pdnn_constants.h
PARAMETERS = (
    ("lambda", "lam", "s", "integrator time constant lambda = RC (gamma = 1/lambda)"),
    ("lam_tol", "lam_tol", None, "relative tolerance of each integrator's lambda, [0, 1)"),
    ("int_dc_gain", "int_dc_gain", None, "integrator op-amp DC gain A0 (leak -d/A0); >= 1e30: ideal"),
    ("int_offset", "int_offset", "V", "integrator input offset bound"),
    ("slew_rate", "slew_rate", "V/s", "integrator slew-rate limit; >= 1e30: ideal"),
    ("int_gbw", "int_gbw", "Hz", "integrator op-amp gain-bandwidth product (a pole in series with each "
     "integrator); >= 1e30: ideal"),
    ("sum_gain_tol", "sum_gain_tol", None, "relative error bound of each summer input weight"),
    ("sum_offset", "sum_offset", "V", "summer input offset bound (times the noise gain)"),
    ("gbw", "gbw", "Hz", "summer op-amp gain-bandwidth product (output pole); >= 1e30: ideal"),
    ("mul_gain_tol", "mul_gain_tol", None, "relative gain error bound of each multiplier"),
    ("mul_offset", "mul_offset", "V", "multiplier output offset bound"),
    ("mul_range", "mul_range", None, "largest |M[i,j]| a multiplier realises (an input beyond it is an error); "
     ">= 1e30: unbounded"),
    ("mul_bits", "mul_bits", None, "resolution of the weights, bits with the sign: M realised as q*rint(M/q), "
     "q = mul_range/2^(bits-1); >= 1e30: exact"),
    ("mul_input_range", "mul_input_range", "V", "multiplier signal input range (the input clips beyond it); "
     ">= 1e30: unbounded"),
    ("mul_bandwidth", "mul_bandwidth", "Hz", "multiplier bandwidth (a first-order pole at each multiplier "
     "output); >= 1e30: ideal"),
    ("mul_slew_rate", "mul_slew_rate", "V/s", "multiplier output slew-rate limit (needs a finite "
     "mul_bandwidth); >= 1e30: ideal"),
    ("lim_threshold_tol", "lim_threshold_tol", "V", "limiter threshold error bound"),
    ("lim_knee", "lim_knee", "V", "limiter soft-knee width; 0: hard clip"),
    ("lim_recovery", "lim_recovery", "s", "limiter overdrive recovery time constant; 0: instant recovery"),
    ("rail", "rail", "V", "op-amp output saturation +-rail; >= 1e30: none"),
    ("kappa", None, "V/unit", "signal scale, volts per problem unit"),
    ("tol", None, None, "settling tolerance: quiescent when ||lambda dd/dt||_2 <= tol*kappa (problem units)"),
    ("integrator", None, None, "ODE integrator, an index without unit: 0 auto (stiff where the stiffness bound "
     "makes explicit steps stability-bound), 1 explicit (DOPRI5; IMEX ARK5(4)8L with lags), 2 stiff (RODAS4, "
     "dense LU)"),
)
DEFAULT_MAX_STEPS = 1_000_000
"""Start value of the step budget of one ``doStep`` (FMU parameter ``max_steps``)."""
CFLAGS = ("-shared", "-fPIC", "-O3", "-Wall", "-Wextra", "-Werror", "-std=c99")
"""Compiler flags of every build of the C core (FMU and kernel)."""
FIXED_K_MAX = 64
"""The largest number of neurons k a build of the C core is specialised for (``-DPDNN_FIXED_K=k``,
:func:`size_defines`): below it the known trip counts let the compiler unroll and vectorise
the short loops; above it the loops are long whatever the build, and one build serves every k."""


def size_defines(k: int) -> tuple:
    """The preprocessor flags that specialise a build of the C core for boards of ``k`` neurons:
    ``("-DPDNN_FIXED_K=k",)`` up to :data:`FIXED_K_MAX`, else none (the build serves any k)."""
    k = int(k)
    return (f"-DPDNN_FIXED_K={k}",) if k <= FIXED_K_MAX else ()


def c_number(x) -> str:
    """A number as C / FMU XML text: ``repr``, ``±1e+30`` for infinite values
    (:func:`pdnn_circuit.core.infinity.render_number`, target ``"c"``)."""
    return render_number(x, "c")


def c_array(ctype, name, values) -> str:
    """A ``static const`` C array of ``values`` (doubles as :func:`c_number`), 8 per line."""
    vals = np.asarray(values).reshape(-1)
    if ctype == "double":
        items = render_numbers_c(vals)
    else:
        items = [str(int(v)) for v in vals.tolist()]
    lines = []
    for i in range(0, len(items), 8):
        lines.append("    " + ", ".join(items[i:i + 8]) + ",")
    return f"static const {ctype} {name}[{len(items)}] = {{\n" + "\n".join(lines) + "\n};\n"


def parameter_values(spec, kappa, tol, integrator="auto"):
    """The parameter vector of the C core in :data:`PARAMETERS` order (infinite values as
    ``±BIG``); ``integrator`` is one of :data:`pdnn_circuit.core.ode.INTEGRATORS`."""
    from pdnn_circuit.core.ode import INTEGRATORS

    if integrator not in INTEGRATORS:
        raise ValueError(f"integrator: {integrator!r} is not one of {', '.join(INTEGRATORS)}")
    vals = []
    for name, field, _, _ in PARAMETERS:
        if name == "kappa":
            vals.append(kappa)
        elif name == "tol":
            vals.append(tol)
        elif name == "integrator":
            vals.append(float(INTEGRATORS.index(integrator)))
        else:
            vals.append(getattr(spec, field))
    return [clip_big(v) for v in vals]


def structure_arrays(board) -> dict:
    """The structure of a lowered board as the C core's ``PdnnBoard`` holds it.

    Returns
    -------
    dict — ``k``, ``n``; ``maskA``, ``maskB`` (k × k, uint8, row-major), ``hasMd``,
    ``hasMTe`` (k, uint8), ``n_inputs`` (``len(SUMMER_ROLES)`` × k, float64, rows in role order)
    """
    net = board.structure()
    real = board.real
    u8 = lambda a: np.ascontiguousarray(np.asarray(a).astype(np.uint8))  # noqa: E731
    return {"k": int(net.k), "n": int(net.n), "maskA": u8(real.maskA), "maskB": u8(real.maskB),
            "hasMd": u8(real.hasMd), "hasMTe": u8(real.hasMTe),
            "n_inputs": np.ascontiguousarray(np.asarray(real.n_inputs, dtype=float))}


def board_resource(board, tol) -> bytes:
    """The FMU's board resource (``resources/board.bin``, :mod:`pdnn_circuit.native.formats`)
    of a lowered board.

    Parameters
    ----------
    board : Board — read for the structure (``netlist``: k, n; the realisation's masks and
        summer input counts), board 0's unit draws ξ, the programmed LVI (``M, p, lo, hi``
        start values), the spec and κ (parameter start values) and the seed
    tol : float — start value of the settling-tolerance parameter, problem units

    Returns
    -------
    bytes — the file's content (deterministic)
    """
    from pdnn_circuit.native.formats import board_bytes

    st = structure_arrays(board)
    real, lvi = board.real, board.lvi
    xi = np.concatenate([np.asarray(real.xi[name][0], float).reshape(-1) for name in XI_ORDER])
    return board_bytes(k=st["k"], n=st["n"], seed=int(board.seed), xi=xi, M0=np.asarray(lvi.M, float),
                       p0=np.asarray(lvi.p, float), lo0=np.maximum(np.asarray(lvi.lo, float), -BIG),
                       hi0=np.minimum(np.asarray(lvi.hi, float), BIG),
                       par0=np.asarray(parameter_values(board.spec, board.kappa, tol), float),
                       maskA=st["maskA"], maskB=st["maskB"], hasMd=st["hasMd"], hasMTe=st["hasMTe"],
                       n_inputs=st["n_inputs"])


def source(name: str) -> str:
    """The text of a static C source of the core (``model.c``, ``model.h``, ``kernel_api.c``)."""
    return resources.files("pdnn_circuit.native").joinpath(name).read_text()


def pack_inputs(lvi, buf=None) -> np.ndarray:
    """The C core's input vector ``[M (row-major), p, lo, hi]`` of an LVI, infinite
    thresholds as ``±BIG`` (:mod:`pdnn_circuit.core.infinity`); written into ``buf`` if given."""
    k = lvi.k
    kk = k * k
    if buf is None:
        buf = np.empty(kk + 3 * k)
    buf[:kk] = np.asarray(lvi.M, float).reshape(-1)
    buf[kk:kk + k] = lvi.p
    np.maximum(lvi.lo, -BIG, out=buf[kk + k:kk + 2 * k])
    np.minimum(lvi.hi, BIG, out=buf[kk + 2 * k:])
    return buf

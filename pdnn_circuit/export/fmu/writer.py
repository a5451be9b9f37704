"""Export the emulator's circuit as an FMI 2.0 or 3.0 co-simulation FMU (generated C).

One source of truth: the FMU is rendered from the same lowered
:class:`~pdnn_circuit.circuit.board.Board` that :mod:`pdnn_circuit.circuit.emulator` runs
(:func:`pdnn_circuit.circuit.emulator.prepare`). The binary resource ``resources/board.bin``
(:mod:`pdnn_circuit.native.formats`, read at instantiation) holds the structure (``k, n``,
multiplier masks, which neurons have Σ1/Σ4, summer input counts), the *unit draws*
ξ ∈ [−1, 1] of every sampled component and the start values; the static C core
``model.c`` computes each component value from ξ and the tolerance parameters exactly
as :func:`~pdnn_circuit.circuit.realization.realize` does, so tolerances, rails, λ, … are FMU
parameters (start values: the spec's) while the seed — the board — is fixed. The C
sources are the same for every board, so the compile time does not grow with k.

Conventions of the FMU (see docs/fmu.md): inputs ``M[i,j]``, ``p[i]``,
``lo[i]``, ``hi[i]`` (FMI 3: the arrays ``M``, ``p``, ``lo``, ``hi``) in problem units,
``|x| ≥ 1e30`` meaning ±∞ for the thresholds and the ideal (infinite) parameters; outputs
``d[i]`` (FMI 3: ``d``), ``residual``, ``settled``, ``settle_time``. Both versions share
the model core ``model.c``, its board reader ``board.c``, the board resource and the
constants it shares with the Python code, ``pdnn_constants.h``
(:mod:`pdnn_circuit.native.constants`); only the thin API layer
(``fmi2.c`` or ``fmi3.c``), the headers and the package layout differ.
"""

from __future__ import annotations

import hashlib
import os
import subprocess
import zipfile
from dataclasses import dataclass
from importlib import resources
from xml.sax.saxutils import escape

import numpy as np

from pdnn_circuit._version import __version__
from pdnn_circuit.core.infinity import render_numbers_c
from pdnn_circuit.native.cache import cached_build, cached_object, compiler_identity, find_compiler
from pdnn_circuit.native.constants import (FMI_VARIABLES, HEADER_NAME, SHARED_SOURCE, constants_header,
                                           shared_source_inputs)
from pdnn_circuit.native.formats import (BOARD_NAME, TOKEN_BUILD_GROUPS, TOKEN_CRC_GROUP, TOKEN_GROUPS,
                                         board_crc)
from pdnn_circuit.native.header import (BIG, CFLAGS, DEFAULT_MAX_STEPS, PARAMETERS, board_resource, c_number,
                                        parameter_values, size_defines, source)

__all__ = ["export_fmu", "FmuExport", "PARAMETERS", "variable_names", "BIG", "fmu_token", "FMU_CACHE"]

FMI_VERSIONS = (2, 3)
_C_FILES = {2: ("model.c", "board.c", "stiff.c", "fmi2.c"), 3: ("model.c", "board.c", "stiff.c", "fmi3.c")}
_STATIC_SOURCES = {v: ("model.h", "board.h", "stiff.h") + files for v, files in _C_FILES.items()}
_FMI_HEADERS = {2: ("fmi2Functions.h", "fmi2FunctionTypes.h", "fmi2TypesPlatform.h"),
                3: ("fmi3Functions.h", "fmi3FunctionTypes.h", "fmi3PlatformTypes.h")}
BUILD_HEADER = "build.h"
"""The generated header with the build's content hash ``PDNN_BUILD_ID`` (see :func:`fmu_token`)."""
FMU_CACHE = "fmu-binaries"
"""The cache sub-folder of compiled FMU binaries (:func:`pdnn_circuit.native.cache.cached_build`):
one per FMI version, size k, model identifier, sources, flags and compiler."""
BINARY_DIRS = {2: "linux64", 3: "x86_64-linux"}
"""``binaries/<dir>`` of the compiled shared library, by FMI version."""


@dataclass
class FmuExport:
    """What :func:`export_fmu` wrote.

    Attributes
    ----------
    path : str — the ``.fmu`` file
    guid : str — GUID (FMI 2) or instantiation token (FMI 3), derived from the content
    model_identifier : str
    k, n : int — neurons, primal variables
    kappa : float — start value of the signal scale, V/unit
    spec : CircuitSpec; seed : int; sparse : bool
    board : Board — the lowered board the FMU renders: ``board.lvi`` the programmed inputs,
        ``board.unscale`` maps the FMU's ``d`` to the problem's, ``board.programmed(lvi)``
        gives another problem's inputs
    """

    path: str
    guid: str
    model_identifier: str
    k: int
    n: int
    kappa: float
    spec: object
    seed: int
    sparse: bool
    fmi_version: int = 2
    board: object = None

    @property
    def instantiation_token(self) -> str:
        """The FMI 3 name of :attr:`guid`."""
        return self.guid

    def to_dict(self) -> dict:
        return {"path": self.path, "guid": self.guid, "model_identifier": self.model_identifier,
                "fmi_version": self.fmi_version, "k": self.k, "n": self.n, "kappa_V_per_unit": self.kappa,
                "circuit": self.spec.name, "seed": self.seed, "sparse": self.sparse,
                **({"programming": self.board.programming, "max_abs_weight": self.board.max_abs_weight}
                   if self.board is not None else {})}


def variable_names(k: int, fmi_version: int = 2) -> dict:
    """FMU variable name → value reference (:data:`~pdnn_circuit.native.constants.FMI_VARIABLES`,
    the layout of the C core's ``VR_*`` / ``VR3_*``).

    FMI 2 has one scalar variable per element (``M[1,1]`` … ``d[k]``); FMI 3 has the
    independent variable ``time`` and one array variable each for ``M`` (k × k,
    row-major), ``p``, ``lo``, ``hi`` and ``d`` (k). The scalar variables that follow
    are the same in both.
    """
    if fmi_version not in FMI_VERSIONS:
        raise ValueError(f"fmi_version: must be 2 or 3, got {fmi_version!r}")
    names = {"time": 0} if fmi_version == 3 else {}
    for var, size in FMI_VARIABLES:  # the order of the C core's VR_* / VR3_* (pdnn_constants.h)
        if size == "npar":
            elements = [p[0] for p in PARAMETERS]
        elif size == 1 or fmi_version == 3:
            elements = [var]
        elif size == "kk":
            elements = [f"{var}[{i + 1},{j + 1}]" for i in range(k) for j in range(k)]
        else:
            elements = [f"{var}[{i + 1}]" for i in range(k)]
        for name in elements:
            names[name] = len(names)
    return names


_UNITS_XML = """  <UnitDefinitions>
    <Unit name="s"><BaseUnit s="1"/></Unit>
    <Unit name="V"><BaseUnit kg="1" m="2" s="-3" A="-1"/></Unit>
    <Unit name="V/s"><BaseUnit kg="1" m="2" s="-4" A="-1"/></Unit>
    <Unit name="Hz"><BaseUnit s="-1"/></Unit>
    <Unit name="1/s"><BaseUnit s="-1"/></Unit>
    <Unit name="V/unit"><BaseUnit kg="1" m="2" s="-3" A="-1"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="errors (always logged)"/>
    <Category name="logAll" description="everything"/>
  </LogCategories>"""

_DESC = {"residual": "projection residual ||P(d - (M d + p)) - d||_inf of the programmed LVI",
         "settle_time": "circuit time since the inputs last changed, frozen once settled",
         "settled": "integrators quiescent since the inputs last changed",
         "max_steps": "ODE step budget of one doStep",
         "seed": "seed of the sampled component values (fixed at export)",
         "k": "neurons", "n": "primal variables",
         "steps": "ODE steps taken since instantiation",
         "convergence_rate": "fitted exponential decay rate of the quiescence ||lambda dd/dt||_2 since the inputs "
                             "last changed (least squares of its log over the points between 10 % of its peak "
                             "and tol); NaN with fewer than 4 such points"}


def _header_attrs(k, n, spec, seed, ident, sparse) -> str:
    return (f'modelName="{escape(ident)}"\n'
            f'  description="LVI-PDNN analog QP-solver circuit (Li et al. 2016, Fig. 1): k = {k}, n = {n}, '
            f'circuit {escape(spec.name)}, seed {seed}, {"sparse" if sparse else "dense"}"\n'
            f'  generationTool="pdnn-circuit {__version__}"\n'
            f'  variableNamingConvention="structured"')


def _default_experiment(spec) -> str:
    return f'  <DefaultExperiment startTime="0" stopTime="{c_number(100 * spec.lam)}" stepSize="{c_number(spec.lam)}"/>'


def _model_description(k, n, lvi, spec, kappa, tol, seed, guid, ident, sparse) -> str:
    vrs = variable_names(k)
    rows, outputs = [], []

    def add(xml, output=False):
        rows.append(xml)
        if output:
            outputs.append(len(rows))

    def real(name, causality, variability, desc, start=None, unit=None, initial=None):
        attrs = f'name="{escape(name)}" valueReference="{vrs[name]}" causality="{causality}" ' \
                f'variability="{variability}"'
        if initial:
            attrs += f' initial="{initial}"'
        attrs += f' description="{escape(desc)}"'
        inner = "<Real"
        if unit:
            inner += f' unit="{escape(unit)}"'
        if start is not None:
            inner += f' start="{c_number(start)}"'
        return f"    <ScalarVariable {attrs}>\n      {inner}/>\n    </ScalarVariable>"

    # the k^2 weights: the rows real() would give, built in one pass (160 000 of them at k = 400)
    starts = iter(render_numbers_c(lvi.M))
    vr_m = vrs["M[1,1]"]
    labels = [str(a + 1) for a in range(k)]
    rows.extend(f'    <ScalarVariable name="M[{a},{b}]" valueReference="{vr_m + ij}" causality="input" '
                f'variability="continuous" description="LVI matrix entry (multiplier weight)">\n'
                f'      <Real start="{next(starts)}"/>\n    </ScalarVariable>'
                for ij, (a, b) in enumerate((a, b) for a in labels for b in labels))
    for i in range(k):
        add(real(f"p[{i + 1}]", "input", "continuous", "LVI vector entry (source)", lvi.p[i]))
    for i in range(k):
        add(real(f"lo[{i + 1}]", "input", "continuous", "lower limiter threshold (<= -1e30: -inf)", lvi.lo[i]))
    for i in range(k):
        add(real(f"hi[{i + 1}]", "input", "continuous", "upper limiter threshold (>= 1e30: +inf)", lvi.hi[i]))
    for i in range(k):
        kind = "primal" if i < n else "dual"
        add(real(f"d[{i + 1}]", "output", "continuous", f"integrator output ({kind}), problem units"),
            output=True)
    add(real("residual", "output", "continuous",
             "projection residual ||P(d - (M d + p)) - d||_inf of the programmed LVI"), output=True)
    add(real("settle_time", "output", "continuous",
             "circuit time since the inputs last changed, frozen once settled", unit="s"), output=True)
    add(real("convergence_rate", "output", "continuous", _DESC["convergence_rate"], unit="1/s"), output=True)
    for (name, _, unit, desc), val in zip(PARAMETERS, parameter_values(spec, kappa, tol)):
        add(real(name, "parameter", "fixed", desc, val, unit=unit, initial="exact"))
    add(f'    <ScalarVariable name="settled" valueReference="{vrs["settled"]}" causality="output" '
        f'variability="discrete" description="integrators quiescent since the inputs last changed">\n'
        f'      <Boolean/>\n    </ScalarVariable>', output=True)
    add(f'    <ScalarVariable name="max_steps" valueReference="{vrs["max_steps"]}" causality="parameter" '
        f'variability="fixed" initial="exact" description="ODE step budget of one doStep">\n'
        f'      <Integer start="{DEFAULT_MAX_STEPS}"/>\n    </ScalarVariable>')
    for name, val, desc in (("seed", seed, "seed of the sampled component values (fixed at export)"),
                            ("k", k, "neurons"), ("n", n, "primal variables")):
        add(f'    <ScalarVariable name="{name}" valueReference="{vrs[name]}" causality="local" '
            f'variability="constant" initial="exact" description="{escape(desc)}">\n'
            f'      <Integer start="{int(val)}"/>\n    </ScalarVariable>')
    add(f'    <ScalarVariable name="steps" valueReference="{vrs["steps"]}" causality="local" '
        f'variability="discrete" initial="calculated" description="ODE steps taken since instantiation">\n'
        f'      <Integer/>\n    </ScalarVariable>')
    outs = "\n".join(f'      <Unknown index="{i}"/>' for i in outputs)
    files = "\n".join(f'        <File name="{f}"/>' for f in _C_FILES[2])
    return f"""<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  guid="{guid}"
  {_header_attrs(k, n, spec, seed, ident, sparse)}
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="{ident}"
    canHandleVariableCommunicationStepSize="true"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    canNotUseMemoryManagementFunctions="false"
    providesDirectionalDerivative="false">
    <SourceFiles>
{files}
    </SourceFiles>
  </CoSimulation>
{_UNITS_XML}
{_default_experiment(spec)}
  <ModelVariables>
{chr(10).join(rows)}
  </ModelVariables>
  <ModelStructure>
    <Outputs>
{outs}
    </Outputs>
    <InitialUnknowns>
{outs}
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
"""


def _model_description3(k, n, lvi, spec, kappa, tol, seed, token, ident, sparse) -> str:
    """modelDescription.xml of FMI 3.0: the inputs and ``d`` as arrays with ``<Dimension>``."""
    vrs = variable_names(k, 3)
    rows, outputs = [], []

    def var(tag, name, causality, variability, desc, start=None, unit=None, initial=None, dims=(),
            output=False):
        attrs = f'name="{name}" valueReference="{vrs[name]}" causality="{causality}"'
        if variability:
            attrs += f' variability="{variability}"'
        if initial:
            attrs += f' initial="{initial}"'
        if unit:
            attrs += f' unit="{escape(unit)}"'
        attrs += f' description="{escape(desc)}"'
        if start is not None:
            vals = np.asarray(start).reshape(-1)  # k² of them for M: rendered in one pass
            attrs += ' start="' + " ".join(render_numbers_c(vals) if tag == "Float64" else
                                           [str(int(v)) for v in vals]) + '"'
        if dims:
            inner = "".join(f'\n      <Dimension start="{d}"/>' for d in dims)
            rows.append(f"    <{tag} {attrs}>{inner}\n    </{tag}>")
        else:
            rows.append(f"    <{tag} {attrs}/>")
        if output:
            outputs.append(vrs[name])

    var("Float64", "time", "independent", "continuous", "simulation time", unit="s")
    var("Float64", "M", "input", "continuous", "LVI matrix (multiplier weights), k x k, row-major", lvi.M,
        dims=(k, k))
    var("Float64", "p", "input", "continuous", "LVI vector (sources)", lvi.p, dims=(k,))
    var("Float64", "lo", "input", "continuous", "lower limiter thresholds (<= -1e30: -inf)", lvi.lo, dims=(k,))
    var("Float64", "hi", "input", "continuous", "upper limiter thresholds (>= 1e30: +inf)", lvi.hi, dims=(k,))
    var("Float64", "d", "output", "continuous",
        f"integrator outputs, problem units: d[1..{n}] primal, d[{n + 1}..{k}] dual", dims=(k,), output=True)
    var("Float64", "residual", "output", "continuous", _DESC["residual"], output=True)
    var("Float64", "settle_time", "output", "continuous", _DESC["settle_time"], unit="s", output=True)
    var("Float64", "convergence_rate", "output", "continuous", _DESC["convergence_rate"], unit="1/s", output=True)
    for (name, _, unit, desc), val in zip(PARAMETERS, parameter_values(spec, kappa, tol)):
        var("Float64", name, "parameter", "fixed", desc, val, unit=unit, initial="exact")
    var("Boolean", "settled", "output", "discrete", _DESC["settled"], output=True)
    var("Int32", "max_steps", "parameter", "fixed", _DESC["max_steps"], DEFAULT_MAX_STEPS, initial="exact")
    for name, val in (("seed", seed), ("k", k), ("n", n)):
        var("Int32", name, "local", "constant", _DESC[name], val, initial="exact")
    var("Int64", "steps", "local", "discrete", _DESC["steps"], initial="calculated")
    structure = [f'    <Output valueReference="{vr}"/>' for vr in outputs]
    structure += [f'    <InitialUnknown valueReference="{vr}"/>' for vr in outputs]
    return f"""<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="3.0"
  instantiationToken="{token}"
  {_header_attrs(k, n, spec, seed, ident, sparse)}>
  <CoSimulation
    modelIdentifier="{ident}"
    canHandleVariableCommunicationStepSize="true"
    canGetAndSetFMUState="true"
    canSerializeFMUState="true"
    hasEventMode="false"
    providesIntermediateUpdate="false"
    mightReturnEarlyFromDoStep="false"/>
{_UNITS_XML}
{_default_experiment(spec)}
  <ModelVariables>
{chr(10).join(rows)}
  </ModelVariables>
  <ModelStructure>
{chr(10).join(structure)}
  </ModelStructure>
</fmiModelDescription>
"""


def _build_description(ident) -> str:
    """``sources/buildDescription.xml`` (FMI 3.0 source-code FMUs)."""
    files = "\n".join(f'      <SourceFile name="{f}"/>' for f in _C_FILES[3])
    return f"""<?xml version="1.0" encoding="UTF-8"?>
<fmiBuildDescription fmiVersion="3.0">
  <BuildConfiguration modelIdentifier="{ident}"
    description="plain C99; needs no preprocessor definitions; link with the C math library (-lm on POSIX)">
    <SourceFileSet language="C99">
{files}
      <IncludeDirectory name="."/>
    </SourceFileSet>
  </BuildConfiguration>
</fmiBuildDescription>
"""


def _api_source(name: str) -> str:
    """``model.*`` from the native core, ``fmi2.c``/``fmi3.c`` from this package."""
    if name.startswith("fmi"):
        return resources.files("pdnn_circuit.export.fmu").joinpath(name).read_text()
    return source(name)


def fmi_headers(version: int = 2) -> dict:
    """The standard FMI headers shipped with fmpy, ``{name: text}``."""
    import fmpy

    if version not in FMI_VERSIONS:
        raise ValueError(f"version: must be 2 or 3, got {version!r}")
    d = os.path.join(os.path.dirname(fmpy.__file__), "c-code")
    names = _FMI_HEADERS[version]
    out = {}
    for n in names:
        p = os.path.join(d, n)
        if not os.path.isfile(p):
            raise RuntimeError(f"{p}: FMI header not found in the fmpy installation")
        with open(p) as fh:
            out[n] = fh.read()
    return out


def fmu_token(build_key: str, board_bin: bytes, model_identifier: str) -> str:
    """An FMU's GUID (FMI 2) / instantiationToken (FMI 3), ``{CCCCCCCC-BBBB-BBBB-HHHH-HHHHHHHHHHHH}``.

    ``C``: the CRC-32 of the board resource, ``B``: the first 8 hexadecimal digits of the
    build's content hash ``build_key`` (the binary's ``PDNN_BUILD_ID``), ``H``: 64 bits of the
    content hash of build, board and model identifier. The binary checks ``B`` against its own
    and refuses a board resource whose CRC-32 is not ``C`` (``pdnn_token_check`` in ``board.c``),
    so that the one cached binary of a size serves every board and still refuses another FMU's.
    """
    h = hashlib.sha256(build_key.encode() + b"\0" + board_bin + b"\0" + model_identifier.encode()).hexdigest()
    groups = {TOKEN_CRC_GROUP: f"{board_crc(board_bin):08x}"}
    at = 0
    for g in TOKEN_BUILD_GROUPS:
        groups[g] = build_key[at:at + TOKEN_GROUPS[g]]
        at += TOKEN_GROUPS[g]
    at = 0
    for g, n in enumerate(TOKEN_GROUPS):
        if g not in groups:
            groups[g] = h[at:at + n]
            at += n
    return "{" + "-".join(groups[g] for g in range(len(TOKEN_GROUPS))) + "}"


def compile_sources(src_dir, out_so, c_files=_C_FILES[2], cc=None, k=None, objects=()):
    """Compile the FMU sources into a shared library with ``-Wall -Wextra -Werror``; with
    ``k`` up to :data:`~pdnn_circuit.native.header.FIXED_K_MAX`, specialised for boards of k
    neurons (``-DPDNN_FIXED_K=k``: the loops' trip counts known to the compiler); the sources
    build without it too, for any k. ``objects``: compiled object files linked in as well."""
    exe = find_compiler(cc, "export FMUs")
    defines = list(size_defines(k)) if k is not None else []
    cmd = [exe, *CFLAGS, *defines, "-I", str(src_dir), "-o", str(out_so),
           *[os.path.join(src_dir, f) for f in c_files], *map(str, objects), "-lm"]
    res = subprocess.run(cmd, capture_output=True, text=True)
    if res.returncode != 0:
        errors = [ln for ln in res.stderr.splitlines() if "error" in ln.lower()]
        first = errors[0].strip() if errors else (res.stderr.strip().splitlines() or ["no message"])[0]
        raise RuntimeError(f"compiling the FMU failed: {first}\n{' '.join(cmd)}\n{res.stderr}")
    return out_so


def export_fmu(lvi_or_qp, path, *, fmi_version: int = 2, circuit="ideal", seed: int = 0,
               sparse: bool = False, tol: float = 1e-6, lam: float | None = None,
               model_identifier: str = "PDNNCircuit", cc: str | None = None,
               programming: str = "scaled") -> FmuExport:
    """Export the circuit of a QP or LVI as a co-simulation FMU.

    Parameters
    ----------
    lvi_or_qp : QP or LVI
        Its size fixes the circuit; its values are the start values of the inputs.
    path : str or PathLike — the ``.fmu`` to write
    fmi_version : int — 2 (FMI 2.0, one scalar variable per element) or 3 (FMI 3.0
        co-simulation, array variables: a modelDescription of 38 variables whatever k, which
        fmpy reads in well under a second where FMI 2's k² + 5k + 31 take seconds from
        k ≈ 240 on and its ``validate_fmu`` minutes from k ≈ 100 on; docs/fmu.md, "Large k")
    circuit : str or CircuitSpec — ``ideal``, ``typical`` or a TOML file
    seed : int — seed of the sampled component values (the board; fixed in the FMU)
    sparse : bool — prune structurally-zero multipliers (from the given problem's M)
    tol : float — settling tolerance, problem units (the FMU's parameter ``tol`` starts at its
        equivalent on the programmed state, :meth:`~pdnn_circuit.circuit.board.Board.quiescence_tol`)
    lam : float, optional — override the spec's λ, s
    model_identifier : str — C identifier of the binary
    cc : str, optional — C compiler (default ``$CC`` or ``gcc``)
    programming : {"scaled", "raw"} — how the problem is programmed
        (:func:`pdnn_circuit.circuit.board.lower`): the FMU's inputs ``M, p, lo, hi`` start
        at the programmed (for ``"scaled"``: equilibrated) values and its ``d`` is the
        programmed state (docs/fmu.md, "Programming")

    Returns
    -------
    FmuExport

    Raises
    ------
    ValueError — invalid arguments; RuntimeError — no C compiler or compilation failed
    """
    from pdnn_circuit.circuit.emulator import prepare
    from pdnn_circuit.core.lvi import LVI
    from pdnn_circuit.core.qp import QP

    if isinstance(fmi_version, bool) or fmi_version not in FMI_VERSIONS:
        raise ValueError(f"fmi_version: must be 2 or 3, got {fmi_version!r}")
    if not isinstance(lvi_or_qp, (QP, LVI)):
        raise TypeError(f"lvi_or_qp: expected a QP or LVI, got {type(lvi_or_qp).__name__}")
    if not model_identifier.isidentifier():
        raise ValueError(f"model_identifier: must be a C identifier, got {model_identifier!r}")
    tol = float(tol)
    if not (0 < tol < BIG):
        raise ValueError(f"tol: must be finite and > 0, got {tol!r}")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or not 0 <= seed < 2 ** 31:
        raise ValueError(f"seed: must be an integer in [0, 2^31), got {seed!r}")
    board = prepare(lvi_or_qp, circuit, seed=int(seed), sparse=sparse, lam=lam, programming=programming)
    net, spec, lvi, kappa = board.netlist, board.spec, board.lvi, board.kappa
    tol = board.quiescence_tol(tol)  # the FMU's quiescence test is on its programmed state
    board_bin = board_resource(board, tol)
    sources = {name: _api_source(name) for name in _STATIC_SOURCES[fmi_version]}
    sources[HEADER_NAME] = constants_header()
    sources.update(fmi_headers(fmi_version))
    exe = find_compiler(cc, "export FMUs")
    defines = size_defines(net.k)
    build = hashlib.sha256()  # everything the binary is built from, nothing of the board
    for name in sorted(sources):
        build.update(name.encode() + b"\0" + sources[name].encode() + b"\0")
    for part in (*CFLAGS, *defines, *_C_FILES[fmi_version], model_identifier, compiler_identity(exe)):
        build.update(part.encode() + b"\0")
    build_key = build.hexdigest()
    build_id = build_key[:sum(TOKEN_GROUPS[g] for g in TOKEN_BUILD_GROUPS)]
    sources[BUILD_HEADER] = (f"/* Generated: the content hash of the FMU's sources and build flags, which its token "
                             f"(GUID) repeats; one binary serves every board of its size. */\n"
                             f'#define PDNN_BUILD_ID "{build_id}"\n')
    guid = fmu_token(build_key, board_bin, model_identifier)
    md = _model_description if fmi_version == 2 else _model_description3
    xml = md(net.k, net.n, lvi, spec, kappa, tol, seed, guid, model_identifier, sparse)
    if fmi_version == 3:
        sources["buildDescription.xml"] = _build_description(model_identifier)
    path = os.fspath(path)
    c_files = _C_FILES[fmi_version]

    def compile_into(tmp):
        for name, text in sources.items():
            with open(os.path.join(tmp, name), "w") as fh:
                fh.write(text)
        # the size-independent source as its object cached for these flags (one compile for every k)
        obj = cached_object(FMU_CACHE, exe, CFLAGS, SHARED_SOURCE, shared_source_inputs(sources))
        return compile_sources(tmp, os.path.join(tmp, model_identifier + ".so"),
                               c_files=tuple(f for f in c_files if f != SHARED_SOURCE), cc=exe, k=net.k, objects=(obj,))

    size = f"k{net.k}" if defines else "kany"  # one binary serves every board of a size beyond FIXED_K_MAX
    so = cached_build(FMU_CACHE, f"{model_identifier}_fmi{fmi_version}_{size}_{build_key[:24]}.so", compile_into,
                      "FMU binary")
    parent = os.path.dirname(os.path.abspath(path))
    os.makedirs(parent, exist_ok=True)
    from pdnn_circuit.core.atomic import atomic_write

    with atomic_write(path, "wb") as fh, zipfile.ZipFile(fh, "w", zipfile.ZIP_DEFLATED) as zf:
        zf.writestr("modelDescription.xml", xml)  # a complete FMU replaces the old one, or nothing does
        zf.write(so, f"binaries/{BINARY_DIRS[fmi_version]}/{model_identifier}.so")
        zf.writestr(f"resources/{BOARD_NAME}", board_bin)
        for name in sorted(sources):
            zf.writestr(f"sources/{name}", sources[name])
    return FmuExport(path=path, guid=guid, model_identifier=model_identifier, k=net.k, n=net.n,
                     kappa=float(kappa), spec=spec, seed=int(seed), sparse=bool(sparse),
                     fmi_version=int(fmi_version), board=board)

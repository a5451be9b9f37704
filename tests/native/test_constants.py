"""One definition of every number the C core shares with Python (pdnn_circuit.native.constants).

(a) ``pdnn_constants.h`` renders every constant, table and layout of the Python definitions,
exactly; (b) the hand-written C sources carry no literal that repeats a shared number, and
every literal they do carry is trivial or a C-only number justified below; (c) with gcc, the
header's formulas and layouts compute what the Python code computes, and the compiled core
still gives the results it gave before its numbers were generated.
"""

from __future__ import annotations

import hashlib
import json
import platform
import re
import subprocess
from importlib import resources

import numpy as np
import pytest

from helpers import require_tool
from pdnn_circuit.circuit import emulator, netlist, realization
from pdnn_circuit.core import ideal, ode
from pdnn_circuit.native import constants, formats, header
from pdnn_circuit.native.constants import (FMI_VARIABLES, HEADER_NAME, KERNEL_OUTPUTS, SCALARS, STIFF_TABLES, TABLES,
                                           constants_header, shared_values)

C_SOURCES = (("pdnn_circuit.native", "model.c"), ("pdnn_circuit.native", "model.h"),
             ("pdnn_circuit.native", "stiff.c"), ("pdnn_circuit.native", "stiff.h"),
             ("pdnn_circuit.native", "kernel_api.c"), ("pdnn_circuit.native", "board.c"),
             ("pdnn_circuit.native", "board.h"), ("pdnn_circuit.native", "profile.c"),
             ("pdnn_circuit.native", "profile.h"), ("pdnn_circuit.export.fmu", "fmi2.c"),
             ("pdnn_circuit.export.fmu", "fmi3.c"))
"""The hand-written C sources of the core and its FMI layers."""

TRIVIAL = {0.0, 1.0, 2.0, 0.5}
"""Magnitudes every C source may write: zero, one (increments, ``1.0 +`` of a relative
tolerance, ``1u`` steps), two (``2 * i`` strides, the FMI version 2) and one half."""

C_ONLY = {
    46340: "model.h: the largest k with k*k in an int (#error guard)",
    3: "model.h: the three vectors x, M x, M^T M x of the power iteration (w_pow); "
       "PDNN_STATE_VERSION 3u; fmi3.c: the FMI version 3 passed to the state functions",
    64: "model.h PDNN_TOKEN_MAX: bytes of the GUID kept in a saved FMU state",
    0x534E4450: "model.h PDNN_STATE_MAGIC, 'PDNS'",
    48: "model.c: buffer for an input's name",
    96: "model.c pdnn_check_parameters: buffer for a formatted reason (mul_bits)",
    160: "model.c: buffer for a message about a state's input",
    128: "fmi2.c: buffer for the instance name",
    512: "fmi2.c, fmi3.c: MSG_LEN, buffer for a log message",
    1e-9: "model.c pdnn_check_step: relative tolerance of the FMI communication point; "
          "profile.c: seconds per nanosecond",
    199309: "profile.c: _POSIX_C_SOURCE 199309L, the POSIX revision with clock_gettime",
    1e-300: "model.c pdnn_check_step: absolute floor of that tolerance",
    37.5: "model.c add_knee: |z| beyond which softplus(z) rounds to z or exp(z) (argued there)",
    746.0: "model.c add_knee: exp(z) underflows to 0 below -746",
    1.4426950408889634: "model.c add_knee: log2(e), the binary exponent of exp(z)",
    2.0 ** -55: "model.c add_knee: a quarter ulp of 1 (0x1p-55)",
    14695981039346656037: "model.c: FNV-1a 64 offset basis (state checksum)",
    1099511628211: "model.c: FNV-1a 64 prime",
    30: "model.c: rate_stride <= 1 << 30 in the state check",
    2147483647: "fmi2.c: INT_MAX, the largest max_steps an fmi2Integer can carry",
}
"""Literals of the C sources that no Python code shares, each with where and why."""

_NUMBER = re.compile(r"(?<![A-Za-z0-9_.])(0[xX](?:[0-9a-fA-F]+\.?[0-9a-fA-F]*|\.[0-9a-fA-F]+)(?:[pP][-+]?\d+)?"
                     r"|(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)([uUlLfF]*)(?![A-Za-z0-9_.])")


def strip_c(text: str) -> str:
    """C text without comments, string and character literals (line breaks kept) and
    without ``#include`` lines."""
    out, i, n = [], 0, len(text)
    while i < n:
        if text.startswith("/*", i):
            j = text.index("*/", i + 2)
            out.append("\n" * text.count("\n", i, j))
            i = j + 2
        elif text.startswith("//", i):
            j = text.find("\n", i)
            i = n if j < 0 else j
        elif text[i] in "\"'":
            q, j = text[i], i + 1
            while text[j] != q:
                j += 2 if text[j] == "\\" else 1
            out.append(q + q)
            i = j + 1
        else:
            out.append(text[i])
            i += 1
    return "\n".join("" if ln.lstrip().startswith("#include") else ln for ln in "".join(out).split("\n"))


def _value(token: str) -> float:
    if token[:2].lower() == "0x":
        return float.fromhex(token) if any(c in token.lower() for c in ".p") else float(int(token, 16))
    return float(token)


def literals(text: str):
    """``(line, token, |value|)`` of every numeric literal of C source text."""
    for ln, line in enumerate(strip_c(text).split("\n"), 1):
        for m in _NUMBER.finditer(line):
            yield ln, m.group(0), abs(_value(m.group(1)))


def _sources():
    return [(name, resources.files(pkg).joinpath(name).read_text()) for pkg, name in C_SOURCES]


def test_scanner_finds_literals():
    text = 'x = 0.01 * y; /* 20 */ s = "1.05"; z = 0x1p-55 + 1e30 + 20u; // 4\n#include "a1.h"\nw = v2 + f9(3);'
    assert [tok for _, tok, _ in literals(text)] == ["0.01", "0x1p-55", "1e30", "20u", "3"]


# ------------------------------------------------------------------- (a) the header
def _defines(text):
    return dict(re.findall(r"^#define (\w+) (.+?)\s*$", text, re.M))


def test_header_renders_every_scalar_exactly():
    text = constants_header()
    defs = _defines(text)
    for c in SCALARS:
        assert c.c_name in defs, c.c_name
        body = defs[c.c_name].strip("()")
        if isinstance(c.value, int):
            assert body == str(c.value), c.owner
        else:
            assert float(body) == c.value and body == repr(float(c.value)), c.owner
        assert c.owner in text  # the comment names the Python definition
    assert float(defs["PDNN_PI"]) == np.pi


def test_header_tables_are_the_python_tableaus():
    text = constants_header()
    for c in TABLES + STIFF_TABLES:
        m = re.search(rf"static const double {c.c_name}((?:\[\d+\])+) = \{{(.*?)\}};", text, re.S)
        assert m, c.c_name
        got = [float(x) for x in re.findall(r"[-+0-9.e]+", m.group(2))]
        rows = c.value if isinstance(c.value, list) else [c.value]
        width = max(len(r) for r in rows)
        want = [float(x) for r in rows for x in list(r) + [0.0] * (width - len(r))]
        assert got == want, c.owner
        assert [int(d) for d in re.findall(r"\d+", m.group(1))] == ([len(rows), width] if isinstance(c.value, list)
                                                                    else [width])


def test_the_owning_modules_define_what_the_header_names():
    owners = {c.owner for c in SCALARS + TABLES + STIFF_TABLES}
    # the numbers the C core used to carry as copies
    for must in ("pdnn_circuit.core.ideal.STIFFNESS_ITERATIONS", "pdnn_circuit.core.ideal.STIFFNESS_MARGIN",
                 "pdnn_circuit.core.ideal.ERR_FACTOR", "pdnn_circuit.circuit.emulator.POLE_ATOL_FRACTION",
                 "pdnn_circuit.circuit.emulator.POLE_ATOL_MOTION", "pdnn_circuit.circuit.emulator.RATE_FIT_TOP",
                 "pdnn_circuit.circuit.emulator.RATE_FIT_MIN_POINTS", "pdnn_circuit.native.header.BIG",
                 "pdnn_circuit.core.ode.STEP_SAFETY", "pdnn_circuit.core.ode.STEP_MAX_FACTOR",
                 "pdnn_circuit.core.ode.STEP_MIN_FACTOR", "pdnn_circuit.core.ode.STEP_REJECT_MIN_FACTOR",
                 "pdnn_circuit.core.ode.STEP_EXPONENT", "pdnn_circuit.core.ode.DIVERGE_AT",
                 "pdnn_circuit.core.ode.DP_A", "pdnn_circuit.core.ode.ARK_AE", "pdnn_circuit.core.ode.ARK_E"):
        assert must in owners, must
    for c in SCALARS + TABLES + STIFF_TABLES:
        assert c.value is getattr(c.module, c.name)  # read from the owner, not copied
    assert len({c.c_name for c in SCALARS + TABLES + STIFF_TABLES}) == len(SCALARS + TABLES + STIFF_TABLES)


def test_python_reads_its_own_definitions(monkeypatch):
    """The Python side uses the named constants too (a change there moves both)."""
    from pdnn_circuit.core.lvi import LVI

    lvi = LVI(M=np.array([[2.0]]), p=np.array([0.0]), lo=np.array([-1.0]), hi=np.array([1.0]), n=1)
    s = ideal.STIFFNESS_MARGIN * 2.0
    assert ideal.stiffness(lvi) == s * (1.0 + s)
    assert ideal.local_error_tol(1e-6, lvi) == ideal.ERR_FACTOR * 1e-6 / (s * (1.0 + s))
    monkeypatch.setattr(ideal, "STIFFNESS_MARGIN", 2.0)
    assert ideal.stiffness(lvi) == 4.0 * 5.0


def test_enums_and_layouts_follow_the_python_tuples():
    text = constants_header()
    enum_p = re.search(r"enum \{([^}]*P_LAMBDA[^}]*)\}", text).group(1)
    assert [e.split("=")[0].strip() for e in enum_p.split(",")] == [f"P_{p[0].upper()}" for p in header.PARAMETERS]
    names = re.search(r"#define PDNN_PARAMETER_NAMES \{(.*?)\}", text, re.S).group(1)
    assert re.findall(r'"(\w+)"', names) == [p[0] for p in header.PARAMETERS]
    roles = re.search(r"enum \{([^}]*PDNN_ROLE_MD[^}]*)\}", text).group(1)
    assert [e.split("=")[0].strip() for e in roles.split(",")] == [f"PDNN_ROLE_{r.upper()}"
                                                                  for r in netlist.SUMMER_ROLES]
    xi = text[text.index("#define PDNN_XI_FIELDS"):]
    xi = xi[:xi.index("/* end */")]
    assert re.findall(r"^    X\((\w+), ", xi, re.M) == list(realization.XI_ORDER)
    board = text[text.index("#define PDNN_BOARD_FIELDS"):]
    board = board[:board.index("/* end */")]
    assert re.findall(r"^    X\((\w+), ", board, re.M) == [f[0] for f in formats.BOARD_FIELDS]
    kout = re.search(r"enum \{([^}]*PDNN_KOUT_RESIDUAL[^}]*)\}", text).group(1)
    assert [e.split("=")[0].strip() for e in kout.split(",")] == [f"PDNN_KOUT_{o.upper()}" for o in KERNEL_OUTPUTS]
    assert [v for v, _ in FMI_VARIABLES][:5] == ["M", "p", "lo", "hi", "d"]


def test_shared_values_cover_scalars_and_tables():
    vals = shared_values()
    assert vals["pdnn_circuit.core.ideal.STIFFNESS_MARGIN"] == 1.05
    assert vals["pdnn_circuit.core.ode.ARK_E[0][0]"] == float(ode.ARK_E[0])
    assert len(vals) == len(SCALARS) + 1 + sum(np.size(constants._rows(c.value)) for c in TABLES + STIFF_TABLES)


# ------------------------------------------------------------- (b) no copies in C
def test_c_sources_repeat_no_shared_number():
    shared = {}
    for owner, v in shared_values().items():
        if abs(v) not in TRIVIAL:
            shared.setdefault(abs(v), owner)
    hits = [f"{name}:{ln}: {tok} is {shared[v]}" for name, text in _sources() for ln, tok, v in literals(text)
            if v in shared]
    assert not hits, "literals duplicating a Python definition (use the PDNN_* macro of pdnn_constants.h):\n" + \
        "\n".join(hits)


def test_c_sources_carry_only_trivial_or_justified_literals():
    allowed = TRIVIAL | {float(v) for v in C_ONLY}
    odd = [f"{name}:{ln}: {tok}" for name, text in _sources() for ln, tok, v in literals(text) if v not in allowed]
    assert not odd, "unexplained numeric literals (share them through pdnn_constants.h, or justify them in " \
                    "C_ONLY):\n" + "\n".join(odd)


def test_c_sources_define_no_generated_name():
    generated = set(_defines(constants_header())) | {c.c_name for c in TABLES + STIFF_TABLES}
    generated |= set(re.findall(r"\b(P_[A-Z_]+|PDNN_ROLE_[A-Z]+|PDNN_KOUT_[A-Z_]+)\b", constants_header()))
    for name, text in _sources():
        code = strip_c(text)
        defined = set(re.findall(r"^\s*#define\s+(\w+)", code, re.M))
        defined |= set(re.findall(r"\bconst\s+double\s+(\w+)\s*\[", code))
        assert not defined & generated, f"{name} redefines {sorted(defined & generated)}"
    assert '#include "pdnn_constants.h"' in dict(_sources())["model.h"]


# --------------------------------------------------------------- (c) with gcc
def _run_c(tmp_path, body: str, k: int = 3) -> list:
    gcc = require_tool("gcc")
    (tmp_path / HEADER_NAME).write_text(constants_header())
    (tmp_path / "probe.c").write_text(
        "#include <stdio.h>\n"
        f"#define PDNN_K {k}\n#define PDNN_MODEL_TABLES\n#define PDNN_STIFF_TABLES\n"
        f'#include "{HEADER_NAME}"\n'
        "int main(void)\n{\n" + body + "    return 0;\n}\n")
    exe = tmp_path / "probe"
    subprocess.run([gcc, "-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-ffp-contract=off", "-o", str(exe),
                    str(tmp_path / "probe.c"), "-lm"], check=True, capture_output=True, text=True)
    return subprocess.run([str(exe)], check=True, capture_output=True, text=True).stdout.split()


def test_c_formulas_compute_the_python_doubles(tmp_path):
    """The header's inline formulas give the Python expressions' doubles, bit for bit."""
    from pdnn_circuit.circuit.spec import get_spec
    from pdnn_circuit.core.lvi import LVI

    rng = np.random.default_rng(7)
    gbws = [1e6, 2.5e7, 3.3e8]
    lams = [1e-6, 3.7e-7]
    n_in = [1.0, 2.0, 5.0, 31.0]
    cs = [0.3, 2.0, 7.123, 41.9]
    errs = [0.0, 1e-12, 0.013, 0.31, 0.999, 1.0]
    rejects = [1.0000001, 2.5, 1e3, 1e12]
    d01 = [(1e-6, 1.0), (2.0, 3.0), (0.5, 1e-6), (7.0, 0.02)]
    hx = float.hex
    body = []
    for g in gbws:
        for lam in lams:
            for n in n_in:
                body.append(f'    printf("%a\\n", pdnn_summer_pole(pdnn_noise_gain({hx(n)}), {hx(g)}, {hx(lam)}));')
    for c in cs:
        body.append(f'    printf("%a\\n", pdnn_local_error_tol(1e-6, pdnn_stiffness({hx(c)} * ({hx(c)} * 1.0))));')
    body += [f'    printf("%a\\n", pdnn_step_grow({hx(e)}));' for e in errs]
    body += [f'    printf("%a\\n", pdnn_step_shrink({hx(e)}));' for e in rejects]
    body += [f'    printf("%a\\n", pdnn_first_step({hx(a)}, {hx(b)}));' for a, b in d01]
    qs = rng.uniform(0, 1e-3, 3).tolist()
    body += [f'    printf("%a\\n", pdnn_pole_atol(1e-6, {hx(q)}));' for q in qs]
    got = [float.fromhex(x) for x in _run_c(tmp_path, "\n".join(body) + "\n")]

    want = []
    for g in gbws:
        for lam in lams:
            spec = get_spec("typical").with_(gbw=g, lam=lam)
            ng = 1.0 + np.array(n_in)
            want += summer_poles_of(spec, ng, np.array(n_in))
    for c in cs:
        lvi = LVI(M=np.array([[c]]), p=np.array([0.0]), lo=np.array([-1.0]), hi=np.array([1.0]), n=1)
        want.append(ideal.local_error_tol(1e-6, lvi))
    for e in errs:  # ode.integrate, accepted step
        fac = ode.STEP_SAFETY * e ** ode.STEP_EXPONENT if e > 0 else ode.STEP_MAX_FACTOR
        want.append(min(ode.STEP_MAX_FACTOR, max(ode.STEP_MIN_FACTOR, fac)))
    want += [max(ode.STEP_REJECT_MIN_FACTOR, ode.STEP_SAFETY * e ** ode.STEP_EXPONENT) for e in rejects]
    for a, b in d01:
        h0 = ode.H0_FRACTION * a / b if a > ode.H0_NORM_FLOOR and b > ode.H0_NORM_FLOOR else ode.H0_DEFAULT
        want.append(min(h0, ode.H0_MAX))
    want += [emulator.POLE_ATOL_FRACTION * 1e-6 + emulator.POLE_ATOL_MOTION * q for q in qs]
    assert [hx(x) for x in got] == [hx(float(x)) for x in want]


def summer_poles_of(spec, noise_gain, n_in) -> list:
    """realization.summer_poles for one summer per entry of ``n_in`` (all with inputs)."""
    tau = realization.summer_poles(spec, noise_gain[None, :], n_in[None, :], 1)
    return [float(x) for x in tau.reshape(-1)]


def test_c_tables_and_layouts_are_the_python_ones(tmp_path):
    from pdnn_circuit.circuit.spec import get_spec
    from pdnn_circuit.core.lvi import LVI
    from pdnn_circuit.export.fmu.writer import variable_names

    k = 3
    body = []
    for c in TABLES + STIFF_TABLES:
        rows = constants._rows(c.value)
        for i in range(len(rows)):
            for j in range(len(rows[0])):
                idx = f"[{j}]" if isinstance(c.value, np.ndarray) else f"[{i}][{j}]"
                body.append(f'    printf("%a\\n", {c.c_name}{idx});')
    vr2 = ["VR_" + constants._VR_NAMES[v] for v, _ in FMI_VARIABLES] + ["VR_COUNT"]
    vr3 = ["VR3_TIME"] + ["VR3_" + constants._VR_NAMES[v] for v, _ in FMI_VARIABLES] + ["VR3_COUNT"]
    enums = [f"P_{p[0].upper()}" for p in header.PARAMETERS] + ["P_NPAR"]
    enums += [f"PDNN_ROLE_{r.upper()}" for r in netlist.SUMMER_ROLES] + ["PDNN_NROLES"]
    enums += [f"PDNN_KOUT_{o.upper()}" for o in KERNEL_OUTPUTS] + ["PDNN_KOUT_COUNT", "PDNN_NXI(PDNN_K)"]
    body += [f'    printf("%d\\n", (int)({n}(PDNN_K)));' for n in vr2]  # FMI 2: functions of k
    body += [f'    printf("%d\\n", (int)({n}));' for n in vr3 + enums]
    body.append("    {\n        int at = 0;\n#define X(name, count) printf(\"%d\\n\", at); at += (int)(count);\n"
                "        PDNN_XI_FIELDS(X, PDNN_K)\n#undef X\n    }")
    out = _run_c(tmp_path, "\n".join(body) + "\n", k=k)
    ntab = sum(np.size(constants._rows(c.value)) for c in TABLES + STIFF_TABLES)
    tables, ints = [float.fromhex(x) for x in out[:ntab]], [int(x) for x in out[ntab:]]
    want_tables = [x for c in TABLES + STIFF_TABLES for r in constants._rows(c.value) for x in r]
    assert [x.hex() for x in tables] == [x.hex() for x in want_tables]

    first = {2: lambda v, size: f"{v}[1,1]" if size == "kk" else f"{v}[1]" if size == "k" else v,
             3: lambda v, size: v}
    for version, macros in ((2, vr2), (3, vr3)):
        names = variable_names(k, version)
        want = ([names["time"]] if version == 3 else [])
        want += [names[header.PARAMETERS[0][0]] if size == "npar" else names[first[version](v, size)]
                 for v, size in FMI_VARIABLES]
        want.append(len(names))
        got, ints = ints[:len(macros)], ints[len(macros):]
        assert got == want, version
    want = list(range(len(header.PARAMETERS))) + [len(header.PARAMETERS)]
    want += list(range(len(netlist.SUMMER_ROLES))) + [len(netlist.SUMMER_ROLES)]
    want += list(range(len(KERNEL_OUTPUTS))) + [len(KERNEL_OUTPUTS)]
    lvi = LVI(M=np.eye(k), p=np.zeros(k), lo=-np.ones(k), hi=np.ones(k), n=k)
    real = realization.realize(netlist.build_netlist(lvi), get_spec("typical"), seed=0)
    want.append(real.xi_flat.shape[1])
    offsets, at = [], 0
    for name in realization.XI_ORDER:  # the flat layout realize() draws
        offsets.append(at)
        at += real.xi[name][0].size
    assert ints == want + offsets


# fingerprints of the compiled core's results on the paper QP (d, residual, settle time,
# convergence rate as float.hex, and the step count), recorded before its numbers were
# generated from the Python definitions; x86-64 Linux with glibc's libm
_FINGERPRINTS = {
    "ideal": "981a9e06fe80feb747751854bd35394ebbd63bcf027c984de800be3e325258dd",
    "typical": "4e17e7f5751e30588d9daf1790c591bd0a5cfad0c5f7dbae991d241ea771fa95",
}


def _fingerprint(out) -> str:
    vals = [x.hex() for x in np.asarray(out.d, float).tolist()]
    vals += [float(out.residual).hex(), float(out.settle_time).hex(), float(out.convergence_rate).hex(),
             str(out.steps), str(out.settled)]
    return hashlib.sha256(json.dumps(vals).encode()).hexdigest()


@pytest.mark.slow  # a kernel build per board (~20 s cold; shared with test_kernel.py in one run)
@pytest.mark.parametrize("circuit", ["ideal", "typical"])
def test_compiled_core_results_unchanged(circuit):
    """Generating the shared numbers changed no double the kernel (= the FMU binary,
    tests/test_kernel.py) computes: DOPRI5 on the ideal board, ARK with summer poles on
    the typical one — as ``typical`` was before it gained the multipliers' range, bits and
    poles and the integrators' op-amp poles: with those switched off, the core that models
    them computes the doubles it computed before them too."""
    require_tool("gcc")
    if platform.system() != "Linux" or platform.machine() != "x86_64" or platform.libc_ver()[0] != "glibc":
        pytest.skip("fingerprints recorded on x86-64 Linux with glibc")
    from pdnn_circuit.circuit.emulator import prepare
    from pdnn_circuit.circuit.spec import get_spec
    from pdnn_circuit.loop.examples import example_problem
    from pdnn_circuit.native.kernel import CircuitKernel

    qp = example_problem("paper-circle")
    spec = get_spec(circuit)
    if circuit == "typical":  # the preset as the fingerprint was recorded
        spec = spec.with_(int_gbw=np.inf, mul_range=np.inf, mul_bits=np.inf, mul_bandwidth=np.inf)
    lvi = prepare(qp, spec, seed=0).lvi
    ker = CircuitKernel(qp, spec, seed=0, tol=1e-6)
    try:
        out = ker.solve(lvi, 1e-3, cold=True)
    finally:
        ker.close()
    assert _fingerprint(out) == _FINGERPRINTS[circuit]

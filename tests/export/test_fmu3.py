"""FMU export, FMI 3.0 co-simulation: validation, the package layout and build description,
solutions against OSQP, bit-level agreement with the FMI 2 FMU of the same board, warm
start, robustness, independent instances, FMU state.

The FMI 2 tests (``test_fmu.py``) cover the model core in depth (emulator tube, random
QPs, small steps, valgrind); the FMI 3 layer shares that core, so these tests aim at the
layer: arrays, the state machine, the doStep signature and the error paths.

Every test needs gcc; it skips without it, or fails when ``PDNN_REQUIRE_TOOLS`` is set.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import zipfile

import numpy as np
import pytest

from helpers import Slave, require_tool, scaled_error
from helpers import expect_error as _expect_error
from pdnn_circuit.core.baselines import solve_osqp
from pdnn_circuit.loop.examples import example_problem
from pdnn_circuit.loop.mpc import MPCConfig, build_qp

BIG = 1e30


@pytest.fixture(scope="module")
def fmu3_dir(tmp_path_factory):
    require_tool("gcc")
    return tmp_path_factory.mktemp("fmu3")


@pytest.fixture(scope="module")
def paper_qp():
    return example_problem("paper-circle")


@pytest.fixture(scope="module")
def paper_fmus3(fmu3_dir, paper_qp):
    from pdnn_circuit.export.fmu import export_fmu

    return {c: export_fmu(paper_qp, fmu3_dir / f"paper3_{c}.fmu", fmi_version=3, circuit=c, seed=0)
            for c in ("ideal", "typical")}


class Slave3:
    """A small driver over fmpy's FMU3Slave that speaks variable names and records log messages."""

    def __init__(self, path, name="inst", tol=None, params=None, init=True):
        from fmpy import extract, read_model_description
        from fmpy.fmi3 import FMU3Slave

        self.md = read_model_description(str(path))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.k = next(int(v.start) for v in self.md.modelVariables if v.name == "k")
        self.dir = extract(str(path))
        self.messages = []

        def log(env, status, category, message):
            self.messages.append((status, message.decode()))

        self.s = FMU3Slave(guid=self.md.guid, unzipDirectory=self.dir,
                           modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=name)
        self.s.instantiate(logMessage=log)
        self.t = 0.0
        self.last = None
        if init:
            self.s.enterInitializationMode(startTime=0.0)
            p = dict(params or {})
            if tol is not None:
                p["tol"] = tol
            for key, val in p.items():
                self.set(key, val)
            self.s.exitInitializationMode()

    def set(self, name, value):
        self.s.setFloat64([self.vr[name]], [float(v) for v in np.ravel(value)])

    def get(self, name, n=1):
        return np.array(self.s.getFloat64([self.vr[name]], n))

    def program(self, lvi):
        """All four input arrays in one fmi3SetFloat64 call (nValues = k² + 3k)."""
        vals = np.concatenate([lvi.M.reshape(-1), lvi.p, np.maximum(lvi.lo, -BIG), np.minimum(lvi.hi, BIG)])
        self.s.setFloat64([self.vr[n] for n in ("M", "p", "lo", "hi")], [float(v) for v in vals])

    def step(self, h):
        self.last = self.s.doStep(self.t, h)
        self.t += h

    @property
    def d(self):
        return self.get("d", self.k)

    def real(self, name):
        return float(self.get(name)[0])

    @property
    def settled(self):
        return bool(self.s.getBoolean([self.vr["settled"]])[0])

    @property
    def steps(self):
        return self.s.getInt64([self.vr["steps"]])[0]

    def free(self):
        self.s.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


# ---------------------------------------------------------------------------- package
@pytest.mark.parametrize("circuit", ["ideal", "typical"])
def test_validate_fmu3_reports_no_problems(paper_fmus3, circuit):
    from fmpy import read_model_description
    from fmpy.validation import validate_fmu

    res = paper_fmus3[circuit]
    assert res.fmi_version == 3
    assert validate_fmu(res.path) == []
    with zipfile.ZipFile(res.path) as zf:
        names = set(zf.namelist())
    assert {"modelDescription.xml", "binaries/x86_64-linux/PDNNCircuit.so", "sources/buildDescription.xml",
            "sources/model.c", "sources/fmi3.c", "sources/model.h", "sources/board.c", "resources/board.bin",
            "sources/build.h",
            "sources/fmi3Functions.h", "sources/fmi3FunctionTypes.h", "sources/fmi3PlatformTypes.h"} <= names
    assert not any(n.startswith("binaries/linux64") or "fmi2" in n for n in names)
    md = read_model_description(res.path)
    assert md.fmiVersion == "3.0" and md.guid == res.instantiation_token
    shapes = {v.name: v.shape for v in md.modelVariables}
    k = res.k
    assert shapes["M"] == (k, k) and shapes["p"] == shapes["lo"] == shapes["hi"] == shapes["d"] == (k,)
    assert shapes["residual"] == shapes["settled"] == ()
    types = {v.name: v.type for v in md.modelVariables}
    assert types["settled"] == "Boolean" and types["max_steps"] == "Int32" and types["d"] == "Float64"


def test_board_resource_is_shared_and_token_is_derived_from_content(fmu3_dir, paper_qp, paper_fmus3):
    """One writer of the board resource for both versions; the token is a content hash."""
    from pdnn_circuit.export.fmu import export_fmu

    again = export_fmu(paper_qp, fmu3_dir / "again3.fmu", fmi_version=3, circuit="ideal", seed=0)
    v2 = export_fmu(paper_qp, fmu3_dir / "v2.fmu", fmi_version=2, circuit="ideal", seed=0)
    assert again.guid == paper_fmus3["ideal"].guid
    assert paper_fmus3["typical"].guid != paper_fmus3["ideal"].guid
    assert v2.guid != again.guid  # the API layer is part of the hashed content
    with zipfile.ZipFile(again.path) as z3, zipfile.ZipFile(v2.path) as z2:
        assert z3.read("resources/board.bin") == z2.read("resources/board.bin")
        assert z3.read("sources/model.c") == z2.read("sources/model.c")
        build = again.guid[10:14] + again.guid[15:19]  # the token repeats the build's hash (fmu_token)
        assert f'PDNN_BUILD_ID "{build}"'.encode() in z3.read("sources/build.h")


def test_sources_rebuild_from_build_description(fmu3_dir, paper_fmus3, paper_qp):
    """Build the binary the way an importer would, from sources/buildDescription.xml only,
    swap it into the FMU and run it: generate → build → simulate."""
    from fmpy.model_description import read_build_description
    from pdnn_circuit.export.fmu.writer import CFLAGS

    res = paper_fmus3["ideal"]
    (cfg,) = read_build_description(res.path)
    assert cfg.modelIdentifier == res.model_identifier
    (fs,) = cfg.sourceFileSets
    assert fs.language == "C99" and fs.sourceFiles == ["model.c", "board.c", "stiff.c", "fmi3.c"] and fs.includeDirectories == ["."]
    root = fmu3_dir / "rebuild"
    with zipfile.ZipFile(res.path) as zf:
        zf.extractall(root)
    src = root / "sources"
    so = root / "binaries" / "x86_64-linux" / f"{res.model_identifier}.so"
    so.unlink()
    cmd = ["gcc", *CFLAGS, *[f"-I{src / d}" for d in fs.includeDirectories],
           *[f"-D{p.name}={p.value}" for p in fs.preprocessorDefinitions],
           "-o", str(so), *[str(src / f) for f in fs.sourceFiles], "-lm"]
    out = subprocess.run(cmd, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    rebuilt = fmu3_dir / "rebuilt.fmu"
    with zipfile.ZipFile(rebuilt, "w") as zf:
        for path in sorted(root.rglob("*")):
            if path.is_file():
                zf.write(path, path.relative_to(root).as_posix())
    s = Slave3(rebuilt, tol=1e-9)
    try:
        s.step(0.1)
        assert s.settled
        assert scaled_error(s.d[:paper_qp.n], solve_osqp(paper_qp).u) <= 1e-6
    finally:
        s.free()


def test_cli_export_fmu3(fmu3_dir, solve_cli):
    out = fmu3_dir / "cli3.fmu"
    res = solve_cli(["export-fmu", "--fmi", 3, "--N", 3, "--Nu", 2, "--circuit", "typical", "--seed", 2,
                     "-o", out, "--json"])
    assert res.code == 0, res.err
    info = json.loads(res.out)
    assert info["fmi_version"] == 3 and info["k"] == 30 and info["seed"] == 2
    with zipfile.ZipFile(out) as zf:
        assert "binaries/x86_64-linux/PDNNCircuit.so" in zf.namelist()
    assert solve_cli(["export-fmu", "--fmi", 4, "-o", out]).code == 2


def test_invalid_fmi_version_is_rejected(fmu3_dir, paper_qp):
    from pdnn_circuit.export.fmu import export_fmu

    with pytest.raises(ValueError, match="fmi_version"):
        export_fmu(paper_qp, fmu3_dir / "x.fmu", fmi_version=1)


# -------------------------------------------------------------------------- solutions
def test_paper_qp_one_mpc_sample_equals_osqp(paper_fmus3, paper_qp):
    s = Slave3(paper_fmus3["ideal"].path, tol=1e-9)
    try:
        s.step(0.1)  # one MPC sample, lambda = 1 us
        event, terminate, early, last = s.last
        assert (event, terminate, early) == (False, False, False) and last == pytest.approx(0.1, abs=1e-15)
        assert s.settled
        assert scaled_error(s.d[:paper_qp.n], solve_osqp(paper_qp).u) <= 1e-6
        assert s.real("residual") <= 1e-8
        assert 1e-6 < s.real("settle_time") < 1e-3
        assert s.real("time") == pytest.approx(0.1, abs=1e-15)
    finally:
        s.free()


def test_fmi3_and_fmi2_give_the_same_trajectory(fmu3_dir, paper_fmus3, paper_qp):
    """Same circuit (typical, seed 0), same doSteps: the two API layers drive the same core,
    so d, residual, settle_time and the ODE step count agree to 1e-12 after every step."""
    from pdnn_circuit.export.fmu import export_fmu

    v2 = export_fmu(paper_qp, fmu3_dir / "typical2.fmu", fmi_version=2, circuit="typical", seed=0)
    a = Slave(v2.path, name="fmi2")
    b = Slave3(paper_fmus3["typical"].path, name="fmi3")
    try:
        for h in [3e-6] * 10 + [1e-3]:
            a.step(h)
            b.step(h)
            assert np.max(np.abs(a.d - b.d)) <= 1e-12
            assert a.real("residual") == pytest.approx(b.real("residual"), abs=1e-12)
            assert a.real("settle_time") == pytest.approx(b.real("settle_time"), abs=1e-12)
            assert a.steps == b.steps and a.settled == b.settled
        assert b.settled
    finally:
        a.free()
        b.free()


# ------------------------------------------------------------------------ warm start
def test_warm_start_after_input_change(paper_fmus3):
    s = Slave3(paper_fmus3["ideal"].path, tol=1e-9)
    try:
        s.step(0.1)
        assert s.settled
        first = s.real("settle_time")
        steps = s.steps
        s.step(0.1)  # inputs unchanged: fast-forward, no integration
        assert s.steps == steps and s.real("settle_time") == first
        qp2 = build_qp([0.02, -0.03, 0.05], [0.05, 0.01], 0.5, 0.25, MPCConfig()).qp
        s.program(qp2.to_lvi())
        assert np.array_equal(s.get("p", s.k), qp2.to_lvi().p)
        assert s.steps == steps and s.real("residual") > 1e-6  # new LVI, old d: applied at the next step
        s.step(0.1)
        assert s.settled
        assert scaled_error(s.d[:qp2.n], solve_osqp(qp2).u) <= 1e-6
        st = s.real("settle_time")
        assert 0 < st < 0.1 and st != first
        assert s.steps > steps
    finally:
        s.free()


def test_two_instances_do_not_interfere(paper_fmus3, paper_qp):
    solo = Slave3(paper_fmus3["ideal"].path, name="solo", tol=1e-9)
    a = Slave3(paper_fmus3["ideal"].path, name="a", tol=1e-9)
    b = Slave3(paper_fmus3["ideal"].path, name="b", tol=1e-9)
    try:
        p2 = paper_qp.to_lvi().p.copy()
        p2[:4] *= -1.0
        b.set("p", p2)
        for _ in range(50):
            a.step(2e-6)
            b.step(2e-6)
            solo.step(2e-6)
        assert np.array_equal(a.d, solo.d)
        assert not np.allclose(a.d, b.d)
    finally:
        for x in (solo, a, b):
            x.free()


def test_fmu_state_get_set_serialize_and_reset(paper_fmus3):
    s = Slave3(paper_fmus3["typical"].path)
    try:
        s.step(1e-5)
        state = s.s.getFMUState()
        d_saved, t_saved = s.d, s.t
        s.step(1e-3)
        d_end = s.d
        s.s.setFMUState(state)
        s.t = t_saved
        assert np.array_equal(s.d, d_saved) and s.real("time") == t_saved
        s.step(1e-3)
        assert np.array_equal(s.d, d_end)
        blob = s.s.serializeFMUState(state)
        s.s.freeFMUState(state)
        state2 = s.s.deserializeFMUState(blob)
        s.s.setFMUState(state2)
        assert np.array_equal(s.d, d_saved)
        s.s.freeFMUState(state2)
        s.s.reset()
        s.s.enterInitializationMode(startTime=0.0)
        s.s.exitInitializationMode()
        s.t = 0.0
        assert np.all(s.d == 0.0) and not s.settled and s.real("time") == 0.0
        s.step(1e-5)
        assert np.array_equal(s.d, d_saved)  # the same transient again after the reset
    finally:
        s.free()


# ------------------------------------------------------------------------ robustness
def _bad(lvi, name, index, value):
    arr = {"M": lvi.M.copy(), "p": lvi.p.copy(), "lo": np.maximum(lvi.lo, -BIG), "hi": np.minimum(lvi.hi, BIG)}[name]
    arr.reshape(-1)[index] = value
    return arr


@pytest.mark.parametrize("name,index,value,label", [("p", 0, np.nan, "p[1]"), ("M", 1, np.inf, "M[1,2]"),
                                                    ("M", 31, -1e30, "M[2,2]"), ("lo", 2, 1e30, "lo[3]"),
                                                    ("hi", 1, -np.inf, "hi[2]"), ("lo", 0, np.nan, "lo[1]")])
def test_bad_input_is_an_error_and_instance_can_be_freed(paper_fmus3, paper_qp, name, index, value, label):
    from fmpy.fmi1 import FMICallException

    s = Slave3(paper_fmus3["ideal"].path)
    try:
        s.step(1e-6)
        msg = _expect_error(s, s.set, name, _bad(paper_qp.to_lvi(), name, index, value))
        assert label in msg and ("NaN" in msg or "finite" in msg or "inf" in msg)
        with pytest.raises(FMICallException):  # after an error only reset, restore or free
            s.s.doStep(s.t, 1e-6)
    finally:
        s.free()


def test_wrong_number_of_values_is_refused(paper_fmus3):
    from fmpy.fmi3 import fmi3Float64, fmi3ValueReference

    s = Slave3(paper_fmus3["ideal"].path)
    try:
        vr = (fmi3ValueReference * 1)(s.vr["p"])
        vals = (fmi3Float64 * 3)(0.0, 0.0, 0.0)
        assert "nValues" in _expect_error(s, s.s.fmi3SetFloat64, s.s.component, vr, 1, vals, 3)
        assert "nValues" in _expect_error(s, s.s.fmi3GetFloat64, s.s.component, vr, 1, vals, 3)
        s.step(1e-6)  # a usage error leaves the instance usable
    finally:
        s.free()


def test_infinite_thresholds_via_1e30_are_accepted(paper_fmus3, paper_qp):
    s = Slave3(paper_fmus3["ideal"].path)
    try:
        lvi = paper_qp.to_lvi()
        s.set("hi", _bad(lvi, "hi", 9, 1e30))
        s.set("lo", _bad(lvi, "lo", 0, -1e300))
        s.step(1e-6)
    finally:
        s.free()


def test_empty_box_is_an_error(paper_fmus3, paper_qp):
    s = Slave3(paper_fmus3["ideal"].path)
    try:
        s.set("lo", _bad(paper_qp.to_lvi(), "lo", 0, 0.5))  # hi[1] = 0.1
        assert "empty" in _expect_error(s, s.step, 1e-6)
    finally:
        s.free()


def test_out_of_order_and_negative_steps_are_errors(paper_fmus3):
    s = Slave3(paper_fmus3["ideal"].path)
    try:
        s.step(1e-6)
        assert "does not match" in _expect_error(s, s.s.doStep, 0.0, 1e-6)
    finally:
        s.free()
    s = Slave3(paper_fmus3["ideal"].path)
    try:
        assert "negative" in _expect_error(s, s.s.doStep, 0.0, -1e-6)
    finally:
        s.free()


@pytest.mark.parametrize("name,value", [("lambda", 0.0), ("lam_tol", 1.0), ("rail", 0.0), ("kappa", np.inf),
                                        ("tol", 0.0), ("sum_offset", -1.0)])
def test_invalid_parameter_is_an_error(paper_fmus3, name, value):
    s = Slave3(paper_fmus3["typical"].path, init=False)
    try:
        s.s.enterInitializationMode(startTime=0.0)
        s.set(name, value)
        assert name in _expect_error(s, s.s.exitInitializationMode)
    finally:
        s.free()


def test_parameters_are_fixed_after_initialization(paper_fmus3):
    s = Slave3(paper_fmus3["ideal"].path)
    try:
        assert "fixed" in _expect_error(s, s.set, "lambda", 2e-6)
        s.step(1e-6)
    finally:
        s.free()


def test_wrong_instantiation_token_is_refused(paper_fmus3):
    from fmpy import extract
    from fmpy.fmi3 import FMU3Slave

    res = paper_fmus3["ideal"]
    d = extract(res.path)
    messages = []
    try:
        s = FMU3Slave(guid="{00000000-0000-4000-8000-000000000000}", unzipDirectory=d,
                      modelIdentifier=res.model_identifier, instanceName="bad")
        with pytest.raises(Exception, match="instantiate"):
            s.instantiate(logMessage=lambda env, st, cat, msg: messages.append(msg.decode()))
        assert any("instantiationToken" in m for m in messages)
        s.freeLibrary()
    finally:
        shutil.rmtree(d, ignore_errors=True)
    assert os.path.isfile(res.path)


# ---------------------------------------------------------------------------- valgrind
_DRIVER3 = r"""
#include <stdio.h>
#include <stdlib.h>
#include <math.h>
#include "fmi3Functions.h"
#include "model.h"
static void logger(fmi3InstanceEnvironment e, fmi3Status s, fmi3String c, fmi3String m)
{ (void)e; (void)s; (void)c; (void)m; }
int main(void)
{
    int i, bad = 0;
    for (i = 0; i < CYCLES; i++) {
        fmi3ValueReference vp = VR3_P, vd = VR3_D;
        fmi3Float64 p[DRIVER_K], d[DRIVER_K];
        fmi3Boolean ev, term, early;
        fmi3Float64 last;
        fmi3FMUState st = NULL, st2 = NULL;
        size_t size = 0;
        fmi3Byte *buf;
        fmi3Instance c = fmi3InstantiateCoSimulation("v", DRIVER_TOKEN, RESOURCES, fmi3False, fmi3False, fmi3False, fmi3False,
                                                     NULL, 0, NULL, logger, NULL);
        if (!c) return 2;
        fmi3EnterInitializationMode(c, fmi3False, 0.0, 0.0, fmi3False, 0.0);
        fmi3ExitInitializationMode(c);
        fmi3GetFloat64(c, &vp, 1, p, DRIVER_K);
        p[0] = 0.1 * (i % 7);
        if (fmi3SetFloat64(c, &vp, 1, p, DRIVER_K) != fmi3OK) bad++;
        if (fmi3DoStep(c, 0.0, 1e-6, fmi3True, &ev, &term, &early, &last) != fmi3OK) bad++;
        fmi3GetFMUState(c, &st);
        if (fmi3DoStep(c, 1e-6, i % 100 == 0 ? 1e-3 : 2e-6, fmi3True, &ev, &term, &early, &last) != fmi3OK) bad++;
        fmi3SerializedFMUStateSize(c, st, &size);
        buf = (fmi3Byte *)malloc(size);
        if (!buf) return 3;
        fmi3SerializeFMUState(c, st, buf, size);
        if (fmi3DeserializeFMUState(c, buf, size, &st2) != fmi3OK) bad++;
        free(buf);
        if (fmi3SetFMUState(c, st2) != fmi3OK) bad++;
        fmi3FreeFMUState(c, &st);
        fmi3FreeFMUState(c, &st2);
        fmi3GetFloat64(c, &vd, 1, d, DRIVER_K);
        if (i % 10 == 0) {
            p[0] = NAN;
            if (fmi3SetFloat64(c, &vp, 1, p, DRIVER_K) != fmi3Error) bad++;
            fmi3Reset(c);
        }
        fmi3FreeInstance(c);
    }
    printf("bad=%d\n", bad);
    return bad != 0;
}
"""


@pytest.mark.slow
def test_valgrind_fmi3_cycles(fmu3_dir):
    """Instantiate / set arrays / step / FMU state / serialize / free under valgrind. The
    1000-cycle run of the shared core is in test_fmu.py; this one covers the FMI 3 layer."""
    vg = require_tool("valgrind")
    from pdnn_circuit import QP
    from pdnn_circuit.export.fmu import export_fmu
    from pdnn_circuit.export.fmu.writer import CFLAGS

    # the weights within the typical multipliers' range |w| <= 1 (a weight beyond it is an error)
    qp = QP(W=[[1.0, 0.25], [0.25, 0.5]], c=[-0.5, 0.25], E=[[0.5, 0.5]], b=[0.25], lb=[-1.0, -1.0], ub=[1.0, 1.0])
    res = export_fmu(qp, fmu3_dir / "vg3.fmu", fmi_version=3, circuit="typical")
    src = fmu3_dir / "vg3_src"
    with zipfile.ZipFile(res.path) as zf:
        zf.extractall(src)
    (src / "driver.c").write_text(_DRIVER3)
    exe = src / "driver"
    flags = [f for f in CFLAGS if f not in ("-shared", "-fPIC") and not f.startswith("-O")]
    subprocess.run(["gcc", *flags, "-g", "-O1", "-DCYCLES=200", f"-DDRIVER_K={res.k}",
                    f'-DRESOURCES="{src / "resources"}/"', f'-DDRIVER_TOKEN="{res.guid}"', "-I", str(src / "sources"),
                    "-o", str(exe), str(src / "driver.c"), str(src / "sources" / "model.c"), str(src / "sources" / "board.c"),
                    str(src / "sources" / "stiff.c"), str(src / "sources" / "fmi3.c"), "-lm"], check=True, capture_output=True, text=True)
    out = subprocess.run([vg, "--error-exitcode=1", "--leak-check=full", "--errors-for-leak-kinds=definite",
                          "-q", str(exe)], capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr[-3000:]
    assert "bad=0" in out.stdout


def test_convergence_rate_equals_fmi2(fmu3_dir, paper_fmus3, paper_qp):
    """The new Float64 output ``convergence_rate`` (scalar) agrees with the FMI 2 FMU."""
    from pdnn_circuit.export.fmu import export_fmu, variable_names

    two = export_fmu(paper_qp, fmu3_dir / "rate2.fmu", circuit="typical", seed=0)
    a = Slave3(paper_fmus3["typical"].path, name="a")
    b = Slave(two.path, name="b")
    try:
        assert a.vr["convergence_rate"] == variable_names(30, fmi_version=3)["convergence_rate"]
        assert np.isnan(a.real("convergence_rate"))
        a.step(0.1)
        b.step(0.1)
        ra = a.real("convergence_rate")
        assert np.isfinite(ra) and ra > 0
        assert ra == pytest.approx(b.real("convergence_rate"), rel=1e-12)
        with pytest.raises(Exception):
            a.set("convergence_rate", 1.0)  # an output, not settable
    finally:
        a.free()
        b.free()

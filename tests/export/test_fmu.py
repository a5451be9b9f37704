"""FMU export (FMI 2.0 co-simulation): validation, solutions against OSQP, agreement with
the Python emulator, warm start, robustness, independent instances, valgrind.

Every test needs gcc; it skips without it, or fails when ``PDNN_REQUIRE_TOOLS`` is set.
"""

from __future__ import annotations

import os
import subprocess
import zipfile

import numpy as np
import pytest

from helpers import random_qp, scaled_error
from pdnn_circuit import QP
from pdnn_circuit.core.baselines import solve_osqp
from pdnn_circuit.loop.examples import example_problem, mpc_example
from pdnn_circuit.loop.mpc import MPCConfig, build_qp

from helpers import Slave, require_tool
from helpers import expect_error as _expect_error


@pytest.fixture(scope="module")
def fmu_dir(tmp_path_factory):
    require_tool("gcc")
    return tmp_path_factory.mktemp("fmu")


@pytest.fixture(scope="module")
def paper_qp():
    return example_problem("paper-circle")


@pytest.fixture(scope="module")
def paper_fmus(fmu_dir, paper_qp):
    from pdnn_circuit.export.fmu import export_fmu

    return {c: export_fmu(paper_qp, fmu_dir / f"paper_{c}.fmu", circuit=c, seed=0) for c in ("ideal", "typical")}


# ---------------------------------------------------------------------------- package
@pytest.mark.parametrize("circuit", ["ideal", "typical"])
def test_validate_fmu_reports_no_problems(paper_fmus, circuit):
    from fmpy.validation import validate_fmu

    res = paper_fmus[circuit]
    assert validate_fmu(res.path) == []
    with zipfile.ZipFile(res.path) as zf:
        names = set(zf.namelist())
    assert {"modelDescription.xml", "binaries/linux64/PDNNCircuit.so", "sources/model.c", "sources/fmi2.c",
            "sources/model.h", "sources/board.c", "sources/board.h", "sources/build.h", "sources/fmi2Functions.h",
            "resources/board.bin"} <= names
    assert "sources/model_data.h" not in names  # the board is data, not a generated header


def test_guid_is_derived_from_content(fmu_dir, paper_qp, paper_fmus):
    from pdnn_circuit.export.fmu import export_fmu

    again = export_fmu(paper_qp, fmu_dir / "again.fmu", circuit="ideal", seed=0)
    other = export_fmu(paper_qp, fmu_dir / "other.fmu", circuit="typical", seed=1)
    assert again.guid == paper_fmus["ideal"].guid
    assert other.guid not in (paper_fmus["ideal"].guid, paper_fmus["typical"].guid)


def test_missing_compiler_is_a_clear_error(fmu_dir, paper_qp):
    from pdnn_circuit.export.fmu import export_fmu

    with pytest.raises(RuntimeError, match="C compiler not found"):
        export_fmu(paper_qp, fmu_dir / "x.fmu", cc="no-such-compiler-pdnn")


def test_cli_export_fmu(fmu_dir, solve_cli):
    import json

    out = fmu_dir / "cli.fmu"
    res = solve_cli(["export-fmu", "--N", 3, "--Nu", 2, "--circuit", "typical", "--seed", 2, "-o", out, "--json"])
    assert res.code == 0, res.err
    info = json.loads(res.out)
    assert info["k"] == 30 and info["seed"] == 2 and info["circuit"] == "typical"
    assert os.path.isfile(out)
    assert solve_cli(["export-fmu", "--qp", "x.npz", "--N", 3, "-o", out]).code == 2


# -------------------------------------------------------------------------- solutions
def test_paper_qp_one_mpc_sample_equals_osqp(paper_fmus, paper_qp):
    s = Slave(paper_fmus["ideal"].path, tol=1e-9)
    try:
        s.step(0.1)  # one MPC sample, lambda = 1 us
        assert s.settled
        ref = solve_osqp(paper_qp).u
        assert scaled_error(s.d[:paper_qp.n], ref) <= 1e-6
        assert s.real("residual") <= 1e-8
        assert 1e-6 < s.real("settle_time") < 1e-3
    finally:
        s.free()


def test_random_qps_through_one_fmu_equal_osqp(fmu_dir):
    """One exported circuit (n = 3, m = 2) re-programmed through its inputs with several QPs."""
    from pdnn_circuit.export.fmu import export_fmu

    rng = np.random.default_rng(7)
    qps = [random_qp(rng, 3, 2, inf_bounds=False).qp for _ in range(4)]
    res = export_fmu(qps[0], fmu_dir / "rand.fmu")
    s = Slave(res.path, tol=1e-10)
    try:
        for qp in qps:
            s.program(qp.to_lvi())
            s.step(0.1)  # one MPC sample; the slowest of these settles after ~11 ms
            assert s.settled
            assert scaled_error(s.d[:qp.n], solve_osqp(qp).u) <= 1e-6
    finally:
        s.free()


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_random_qp_exported_with_infinite_bounds(fmu_dir, seed):
    from pdnn_circuit.export.fmu import export_fmu

    qp = random_qp(np.random.default_rng(seed), 4, 3, inf_bounds=True).qp
    res = export_fmu(qp, fmu_dir / f"rq{seed}.fmu")
    s = Slave(res.path, tol=1e-10)
    try:
        s.step(1e-2)
        assert s.settled
        assert scaled_error(s.d[:qp.n], solve_osqp(qp).u) <= 1e-6
    finally:
        s.free()


def test_typical_trajectory_agrees_with_emulator(paper_fmus, paper_qp):
    """Same netlist, same seed, same tolerance: the FMU's d(t) at the emulator's step
    points lies in a tube of 1e-6 (relative to max(1, |d|)), and the end points agree."""
    from pdnn_circuit.circuit.emulator import prepare, program, run_model

    board = prepare(paper_qp, "typical", seed=0)
    net, real, kappa = board.netlist, board.real, board.kappa
    model = program(real, net.lvi, kappa)
    run = run_model(model, tol=1e-6, t_max=1e-3, record=True)
    assert run.status == "settled"
    assert kappa == pytest.approx(paper_fmus["typical"].kappa, rel=1e-15)
    d_emu = run.ys[:, 0, :net.k] / kappa
    s = Slave(paper_fmus["typical"].path)
    try:
        idx = np.unique(np.linspace(1, len(run.t) - 1, 60).astype(int))
        worst = 0.0
        for i in idx:
            s.step_to(float(run.t[i]))
            worst = max(worst, float(np.max(np.abs(s.d - d_emu[i])) / max(1.0, np.max(np.abs(d_emu[i])))))
        assert worst <= 1e-6
        s.step(1e-3)
        assert s.settled
        assert np.max(np.abs(s.d - run.d[0])) <= 1e-6
        # the FMU was stopped at the emulator's step points, so its own steps differ: the
        # settle times agree to the IMEX scheme's settle-time accuracy (≤ 1 % against a
        # fine reference, tests/test_ark.py), not to the bit
        assert s.real("settle_time") == pytest.approx(float(run.settle_time[0]), rel=1e-2)
    finally:
        s.free()


def test_many_small_steps_equal_one_large_step(paper_fmus, paper_qp):
    a = Slave(paper_fmus["ideal"].path, name="a", tol=1e-9)
    b = Slave(paper_fmus["ideal"].path, name="b", tol=1e-9)
    try:
        a.step(1e-3)
        for _ in range(2000):
            b.step(1e-8)  # 20 us of circuit time in 1e-8 s steps (settles after ~60 us)
        b.step(1e-3)
        assert a.settled and b.settled
        assert np.max(np.abs(a.d - b.d)) <= 1e-7
    finally:
        a.free()
        b.free()


# ------------------------------------------------------------------------ warm start
def test_warm_start_after_settling(paper_fmus):
    s = Slave(paper_fmus["ideal"].path, tol=1e-9)
    try:
        s.step(0.1)
        assert s.settled
        first = s.real("settle_time")
        steps = s.steps
        s.step(0.1)  # inputs unchanged: fast-forward, no integration
        assert s.steps == steps and s.real("settle_time") == first
        # the next MPC sample: another robot pose, same problem size
        qp2 = build_qp([0.02, -0.03, 0.05], [0.05, 0.01], 0.5, 0.25, MPCConfig()).qp
        assert qp2.to_lvi().k == s.k
        s.program(qp2.to_lvi())
        s.step(0.1)
        assert s.settled
        assert scaled_error(s.d[:qp2.n], solve_osqp(qp2).u) <= 1e-6
        st = s.real("settle_time")
        assert 0 < st < 0.1 and st != first
        assert s.steps > steps
    finally:
        s.free()


def test_fmu_state_get_set_and_reset(paper_fmus):
    s = Slave(paper_fmus["ideal"].path, tol=1e-9)
    try:
        s.step(1e-5)
        state = s.s.getFMUstate()
        d_saved, t_saved = s.d, s.t
        s.step(1e-3)
        d_end = s.d
        s.s.setFMUstate(state)
        s.t = t_saved
        assert np.array_equal(s.d, d_saved)
        s.step(1e-3)
        assert np.array_equal(s.d, d_end)
        blob = s.s.serializeFMUstate(state)
        s.s.freeFMUstate(state)
        state2 = s.s.deSerializeFMUstate(blob)
        s.s.setFMUstate(state2)
        assert np.array_equal(s.d, d_saved)
        s.s.freeFMUstate(state2)
        s.s.reset()
        s.s.setupExperiment(startTime=0.0)
        s.s.enterInitializationMode()
        s.s.exitInitializationMode()
        s.t = 0.0
        assert np.all(s.d == 0.0) and not s.settled
    finally:
        s.free()


def test_two_instances_do_not_interfere(paper_fmus, paper_qp):
    solo = Slave(paper_fmus["ideal"].path, name="solo", tol=1e-9)
    a = Slave(paper_fmus["ideal"].path, name="a", tol=1e-9)
    b = Slave(paper_fmus["ideal"].path, name="b", tol=1e-9)
    try:
        lvi = paper_qp.to_lvi()
        p2 = lvi.p.copy()
        p2[:4] *= -1.0
        b.s.setReal([b.vr[n] for n in b.names("p")[:4]], list(p2[:4]))
        for _ in range(50):
            a.step(2e-6)
            b.step(2e-6)
            solo.step(2e-6)
        assert np.array_equal(a.d, solo.d)
        assert not np.allclose(a.d, b.d)
    finally:
        for x in (solo, a, b):
            x.free()


# ------------------------------------------------------------------------ robustness
@pytest.mark.parametrize("name,value", [("p[1]", np.nan), ("M[1,2]", np.inf), ("M[2,2]", -1e30),
                                        ("lo[3]", 1e30), ("hi[2]", -np.inf), ("lo[1]", np.nan)])
def test_bad_input_is_an_error_and_instance_can_be_freed(paper_fmus, name, value):
    s = Slave(paper_fmus["ideal"].path)
    try:
        s.step(1e-6)
        msg = _expect_error(s, s.set, name, value)
        assert "NaN" in msg or "finite" in msg or "inf" in msg
    finally:
        s.free()


def test_infinite_thresholds_via_1e30_are_accepted(paper_fmus):
    s = Slave(paper_fmus["ideal"].path)
    try:
        s.set("hi[10]", 1e30)
        s.set("lo[1]", -1e300)
        s.step(1e-6)
    finally:
        s.free()


def test_empty_box_is_an_error(paper_fmus):
    s = Slave(paper_fmus["ideal"].path)
    try:
        s.set("lo[1]", 0.5)  # hi[1] = 0.1
        assert "empty" in _expect_error(s, s.step, 1e-6)
    finally:
        s.free()


def test_out_of_order_and_negative_steps_are_errors(paper_fmus):
    s = Slave(paper_fmus["ideal"].path)
    try:
        s.step(1e-6)
        assert "does not match" in _expect_error(s, s.s.doStep, 0.0, 1e-6)
    finally:
        s.free()
    s = Slave(paper_fmus["ideal"].path)
    try:
        assert "negative" in _expect_error(s, s.s.doStep, 0.0, -1e-6)
    finally:
        s.free()


@pytest.mark.parametrize("name,value", [("lambda", 0.0), ("lambda", -1e-6), ("lam_tol", 1.0),
                                        ("rail", 0.0), ("kappa", np.inf), ("tol", 0.0), ("sum_offset", -1.0)])
def test_invalid_parameter_is_an_error(paper_fmus, name, value):
    s = Slave(paper_fmus["typical"].path, init=False)
    try:
        s.s.setupExperiment(startTime=0.0)
        s.s.enterInitializationMode()
        s.set(name, value)
        assert name in _expect_error(s, s.s.exitInitializationMode)
    finally:
        s.free()


# ---------------------------------------------------------------------------- valgrind
_DRIVER = r"""
#include <stdio.h>
#include <stdlib.h>
#include <math.h>
#include "fmi2Functions.h"
#include "model.h"
static void logger(fmi2ComponentEnvironment e, fmi2String n, fmi2Status s, fmi2String c, fmi2String m, ...)
{ (void)e; (void)n; (void)s; (void)c; (void)m; }
int main(void)
{
    fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};
    int i, bad = 0;
    for (i = 0; i < 1000; i++) {
        fmi2ValueReference vp = VR_P(DRIVER_K), vd = VR_D(DRIVER_K);
        fmi2Real v = 0.1 * (i % 7), d = 0.0, nan = NAN;
        fmi2FMUstate st = NULL;
        fmi2Component c = fmi2Instantiate("v", fmi2CoSimulation, DRIVER_TOKEN, RESOURCES, &cb, fmi2False, fmi2False);
        if (!c) return 2;
        fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0);
        fmi2EnterInitializationMode(c);
        fmi2ExitInitializationMode(c);
        fmi2SetReal(c, &vp, 1, &v);
        if (fmi2DoStep(c, 0.0, 1e-6, fmi2True) != fmi2OK) bad++;
        fmi2GetFMUstate(c, &st);
        if (fmi2DoStep(c, 1e-6, i % 100 == 0 ? 1e-3 : 2e-6, fmi2True) != fmi2OK) bad++;
        fmi2SetFMUstate(c, st);
        fmi2FreeFMUstate(c, &st);
        fmi2GetReal(c, &vd, 1, &d);
        if (i % 10 == 0 && fmi2SetReal(c, &vp, 1, &nan) != fmi2Error) bad++;
        fmi2FreeInstance(c);
    }
    printf("bad=%d\n", bad);
    return bad != 0;
}
"""


@pytest.mark.slow
def test_valgrind_1000_cycles(fmu_dir):
    require_tool("gcc")
    vg = require_tool("valgrind")
    from pdnn_circuit.export.fmu import export_fmu
    from pdnn_circuit.export.fmu.writer import CFLAGS

    # the weights within the typical multipliers' range |w| <= 1 (a weight beyond it is an error)
    qp = QP(W=[[1.0, 0.25], [0.25, 0.5]], c=[-0.5, 0.25], E=[[0.5, 0.5]], b=[0.25], lb=[-1.0, -1.0], ub=[1.0, 1.0])
    res = export_fmu(qp, fmu_dir / "vg.fmu", circuit="typical")
    src = fmu_dir / "vg_src"
    with zipfile.ZipFile(res.path) as zf:
        zf.extractall(src)
    (src / "driver.c").write_text(_DRIVER)
    exe = src / "driver"
    flags = [f for f in CFLAGS if f not in ("-shared", "-fPIC") and not f.startswith("-O")]
    subprocess.run(["gcc", *flags, "-g", "-O1", f"-DDRIVER_K={res.k}", f'-DRESOURCES="{(src / "resources").as_uri()}"',
                    f'-DDRIVER_TOKEN="{res.guid}"',
                    "-I", str(src / "sources"), "-o", str(exe), str(src / "driver.c"),
                    *[str(src / "sources" / f) for f in ("model.c", "board.c", "stiff.c", "fmi2.c")],
                    "-lm"], check=True, capture_output=True, text=True)
    out = subprocess.run([vg, "--error-exitcode=1", "--leak-check=full", "--errors-for-leak-kinds=definite",
                          "-q", str(exe)], capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr[-3000:]
    assert "bad=0" in out.stdout


# ------------------------------------------------------------------ convergence rate
@pytest.mark.parametrize("circuit", ["ideal", "typical"])
def test_convergence_rate_output_equals_emulator_fit(paper_fmus, paper_qp, circuit):
    """The FMU fits the decay rate of ‖λ ḋ‖₂ over its accepted steps as
    ``emulator.ModelRun.convergence_rate`` does over the same transient: equal to 1e-3
    relative in one doStep (the same ODE, step points a few % apart); communication
    points in between truncate steps and move the fitted points, which changes the fit
    by well under 1 %; NaN before the first step."""
    from pdnn_circuit.circuit.emulator import prepare, program, run_model

    board = prepare(paper_qp, circuit, seed=0)
    net, real, kappa = board.netlist, board.real, board.kappa
    run = run_model(program(real, net.lvi, kappa), tol=1e-6, t_max=1e-3, record=True)
    ref = run.convergence_rate(0, 1e-6)
    one = Slave(paper_fmus[circuit].path)
    s = Slave(paper_fmus[circuit].path)
    try:
        assert np.isnan(s.real("convergence_rate"))
        one.step(0.1)
        assert one.settled
        assert np.isfinite(ref) and ref > 1e4
        assert one.real("convergence_rate") == pytest.approx(ref, rel=1e-3)
        for _ in range(5):
            s.step(2e-6)
        s.step(0.1)
        assert s.settled
        rate = s.real("convergence_rate")
        assert rate == pytest.approx(ref, rel=1e-2)
        s.step(0.1)  # fast-forward: the fit of the transient stays
        assert s.real("convergence_rate") == rate
    finally:
        s.free()
        one.free()


def test_convergence_rate_layout(paper_fmus):
    from fmpy import read_model_description

    from pdnn_circuit.export.fmu import variable_names

    for version in (2, 3):
        names = variable_names(30, fmi_version=version)
        assert names["convergence_rate"] == max(names.values())  # appended: earlier references unchanged
    md = read_model_description(paper_fmus["ideal"].path)
    var = next(v for v in md.modelVariables if v.name == "convergence_rate")
    assert var.causality == "output" and var.unit == "1/s"
    assert var in [o.variable for o in md.outputs]

"""FMUs (FMI 2 and 3) of boards with the multiplier, integrator and limiter effects.

* The new parameters (``int_gbw``, ``mul_range``, ``mul_bits``, ``mul_input_range``,
  ``mul_bandwidth``, ``mul_slew_rate``, ``lim_recovery``) are FMU parameters with their
  units and the spec's start values, and are checked like the others.
* A weight input beyond the multipliers' range (``|M[i,j]| > mul_range``) is an error
  (fmi2Error / fmi3Error) with a log line naming the input.
* On boards with each effect alone and all on (``analog-multiplier``), the paper QP and a
  random QP: the FMUs compute the kernel's doubles (one C core; the kernel is compared
  with the numpy model in ``tests/native/test_kernel_numpy.py``) and so agree with the
  numpy model's d within that test's bound, 3e-6 (both stop at ‖λḋ‖₂ ≤ tol = 1e-6).
"""

from __future__ import annotations

import numpy as np
import pytest

from helpers import Slave, effect_boards, expect_error, require_tool, unit_weight_lvi
from pdnn_circuit.circuit.spec import get_spec
from pdnn_circuit.core.lvi import LVI
from pdnn_circuit.loop.examples import example_problem

TOL = 1e-6
BOARDS = effect_boards()
NEW = {"int_gbw": "Hz", "mul_range": None, "mul_bits": None, "mul_input_range": "V", "mul_bandwidth": "Hz",
       "mul_slew_rate": "V/s", "lim_recovery": "s"}


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    """FMI 2 and 3 FMUs of a k = 2 LVI on the analog-multiplier board (|w| <= 1)."""
    require_tool("gcc")
    from pdnn_circuit.export.fmu import export_fmu

    d = tmp_path_factory.mktemp("fmu_effects")
    lvi = LVI(M=np.array([[0.5, 0.25], [-0.25, 0.0]]), p=np.array([0.1, -0.2]), lo=np.array([-1.0, 0.0]),
              hi=np.array([1.0, np.inf]), n=1)
    return {v: export_fmu(lvi, d / f"am{v}.fmu", fmi_version=v, circuit="analog-multiplier") for v in (2, 3)}


class Slave3:
    """Just enough of an FMI 3 driver (fmpy's FMU3Slave) for these tests."""

    def __init__(self, path, params=None):
        from fmpy import extract, read_model_description
        from fmpy.fmi3 import FMU3Slave

        self.md = read_model_description(str(path))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.messages = []
        self.s = FMU3Slave(guid=self.md.guid, unzipDirectory=extract(str(path)),
                           modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName="fx")
        self.s.instantiate(logMessage=lambda env, st, cat, msg: self.messages.append((st, msg.decode())))
        self.s.enterInitializationMode(startTime=0.0)
        for key, val in (params or {}).items():
            self.s.setFloat64([self.vr[key]], [float(val)])

    def free(self):
        self.s.freeInstance()


def test_new_parameters_have_units_and_the_spec_start_values(small):
    from fmpy import read_model_description

    spec = get_spec("analog-multiplier")
    for version, fmu in small.items():
        md = read_model_description(str(fmu.path))
        var = {v.name: v for v in md.modelVariables}
        for name, unit in NEW.items():
            v = var[name]
            assert v.causality == "parameter" and v.variability == "fixed", (version, name)
            assert v.unit == unit, (version, name)
            assert float(v.start) == min(getattr(spec, name), 1e30), (version, name)


@pytest.mark.parametrize("name,value,why", [("mul_bits", 3.5, "whole number"), ("mul_bits", 1.0, "whole number"),
                                            ("mul_bandwidth", 0.0, "> 0"), ("lim_recovery", -1e-6, ">= 0"),
                                            ("mul_range", 1e30, "finite mul_range"),
                                            ("mul_input_range", -1.0, "> 0"), ("int_gbw", 0.0, "> 0")])
def test_invalid_new_parameter_is_an_error(small, name, value, why):
    s = Slave(small[2].path, init=False)
    try:
        s.s.setupExperiment(startTime=0.0)
        s.s.enterInitializationMode()
        s.set(name, value)
        msg = expect_error(s, s.s.exitInitializationMode)
        assert ("mul_bits" if name == "mul_range" else name) in msg and why in msg
    finally:
        s.free()


def test_multiplier_slew_needs_a_bandwidth(small):
    s = Slave(small[2].path, init=False)
    try:
        s.s.setupExperiment(startTime=0.0)
        s.s.enterInitializationMode()
        s.set("mul_bandwidth", 1e30)
        assert "mul_slew_rate" in expect_error(s, s.s.exitInitializationMode)
    finally:
        s.free()


def test_weight_beyond_range_is_an_error_fmi2(small):
    s = Slave(small[2].path)
    try:
        s.step(1e-5)
        msg = expect_error(s, s.set, "M[2,1]", -1.25)
        assert "M[2,1]" in msg and "mul_range" in msg
        assert s.messages[-1][0] == 3  # fmi2Error
    finally:
        s.free()
    s = Slave(small[2].path, init=False)  # a range set below a weight already programmed
    try:
        s.s.setupExperiment(startTime=0.0)
        s.s.enterInitializationMode()
        s.set("mul_range", 0.4)
        s.set("mul_bits", 1e30)
        msg = expect_error(s, s.s.exitInitializationMode)
        assert "M[1,1] = 0.5" in msg and "mul_range = 0.4" in msg
    finally:
        s.free()


def test_weight_beyond_range_is_an_error_fmi3(small):
    from fmpy.fmi1 import FMICallException

    s = Slave3(small[3].path)
    try:
        s.s.exitInitializationMode()
        s.s.doStep(0.0, 1e-5)
        M = np.array([[0.5, 0.25], [-0.25, 1.5]])
        n = len(s.messages)
        with pytest.raises(FMICallException):
            s.s.setFloat64([s.vr["M"]], list(M.reshape(-1)))
        assert len(s.messages) > n
        status, msg = s.messages[-1]
        assert status == 3 and "M[2,2] = 1.5" in msg and "mul_range" in msg  # fmi3Error
    finally:
        s.free()


@pytest.mark.slow  # two exports (FMI 2 and 3) per board and problem
@pytest.mark.parametrize("problem", ["random", "paper"])
@pytest.mark.parametrize("case", list(BOARDS))
def test_fmus_agree_with_numpy_and_the_kernel(tmp_path, case, problem):
    """The FMUs (FMI 2 and 3 through fmpy) compile the kernel's core with the board's draws:
    the same doubles as the kernel, and the numpy model's d within 3e-6."""
    require_tool("gcc")
    from pdnn_circuit.circuit.emulator import prepare, program, run_model
    from pdnn_circuit.export.fmu import export_fmu
    from pdnn_circuit.native.kernel import CircuitKernel

    lvi = {"paper": example_problem("paper-circle").to_lvi(), "random": unit_weight_lvi(11)}[problem]
    spec = BOARDS[case]
    T = 2000 * spec.lam
    run = run_model(program(prepare(lvi, spec, seed=2)), tol=TOL, t_max=T)
    assert run.status == "settled", run.message
    tol = TOL * lvi.settle_scale  # the FMU's and the kernel's tol is the threshold itself
    ker = CircuitKernel(lvi, spec, seed=2, tol=tol)
    try:
        want = ker.solve(lvi, T, cold=True)
    finally:
        ker.close()
    s = Slave(export_fmu(lvi, tmp_path / "b2.fmu", circuit=spec, seed=2, tol=tol).path)
    try:
        s.step(T)
        got = [(s.d, s.real("settle_time"))]
    finally:
        s.free()
    s3 = Slave3(export_fmu(lvi, tmp_path / "b3.fmu", fmi_version=3, circuit=spec, seed=2, tol=tol).path)
    try:
        s3.s.exitInitializationMode()
        s3.s.doStep(0.0, T)
        got.append((np.array(s3.s.getFloat64([s3.vr["d"]], lvi.k)), s3.s.getFloat64([s3.vr["settle_time"]])[0]))
    finally:
        s3.free()
    for d, st in got:
        assert np.array_equal(d, want.d) and st == want.settle_time
        assert np.max(np.abs(d - run.d[0])) <= 3e-6

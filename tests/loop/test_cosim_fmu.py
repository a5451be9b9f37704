"""The FMU as the closed loop's circuit backend (Stage 4 with Stage 3)."""

import shutil

import numpy as np
import pytest

from pdnn_circuit.crosscheck.common import tools_required
from pdnn_circuit.loop.cosim import run_closed_loop
from pdnn_circuit.loop.trajectory import Circle

if shutil.which("gcc") is None:
    if tools_required():
        raise RuntimeError("gcc is required (PDNN_REQUIRE_TOOLS=1) but not found")
    pytest.skip("gcc not found: FMUs cannot be built", allow_module_level=True)

POSE0 = (2.3, -0.2, 1.5)


def test_fmu_ideal_loop_equals_exact_mpc():
    kw = dict(duration=5.0, pose0=POSE0, tol=1e-10)
    a = run_closed_loop(Circle(), solver="fmu", **kw).log
    b = run_closed_loop(Circle(), solver="osqp", **kw).log
    # as for the emulator: quiescence 1e-10 per QP, OSQP at eps 1e-10 -> ~1e-8 m
    for c in ("x", "y", "theta"):
        assert np.max(np.abs(a[c] - b[c])) < 1e-6


def test_fmu_and_emulator_give_the_same_typical_loop():
    kw = dict(duration=0.4, pose0=POSE0, circuit="typical", seed=0)
    a = run_closed_loop(Circle(), solver="fmu", **kw)
    b = run_closed_loop(Circle(), solver="emulator", **kw)
    la, lb = a.log, b.log
    # The same board and ODE in C and in numpy; they differ only in how a warm start
    # treats the summer poles (the FMU keeps the summers' charge, the emulator restarts
    # them at their outputs for the new inputs), ~1e-6 in Δu per sample.
    assert np.max(np.abs(la["du1"] - lb["du1"])) < 1e-5
    assert np.max(np.abs(la["du2"] - lb["du2"])) < 1e-5
    for c in ("x", "y", "theta"):
        assert np.max(np.abs(la[c] - lb[c])) < 1e-6
    # settling times agree within a few percent (python-control's atol=dt idea: the
    # first quiescent step point, steps of ~0.02 λ)
    np.testing.assert_allclose(la["settle_time_s"], lb["settle_time_s"], rtol=0.05)
    assert a.summary()["realtime_margin"] > 100
    assert a.failed_steps == 0

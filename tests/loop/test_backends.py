"""The closed loop's circuit backends (pdnn_circuit.loop.backends)."""

import numpy as np
import pytest

from helpers import require_tool
from pdnn_circuit.loop.mpc import MPCConfig, build_qp
from pdnn_circuit.loop.backends import BACKENDS, make_backend
from pdnn_circuit.loop.backends.digital import DigitalBackend
from pdnn_circuit.loop.backends.emulator import EmulatorBackend
from pdnn_circuit.loop.backends.fmu import FMUBackend


@pytest.fixture(scope="module")
def gcc():
    return require_tool("gcc")


def test_backend_one_dostep_per_sample_unless_recorded(gcc):
    """The fmu backend advances a sample in one doStep (the FMU reports the rate), and in
    sub-steps only when that sample's transient is asked for."""
    from pdnn_circuit.loop.backends.fmu import FMUBackend

    prob = build_qp([0.05, 0.05, 0.07], [0.0, 0.0], 0.5, 0.25, MPCConfig())
    be = FMUBackend("ideal", record=False)
    try:
        res = be.solve(prob)
        inst = next(iter(be._inst.values()))
        assert res.status == "solved" and res.t is None and np.isfinite(res.rate) and res.rate > 0
        assert inst.t == pytest.approx(prob.config.tau)
        rec = be.solve(build_qp([0.04, 0.05, 0.07], [0.01, 0.0], 0.5, 0.25, MPCConfig()), record=True)
        assert rec.t is not None and len(rec.t) > 2 and rec.d.shape == (len(rec.t), 30)
        assert np.max(np.abs(rec.d[-1, :prob.qp.n] - rec.du)) < 1e-5
    finally:
        be.close()


def test_make_backend_knows_every_name():
    assert set(BACKENDS) == {"fmu", "emulator", "slsqp", "osqp"}
    assert isinstance(make_backend("emulator", lam=2e-6, max_wall=5.0), EmulatorBackend)
    assert make_backend("osqp").name == "osqp"
    with pytest.raises(ValueError, match="solver: unknown backend 'nope'"):
        make_backend("nope")


@pytest.mark.parametrize("make, name", [
    (lambda: make_backend("emulator", sub_step=1.0), "sub_step"),
    (lambda: make_backend("osqp", lam=1e-6), "lam"),
    (lambda: make_backend("fmu", warm_start=False), "warm_start"),
    (lambda: FMUBackend("ideal", max_wall=3.0), "max_wall"),
    (lambda: EmulatorBackend("ideal", bogus=1), "bogus"),
    (lambda: DigitalBackend("slsqp", tol=1e-6), "tol"),
])
def test_unknown_options_are_refused_by_name(make, name):
    with pytest.raises(ValueError, match=f"^{name}: not an option of"):
        make()


def test_fmu_and_emulator_agree_under_scaled_programming(gcc):
    """A lane-change sample (|M_ij| up to 3.41) on the typical board (multiplier range 1):
    both backends program the equilibrated LVI — the FMU's inputs are those programmed
    values, within the range — and their unscaled Δu agree with each other (the same board
    and ODE in C and numpy, to the integrators' local error) and with OSQP to the boards'
    non-idealities (gain errors 5e-4, offsets 0.5 mV at κ ≈ 4 V/unit: ~1e-3)."""
    from pdnn_circuit.loop.mpc import PAPER_LANE_CHANGE

    probs = [build_qp([0.05, -0.1, 0.05], [0.0, 0.0], 1.0, 0.0, PAPER_LANE_CHANGE),
             build_qp([0.04, -0.09, 0.04], [0.01, 0.0], 1.0, 0.02, PAPER_LANE_CHANGE)]
    import math

    from pdnn_circuit.circuit.spec import get_spec

    # the typical board's range-1 multipliers, with the parts both cores model (no multiplier or
    # integrator op-amp poles, exact weights)
    spec = get_spec("typical").with_(mul_bandwidth=math.inf, int_gbw=math.inf, mul_bits=math.inf)
    fmu, emu = FMUBackend(spec, record=False), EmulatorBackend(spec, record=False)
    from pdnn_circuit.core.baselines import available

    ref = DigitalBackend("osqp" if available("osqp") else "slsqp")
    try:
        for prob in probs:
            lvi = prob.qp.to_lvi()
            a, b = fmu.solve(prob), emu.solve(prob)
            board = fmu.programmed(lvi)
            assert board.programming == "scaled" and board.max_abs_weight <= 1.0 < np.max(np.abs(lvi.M))
            inst = fmu.instance(lvi)
            i, j = np.unravel_index(np.argmax(np.abs(board.lvi.M)), lvi.M.shape)
            assert inst.real(f"M[{i + 1},{j + 1}]") == board.lvi.M[i, j]  # the FMU holds the programmed value
            assert inst.real("p[1]") == board.lvi.p[0]
            assert a.status == b.status == "solved"
            assert np.max(np.abs(a.du - b.du)) < 1e-5
            assert a.residual == pytest.approx(b.residual, rel=1e-3, abs=1e-6)  # the problem's residual, both
            assert np.max(np.abs(a.du - ref.solve(prob).du)) < 5e-3
    finally:
        fmu.close()
        emu.close()

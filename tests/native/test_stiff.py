"""The compiled core's stiff integrator (RODAS4, ``integrator="stiff"``) against its
explicit ones (DOPRI5; ARK5(4)8L[2]SA with lags), in the ctypes kernel and in the FMU.

Tolerances: both integrators stop at the first step point where the quiescence
``‖λḋ‖₂ ≤ tol·κ``; with their different step points and truncation errors the settle times
agree to about 1e-3 (measured: ≤ 8e-4 ideal, ≤ 6e-3 typical), checked within 1 %. The
settled states are each within about ``tol/(λα)`` of the equilibrium (α the slowest decay
rate, of order 1/λ here), so at ``tol = 1e-9`` they agree to ~1e-9 (measured ≤ 1.3e-9),
checked within 1e-7 (problem units).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from helpers import Slave, random_qp, require_tool
from pdnn_circuit.loop.examples import example_problem, mpc_example
from pdnn_circuit.loop.mpc import PAPER_CIRCLE

TOL = 1e-9


@pytest.fixture(scope="module")
def gcc():
    return require_tool("gcc")


def _solve(qp, circuit, integrator, tol=TOL, seed=0, max_steps=1_000_000):
    from pdnn_circuit.native.kernel import CircuitKernel

    ker = CircuitKernel(qp, circuit, seed=seed, tol=tol, integrator=integrator, max_steps=max_steps)
    try:
        return ker.solve(ker.lowered.lvi, h=1e5 * ker.spec.lam, cold=True), ker.spec.lam
    finally:
        ker.close()


def _agree(qp, circuit, seed=0):
    e, _ = _solve(qp, circuit, "explicit", seed=seed)
    s, _ = _solve(qp, circuit, "stiff", seed=seed)
    assert e.settled and s.settled
    assert s.settle_time == pytest.approx(e.settle_time, rel=1e-2)
    assert np.max(np.abs(s.d - e.d)) <= 1e-7
    return e, s


@pytest.mark.parametrize("name", ["paper-circle", "paper-lane-change"])
def test_stiff_agrees_with_dopri5_on_paper_qps(gcc, name):
    _agree(example_problem(name), "ideal")


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_stiff_agrees_with_dopri5_on_random_qps(gcc, seed):
    rq = random_qp(np.random.default_rng(100 + seed), 6, 4)
    _agree(rq.qp, "ideal")


@pytest.mark.slow
@pytest.mark.parametrize("name", ["paper-circle", "paper-lane-change"])
def test_stiff_agrees_with_ark_on_typical_boards(gcc, name):
    """Summer, integrator and multiplier poles, rails, soft knees, gain errors and offsets:
    the whole state (9k states) through the stiff step."""
    _agree(example_problem(name), "typical", seed=1)


@pytest.mark.slow
def test_stiff_agrees_with_ark_on_a_random_typical_board(gcc):
    rq = random_qp(np.random.default_rng(7), 5, 3)
    _agree(rq.qp, "typical", seed=2)


def test_auto_takes_explicit_steps_on_the_paper_qp(gcc):
    """The paper QP's stiffness bound (≈ 11 per λ) is far below the threshold: ``auto`` is
    the explicit integrator, step for step."""
    qp = example_problem("paper-circle")
    a, _ = _solve(qp, "ideal", "auto")
    e, _ = _solve(qp, "ideal", "explicit")
    assert a.steps == e.steps and np.array_equal(a.d, e.d)


@pytest.mark.slow
def test_k138_mpc_qp_settles_with_the_stiff_integrator(gcc):
    """N = 20, N_u = 3 (k = 138, stiffness bound 3e4 per λ): DOPRI5 spends a 2·10⁴-step
    budget in the first 3 λ; RODAS4 (and ``auto``, which takes it) settles in a few hundred
    steps, at the projection residual of the settling tolerance."""
    qp = mpc_example("paper-circle", replace(PAPER_CIRCLE, N=20, Nu=3)).qp
    with pytest.raises(RuntimeError, match="budget"):
        _solve(qp, "ideal", "explicit", tol=1e-6, max_steps=20_000)
    s, lam = _solve(qp, "ideal", "stiff", tol=1e-6, max_steps=20_000)
    a, _ = _solve(qp, "ideal", "auto", tol=1e-6, max_steps=20_000)
    assert s.settled and s.steps < 2_000 and s.settle_time < 1e3 * lam
    assert a.steps == s.steps and np.array_equal(a.d, s.d)
    assert s.residual <= 1e-5


def test_integrator_choice_is_checked(gcc):
    from pdnn_circuit.native.header import parameter_values
    from pdnn_circuit.native.kernel import CircuitKernel
    from pdnn_circuit.circuit.spec import get_spec

    with pytest.raises(ValueError, match="integrator"):
        parameter_values(get_spec("ideal"), 1.0, 1e-6, "implicit")
    with pytest.raises(ValueError, match="integrator"):
        CircuitKernel(example_problem("paper-circle"), "ideal", integrator="rk4")
    # per-product multiplier lags (a slew limit) are 2k² states: beyond the stiff step
    with pytest.raises(RuntimeError, match="integrator = 2"):
        _solve(example_problem("paper-circle"), "analog-multiplier", "stiff", tol=1e-6)


@pytest.mark.slow
def test_fmu_parameter_integrator(gcc, tmp_path):
    """The FMU's parameter ``integrator`` (2: stiff) gives the explicit run's solution."""
    from pdnn_circuit.export.fmu import export_fmu

    qp = example_problem("paper-circle")
    res = export_fmu(qp, tmp_path / "paper.fmu", circuit="ideal", seed=0)
    out = {}
    for how in (1, 2):
        s = Slave(res.path, tol=TOL, params={"integrator": how})
        try:
            s.step(0.1)
            assert s.settled
            out[how] = (s.d, s.real("settle_time"))
        finally:
            s.free()
    assert np.max(np.abs(out[2][0] - out[1][0])) <= 1e-7
    assert out[2][1] == pytest.approx(out[1][1], rel=1e-2)

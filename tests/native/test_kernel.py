"""The compiled circuit core through ctypes (pdnn_circuit.native.kernel) against the Python
emulator and the FMU; the Monte Carlo kernel engine.

Tolerances: a single board from ``d = 0`` takes the same ODE steps in C and in numpy
(the error norms are summed in another order — numpy pairwise, C in sequence — so the
step sizes differ in the last bits and, after a rejected step, by up to ~1 %); ideal
outputs agree to ~1e-12, boards with summer poles to ~1e-8 in d and ~1e-3 in settle
time, and we ask 1e-6 (the settling tolerance). A Monte Carlo chunk
of the emulator shares one step size between its boards, while the kernel integrates
each board on its own; both stop at quiescence ‖λ ḋ‖₂ ≤ tol, which leaves each within
about tol/(λ α) ≈ 3e-6 of its equilibrium (α ≈ 3e5 /s, the convergence rate), so those
are compared within 1e-5.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from helpers import Slave, require_tool
from pdnn_circuit.loop.examples import example_problem
from pdnn_circuit.core.lvi import LVI

TOL = 1e-6


@pytest.fixture(scope="module")
def gcc():
    return require_tool("gcc")


@pytest.fixture(scope="module")
def paper_qp():
    return example_problem("paper-circle")


@pytest.mark.parametrize("seed", [0, 1])
def test_kernel_ark_mirrors_emulator_ark(gcc, paper_qp, seed):
    """The C port of the IMEX step (summer poles) takes the numpy one's steps: the same
    number of step attempts (± 2: the error norms are summed in another order, which can
    flip a rejection near err = 1), settle times within 2e-3, d within 1e-7."""
    from pdnn_circuit.circuit.emulator import prepare, program, run_model
    from pdnn_circuit.native.kernel import CircuitKernel

    board = prepare(paper_qp, "typical", seed=seed)
    net, real, kappa = board.netlist, board.real, board.kappa
    run = run_model(program(real, net.lvi, kappa), tol=TOL, t_max=1e-3)
    assert run.status == "settled" and run.rejected > 0  # rejections are part of what is compared
    ker = CircuitKernel(paper_qp, "typical", seed=seed, tol=TOL)
    try:
        out = ker.solve(net.lvi, 1e-3, cold=True)
    finally:
        ker.close()
    assert out.settled
    assert abs(out.steps - (run.steps + run.rejected)) <= 2
    assert out.settle_time == pytest.approx(float(run.settle_time[0]), rel=2e-3)
    assert np.max(np.abs(out.d - run.d[0])) <= 1e-7


@pytest.mark.parametrize("circuit", ["ideal", "typical"])
def test_kernel_equals_emulator_on_paper_qp(gcc, paper_qp, circuit):
    from pdnn_circuit.circuit.emulator import prepare, program, run_model
    from pdnn_circuit.native.kernel import CircuitKernel

    board = prepare(paper_qp, circuit, seed=0)
    net, real, kappa = board.netlist, board.real, board.kappa
    run = run_model(program(real, net.lvi, kappa), tol=TOL, t_max=1e-3, record=True)
    assert run.status == "settled"
    ker = CircuitKernel(paper_qp, circuit, seed=0, tol=TOL)
    try:
        assert ker.kappa == kappa
        out = ker.solve(net.lvi, 1e-3, cold=True)
        assert out.settled
        assert np.max(np.abs(out.d - run.d[0])) <= 1e-6
        assert out.settle_time == pytest.approx(float(run.settle_time[0]), rel=1e-2)
        assert out.convergence_rate == pytest.approx(run.convergence_rate(0, TOL), rel=1e-2)
        if circuit == "ideal":  # the nominal LVI's residual; a typical board solves a perturbed one
            assert out.residual <= 1e-5
        again = ker.solve(net.lvi, 1e-3, cold=True)  # discharged again: the same transient
        assert np.array_equal(again.d, out.d)
    finally:
        ker.close()


@pytest.mark.parametrize("circuit", ["ideal", "typical"])
def test_kernel_equals_fmu_bit_for_bit(gcc, tmp_path, paper_qp, circuit):
    """One C core: the FMU (ξ compiled in) and the kernel (ξ passed in) give the same d."""
    from pdnn_circuit.export.fmu import export_fmu
    from pdnn_circuit.native.kernel import CircuitKernel

    fmu = export_fmu(paper_qp, tmp_path / f"k_{circuit}.fmu", circuit=circuit, seed=3)
    s = Slave(fmu.path)
    ker = CircuitKernel(paper_qp, circuit, seed=3)
    try:
        for h in (3e-6, 5e-6, 1e-3):
            s.step(h)
            ker.step(h)
            assert np.max(np.abs(s.d - ker.outputs().d)) <= 1e-12
        out = ker.outputs()
        assert out.settle_time == s.real("settle_time")
        assert out.convergence_rate == s.real("convergence_rate")
    finally:
        s.free()
        ker.close()


def test_kernel_boards_equal_emulator_boards(gcc, paper_qp):
    """A few Monte Carlo boards (the same ξ from ``realize``), each against the emulator
    running that board alone."""
    from pdnn_circuit.circuit.emulator import prepare, program, run_model
    from pdnn_circuit.native.kernel import run_boards
    from pdnn_circuit.circuit.realization import realize

    board = prepare(paper_qp, "typical", seed=5)
    net, real, kappa = board.netlist, board.real, board.kappa
    boards = realize(net, real.spec, seed=5, batch=4)
    d, st, steps, status, _ = run_boards(board.with_boards(boards), tol=TOL, threads=2)
    assert np.all(status == 0) and np.all(np.isfinite(st))
    for b in range(4):
        one = realize(net, real.spec, seed=5, batch=1, start=b)
        run = run_model(program(one, net.lvi, kappa), tol=TOL, t_max=1e-3)
        assert np.max(np.abs(d[b] - run.d[0])) <= 1e-6
        assert st[b] == pytest.approx(float(run.settle_time[0]), rel=1e-2)
    assert np.ptp(d[:, 0]) > 1e-5  # the boards do differ


def test_monte_carlo_kernel_engine_matches_emulator(gcc, paper_qp):
    from pdnn_circuit.studies.montecarlo import monte_carlo

    a = monte_carlo(paper_qp, "typical", samples=6, chunk=3, seed=1, progress=False, engine="kernel")
    b = monte_carlo(paper_qp, "typical", samples=6, chunk=3, seed=1, progress=False)
    assert np.all(a.settled) and np.all(b.settled)
    assert np.max(np.abs(a.u - b.u)) <= 1e-5
    assert np.max(np.abs(a.u_ref - b.u_ref)) <= 1e-7
    np.testing.assert_allclose(a.settle_times, b.settle_times, rtol=0.05)
    with pytest.raises(ValueError, match="engine"):
        monte_carlo(paper_qp, "typical", samples=2, engine="gpu")


def test_kernel_cache_and_errors(gcc, tmp_path, monkeypatch, paper_qp):
    from pdnn_circuit.native import kernel
    from pdnn_circuit.circuit.emulator import prepare

    monkeypatch.delenv("PDNN_CACHE_DIR", raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    monkeypatch.setattr(kernel, "_LIBS", {})
    board = prepare(paper_qp, "ideal")
    lib = kernel.load_kernel(board)
    assert lib.path.startswith(str(tmp_path / "pdnn-circuit" / "kernels"))
    assert kernel.load_kernel(board) is lib
    monkeypatch.setattr(kernel, "_LIBS", {})
    assert kernel.load_kernel(board).path == lib.path  # from the disk cache, not rebuilt
    ker = kernel.CircuitKernel(paper_qp, "ideal")
    try:
        lvi = paper_qp.to_lvi()
        bad = dataclasses.replace(lvi, p=np.where(np.arange(lvi.k) == 2, np.nan, lvi.p))
        with pytest.raises(ValueError, match=r"p\[3\].*NaN"):
            ker.program(bad)
        with pytest.raises(ValueError, match="lvi"):
            ker.program(LVI(M=np.eye(2), p=np.zeros(2), lo=-np.ones(2), hi=np.ones(2), n=2))
    finally:
        ker.close()

"""The compiled core against the numpy model on boards with each new effect alone and all on.

Boards: the ideal circuit with one effect switched on — quantised weights, the multipliers'
input clip, multiplier poles (held as row sums), multiplier poles with a slew limit (one
state per product), the integrators' op-amp poles, limiter overdrive recovery — and the
``analog-multiplier`` preset (all of them, with summer poles and every tolerance drawn).
Problems: the paper's circle QP (k = 30) and a random QP (k = 7, weights scaled into ±1 so
that every preset's multipliers realise them), board seed 2, both run from ``d = 0`` until
quiescent.

Tolerances: C and numpy take the same steps (the same tableaus, controller and error
scales from one definition; the sums run in another order, so step sizes differ in the
last bits and a rejection near ``err = 1`` can flip: step counts within a few). Both stop
at ``‖λḋ‖₂ ≤ tol`` (tol = 1e-6), which leaves each within about ``tol/(λα)`` of the
equilibrium along the slowest mode (α λ ≳ 0.3 here), so d agrees to ~3e-6 at worst;
measured ≤ 7.3e-7, we ask 3e-6. Settle times: the crossing of the threshold is
interpolated between step points that differ by the step sizes; measured within 0.6 %,
we ask 2 %.
"""

from __future__ import annotations

import numpy as np
import pytest

from helpers import effect_boards, require_tool, unit_weight_lvi
from pdnn_circuit.loop.examples import example_problem

TOL = 1e-6
BOARDS = effect_boards()


def problems() -> dict:
    return {"paper": example_problem("paper-circle").to_lvi(), "random": unit_weight_lvi(11)}


def numpy_run(lvi, spec, seed=2):
    from pdnn_circuit.circuit.emulator import prepare, program, run_model

    board = prepare(lvi, spec, seed=seed)
    run = run_model(program(board), tol=TOL, t_max=2000 * spec.lam)
    assert run.status == "settled", run.message
    return board, run


@pytest.fixture(scope="module")
def gcc():
    return require_tool("gcc")


@pytest.mark.parametrize("problem", ["random", pytest.param("paper", marks=pytest.mark.slow)])
@pytest.mark.parametrize("case", list(BOARDS))
def test_kernel_agrees_with_numpy(gcc, case, problem):
    from pdnn_circuit.native.kernel import CircuitKernel

    lvi, spec = problems()[problem], BOARDS[case]
    board, run = numpy_run(lvi, spec)
    ker = CircuitKernel(lvi, spec, seed=2, tol=TOL * lvi.settle_scale)
    try:
        assert ker.kappa == board.kappa
        out = ker.solve(lvi, 2000 * spec.lam, cold=True)
    finally:
        ker.close()
    assert out.settled
    assert np.max(np.abs(out.d - run.d[0])) <= 3e-6
    assert out.settle_time == pytest.approx(float(run.settle_time[0]), rel=2e-2)
    assert abs(out.steps - (run.steps + run.rejected)) <= max(5, 0.05 * out.steps)

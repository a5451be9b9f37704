"""export.parts: what the SPICE and Modelica writers draw, read from the lowered Board."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pdnn_circuit.circuit import emulator
from pdnn_circuit.circuit.spec import PRESETS
from pdnn_circuit.export.parts import board_parts, initial_lags
from pdnn_circuit.loop.examples import example_problem


@pytest.fixture(scope="module")
def paper():
    return example_problem("paper-circle")


def test_parts_off_for_the_ideal_board(paper):
    parts = board_parts(emulator.prepare(paper, "ideal"))
    assert parts.kind == "mdac" and not parts.analog
    assert (parts.input_range, parts.mul_tau, parts.mul_slew, parts.int_tau, parts.lim_tau) == (None,) * 5
    np.testing.assert_array_equal(parts.weightA, paper.to_lvi().M)


def test_parts_of_the_analog_board(paper):
    spec = PRESETS["analog-multiplier"]
    board = emulator.prepare(paper, spec, seed=2, sparse=True)
    parts = board_parts(board)
    assert parts.analog and parts.input_range == 10.0
    assert parts.mul_tau == pytest.approx(1 / (2 * math.pi * spec.mul_bandwidth), rel=1e-15)
    assert parts.mul_slew == pytest.approx(spec.mul_slew_rate, rel=1e-15)
    assert parts.int_tau == pytest.approx(1 / (2 * math.pi * spec.int_gbw), rel=1e-15)
    assert parts.lim_tau == pytest.approx(spec.lim_recovery, rel=1e-15)
    # gain × weight is the board's realised product, the weights on the 12-bit grid
    gA, wA = parts.bank("A")
    np.testing.assert_array_equal(gA * wA, board.MA[0])
    np.testing.assert_array_equal(parts.bank("B")[0] * parts.bank("B")[1], board.MB[0])
    q = spec.mul_range / 2 ** (spec.mul_bits - 1)
    np.testing.assert_array_equal(wA / q, np.rint(wA / q))
    with pytest.raises(ValueError, match="bank"):
        parts.bank("C")


@pytest.mark.parametrize("slew", [2e7, math.inf])
def test_initial_products_are_their_targets(paper, slew):
    """Held per product (slew limit) or as row sums (none), each multiplier output starts at
    its product; the row sums the model holds are the summer's view of them."""
    spec = PRESETS["analog-multiplier"].with_(mul_slew_rate=slew)
    board = emulator.prepare(paper, spec, sparse=True)
    model = emulator.program(board)
    d0 = np.linspace(-0.5, 0.5, board.k)
    y0 = initial_lags(board, model, d0)
    assert set(y0) == {"d", "Md", "s", "e", "MTe", "r", "ri", "q", "mA", "mB"}
    np.testing.assert_allclose(y0["d"], board.kappa * d0, rtol=1e-15)
    state = model.initial_state(d0)[0]
    sums = (board.real.gsA[0] * y0["mA"]).sum(axis=1)
    if not math.isfinite(slew):  # row sums
        np.testing.assert_allclose(state[model.block("mA")], sums, rtol=1e-12, atol=1e-15)
    else:
        np.testing.assert_array_equal(state[model.block("mA")], y0["mA"].ravel())
    x = np.clip(y0["d"], -10, 10)
    np.testing.assert_allclose(y0["mA"], np.clip(board.MA[0] * x + board.real.omA[0], -10, 10), rtol=1e-15)

"""crosscheck.common: the oscillation read off a waveform."""

from __future__ import annotations

import numpy as np
import pytest

from pdnn_circuit.crosscheck.common import oscillation


@pytest.mark.parametrize("rate", [0.3, -0.3, 0.0])
def test_oscillation_reads_rate_and_frequency(rate):
    t = np.linspace(0.0, 10.0, 4001)
    y = 2.0 + 1e-3 * np.exp(rate * t) * np.cos(2 * np.pi * 1.7 * t + 0.4)
    osc = oscillation(t, y, 2.0, t_from=0.5)
    assert osc.rate == pytest.approx(rate, abs=2e-3)
    assert osc.freq == pytest.approx(1.7, rel=1e-4)
    assert osc.half_periods == 31
    assert set(osc.to_dict()) == {"growth_rate_per_s", "frequency_Hz", "half_periods"}


def test_oscillation_needs_three_half_periods():
    t = np.linspace(0.0, 1.0, 101)
    with pytest.raises(ValueError, match="half periods"):
        oscillation(t, np.cos(2 * np.pi * t), 0.0)

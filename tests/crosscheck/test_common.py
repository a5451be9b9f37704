"""crosscheck.common: the oscillation read off a waveform."""

from __future__ import annotations

import numpy as np
import pytest

from pdnn_circuit.crosscheck.common import oscillation, tube_violations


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


def _tube_by_definition(t_ref, y_ref, t, y, value_tol, time_tol):
    """The tube of the docstring, sample by sample: min/max of the reference's samples in the
    window and of its linear interpolation at the window's ends and at t."""
    bad = 0
    for ti, yi in zip(t, y):
        a, b = ti - time_tol, ti + time_tol
        pts = [y_ref[(t_ref >= a) & (t_ref <= b)]]
        for te in (a, b, ti):
            te = min(max(te, t_ref[0]), t_ref[-1])
            pts.append(np.array([[np.interp(te, t_ref, y_ref[:, j]) for j in range(y_ref.shape[1])]]))
        band = np.vstack(pts)
        bad += int(np.count_nonzero((yi < band.min(0) - value_tol) | (yi > band.max(0) + value_tol)))
    return bad


@pytest.mark.parametrize("seed", range(40))
def test_tube_violations_counts_as_defined(seed):
    rng = np.random.default_rng(seed)
    k = int(rng.integers(1, 5))
    t_ref = np.unique(rng.uniform(0.0, 1.0, int(rng.integers(1, 60))))
    y_ref = rng.standard_normal((t_ref.size, k)).cumsum(axis=0)
    t = np.sort(rng.uniform(-0.2, 1.2, int(rng.integers(0, 80))))  # also outside the reference's span
    y = np.array([np.interp(t, t_ref, y_ref[:, j]) for j in range(k)]).T.reshape(t.size, k)
    y = y + rng.normal(0.0, 0.3, y.shape)
    for time_tol in (0.0, 0.01, 0.1, 0.5):
        for value_tol in (0.0, 0.1):
            assert tube_violations(t_ref, y_ref, t, y, value_tol=value_tol, time_tol=time_tol) == \
                _tube_by_definition(t_ref, y_ref, t, y, value_tol, time_tol)

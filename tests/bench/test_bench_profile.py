"""The compiled path's C profile in the benchmark's bounds (suite.profile_growth_text)."""

from __future__ import annotations

from pdnn_circuit.bench.suite import profile_growth_text
from pdnn_circuit.native.constants import PROFILE_COUNTERS
from pdnn_circuit.native.kernel import KernelProfile


def _profile(k):
    names = [n for n, _ in PROFILE_COUNTERS]
    lu, rest = 1e-9 * k ** 3, 1e-7 * k ** 2  # LUs grow as k^3, every other part as k^2
    cpu = dict(zip(names, (5 * rest + lu, rest, rest, 0.0, lu, rest, 2 * rest, rest)))
    counts = dict(zip(names, (100, 1, k // 10, k // 10, k, 600, 1000, k + 10)))
    return KernelProfile(k=k, n_states=k, counts=counts, cpu=cpu, wall=cpu, calls=1, call_cpu=6 * rest + lu,
                         call_wall=6 * rest + lu, steps=100)


def test_growth_text_fits_each_part():
    text = profile_growth_text({k: _profile(k) for k in (90, 180, 360)})
    assert text.startswith("profile (C) over k = 90, 180, 360: CPU time ∝ k^e with e = ")
    assert "Jacobians 2.00" in text and "LUs 3.00" in text and "stage solves 2.00" in text and "rhs 2.00" in text
    assert "counts k = 90 → 360: LUs 90 → 360" in text and "rank updates 9 → 36" in text
    assert profile_growth_text({90: _profile(90)}) == ""

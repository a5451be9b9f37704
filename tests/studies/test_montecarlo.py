"""Monte Carlo over circuit instances: zero tolerance → zero spread; spread grows with tolerance."""

import math

import numpy as np
import pytest

from pdnn_circuit.loop.examples import example_problem
from pdnn_circuit.studies.montecarlo import monte_carlo, summary_stats
from pdnn_circuit.circuit.spec import PRESETS

BASE = PRESETS["typical"].with_(gbw=math.inf)  # no summer poles: fast, tolerances unchanged


@pytest.fixture(scope="module")
def qp():
    return example_problem("paper-circle")


@pytest.fixture(scope="module")
def u_ref(qp):
    from pdnn_circuit import solve

    return solve(qp, tol=1e-10).u


def test_zero_tolerance_gives_zero_spread(qp, u_ref):
    res = monte_carlo(qp, BASE.scaled_tolerances(0.0), samples=20, chunk=8, progress=False, u_ref=u_ref)
    assert res.samples == 20 and res.settled.all()
    assert np.std(res.errors) < 1e-12
    assert np.std(res.settle_times) < 1e-15
    assert np.ptp(res.u, axis=0).max() < 1e-12


def test_ideal_instances_are_exact(qp, u_ref):
    res = monte_carlo(qp, "ideal", samples=6, chunk=3, progress=False, u_ref=u_ref)
    assert np.std(res.errors) < 1e-12
    assert res.errors.max() < 1e-5  # settled to tol = 1e-6 (distance ≲ tol / μ_min ≈ 4.4 tol)


def test_spread_grows_with_tolerance(qp, u_ref):
    stds, means = [], []
    for factor in (0.5, 1.0, 2.0):
        res = monte_carlo(qp, BASE.scaled_tolerances(factor), samples=30, chunk=15, progress=False, u_ref=u_ref)
        assert res.settled_fraction == 1.0
        stds.append(np.std(res.errors))
        means.append(np.mean(res.errors))
    assert 0 < stds[0] < stds[1] < stds[2]
    assert means[0] < means[1] < means[2]


def test_reproducible_and_chunked(qp, u_ref):
    a = monte_carlo(qp, BASE, samples=10, chunk=4, seed=5, progress=False, u_ref=u_ref)
    b = monte_carlo(qp, BASE, samples=10, chunk=4, seed=5, progress=False, u_ref=u_ref)
    np.testing.assert_array_equal(a.errors, b.errors)
    c = monte_carlo(qp, BASE, samples=10, chunk=4, seed=6, progress=False, u_ref=u_ref)
    assert not np.array_equal(a.errors, c.errors)
    assert a.statuses == ["settled"] * 3  # chunks of 4, 4, 2


def test_summary_plot_and_progress(qp, u_ref, tmp_path, capsys):
    seen = []
    res = monte_carlo(qp, BASE, samples=6, chunk=3, progress=True, u_ref=u_ref)
    err = capsys.readouterr().err
    assert "\r[" in err and "6/6" in err
    monte_carlo(qp, BASE, samples=6, chunk=3, progress=lambda d, t: seen.append((d, t)), u_ref=u_ref)
    assert seen == [(0, 6), (3, 6), (6, 6)]
    monte_carlo(qp, BASE, samples=3, chunk=3, progress=False, u_ref=u_ref)
    assert capsys.readouterr().err == ""
    d = res.to_dict()
    for key in ("settled_fraction", "error", "settle_time_s", "settle_time_lambda", "samples", "wall_time_s"):
        assert key in d
    assert d["settle_time_lambda"]["mean"] == pytest.approx(d["settle_time_s"]["mean"] / 1e-6)
    png = tmp_path / "mc.png"
    res.plot(png)
    assert png.stat().st_size > 1000


def test_summary_stats():
    s = summary_stats([1.0, 2.0, 3.0, np.nan])
    assert s["n"] == 3 and s["mean"] == 2.0 and s["p50"] == 2.0
    assert summary_stats([np.nan])["mean"] is None


@pytest.mark.parametrize("kw", [{"samples": 0}, {"chunk": 0}, {"tol": -1.0}])
def test_bad_arguments(qp, kw):
    with pytest.raises(ValueError):
        monte_carlo(qp, BASE, progress=False, **kw)

"""``simulate``: recorded transients, CSV/PNG output, agreement with ``solve``."""

import csv
import math

import numpy as np
import pytest

from pdnn_circuit import solve
from pdnn_circuit.loop.examples import example_problem
from pdnn_circuit.circuit.spec import PRESETS
from pdnn_circuit.studies.transient import parse_nets, simulate

TOL = 1e-6
# ``solve`` stops at the first quiescent step (‖λḋ‖₂ ≤ tol); simulate continues on the
# same trajectory to t_end. Near the equilibrium the distance left is about
# ‖λḋ‖₂ / μ_min, μ_min the slowest decay rate of the linearised circuit in 1/λ: for the
# paper QP μ_min ≈ 0.23 (eigenvalues of (I + Mᵀ)(D(I − M) − I) at d*), i.e. ≈ 4.4·tol.
# 10·tol leaves a factor-2 margin for the non-normality of that matrix.
AGREE = 10 * TOL

TYPICAL_FAST = PRESETS["typical"].with_(gbw=math.inf)  # no summer poles: not stiff


@pytest.fixture(scope="module")
def qp():
    return example_problem("paper-circle")


def _read_csv(path):
    with open(path, newline="") as fh:
        rows = list(csv.reader(fh))
    return rows[0], np.array(rows[1:], dtype=float)


@pytest.mark.parametrize("circuit", ["ideal", TYPICAL_FAST], ids=["ideal", "typical-no-gbw"])
@pytest.mark.parametrize("seed", [0, 3])
def test_csv_final_row_equals_solve(qp, tmp_path, circuit, seed):
    tr = simulate(qp, circuit=circuit, seed=seed, tol=TOL)
    assert tr.settled
    path = tmp_path / "d.csv"
    tr.to_csv(path)
    header, data = _read_csv(path)
    assert header == ["t_s"] + [f"d[{i}]" for i in range(1, 31)]
    assert data[0, 0] == 0.0 and np.all(np.diff(data[:, 0]) > 0)
    assert data[-1, 0] == pytest.approx(2 * tr.first_settle_time, rel=1e-9)  # default t_end
    sol = solve(qp, circuit=circuit, seed=seed, tol=TOL)
    assert sol.status == "solved"
    np.testing.assert_allclose(data[-1, 1:], sol.d, rtol=0, atol=AGREE)
    # the continued run is closer to the equilibrium than the first quiescent point
    if circuit == "ideal":
        ref = solve(qp, tol=1e-11).d
        assert np.max(np.abs(data[-1, 1:] - ref)) <= np.max(np.abs(sol.d - ref)) + 1e-12


@pytest.mark.slow
def test_csv_final_row_equals_solve_typical_with_bandwidth(qp, tmp_path):
    tr = simulate(qp, circuit="typical", seed=1, tol=TOL)
    tr.to_csv(tmp_path / "d.csv")
    _, data = _read_csv(tmp_path / "d.csv")
    sol = solve(qp, circuit="typical", seed=1, tol=TOL)
    np.testing.assert_allclose(data[-1, 1:], sol.d, rtol=0, atol=AGREE)


def test_summary_and_plot(qp, tmp_path):
    tr = simulate(qp, circuit=TYPICAL_FAST, seed=0, nets="d,e[3]", tol=TOL)
    assert tr.names[-1] == "e[3]" and len(tr.names) == 31
    np.testing.assert_allclose(tr.volts, tr.values * tr.kappa)
    s = tr.to_dict()
    for key in ("settle_time_s", "final_residual", "saturated_nets", "peak_V_by_kind", "peak_V_by_net"):
        assert key in s
    assert set(s["peak_V_by_kind"]) == {"integrator", "limiter", "summer", "multiplier"}
    assert max(s["peak_V_by_kind"].values()) <= TYPICAL_FAST.rail
    assert s["saturated_nets"] == []
    assert 0 < s["settle_time_s"] < s["t_end_s"]
    # the settling time marks where the recorded quiescence stays below tol
    after = tr.t >= tr.settle_time
    assert np.all(tr.quiescence[after] <= TOL) and tr.quiescence[~after][-1] > TOL
    png = tmp_path / "fig6.png"
    tr.plot(png, duals=True)
    assert png.stat().st_size > 1000


def test_short_t_end_is_not_settled(qp):
    tr = simulate(qp, t_end=2e-6)
    assert tr.status == "not_settled" and math.isnan(tr.settle_time)
    assert tr.t[-1] == pytest.approx(2e-6)


def test_volts_csv(qp, tmp_path):
    tr = simulate(qp, circuit=TYPICAL_FAST, nets=["d[1]", "s[2]"], t_end=5e-6)
    tr.to_csv(tmp_path / "v.csv", units="volts")
    header, data = _read_csv(tmp_path / "v.csv")
    assert header == ["t_s", "d[1]_V", "s[2]_V"]  # volts: the unit is in the column name
    np.testing.assert_allclose(data[:, 1:], tr.volts)


def test_parse_nets():
    assert parse_nets("all", 2) == ["d[1]", "d[2]", "Md[1]", "Md[2]", "s[1]", "s[2]", "g[1]", "g[2]",
                                    "e[1]", "e[2]", "MTe[1]", "MTe[2]", "r[1]", "r[2]"]
    assert parse_nets("e[2], d", 2) == ["e[2]", "d[1]", "d[2]"]
    for bad in ("x[1]", "d[3]", "d[0]", ""):
        with pytest.raises(ValueError, match="nets"):
            parse_nets(bad, 2)

"""Closed-loop Monte Carlo (``studies/loop_montecarlo.py``): the yield and its interval
against closed forms, per-board seeding, failing boards never within the target."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pdnn_circuit.circuit.spec import PRESETS
from pdnn_circuit.loop.backends.base import Backend, SampleResult
from pdnn_circuit.loop.backends.digital import DigitalBackend
from pdnn_circuit.loop.scenario import default_scenario_path, load_scenario
from pdnn_circuit.studies.loop_montecarlo import (METRICS, ROW_COLUMNS, LoopMonteCarloResult, loop_monte_carlo,
                                                  yield_interval)

INF = float("inf")
# the typical tolerances without the op-amp and multiplier poles: quick to integrate, boards differ
FAST = PRESETS["typical"].with_(gbw=INF, int_gbw=INF, mul_bandwidth=INF, name="typical-fast")


@pytest.fixture(scope="module")
def circle():
    return load_scenario(default_scenario_path("paper_circle"))


# ------------------------------------------------------------ the interval
@pytest.mark.parametrize("n", [1, 7, 20, 200])
@pytest.mark.parametrize("confidence", [0.9, 0.95, 0.99])
def test_clopper_pearson_edges_closed_form(n, confidence):
    a = 1 - confidence
    lo, hi = yield_interval(0, n, confidence)
    assert lo == 0.0 and hi == pytest.approx(1 - (a / 2) ** (1 / n), rel=1e-12)
    lo, hi = yield_interval(n, n, confidence)
    assert hi == 1.0 and lo == pytest.approx((a / 2) ** (1 / n), rel=1e-12)


@pytest.mark.parametrize("k,n", [(1, 2), (3, 20), (10, 20), (17, 20), (95, 100)])
def test_clopper_pearson_is_the_binomial_tail_inversion(k, n):
    # the exact interval's ends are where the binomial tails equal α/2:
    # P(X ≥ k | p_lo) = α/2 and P(X ≤ k | p_hi) = α/2
    from math import comb

    lo, hi = yield_interval(k, n, 0.95)

    def tail_ge(p):
        return sum(comb(n, j) * p ** j * (1 - p) ** (n - j) for j in range(k, n + 1))

    def tail_le(p):
        return sum(comb(n, j) * p ** j * (1 - p) ** (n - j) for j in range(0, k + 1))

    assert tail_ge(lo) == pytest.approx(0.025, rel=1e-9)
    assert tail_le(hi) == pytest.approx(0.025, rel=1e-9)


@pytest.mark.parametrize("k,n", [(0, 10), (3, 20), (10, 20), (20, 20)])
def test_wilson_closed_form(k, n):
    z = 1.959963984540054  # the normal 97.5 % quantile
    p = k / n
    mid = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    lo, hi = yield_interval(k, n, 0.95, "wilson")
    assert lo == pytest.approx(max(0.0, mid - half), abs=1e-12)
    assert hi == pytest.approx(min(1.0, mid + half), abs=1e-12)
    assert lo <= p <= hi


@pytest.mark.parametrize("args,match", [((3, 2), "k, n"), ((-1, 2), "k, n"), ((0, 0), "k, n"),
                                        ((1.5, 2), "k:"), ((1, 2, 1.0), "confidence"),
                                        ((1, 2, 0.0), "confidence"), ((1, 2, 0.95, "normal"), "method")])
def test_interval_refuses_bad_input(args, match):
    with pytest.raises(ValueError, match=match):
        yield_interval(*args)


# ------------------------------------------------- the yield from the rows
def _row(b, rms, status="ok", target=0.1):
    row = {c: 0 for c in ROW_COLUMNS}
    row.update(board=b, status=status, rms_position_error_m=rms, max_position_error_m=rms,
               final_position_error_m=rms, max_settle_time_s=3e-5, reason="" if status == "ok" else "why",
               meets_target=status == "ok" and rms <= target)
    return row


def test_yield_counts_every_board_and_never_a_failed_one():
    rows = ([_row(b, 0.05) for b in range(6)] + [_row(6, 0.2), _row(7, 0.3)]
            + [_row(8, 0.01, "failed"), _row(9, math.nan, "error")])
    res = LoopMonteCarloResult(rows=rows, scenario={"name": "x", "circuit": "c", "duration": 1.0}, target=0.1)
    d = res.to_dict()
    assert (d["ok_count"], d["failed_count"], d["error_count"]) == (8, 1, 1)
    assert d["pass_count"] == 6 and d["yield"] == pytest.approx(6 / 10)  # the failed board's 0.01 m does not count
    ci = d["yield_interval"]
    assert (ci["low"], ci["high"]) == pytest.approx(yield_interval(6, 10, 0.95))
    assert ci["method"] == "clopper-pearson" and ci["confidence"] == 0.95
    # the distribution is over the judged boards (ok and failed), not the one that could not be judged
    assert d["distribution"]["rms_position_error_m"]["n"] == 9
    assert d["distribution"]["rms_position_error_m"]["min"] == pytest.approx(0.01)
    assert {f["board"] for f in d["failures"]} == {8, 9}
    no_target = LoopMonteCarloResult(rows=rows, scenario={}, target=None).to_dict()
    assert no_target["yield"] is None and no_target["yield_interval"] is None and no_target["pass_count"] is None


# ------------------------------------------------------ boards in the loop
class FlakyBackend(Backend):
    """OSQP's answers, with sample ``fail_at`` reported as ``status`` (or raising)."""

    name = "flaky"
    is_circuit = True

    def __init__(self, fail_at=None, status="not_settled"):
        self.inner = DigitalBackend("slsqp")
        self.fail_at, self.status, self.k = fail_at, status, 0

    def solve(self, problem, record=None):
        res = self.inner.solve(problem)
        k, self.k = self.k, self.k + 1
        if k == self.fail_at:
            if self.status == "raise":
                raise RuntimeError("the board's run broke")
            return SampleResult(du=res.du, status=self.status, settle_time=np.nan)
        return SampleResult(du=res.du, status="solved", settle_time=2e-5)


def test_failing_boards_are_counted_and_never_meet_the_target(circle):
    plan = {0: FlakyBackend(), 1: FlakyBackend(1, "not_settled"), 2: FlakyBackend(0, "saturated"),
            3: FlakyBackend(1, "raise")}
    res = loop_monte_carlo(circle, 4, duration=0.3, target=10.0, reference=False,
                           backend_factory=lambda b: plan[b])
    rows = res.rows
    assert [r["status"] for r in rows] == ["ok", "failed", "failed", "error"]
    assert [r["meets_target"] for r in rows] == [True, False, False, False]
    assert rows[1]["not_settled_steps"] == 1 and rows[1]["failed_steps"] == 1
    assert rows[2]["saturated_steps"] == 1 and "rails" in rows[2]["reason"]
    assert "RuntimeError" in rows[3]["reason"] and "broke" in rows[3]["reason"]
    # the failed boards' tracking error is measured (the loop went on), all within 10 m
    assert all(r["rms_position_error_m"] < 10.0 for r in rows[:3])
    assert res.passes == 1 and res.yield_ == pytest.approx(0.25)
    assert res.yield_ci() == pytest.approx(yield_interval(1, 4))


def test_non_finite_tracking_error_cannot_be_judged(circle):
    class Diverging(FlakyBackend):
        def solve(self, problem, record=None):
            return SampleResult(du=np.full(problem.qp.n, 1e308), status="solved", settle_time=1e-5)

    with np.errstate(all="ignore"):
        res = loop_monte_carlo(circle, 1, duration=0.3, target=1.0, reference=False,
                               backend_factory=lambda b: Diverging())
    assert res.rows[0]["status"] == "error" and not res.rows[0]["meets_target"]


def test_board_0_is_the_cosim_board_and_board_1_another(circle):
    from pdnn_circuit.loop.backends import make_backend
    from pdnn_circuit.loop.cosim import run_closed_loop

    res = loop_monte_carlo(circle, 2, circuit=FAST, seed=3, duration=0.2, reference=True)
    b = make_backend("emulator", circuit=FAST, seed=3, tol=circle.tol)
    s = run_closed_loop(circle.make_trajectory(), duration=0.2, config=circle.mpc, pose0=circle.pose0,
                        backend=b).summary()
    b.close()
    for c in METRICS.values():
        assert res.rows[0][c] == s[c]
    assert res.rows[1]["rms_position_error_m"] != res.rows[0]["rms_position_error_m"]
    assert [r["seed"] for r in res.rows] == [3, 3] and [r["board"] for r in res.rows] == [0, 1]
    assert res.reference["solver"] in ("osqp", "slsqp") and res.reference["failed_steps"] == 0


@pytest.mark.slow
def test_rows_do_not_change_with_five_more_boards(circle):
    # board b is drawn from (seed, b) and runs on a fresh circuit: N or N + 5 boards give the same rows
    kw = dict(circuit=FAST, seed=1, duration=0.2, reference=False)
    few = loop_monte_carlo(circle, 2, **kw).rows
    more = loop_monte_carlo(circle, 7, **kw).rows
    for a, b in zip(few, more[:2]):
        assert {c: v for c, v in a.items() if c != "wall_time_s"} == {c: v for c, v in b.items() if c != "wall_time_s"}


def test_emulator_backend_board_is_board_b_of_the_seed(circle):
    from pdnn_circuit.circuit.realization import XI_ORDER
    from pdnn_circuit.loop.backends import make_backend
    from pdnn_circuit.loop.mpc import build_qp
    from pdnn_circuit.loop.plant import tracking_error
    from pdnn_circuit.circuit.emulator import prepare

    ref = circle.make_trajectory().reference(0.0)
    prob = build_qp(tracking_error(np.asarray(circle.pose0), ref), np.zeros(2), ref.v, ref.omega, circle.mpc)
    batch = prepare(prob.qp, FAST.with_(scale=1.0), seed=4, batch=3).real
    for b in (0, 2):
        be = make_backend("emulator", circuit=FAST, seed=4, board=b)
        real = be.solve(prob, record=True).programmed.real
        be.close()
        for name in XI_ORDER:
            np.testing.assert_array_equal(real.xi[name][0], batch.xi[name][b], err_msg=name)
    with pytest.raises(ValueError, match="board"):
        make_backend("emulator", circuit=FAST, board=-1)


@pytest.mark.parametrize("kw,match", [
    (dict(boards=0), "boards"), (dict(boards=2.5), "boards"), (dict(target=-1.0), "target"),
    (dict(target=math.inf), "target"), (dict(metric="mean"), "metric"), (dict(confidence=1.0), "confidence"),
    (dict(interval="normal"), "method"), (dict(seed=-1), "seed"), (dict(duration=-1.0), "duration"),
    (dict(duration=1e9), "MAX_COSIM_SAMPLES")])
def test_refuses_bad_parameters(circle, kw, match):
    kw = dict(dict(boards=1, reference=False), **kw)
    with pytest.raises(ValueError, match=match):
        loop_monte_carlo(circle, **kw)


def test_refuses_more_boards_than_the_limit(circle, monkeypatch):
    monkeypatch.setenv("PDNN_LIMIT_MAX_BOARDS", "3")
    with pytest.raises(ValueError, match="MAX_BOARDS"):
        loop_monte_carlo(circle, 4, reference=False)


def test_plot_and_csv(tmp_path):
    rows = [_row(b, 0.05 + 0.01 * b) for b in range(5)] + [_row(5, 0.02, "failed")]
    res = LoopMonteCarloResult(rows=rows, scenario={"name": "x", "circuit": "c", "duration": 1.0}, target=0.08,
                               reference={"solver": "osqp", **{c: 0.04 for c in METRICS.values()}})
    res.plot(tmp_path / "y.png")
    res.to_csv(tmp_path / "b.csv")
    assert (tmp_path / "y.png").stat().st_size > 5000
    lines = (tmp_path / "b.csv").read_text().splitlines()
    assert lines[0].split(",") == list(ROW_COLUMNS) and len(lines) == 7

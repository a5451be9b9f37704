"""The assertion helpers: they pass on what holds, and fail with the numbers, the offending
sample and a hint on what does not."""

from __future__ import annotations

import numpy as np
import pytest

from pdnn_circuit import QP, MPCConfig, solve
from pdnn_circuit.loop.cosim import LOG_COLUMNS, CosimResult
from pdnn_circuit.testing import (assert_agrees, assert_converges, assert_realtime, assert_tracks,
                                  first_problem)

SMALL = QP([[2.0, 0.0], [0.0, 2.0]], [-2.0, -5.0], E=[[1.0, 1.0]], b=[1.0], lb=[0.0, 0.0], ub=[10.0, 10.0])


def _loop(settle, *, err=None, status=None, tau=0.1, solver="emulator"):
    """A closed-loop result with given per-sample settling times and position errors."""
    n = len(settle)
    log = {c: np.zeros(n) for c in LOG_COLUMNS}
    log["t"] = np.arange(n) * tau
    log["x_r"] = np.asarray(err if err is not None else np.zeros(n), float)
    log["settle_time_s"] = np.asarray(settle, float)
    log["status"] = np.array(status or ["solved"] * n, dtype=object)
    failed = sum(s != "solved" for s in log["status"])
    return CosimResult(log=log, config=MPCConfig(), solver=solver, tau=tau, wall_time=0.0,
                       infeasible_steps=0, failed_steps=failed, max_violation=0.0)


def test_converges_measures_the_theorem_1_rate():
    res = assert_converges(SMALL, rate_min=0.1, within=100e-6)
    assert res.solution.success and res.rate_per_lambda == pytest.approx(res.rate * 1e-6)
    assert 0.1 < res.rate_per_lambda < 5 and res.fit_window[0] < res.fit_window[1]
    with pytest.raises(AssertionError) as exc:
        assert_converges(SMALL, rate_min=50.0)
    msg = str(exc.value)
    assert f"α = {res.rate_per_lambda:.4g}/λ" in msg and "below rate_min = 50/λ" in msg and "hint:" in msg


def test_converges_names_a_late_settling_and_an_infeasible_problem():
    with pytest.raises(AssertionError, match=r"settled in 2\.\d+e-05 s = 2\d\.\d+ λ .* later than within = 1e-06 s"):
        assert_converges(SMALL, within=1e-6)
    bad = QP([[1.0]], [0.0], E=[[1.0], [-1.0]], b=[-1.0, -1.0])
    with pytest.raises(AssertionError, match="the QP is infeasible, so there is nothing to converge to"):
        assert_converges(bad)


def test_converges_names_a_board_that_does_not_settle():
    with pytest.raises(AssertionError) as exc:
        assert_converges(SMALL, t_max=3e-6)
    msg = str(exc.value)
    assert "did not settle (not_settled) on circuit 'ideal', λ = 1e-06 s" in msg and "hint:" in msg, msg


def test_converges_says_when_the_boards_poles_make_it_unstable(monkeypatch):
    """The hint of a board whose equilibrium its poles destabilise (solve's pole_stability)."""
    import pdnn_circuit.circuit.solve as solve_module

    real = solve_module.solve

    def unstable(qp, **kw):
        sol = real(qp, **dict(kw, t_max=2e-6))  # stops early, not_settled
        sol.extra["pole_stability"] = {"max_real_part_per_lambda": 0.02, "frequency_Hz": 2.5e6, "stable": False}
        return sol

    monkeypatch.setattr(solve_module, "solve", unstable)
    with pytest.raises(AssertionError) as exc:
        assert_converges(SMALL, circuit="ideal")
    msg = str(exc.value)
    assert "unstable with its poles (a mode grows at 0.02/λ, 2.5 MHz): choose a larger λ" in msg, msg


def test_converges_takes_an_mpc_problem_and_a_scenario():
    from pdnn_circuit.loop.examples import mpc_example
    from pdnn_circuit.loop.scenario import default_scenario_path, load_scenario

    assert assert_converges(mpc_example("paper-circle")).solution.success
    sc = load_scenario(default_scenario_path("paper_circle"))
    res = assert_converges(sc)
    assert res.circuit == "ideal" and res.solution.u.shape == (first_problem(sc).qp.n,)
    with pytest.raises(TypeError, match="problem: expected a QP"):
        assert_converges([[1.0]])


def test_realtime_passes_with_margin_and_names_the_slowest_and_unsettled_samples():
    assert assert_realtime(_loop([1e-5, 2e-5]), margin=100) == pytest.approx(0.1 / 2e-5)
    with pytest.raises(AssertionError) as exc:
        assert_realtime(_loop([1e-5, 2e-3, np.nan, 1e-5], status=["solved", "solved", "not_settled", "solved"]),
                        margin=100)
    msg = str(exc.value)
    assert "2 of 4 samples miss τ/margin = 0.1 s/100 = 0.001 s" in msg
    assert "sample 2 at t = 0.2 s, status not_settled" in msg and "slowest: sample 1 at t = 0.1 s" in msg
    with pytest.raises(AssertionError, match="digital"):
        assert_realtime(_loop([np.nan, np.nan], solver="osqp"))
    sol = solve(SMALL)
    assert assert_realtime([sol, sol], tau=1e-3) == pytest.approx(1e-3 / sol.settle_time)
    with pytest.raises(ValueError, match="tau"):
        assert_realtime(sol)


def test_tracks_names_the_worst_sample():
    ok = _loop([1e-5] * 3, err=[0.1, 0.05, 0.01])
    assert assert_tracks(ok, rms_max=0.1, final_max=0.02)["final_position_error_m"] == pytest.approx(0.01)
    with pytest.raises(AssertionError) as exc:
        assert_tracks(ok, final_max=0.001, max_max=0.08)
    msg = str(exc.value)
    assert "final position error 0.01 m (t = 0.2 s) exceeds final_max = 0.001 m" in msg
    assert "position error 0.1 m at sample 0 exceeds max_max = 0.08 m" in msg and "hint:" in msg
    failed = _loop([1e-5, np.nan], status=["solved", "saturated"])
    with pytest.raises(AssertionError, match="1 samples' QPs failed .* sample 1 at t = 0.1 s, status saturated"):
        assert_tracks(failed)


def test_agrees_within_a_tube_and_names_the_worst_point():
    t = np.linspace(0, 1, 101)
    ref = np.column_stack([np.sin(t), (t > 0.5).astype(float)])  # a switching at t = 0.5
    late = np.column_stack([np.sin(t) + 1e-4, (t > 0.52).astype(float)])
    assert assert_agrees((t, late), (t, ref), tube=1e-3, time_tol=0.03) == 101
    with pytest.raises(AssertionError) as exc:
        assert_agrees((t, late), (t, ref), tube=1e-3)
    msg = str(exc.value)
    assert "2 of 101 samples of result_a leave the tube" in msg and "worst: y[2] = 0 at t = 0.51 s" in msg
    a, b = solve(SMALL, record=True), solve(SMALL, record=True, tol=1e-9)
    assert assert_agrees(a, b, tube=1e-5) == a.t.size
    with pytest.raises(ValueError, match="result_a: no recorded transient"):
        assert_agrees(solve(SMALL), b, tube=1.0)

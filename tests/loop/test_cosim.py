"""Closed loop (Stage 4 core): the ideal circuit in the loop equals the exact digital MPC."""

import math

import numpy as np
import pytest

from pdnn_circuit.loop.cosim import run_closed_loop
from pdnn_circuit.loop.plant import Unicycle
from pdnn_circuit.loop.trajectory import Circle
from pdnn_circuit.testing import assert_agrees, assert_realtime, assert_tracks

POSE0 = (2.3, -0.2, 1.5)


@pytest.fixture(scope="module")
def loops():
    kw = dict(duration=8.0, pose0=POSE0, tol=1e-10)
    return {s: run_closed_loop(Circle(), solver=s, **kw) for s in ("emulator", "osqp")}


def test_ideal_circuit_loop_equals_exact_mpc(loops):
    # Each QP is settled to quiescence 1e-10 (error ~1e-9 in Δu) and solved by OSQP at
    # eps 1e-10 with polishing; over 80 samples the poses (x, y, θ) then agree to ~1e-8 m.
    assert assert_agrees(loops["emulator"], loops["osqp"], tube=1e-6) == 80


def test_loop_summary_contract(loops):
    s = loops["emulator"].summary()
    for key in ("steps", "rms_position_error_m", "max_position_error_m", "final_position_error_m",
                "max_abs_heading_error_rad", "max_constraint_violation", "infeasible_steps",
                "max_settle_time_s", "sample_time_s", "realtime_margin",
                "min_convergence_rate_per_s", "wall_time_s", "wall_per_step_s"):
        assert key in s
    assert s["steps"] == 80
    # λ = 1 µs settles in tens of µs against τ = 0.1 s
    assert assert_realtime(loops["emulator"], margin=100) == pytest.approx(s["realtime_margin"])
    assert s["min_convergence_rate_per_s"] > 0
    assert s["max_constraint_violation"] < 1e-6


def test_tracking_error_decreases_from_offset_start(loops):
    pe = loops["osqp"].position_error()
    assert pe[-1] < 0.7 * pe[0]
    assert_tracks(loops["emulator"], final_max=0.7 * pe[0])


def test_infeasible_start_is_softened_and_counted():
    r = run_closed_loop(Circle(), duration=1.0, pose0=(0.0, 0.0, 0.0), solver="osqp")
    assert r.infeasible_steps > 0
    assert r.failed_steps == 0


def test_unicycle_exact_step_matches_scipy():
    from scipy.integrate import solve_ivp

    pose, v, w, dt = np.array([0.3, -0.1, 0.7]), 0.6, -0.4, 0.1
    sol = solve_ivp(lambda t, q: Unicycle.derivative(q, v, w), (0, dt), pose, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(Unicycle.step(pose, v, w, dt), sol.y[:, -1], atol=1e-11)
    np.testing.assert_allclose(Unicycle.step(pose, v, 0.0, dt),
                               pose + dt * np.array([v * math.cos(0.7), v * math.sin(0.7), 0]), atol=1e-15)

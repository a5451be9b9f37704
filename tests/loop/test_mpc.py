"""The paper's MPC: condensed prediction (20), the QP (26)-(28), its configuration, and
the reference trajectories / tracking error it is fed with (SPEC §2-§3)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pdnn_circuit import MPCConfig, build_qp
from pdnn_circuit.loop.mpc import error_model, prediction
from pdnn_circuit.loop.plant import tracking_error, wrap_angle
from pdnn_circuit.loop.trajectory import Circle, FigureEight, LaneChange

HORIZONS = [(1, 1), (3, 1), (3, 2), (3, 3), (5, 3), (6, 6), (10, 4), (12, 1)]


def simulate(A, B, x_e, u_prev, du, N, Nu):
    """Step-by-step ``x(k+1) = A x + B u`` with ``u(k+j) = u_prev + Σ_{i≤min(j,Nu−1)} Δu_i``."""
    nu = B.shape[1]
    du = np.asarray(du, dtype=float).reshape(Nu, nu)
    x = np.asarray(x_e, dtype=float)
    X, U = [], []
    for j in range(N):
        u = u_prev + du[: min(j, Nu - 1) + 1].sum(axis=0)
        x = A @ x + B @ u
        X.append(x)
        U.append(u)
    return np.concatenate(X), np.array(U)


def random_model(rng, kind):
    if kind == "error_model":
        return error_model(rng.uniform(0.2, 1.0), rng.uniform(-0.5, 0.5), 0.1)
    # a generic (3 states, 2 inputs) model, spectral radius about 1
    A = np.eye(3) + 0.3 * rng.standard_normal((3, 3))
    A /= max(1.0, float(np.max(np.abs(np.linalg.eigvals(A)))))
    return A, rng.standard_normal((3, 2))


# ------------------------------------------------------------------ prediction (20)
@pytest.mark.parametrize("kind", ["error_model", "generic"])
@pytest.mark.parametrize("N,Nu", HORIZONS)
@pytest.mark.parametrize("seed", range(3))
def test_prediction_equals_step_by_step_simulation(N, Nu, kind, seed):
    rng = np.random.default_rng([N, Nu, seed, kind == "generic"])
    A, B = random_model(rng, kind)
    x_e = rng.uniform(-0.5, 0.5, 3)
    u_prev = rng.uniform(-1.0, 1.0, 2)
    du = rng.uniform(-0.3, 0.3, 2 * Nu)
    X_ref, _ = simulate(A, B, x_e, u_prev, du, N, Nu)
    pred = prediction(A, B, x_e, u_prev, N, Nu)
    assert pred.G.shape == (3 * N, 2 * Nu)
    X = pred.predict(du)
    # Both sides are the same linear recursion summed in a different order: agreement to
    # rounding (a few ulps of the largest value, with N ≤ 12 terms).
    np.testing.assert_allclose(X, X_ref, rtol=0, atol=1e-12 * max(1.0, np.max(np.abs(X_ref))))


@pytest.mark.parametrize("N,Nu", [(3, 2), (5, 3), (4, 1)])
def test_prediction_parts_free_response_and_held_input(N, Nu):
    """``f`` is the free response (zero input), ``g̃`` the effect of holding ``u_prev``."""
    rng = np.random.default_rng([7, N, Nu])
    A, B = random_model(rng, "error_model")
    x_e, u_prev = rng.uniform(-0.5, 0.5, 3), rng.uniform(-1, 1, 2)
    pred = prediction(A, B, x_e, u_prev, N, Nu)
    free, _ = simulate(A, B, x_e, np.zeros(2), np.zeros(2 * Nu), N, Nu)
    held, _ = simulate(A, B, np.zeros(3), u_prev, np.zeros(2 * Nu), N, Nu)
    np.testing.assert_allclose(pred.f, free, rtol=0, atol=1e-13)  # rounding only
    np.testing.assert_allclose(pred.g, held, rtol=0, atol=1e-13)


def test_error_model_is_the_paper_discretisation():
    A, B = error_model(0.5, 0.25, 0.1)
    np.testing.assert_array_equal(A, [[1.0, 0.025, 0.0], [-0.025, 1.0, 0.05], [0.0, 0.0, 1.0]])
    np.testing.assert_array_equal(B, [[0.1, 0.0], [0.0, 0.0], [0.0, 0.1]])


# ---------------------------------------------------------------------- the QP (26)-(28)
def random_state(rng):
    return dict(x_e=rng.uniform(-0.5, 0.5, 3), u_prev=rng.uniform(-0.9, 0.9, 2),
                v_r=rng.uniform(0.2, 1.0), omega_r=rng.uniform(-0.5, 0.5))


@pytest.mark.parametrize("N,Nu", HORIZONS)
def test_qp_structure(N, Nu):
    rng = np.random.default_rng([11, N, Nu])
    st = random_state(rng)
    cfg = MPCConfig(N=N, Nu=Nu, q=2.0, r=0.3)
    prob = build_qp(config=cfg, **st)
    qp = prob.qp
    W = qp.W
    np.testing.assert_array_equal(W, W.T)
    assert np.linalg.eigvalsh(W)[0] >= 2 * 0.3 * (1 - 1e-12)  # W ⪰ 2R = 0.6 I (rounding)
    assert qp.E.shape == (4 * Nu + 6 * N, 2 * Nu)
    assert qp.to_lvi().k == 6 * Nu + 6 * N == cfg.k
    np.testing.assert_array_equal(qp.lb, np.full(2 * Nu, -0.1))
    np.testing.assert_array_equal(qp.ub, np.full(2 * Nu, 0.1))
    G, fg = prob.prediction.G, prob.prediction.f + prob.prediction.g
    # eq. (26), rounding-level agreement
    np.testing.assert_allclose(W, 2 * (2.0 * G.T @ G + 0.3 * np.eye(2 * Nu)), rtol=1e-13, atol=1e-14)
    np.testing.assert_allclose(qp.c, 2 * 2.0 * G.T @ fg, rtol=1e-13, atol=1e-14)


@pytest.mark.parametrize("N,Nu", HORIZONS)
def test_qp_objective_is_the_mpc_cost(N, Nu):
    """½ΔuᵀWΔu + cᵀΔu = ‖X‖²_Q + ‖Δu‖²_R − ‖f + g̃‖²_Q for every Δu (cost (12))."""
    rng = np.random.default_rng([12, N, Nu])
    st = random_state(rng)
    cfg = MPCConfig(N=N, Nu=Nu, q=1.5, r=0.2)
    prob = build_qp(config=cfg, **st)
    A, B = error_model(st["v_r"], st["omega_r"], cfg.tau)
    X0, _ = simulate(A, B, st["x_e"], st["u_prev"], np.zeros(2 * Nu), N, Nu)
    for du in rng.uniform(-0.5, 0.5, (5, 2 * Nu)):
        X, _ = simulate(A, B, st["x_e"], st["u_prev"], du, N, Nu)
        J = 1.5 * X @ X + 0.2 * du @ du
        # rounding of O(10) terms of size O(1)
        assert prob.qp.objective(du) == pytest.approx(J - 1.5 * X0 @ X0, abs=1e-11)


@pytest.mark.parametrize("N,Nu", HORIZONS)
def test_qp_constraints_equal_the_stated_ones(N, Nu):
    """E Δu ≤ b  ⟺  u_min ≤ u(k+j) ≤ u_max and x_min ≤ X ≤ x_max (14)-(16)."""
    rng = np.random.default_rng([13, N, Nu])
    st = random_state(rng)
    cfg = MPCConfig(N=N, Nu=Nu, u_min=(-1.0, -0.8), u_max=(0.9, 1.0),
                    x_min=(-0.6, -0.5, -0.7), x_max=(0.7, 0.6, 0.5))
    prob = build_qp(config=cfg, **st)
    qp = prob.qp
    A, B = error_model(st["v_r"], st["omega_r"], cfg.tau)
    outcomes = []
    # increments large enough that about half of the samples violate something
    for du in rng.uniform(-0.6, 0.6, (300, 2 * Nu)) / np.sqrt(Nu):
        X, U = simulate(A, B, st["x_e"], st["u_prev"], du, N, Nu)
        Xs = X.reshape(N, 3)
        stated = (np.all(U >= cfg.u_min) and np.all(U <= cfg.u_max)
                  and np.all(Xs >= cfg.x_min) and np.all(Xs <= cfg.x_max))
        np.testing.assert_allclose(prob.u_sequence(du), U[:Nu], rtol=0, atol=1e-14)
        assert bool(np.all(qp.E @ du <= qp.b)) == bool(stated)
        outcomes.append(bool(stated))
    # the check is only meaningful if both outcomes occurred
    assert 0 < sum(outcomes) < len(outcomes), f"{sum(outcomes)} of {len(outcomes)} feasible"


def test_infinite_state_bounds_drop_rows():
    N, Nu = 4, 2
    cfg = MPCConfig(N=N, Nu=Nu, x_min=(-1.0, -np.inf, -1.0), x_max=(1.0, 1.0, np.inf))
    prob = build_qp([0.1, 0.0, 0.05], [0.0, 0.0], 0.5, 0.25, cfg)
    assert prob.qp.m == 4 * Nu + 6 * N - 2 * N
    assert prob.state_rows.sum() == 6 * N - 2 * N
    assert np.all(np.isfinite(prob.qp.b))


def test_soften_state_drops_every_state_row():
    prob = build_qp([0.1, 0.0, 0.05], [0.0, 0.0], 0.5, 0.25, MPCConfig(N=3, Nu=2), soften_state=True)
    assert prob.qp.m == 4 * 2
    assert not prob.state_rows.any()


# ----------------------------------------------------------------- MPCConfig validation
@pytest.mark.parametrize("kwargs,field", [
    (dict(N=2, Nu=3), "Nu"),
    (dict(N=0, Nu=1), "N"),
    (dict(N=-1), "N"),
    (dict(N=2.5), "N"),
    (dict(N=True), "N"),
    (dict(Nu=0), "Nu"),
    (dict(q=0.0), "q"),
    (dict(q=-1.0), "q"),
    (dict(q=np.nan), "q"),
    (dict(r=0.0), "r"),
    (dict(tau=-0.1), "tau"),
    (dict(u_min=(0.5, 0.0), u_max=(0.4, 1.0)), "u_min"),
    (dict(du_min=(-0.1, -0.1, -0.1)), "du_min"),
    (dict(x_max=np.nan), "x_max"),
    (dict(x_min=np.inf), "x_min"),
])
def test_mpc_config_validation_names_the_field(kwargs, field):
    with pytest.raises(ValueError) as exc:
        MPCConfig(**kwargs)
    assert str(exc.value).startswith(f"{field}:"), str(exc.value)


def test_mpc_config_defaults_are_the_paper_circle():
    cfg = MPCConfig()
    assert (cfg.N, cfg.Nu, cfg.q, cfg.r, cfg.tau) == (3, 2, 1.0, 0.1, 0.1)
    assert cfg.k == 30 and cfg.n == 4


# ------------------------------------------------------------------------ trajectories
def angle_diff(a, b):
    return abs(math.remainder(a - b, 2 * math.pi))


@pytest.mark.parametrize("radius,rate", [(2.0, 0.25), (1.0, 0.5), (3.5, 0.1)])
@pytest.mark.parametrize("t", [0.0, 1.3, 6.0, 12.56, 20.0, 100.0, 1234.5])
def test_circle_flat_outputs(radius, rate, t):
    ref = Circle(radius=radius, rate=rate).reference(t)
    assert ref.v == pytest.approx(radius * rate, rel=1e-14)  # rounding only
    assert ref.omega == pytest.approx(rate, rel=1e-12)       # rounding in the quotient
    assert -math.pi < ref.theta <= math.pi
    # the heading is tangent to the circle: w t + π/2 (mod 2π); atan2 of O(1) values,
    # rounding grows with the argument w t
    assert angle_diff(ref.theta, wrap_angle(rate * t + math.pi / 2)) < 1e-12 * max(1.0, rate * t)
    assert ref.x == pytest.approx(radius * math.cos(rate * t), abs=1e-14 * radius)
    assert ref.y == pytest.approx(radius * math.sin(rate * t), abs=1e-14 * radius)


@pytest.mark.parametrize("traj", [LaneChange(), LaneChange(speed=1.0, steepness=3.0, center=1.0),
                                  Circle(), FigureEight()], ids=["lane", "lane2", "circle", "eight"])
@pytest.mark.parametrize("t", [0.0, 2.0, 3.7, 4.0, 5.1, 8.0, 15.0])
def test_derivatives_match_finite_differences(traj, t):
    h = 1e-4
    p = lambda s: np.array(traj.derivatives(s), dtype=float)  # noqa: E731
    d0, dp, dm = p(t), p(t + h), p(t - h)
    # central differences: truncation h²/6·|x'''| ≲ 1e-8 for these smooth references
    # (|x'''| ≲ 50), rounding ε/h ≈ 1e-12
    np.testing.assert_allclose((dp[:2] - dm[:2]) / (2 * h), d0[2:4], rtol=0, atol=1e-7)
    np.testing.assert_allclose((dp[2:4] - dm[2:4]) / (2 * h), d0[4:6], rtol=0, atol=1e-7)


@pytest.mark.parametrize("t", [0.0, 2.0, 4.0, 6.0])
def test_lane_change_flat_outputs(t):
    traj = LaneChange()
    x, y, dx, dy, ddx, ddy = traj.derivatives(t)
    ref = traj.reference(t)
    assert x == pytest.approx(0.5 * t, abs=1e-15)
    assert y == pytest.approx(2.0 / (1.0 + math.exp(-2.0 * (0.5 * t - 2.0))), rel=1e-14)
    assert ref.v == pytest.approx(math.hypot(dx, dy), rel=1e-15)
    assert ref.theta == pytest.approx(math.atan2(dy, dx), abs=1e-15)
    assert ref.omega == pytest.approx((dx * ddy - dy * ddx) / (dx * dx + dy * dy), rel=1e-13)


# ---------------------------------------------------------------------- tracking error
@pytest.mark.parametrize("angle,expected", [
    (0.0, 0.0), (math.pi, math.pi), (-math.pi, math.pi), (3 * math.pi, math.pi),
    (-3 * math.pi, math.pi), (2 * math.pi, 0.0), (7.0, 7.0 - 2 * math.pi), (-4.0, 2 * math.pi - 4.0),
    (1e3, 1e3 - 159 * 2 * math.pi),
])
def test_wrap_angle_to_half_open_interval(angle, expected):
    w = wrap_angle(angle)
    assert -math.pi < w <= math.pi
    assert w == pytest.approx(expected, abs=1e-12)  # rounding of the 2π multiples


@pytest.mark.parametrize("seed", range(5))
def test_tracking_error_zero_at_the_reference_pose(seed):
    rng = np.random.default_rng([21, seed])
    pose = np.array([rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-math.pi, math.pi)])
    np.testing.assert_array_equal(tracking_error(pose, pose), np.zeros(3))
    # the same pose with the heading off by a full turn is still no error
    np.testing.assert_allclose(tracking_error(pose, pose + [0, 0, 2 * math.pi]), 0.0, atol=1e-15)


@pytest.mark.parametrize("seed", range(8))
def test_tracking_error_is_invariant_under_rigid_motions(seed):
    """Eq. (3) is the error in the robot frame: rotating/translating both poses leaves it."""
    rng = np.random.default_rng([22, seed])
    pose = np.array([rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-3, 3)])
    ref = pose + np.array([rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)])
    phi, shift = rng.uniform(-math.pi, math.pi), rng.uniform(-2, 2, 2)
    R = np.array([[math.cos(phi), -math.sin(phi)], [math.sin(phi), math.cos(phi)]])

    def move(q):
        return np.concatenate([R @ q[:2] + shift, [q[2] + phi]])

    e1, e2 = tracking_error(pose, ref), tracking_error(move(pose), move(ref))
    np.testing.assert_allclose(e2[:2], e1[:2], rtol=0, atol=1e-13)  # rounding of O(5) values
    assert angle_diff(e2[2], e1[2]) < 1e-13


@pytest.mark.parametrize("theta,expected", [
    (0.0, (1.0, 2.0)), (math.pi / 2, (2.0, -1.0)), (math.pi, (-1.0, -2.0)), (-math.pi / 2, (-2.0, 1.0)),
])
def test_tracking_error_worked_examples(theta, expected):
    # robot at the origin, reference 1 m ahead in x and 2 m in y of the world frame
    e = tracking_error((0.0, 0.0, theta), (1.0, 2.0, theta + 0.3))
    np.testing.assert_allclose(e[:2], expected, rtol=0, atol=1e-15)
    assert e[2] == pytest.approx(0.3, abs=1e-15)

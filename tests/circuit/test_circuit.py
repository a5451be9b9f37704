"""The emulated netlist against eq. (32), closed-form component responses, and the
perturbed projection equation read off the components (Stage 2 physics)."""

import math

import numpy as np
import pytest

from pdnn_circuit import solve
from pdnn_circuit.circuit.effective import effective_lvi, solve_projection
from pdnn_circuit.circuit.emulator import prepare, program, run_model
from pdnn_circuit.loop.examples import example_problem, mpc_example
from pdnn_circuit.core.lvi import LVI
from pdnn_circuit.loop.mpc import MPCConfig
from pdnn_circuit.circuit.netlist import build_netlist
from pdnn_circuit.core.ode import integrate
from pdnn_circuit.core.ideal import pdnn_rhs
from pdnn_circuit.circuit.realization import realize
from pdnn_circuit.circuit.spec import PRESETS, CircuitSpec, get_spec
from helpers import require_tool

IDEAL = CircuitSpec(name="ideal-netlist")
INF = math.inf


@pytest.fixture(scope="module")
def paper_qp():
    return example_problem("paper-circle")


@pytest.fixture(scope="module")
def paper_ref(paper_qp):
    return solve(paper_qp, tol=1e-11)


def _model(lvi, spec, seed=0, sparse=False, kappa=1.0):
    net = build_netlist(lvi, sparse=sparse)
    return program(realize(net, spec, seed=seed), lvi, kappa)


# ------------------------------------------------------------ ideal == eq. (32)
@pytest.mark.parametrize("sparse", [False, True], ids=["dense", "sparse"])
@pytest.mark.parametrize("example", ["paper-circle", "paper-lane-change"])
def test_ideal_netlist_rhs_is_eq32(example, sparse):
    lvi = example_problem(example).to_lvi()
    model = _model(lvi, IDEAL, sparse=sparse)
    D = np.random.default_rng(1).normal(scale=0.5, size=(20, lvi.k))
    # same arithmetic up to summation order: a few ulps of the largest term
    np.testing.assert_allclose(model.rhs(D), pdnn_rhs(lvi)(D), rtol=0, atol=1e-13)


def _rk4(f, y, h, steps):
    out = [y]
    for _ in range(steps):
        k1 = f(y)
        k2 = f(y + 0.5 * h * k1)
        k3 = f(y + 0.5 * h * k2)
        k4 = f(y + h * k3)
        y = y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        out.append(y)
    return np.asarray(out)[:, 0]


@pytest.mark.parametrize("sparse", [False, True], ids=["dense", "sparse"])
def test_ideal_netlist_trajectory_is_eq32(paper_qp, sparse):
    lvi = paper_qp.to_lvi()
    model = _model(lvi, IDEAL, sparse=sparse)
    # A fixed step, so that both systems are sampled at the same instants: an adaptive
    # method would let rounding differences pick different steps at limiter kinks.
    # h = 0.05 λ is well inside RK4's stability region for the fastest mode (|μ| ≈ 6/λ).
    ya = _rk4(model.rhs, np.zeros((1, lvi.k)), 0.05, 800)
    yb = _rk4(pdnn_rhs(lvi), np.zeros((1, lvi.k)), 0.05, 800)
    scale = np.max(np.abs(yb))
    assert np.max(np.abs(ya - yb)) <= 1e-9 * scale  # "same trajectory to 1e-9 relative"
    assert np.max(np.abs(yb[-1] - solve(paper_qp, tol=1e-10).d)) < 1e-6  # and it is the PDNN's


def test_sparse_netlist_is_smaller_and_same_solution(paper_qp, paper_ref):
    dense = build_netlist(paper_qp.to_lvi())
    sparse = build_netlist(paper_qp.to_lvi(), sparse=True)
    assert sparse.counts()["multipliers"] < dense.counts()["multipliers"]
    sol = solve(paper_qp, circuit=IDEAL, sparse=True, tol=1e-10)
    assert sol.status == "solved"
    # tol 1e-10 on quiescence -> error ~1e-9 (rho of Theorem 1 is ~0.2 here)
    np.testing.assert_allclose(sol.u, paper_ref.u, atol=1e-8)


def test_paper_counts():
    net = build_netlist(example_problem("paper-circle").to_lvi())
    assert net.counts() == {"integrators": 30, "limiters": 30, "multipliers": 1800, "summers": 150}
    assert net.summers_by_role() == {"Md": 30, "s": 30, "e": 30, "MTe": 30, "r": 30}


# -------------------------------------------------------- closed-form responses
def _scalar_lvi(c):
    """k = 1, M = 0: every summer passes a constant, r = −c drives the integrator."""
    return LVI(M=np.zeros((1, 1)), p=np.array([c]), lo=np.array([-INF]), hi=np.array([INF]), n=1)


def test_leaky_integrator_step_response():
    A0, c = 50.0, 0.2
    model = _model(_scalar_lvi(c), IDEAL.with_(int_dc_gain=A0))
    run = integrate(model.rhs, model.initial_state(), t_end=300.0, settle_tol=0, rtol=1e-10,
                    atol=1e-12, record=True, stop_on_settle=False)
    t = np.asarray(run.ts)
    d = np.asarray(run.ys)[:, 0, 0]
    # λ ḋ = −c − d/A0  ->  d = −c A0 (1 − exp(−t/A0)), t in units of λ
    np.testing.assert_allclose(d, -c * A0 * (1 - np.exp(-t / A0)), atol=1e-9)


def test_summer_bandwidth_first_order_step():
    gbw = 2e6  # Σ1 of a k = 1 neuron has one input: τ = 2/(2π GBW) = 0.159 µs = 0.159 λ
    lvi = LVI(M=np.array([[0.5]]), p=np.array([0.0]), lo=np.array([-INF]), hi=np.array([INF]), n=1)
    # integrators frozen by a negligible slew rate, so Σ1's input d is constant
    model = _model(lvi, IDEAL.with_(gbw=gbw, slew_rate=1e-20))
    d0 = 1.0
    y0 = np.zeros((1, model.n_states))
    y0[0, 0] = d0  # power-on: summers discharged, integrator at d0
    tau = model.real.tau[0, 0, 0]
    assert tau == pytest.approx(2 / (2 * np.pi * gbw) / 1e-6)
    run = integrate(model.rhs, y0, t_end=5 * tau, settle_tol=0, rtol=1e-10, atol=1e-12,
                    record=True, stop_on_settle=False)
    t = np.asarray(run.ts)
    Md = np.asarray(run.ys)[:, 0, 1]
    np.testing.assert_allclose(Md, 0.5 * d0 * (1 - np.exp(-t / tau)), atol=1e-9)


def test_slew_rate_limited_ramp():
    sr = 2e5  # V/s; the unlimited rate would be c/λ = 1e6 V/s
    model = _model(_scalar_lvi(1.0), IDEAL.with_(slew_rate=sr))
    run = integrate(model.rhs, model.initial_state(), t_end=10.0, settle_tol=0, rtol=1e-10,
                    atol=1e-12, record=True, stop_on_settle=False)
    t = np.asarray(run.ts) * 1e-6
    d = np.asarray(run.ys)[:, 0, 0]
    np.testing.assert_allclose(d, -sr * t, atol=1e-9)


def test_saturating_integrator_holds_at_rail():
    # p = 0, M = 0: every summer output is 0 and only the integrator's input offset
    # drives it, so it ramps at V_os per λ and must then hold at the rail.
    rail = 2e-3
    model = _model(_scalar_lvi(0.0), IDEAL.with_(rail=rail, scale=1.0, int_offset=1e-4), seed=3)
    vos = model.real.oI[0, 0]
    assert abs(vos) > 1e-5
    run = integrate(model.rhs, model.initial_state(), t_end=3 * rail / abs(vos), settle_tol=0,
                    rtol=1e-10, atol=1e-12, record=True, stop_on_settle=False, post_step=model.clamp)
    t = np.asarray(run.ts)
    d = np.asarray(run.ys)[:, 0, 0]
    np.testing.assert_allclose(d, np.clip(vos * t, -rail, rail), atol=1e-12)
    assert abs(d[-1]) == rail
    assert np.all(model.rhs(run.y) == 0.0)  # held: no drift beyond the rail


# ---------------------------------------- gain errors are physics, not noise
PERTURBED = [
    CircuitSpec(name="gains", sum_gain_tol=1e-3, mul_gain_tol=1e-3),
    CircuitSpec(name="gains+offsets", sum_gain_tol=1e-3, mul_gain_tol=1e-3, sum_offset=1e-4,
                mul_offset=1e-4, int_offset=1e-4, lim_threshold_tol=1e-3, scale=3.0),
    CircuitSpec(name="all-affine", sum_gain_tol=2e-3, mul_gain_tol=1e-3, sum_offset=1e-4,
                mul_offset=1e-4, int_offset=1e-4, lim_threshold_tol=1e-3, int_dc_gain=1e4,
                lam_tol=0.05, scale=3.0),
]


@pytest.mark.parametrize("spec", PERTURBED, ids=lambda s: s.name)
@pytest.mark.parametrize("seed", [1, 2])
@pytest.mark.parametrize("example", ["paper-circle", "paper-lane-change"])
def test_perturbed_circuit_solves_perturbed_projection_equation(example, spec, seed):
    qp = example_problem(example)
    ideal = solve(qp, tol=1e-11)
    board = prepare(qp, spec, seed=seed)
    net, real, kappa = board.netlist, board.real, board.kappa
    model = program(real, net.lvi, kappa)
    run = run_model(model, tol=1e-11, t_max=1e-3)
    assert run.status == "settled"
    eff = effective_lvi(model)
    z = solve_projection(eff.M, eff.p, eff.lo, eff.hi, eff.D @ (kappa * ideal.d) + eff.delta)
    d_eff = eff.to_d(z)
    # the emulator lands on the perturbed equilibrium (quiescence 1e-11 -> ~1e-10 error) ...
    assert np.max(np.abs(run.d[0] - d_eff)) <= 1e-6
    # ... which is measurably not the ideal one: the errors are physics, not noise
    assert np.max(np.abs(d_eff[:qp.n] - ideal.u)) > 1e-5


# ---------------------------------------------------- settling time vs λ
@pytest.mark.parametrize("circuit", [IDEAL, PRESETS["typical"].with_(gbw=INF)], ids=["ideal", "typical-no-gbw"])
def test_settle_time_linear_in_lambda(paper_qp, circuit):
    times = [solve(paper_qp, circuit=circuit, lam=lam, seed=4).settle_time for lam in (1e-6, 1e-5)]
    assert times[1] / times[0] == pytest.approx(10.0, rel=0.05)


def test_typical_circuit_solves_paper_qp_near_optimum(paper_qp, paper_ref):
    sol = solve(paper_qp, circuit="typical", seed=0)
    assert sol.status == "solved"
    # the typical preset's offsets (0.1-0.5 mV against signals of ~0.4 V) move the
    # optimum by ~1e-3 in Δu units (|Δu| ≤ 0.1): see docs/circuit-tools.md (Monte Carlo: the error budget)
    assert np.max(np.abs(sol.u - paper_ref.u)) < 2e-2
    assert sol.extra["headroom"]["saturated_nets"] == []
    assert 0 < sol.extra["kappa_V_per_unit"] < INF


def test_batch_instances_match_single_instances(paper_qp):
    spec = PRESETS["typical"].with_(gbw=INF)
    board = prepare(paper_qp, spec, seed=7, batch=3)
    net, real, kappa = board.netlist, board.real, board.kappa
    # circuit time and steps bound the runs, not the wall clock (a loaded machine must not change the test)
    run = run_model(program(real, net.lvi, kappa), tol=1e-9, t_max=1e-3, max_wall=np.inf)
    assert run.status == "settled"
    for b in range(3):
        single = run_model(program(real.instance(b), net.lvi, kappa), tol=1e-9, t_max=1e-3, max_wall=np.inf)
        assert single.status == "settled"
        # both settled to quiescence 1e-9: equal to ~1e-8
        np.testing.assert_allclose(run.d[b], single.d[0], atol=1e-7)


# ------------------------------------------------------------- specifications
@pytest.mark.parametrize("field,value,key", [
    ("lam", -1e-6, "integrator.lam"),
    ("rail", -5.0, "signals.rail"),
    ("sum_gain_tol", 1.0, "summer.gain_tol"),
    ("mul_gain_tol", 1.5, "multiplier.gain_tol"),
    ("lam_tol", -0.1, "integrator.lam_tol"),
    ("headroom", 0.0, "signals.headroom"),
    ("scale", "big", "signals.scale"),
])
def test_bad_spec_names_key(field, value, key):
    with pytest.raises(ValueError, match=key.replace(".", r"\.")):
        CircuitSpec(**{field: value})


def test_toml_round_trip_and_unknown_key(tmp_path):
    path = tmp_path / "board.toml"
    path.write_text(PRESETS["typical"].to_toml())
    spec = get_spec(str(path))
    assert spec.with_(name="typical") == PRESETS["typical"]
    bad = tmp_path / "bad.toml"
    bad.write_text('preset = "typical"\n[summer]\ngainn = 0.1\n')
    with pytest.raises(ValueError, match=r"summer\.gainn"):
        get_spec(str(bad))


def test_same_seed_same_board_whatever_tolerances():
    lvi = mpc_example("paper-circle", MPCConfig(N=3, Nu=1)).qp.to_lvi()
    net = build_netlist(lvi)
    a = realize(net, CircuitSpec(sum_gain_tol=1e-3), seed=5)
    b = realize(net, CircuitSpec(sum_gain_tol=1e-3, mul_offset=1e-3), seed=5)
    np.testing.assert_array_equal(a.gsA, b.gsA)
    assert not np.array_equal(a.gsA, realize(net, CircuitSpec(sum_gain_tol=1e-3), seed=6).gsA)


def _raw_typical(**changes):
    """The typical board with multipliers of unbounded range, so that the lane-change QP
    (|M_ij| up to 3.4) can be programmed raw."""
    return get_spec("typical").with_(mul_range=math.inf, mul_bits=math.inf, **changes)


def test_finite_gbw_oscillation_on_the_lane_change_qp():
    """docs/circuit-model.md, 'Finite bandwidth can make the circuit oscillate': the dense typical board
    programmed raw does not settle on the lane-change QP (its Σ1/Σ4 poles, noise gain 31, are
    too slow for this loop gain), while the sparse board and the dense one at 200 MHz GBW do;
    and the emulator says where to look. Programmed scaled (weights within range 1, so a
    smaller loop gain), the dense typical board settles."""
    from pdnn_circuit.native.kernel import CircuitKernel

    require_tool("gcc")
    qp = example_problem("paper-lane-change")
    lvi = qp.to_lvi()
    # the summer poles alone: without the MDACs' 10 MHz pole and the integrators' op-amp pole
    summers_only = _raw_typical(mul_bandwidth=math.inf, int_gbw=math.inf)
    for circuit, sparse, settles in ((_raw_typical(), False, False), (summers_only, True, True),
                                     (summers_only.with_(gbw=200e6), False, True)):
        ker = CircuitKernel(qp, circuit, tol=1e-6, sparse=sparse, max_steps=1_000_000, programming="raw")
        try:
            out = ker.solve(lvi, 5e-4, cold=True)  # 500 λ; a settling board needs ~10 λ
        finally:
            ker.close()
        assert out.settled == settles, (circuit, sparse)
        if not settles:
            assert out.residual > 1e-2  # not merely slow: far from any equilibrium
    sol = solve(qp, circuit=_raw_typical(), check=False, t_max=3e-5, max_wall=600.0,
                programming="raw")  # the instability watch, not a budget, ends it
    assert sol.status == "unstable" and sol.extra["t_reached_s"] < 3e-5  # see also test_pole_stability
    assert "linearised mode grows" in sol.message and "larger λ" in sol.message
    assert solve(qp, circuit="typical", check=False).status == "solved"  # scaled (the default)


def test_pole_stability_explains_the_oscillation():
    """Linearised at its own equilibrium, the dense typical board on the lane-change QP has
    a growing complex pair (the oscillation above); on the circle QP, and sparse, all modes
    decay. The equilibrium is the pole-free board's, and the poles do not move it."""
    from pdnn_circuit.circuit.emulator import pole_stability
    from pdnn_circuit.circuit.realization import realize_like, summer_poles

    summers_only = _raw_typical(mul_bandwidth=math.inf, int_gbw=math.inf)
    for name, circuit, sparse, stable in (("paper-lane-change", _raw_typical(), False, False),
                                          ("paper-lane-change", summers_only, True, True),
                                          # the MDACs' 10 MHz pole destabilises the sparse board too
                                          ("paper-lane-change", _raw_typical(), True, False),
                                          ("paper-circle", "typical", False, True)):
        qp = example_problem(name)
        board = prepare(qp, circuit, seed=0, sparse=sparse, programming="raw")
        net, real, kappa = board.netlist, board.real, board.kappa
        model = program(real, net.lvi, kappa)
        st = pole_stability(model)
        assert st.stable == stable, (name, circuit, sparse, st)
        assert np.max(np.abs(model.rhs(model.initial_state(st.d_eq)))) < 1e-7 * kappa  # an equilibrium
        if not stable:
            assert st.rate > 0.05 and 0.1e6 < st.freq < 50e6  # an oscillation, not a drift
    np.testing.assert_array_equal(realize_like(real, gbw=real.spec.gbw).tau, real.tau)
    assert not np.any(summer_poles(real.spec.with_(gbw=math.inf), real.noise_gain, real.n_inputs, 1))
    with pytest.raises(ValueError, match="changes"):
        realize_like(real, mul_offset=0.0)
    sol = solve(example_problem("paper-lane-change"), circuit=_raw_typical(), check=False, t_max=3e-5,
                max_wall=600.0, programming="raw")
    assert sol.status == "unstable" and sol.extra["pole_stability"]["stable"] is False
    assert sol.extra["instability"]["rate_per_lambda"] == pytest.approx(
        sol.extra["pole_stability"]["max_real_part_per_lambda"])

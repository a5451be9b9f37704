"""The components as parts: quantised weights, multiplier poles, slew and input range, the
integrator op-amp's pole and limiter overdrive recovery — each against a closed form."""

import math

import numpy as np
import pytest

from pdnn_circuit.circuit.board import lower, quantise_weights, time_constant
from pdnn_circuit.circuit.emulator import CircuitModel, pole_stability, run_model
from pdnn_circuit.circuit.spec import PRESETS
from pdnn_circuit.core.lvi import LVI
from pdnn_circuit.loop.examples import example_problem

IDEAL = PRESETS["ideal"]
INF = math.inf


def one_neuron(m=0.5, p=0.2, lo=-INF, hi=INF):
    """k = 1: ``λḋ = e + MTe`` with ``e = g − d``, ``g = P(d − md − p)``."""
    return LVI(M=np.array([[m]]), p=np.array([p]), lo=np.array([lo]), hi=np.array([hi]), n=1)


def model(lvi, spec, **kw):
    return CircuitModel(lower(lvi, spec, **kw))


# ---------------------------------------------------------------- validation
@pytest.mark.parametrize("changes,key", [
    ({"mul_bits": 12}, "multiplier.bits"),                        # bits need a finite range
    ({"mul_range": 1.0, "mul_bits": 12.5}, "multiplier.bits"),
    ({"mul_range": 1.0, "mul_bits": 1}, "multiplier.bits"),
    ({"mul_kind": "opamp"}, "multiplier.kind"),
    ({"mul_kind": "analog", "mul_input_range": 10.0, "mul_range": 2.0}, "multiplier.range"),
    ({"mul_slew_rate": 1e7}, "multiplier.slew_rate"),             # slew acts on the output pole
    ({"lim_recovery": -1e-6}, "limiter.recovery"),
    ({"int_gbw": 0.0}, "integrator.gbw"),
    ({"mul_bandwidth": -1.0}, "multiplier.bandwidth"),
])
def test_part_values_are_validated_naming_the_key(changes, key):
    with pytest.raises(ValueError, match=key.replace(".", r"\.")):
        IDEAL.with_(**changes)


def test_presets_round_trip_through_toml(tmp_path):
    from pdnn_circuit.circuit.spec import load_spec

    for name, spec in PRESETS.items():
        f = tmp_path / f"{name}.toml"
        f.write_text(spec.to_toml())
        assert load_spec(f) == spec
    assert PRESETS["analog-multiplier"].mul_range <= PRESETS["analog-multiplier"].mul_input_range / 10.0
    assert IDEAL.is_ideal and not IDEAL.has_lags and IDEAL.with_(mul_kind="analog").is_ideal


# ---------------------------------------------------------------- quantisation
def test_quantised_weights_lie_on_the_code_grid():
    spec = IDEAL.with_(mul_range=1.0, mul_bits=4)  # q = 1/8
    M = np.array([[0.0625, -0.1875, 0.3], [0.99, -1.0, 0.05]])
    # rint rounds half to even: 0.0625 = 0.5 q -> 0, -0.1875 = -1.5 q -> -2 q
    np.testing.assert_array_equal(quantise_weights(M, spec), [[0.0, -0.25, 0.25], [1.0, -1.0, 0.0]])
    np.testing.assert_array_equal(quantise_weights(M, IDEAL), M)
    rng = np.random.default_rng(0)
    R = rng.uniform(-1, 1, (50, 50))
    W = quantise_weights(R, IDEAL.with_(mul_range=1.0, mul_bits=14))
    q = 2.0 ** -13
    assert np.max(np.abs(W - R)) <= q / 2 and np.array_equal(W / q, np.round(W / q))


def test_the_board_realises_the_quantised_weights():
    lvi = one_neuron(m=0.3)
    b = lower(lvi, IDEAL.with_(mul_range=1.0, mul_bits=3))  # q = 1/4: 0.3 -> 0.25
    assert b.W[0, 0] == 0.25 and b.MA[0, 0, 0] == 0.25 and b.MB[0, 0, 0] == 0.25
    run = run_model(CircuitModel(b), tol=1e-10, t_max=1e-3)
    # unconstrained: the equilibrium solves W d + p = 0
    assert run.status == "settled" and abs(run.d[0, 0] - (-0.2 / 0.25)) < 1e-8


# ---------------------------------------------------------------- poles
def test_multiplier_pole_linearisation_matches_the_closed_form():
    """k = 1 unconstrained with multiplier poles τ on both banks, states (d, y_A, y_B):
    λḋ = −y_A − p + y_B, τẏ_A = m d − y_A, τẏ_B = −m(y_A + p) − y_B."""
    m, f = 0.5, 1e6
    spec = IDEAL.with_(mul_bandwidth=f)
    mdl = model(one_neuron(m=m), spec)
    tau = time_constant(f, spec.lam)
    assert mdl.n_states == 3 and tau == pytest.approx(1 / (2 * math.pi))
    J = np.array([[0, -1, 1], [m / tau, -1 / tau, 0], [0, -m / tau, -1 / tau]])
    ev = np.linalg.eigvals(J)
    st = pole_stability(mdl)
    assert st.rate == pytest.approx(ev.real.max(), rel=1e-5)
    np.testing.assert_allclose(st.d_eq, [-0.2 / m], atol=1e-8)


def test_integrator_pole_linearisation_matches_the_closed_form():
    """k = 1 with the integrator op-amp's pole: λḋ = ri, τ ṙi = r − ri, r = −(1+m)(m d + p)."""
    m, gbw = 0.5, 2e5  # a slow op-amp, so that the pole matters: τ = 0.8 λ
    spec = IDEAL.with_(int_gbw=gbw)
    mdl = model(one_neuron(m=m), spec)
    tau = time_constant(gbw, spec.lam)
    J = np.array([[0, 1], [-(1 + m) * m / tau, -1 / tau]])
    st = pole_stability(mdl)
    assert st.rate == pytest.approx(np.linalg.eigvals(J).real.max(), rel=1e-5)
    # a complex pair: the series pole makes the integrator ring
    assert st.freq == pytest.approx(abs(np.linalg.eigvals(J).imag).max() / (2 * math.pi * spec.lam), rel=1e-5)


def test_multiplier_pole_step_response_is_first_order():
    """With the integrator held (λ → huge), a product follows its target as 1 − e^{−t/τ}."""
    spec = IDEAL.with_(mul_bandwidth=1e6, lam=1.0)  # λ = 1 s: d does not move in microseconds
    mdl = model(one_neuron(m=0.5, p=0.0), spec)
    y0 = mdl.initial_state([1.0])
    y0[0, mdl.block("mA")] = 0.0  # the product starts at 0, its target is m·d = 0.5 V
    f = mdl.rhs(y0)
    tau = time_constant(1e6, 1.0)
    assert f[0, mdl.block("mA")][0] == pytest.approx(0.5 / tau)


def test_slew_limit_caps_the_product_rate_and_per_product_states_agree_with_row_sums():
    qp = example_problem("paper-circle")
    fast = IDEAL.with_(mul_bandwidth=1e6)
    slew = fast.with_(mul_slew_rate=1e20)  # never binds: per-product states, the same circuit
    a, b = model(qp, fast), model(qp, slew)
    k = a.k
    assert a.n_states == k + 2 * k and b.n_states == k + 2 * k * k and b.error_weights is not None
    ra = run_model(a, tol=1e-6, t_max=1e-3)
    rb = run_model(b, tol=1e-6, t_max=1e-3)
    assert ra.status == rb.status == "settled"
    # both settle to quiescence 1e-6 (problem units): equal to that order
    np.testing.assert_allclose(ra.d, rb.d, atol=2e-5)
    assert rb.settle_time[0] == pytest.approx(ra.settle_time[0], rel=0.05)
    # a binding slew limit: the rate is capped at SR (V per λ)
    capped = model(one_neuron(m=0.5, p=0.0), IDEAL.with_(mul_bandwidth=1e6, mul_slew_rate=1e5))
    y0 = capped.initial_state([1.0])
    y0[0, capped.block("mA")] = 0.0
    assert capped.rhs(y0)[0, capped.block("mA")][0] == pytest.approx(1e5 * 1e-6)


def test_input_range_clips_the_multiplier_input():
    spec = IDEAL.with_(mul_kind="analog", mul_input_range=2.0, mul_range=0.2)
    mdl = model(one_neuron(m=0.1, p=0.0), spec)
    nets = mdl.nets(mdl.initial_state([5.0]))  # d = 5 V, clipped at 2 V
    assert nets["Md"][0, 0] == pytest.approx(0.1 * 2.0)


# ---------------------------------------------------------------- recovery
def test_limiter_recovery_holds_the_output_at_the_threshold():
    """s beyond hi = 1 by 0.5 V charges the stored overdrive q towards 0.5 V; while s + q
    exceeds the threshold after s returns inside, the output stays at the threshold."""
    spec = IDEAL.with_(lim_recovery=2e-6)
    mdl = model(one_neuron(m=0.0, p=0.0, lo=-1.0, hi=1.0), spec)
    y = mdl.initial_state([0.0])
    q = mdl.block("q")
    y[0, 0] = 0.8                # d = 0.8 V -> s = d - 0·d - p = 0.8 V, inside the threshold
    y[0, q] = 0.5                # stored overdrive 0.5 V
    nets = mdl.nets(y)
    assert nets["s"][0, 0] == pytest.approx(0.8) and nets["g"][0, 0] == pytest.approx(1.0)  # held
    f = mdl.rhs(y)
    assert f[0, q][0] == pytest.approx((0.0 - 0.5) / 2.0)  # decays with τ = 2 λ towards ov = 0
    y[0, 0], y[0, q] = 1.5, 0.0  # overdriven by 0.5 V: q charges towards it
    assert mdl.rhs(y)[0, q][0] == pytest.approx(0.5 / 2.0)
    # at rest the equilibrium is the LVI's: the recovery does not move it
    run = run_model(model(one_neuron(m=0.5, p=-1.0, lo=-1.0, hi=1.0), spec), tol=1e-10, t_max=1e-3)
    ref = run_model(model(one_neuron(m=0.5, p=-1.0, lo=-1.0, hi=1.0), IDEAL), tol=1e-10, t_max=1e-3)
    np.testing.assert_allclose(run.d, ref.d, atol=1e-8)


def test_lags_do_not_move_the_equilibrium_on_the_paper_qp():
    qp = example_problem("paper-lane-change")
    ref = run_model(model(qp, IDEAL), tol=1e-9, t_max=1e-3)
    spec = IDEAL.with_(gbw=1e9, int_gbw=1e9, mul_bandwidth=1e8, lim_recovery=1e-8)
    mdl = model(qp, spec)
    assert pole_stability(mdl).stable
    run = run_model(mdl, tol=1e-9, t_max=1e-3)
    assert run.status == "settled"
    np.testing.assert_allclose(run.d, ref.d, atol=1e-6)


def test_analog_multiplier_preset_at_the_paper_lambda_is_unstable_on_the_lane_change():
    """The AD633-class 1 MHz pole against λ = 1 µs: a growing mode; at λ = 100 µs the board
    is stable (docs/design.md tabulates the designed λ)."""
    qp = example_problem("paper-lane-change")
    spec = PRESETS["analog-multiplier"]
    fast = pole_stability(model(qp, spec.with_(lam=1e-6)))
    assert not fast.stable and fast.freq > 1e4  # an oscillation, not a drift
    assert pole_stability(model(qp, spec.with_(lam=1e-4))).stable



def test_effective_equation_accounts_for_the_limiter_knee():
    """With a 5 mV soft knee the emulator's equilibrium solves the perturbed equation with
    the soft clip (to the run's quiescence 1e-12), and measurably not the hard-clip one."""
    from pdnn_circuit.circuit.effective import effective_lvi, solve_projection

    spec = IDEAL.with_(lim_knee=5e-3, sum_gain_tol=1e-3, mul_offset=1e-4, rail=10.0)
    mdl = model(example_problem("paper-circle"), spec, seed=1)
    run = run_model(mdl, tol=1e-12, t_max=1e-3)
    eff = effective_lvi(mdl)
    z0 = eff.D @ (mdl.kappa * run.d[0]) + eff.delta
    assert eff.knee == 5e-3
    assert np.max(np.abs(eff.to_d(eff.solve(z0)) - run.d[0])) < 1e-9
    hard = solve_projection(eff.M, eff.p, eff.lo, eff.hi, z0)
    assert np.max(np.abs(eff.to_d(hard) - run.d[0])) > 1e-7

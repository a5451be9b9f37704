"""The compiled core's multiplier, integrator and limiter effects against closed forms.

Each case is a one-neuron circuit (k = 1, ``M = [[a]]``, no rails, κ = 1 V per unit, every
tolerance zero) whose trajectory is known exactly: for the ideal circuit ``λḋ = e + MTe``,
``e = g − d``, ``g = clip(s)``, ``s = d − Md − p``, ``Md = a·d`` and ``MTe = a·e`` (banks A
and B), and each effect replaces one of these relations by its lag (time in units of λ).
Where the dynamics are linear the exact solution is a matrix exponential (``scipy.linalg.expm``
of the system augmented with its constant forcing); where a clip switches (slew ramp,
limiter release) the switching instant is found by root finding.

The circuit starts at rest (``p = 0``: every net 0, every lag at its target) and the step
of ``p`` is the input change of a second ``program``, so the initial state of the closed
form is exact. Tolerance: the kernel's local error tolerance is ``ERR_FACTOR·tol = 1e-8``
relative per step (``tol = 1e-6``, stiffness ≤ 1), and the errors of the few hundred steps
add up to below 1e-6 V over these horizons of a few λ; we ask 2e-6 (1e-5 across a
limiter's release, where the kink costs the embedded error estimate its order).
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.linalg import expm
from scipy.optimize import brentq

from helpers import require_tool
from pdnn_circuit.circuit.spec import CircuitSpec
from pdnn_circuit.core.lvi import LVI

LAM = 1e-6
TOL = 1e-6
BIG = 1e30


@pytest.fixture(scope="module")
def gcc():
    return require_tool("gcc")


def lvi1(a, p, lo=-np.inf, hi=np.inf) -> LVI:
    return LVI(M=np.array([[float(a)]]), p=np.array([float(p)]), lo=np.array([float(lo)]),
               hi=np.array([float(hi)]), n=1)


def spec(**kw) -> CircuitSpec:
    return CircuitSpec(name="probe", lam=LAM, scale=1.0, **kw)


def run(sp, phases, a, lo=-np.inf, hi=np.inf):
    """``d`` at the end of each phase ``(p, duration/λ)`` of a kernel started at rest."""
    from pdnn_circuit.native.kernel import CircuitKernel

    ker = CircuitKernel(lvi1(a, 0.0, lo, hi), sp, tol=TOL)
    try:
        ker.step(LAM)  # at rest: the inputs are applied, nothing moves
        assert ker.outputs().settled and ker.outputs().d[0] == 0.0
        out = []
        for p, T in phases:
            ker.program(lvi1(a, p, lo, hi))
            ker.step(T * LAM)
            out.append(float(ker.outputs().d[0]))
        return out
    finally:
        ker.close()


def flow(A, x0, t):
    """``x(t)`` of ``ẋ = A x`` (the last entry of x a constant 1 carries the forcing)."""
    return expm(np.asarray(A, float) * t) @ np.asarray(x0, float)


def mul_tau(f):
    return 1.0 / (2 * np.pi * f) / LAM


def test_integrator_series_pole(gcc):
    """``M = 0``, step ``p = −c``: ``r = c`` at once, the op-amp pole ``τ ṙi = r − ri``
    lags it, so ``d(t) = c·(t − τ(1 − e^{−t/τ}))``."""
    f = 1.0 / (2 * np.pi * 0.3 * LAM)  # τ = 0.3 λ
    tau, c = 1.0 / (2 * np.pi * f) / LAM, 0.7
    got = run(spec(int_gbw=f), [(-c, 0.5), (-c, 1.5)], a=0.0)
    for t, d in zip((0.5, 2.0), got):
        assert d == pytest.approx(c * (t - tau * (1 - np.exp(-t / tau))), abs=2e-6)
    ideal = run(spec(), [(-c, 2.0)], a=0.0)[0]
    assert ideal == pytest.approx(2.0 * c, abs=2e-6)  # without the pole: the pure ramp
    assert ideal - got[1] == pytest.approx(c * tau * (1 - np.exp(-2.0 / tau)), abs=2e-6)  # what the pole lags


def test_multiplier_pole_step_response(gcc):
    """Multiplier poles ``τ ṁ = P − m`` on both banks (``Md = mA``, ``MTe = mB``): the step
    of ``p`` from rest is the linear system ``ḋ = −mA − p + mB``, ``τ ṁA = a d − mA``,
    ``τ ṁB = a(−mA − p) − mB``."""
    a, p, tau = 0.5, -0.8, 0.25
    f = 1.0 / (2 * np.pi * tau * LAM)
    T = (0.4, 1.0, 2.5)
    got = run(spec(mul_bandwidth=f), [(p, T[0]), (p, T[1] - T[0]), (p, T[2] - T[1])], a=a)
    A = [[0, -1, 1, -p], [a / tau, -1 / tau, 0, 0], [0, -a / tau, -1 / tau, -a * p / tau], [0, 0, 0, 0]]
    want = [flow(A, [0, 0, 0, 1], t)[0] for t in T]
    np.testing.assert_allclose(got, want, atol=2e-6)
    # the lag shows: the same circuit without poles, ḋ = −(1 + a)(a d + p), is elsewhere
    ideal = [(-p / a) * (1 - np.exp(-(1 + a) * a * t)) for t in T]
    assert np.max(np.abs(np.subtract(want, ideal))) > 1e-2
    np.testing.assert_allclose(run(spec(), [(p, T[0]), (p, T[1] - T[0]), (p, T[2] - T[1])], a=a), ideal, atol=2e-6)


def test_multiplier_slew_ramp(gcc):
    """With a slew limit the bank-B product's step (target ``a·e = −a p`` from 0) is a ramp
    ``mB = SR·t`` while ``|a e − mB| > τ SR``; bank A's lag stays below its limit. In that
    window the system is linear with ``ṁB = SR``: ``ḋ = −mA − p + mB``, ``τ ṁA = a d − mA``."""
    a, p, tau, sr = 0.5, -1.0, 0.1, 1.0  # SR = 1 V/λ, the target step 0.5 V: 0.5 λ of ramp
    f = 1.0 / (2 * np.pi * tau * LAM)
    A = [[0, -1, 1, -p], [a / tau, -1 / tau, 0, 0], [0, 0, 0, sr], [0, 0, 0, 0]]
    ts = np.linspace(0, 0.3, 31)
    xs = np.array([flow(A, [0, 0, 0, 1], t) for t in ts])
    d, mA, mB = xs[:, 0], xs[:, 1], xs[:, 2]
    e = -mA - p
    assert np.all(np.abs(a * e - mB) > tau * sr) and np.all(np.abs(a * d - mA) < tau * sr)  # the window
    got = run(spec(mul_bandwidth=f, mul_slew_rate=sr / LAM), [(p, 0.15), (p, 0.15)], a=a)
    np.testing.assert_allclose(got, [xs[15, 0], xs[30, 0]], atol=2e-6)
    free = run(spec(mul_bandwidth=f), [(p, 0.3)], a=a)[0]  # without the limit mB jumps faster
    assert free - got[1] > 1e-2


def test_multiplier_input_clip(gcc):
    """``a = 0.5``, ``p = −1``, input range X = 1 V: the equilibrium d* = 2 lies beyond the
    clip. ``ḋ = 1.5(1 − d/2)`` until ``d = X`` at ``t₁ = ln 2/0.75``, then bank A's product
    is held at ``a X``: ``ḋ = 1.5·(1 − a X) = 0.75``, a ramp."""
    t1 = np.log(2.0) / 0.75
    got = run(spec(mul_input_range=1.0), [(-1.0, 0.5), (-1.0, 2.5)], a=0.5)
    assert got[0] == pytest.approx(2 * (1 - np.exp(-0.75 * 0.5)), abs=2e-6)
    assert got[1] == pytest.approx(1.0 + 0.75 * (3.0 - t1), abs=1e-5)


@pytest.mark.parametrize("bits,a,w", [(4, 0.3, 0.25), (4, 0.3125, 0.25), (4, 0.4375, 0.5), (12, 0.3, 614 / 2048)])
def test_quantised_weight_sets_the_equilibrium(gcc, bits, a, w):
    """Weights realised as ``q·rint(M/q)``, ``q = range/2^(bits−1)`` (round half to even:
    0.3125 = 2.5 q → 2 q): the equilibrium ``d* = −p/W`` of ``λḋ = −(1 + W)(W d + p)``."""
    p = -0.1
    got = run(spec(mul_range=1.0, mul_bits=bits), [(p, 60.0)], a=a)[0]
    assert got == pytest.approx(-p / w, rel=1e-4)


def test_limiter_recovery_delay(gcc):
    """``hi = h``, ``M = 0``. Overdrive ``p = −c`` (s = d + c > h) for T₁: the output is held
    at h, ``ḋ = h − d``, while the memory charges, ``τ q̇ = (s − h) − q``. Then ``p = 2``
    (s = d − 2 < h, no overdrive): the output ``clip(s + q)`` stays at h until the memory
    has decayed to ``h − s`` — the recovery delay t_A — then follows ``s + q``:
    ``ḋ = −2 + q``."""
    h, c, tau, T1 = 1.0, 4.0, 1.0, 2.0
    sp = spec(lim_recovery=tau * LAM)
    A1 = [[-1, 0, h], [1 / tau, -1 / tau, (c - h) / tau], [0, 0, 0]]
    d1, q1, _ = flow(A1, [0, 0, 1], T1)
    d_held = lambda t: h + (d1 - h) * np.exp(-t)  # noqa: E731
    tA = brentq(lambda t: d_held(t) - 2.0 + q1 * np.exp(-t / tau) - h, 0.0, 20.0)
    assert tA > 0.3  # held well past the end of the overdrive

    def d2(t):
        if t <= tA:
            return d_held(t)
        return d_held(tA) - 2.0 * (t - tA) + q1 * tau * (np.exp(-tA / tau) - np.exp(-t / tau))

    T = (0.5 * tA, tA + 0.5, tA + 2.0)
    got = run(sp, [(-c, T1), (2.0, T[0]), (2.0, T[1] - T[0]), (2.0, T[2] - T[1])], a=0.0, hi=h)
    assert got[0] == pytest.approx(d1, abs=2e-6)
    np.testing.assert_allclose(got[1:], [d2(t) for t in T], atol=1e-5)
    # without recovery the output leaves h at once: ḋ = −2 from the switch
    instant = run(spec(), [(-c, T1), (2.0, T[0])], a=0.0, hi=h)
    assert instant[1] == pytest.approx(instant[0] - 2.0 * T[0], abs=2e-6)


def test_weight_beyond_range_is_an_error_naming_it(gcc):
    from pdnn_circuit.native.kernel import CircuitKernel, run_boards

    M = np.array([[0.5, 0.2], [1.5, 0.5]])
    lvi = LVI(M=M, p=np.zeros(2), lo=-np.ones(2), hi=np.ones(2), n=2)
    ok = LVI(M=np.clip(M, -1, 1), p=np.zeros(2), lo=-np.ones(2), hi=np.ones(2), n=2)
    sp = spec(mul_range=1.0)
    ker = CircuitKernel(ok, sp, tol=TOL)
    try:
        with pytest.raises(ValueError, match=r"M\[2,1\] = 1\.5.*mul_range = 1"):
            ker.program(lvi)
        ker.program(ok)  # the kernel is still usable
        ker.step(10 * LAM)
    finally:
        ker.close()
    from pdnn_circuit.circuit.emulator import prepare

    # a raw board refuses the weight before it reaches the kernel (scaled programming fits it)
    board = prepare(ok, sp, programming="raw")
    with pytest.raises(ValueError, match=r"M\[2,1\]"):
        run_boards(board.programmed(lvi), tol=TOL)

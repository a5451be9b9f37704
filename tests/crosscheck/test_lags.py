"""The new lags of a board reproduced by ngspice and rumoca.

* (a) a multiplier pole: a small linear board (limiters never active, no rails) whose only
  non-ideality is the multipliers' bandwidth has the closed-form solution
  ``x(t) = e^{At} x0 + ...`` of its linear ODE, written here from the circuit's equations
  (not from the emulator); both tools follow it, and on a QP board both agree with the
  emulator inside the cross-check's tube;
* (b) the onset of oscillation: a board at a λ just below its stability limit (found with
  ``pole_stability``) started next to its equilibrium oscillates in both tools and in the
  emulator with the growth rate and frequency of the linearisation; just above the limit
  the same start decays in all three.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.linalg import expm

from helpers import random_qp, require, require_tool
from pdnn_circuit.circuit import emulator
from pdnn_circuit.circuit.spec import PRESETS
from pdnn_circuit.core.lvi import LVI

LAM = 1e-6
TAU = 0.25  # the multipliers' pole, units of λ


def _linear_board():
    """A k = 2 LVI with box bounds far outside its trajectory (the limiters pass ``s``)."""
    M = np.array([[1.0, 0.6], [-0.6, 0.8]])
    lvi = LVI(M=M, p=np.array([0.3, -0.2]), lo=np.full(2, -50.0), hi=np.full(2, 50.0), n=2)
    spec = PRESETS["ideal"].with_(name="mul-pole", mul_bandwidth=1.0 / (2 * math.pi * TAU * LAM))
    return lvi, spec


def _closed_form(lvi, t):
    """d(t) of the ideal circuit with a first-order pole τ at every multiplier, from d = 0
    with every multiplier output at its product: states d (k), a = mA (k×k), b = mB (k×k),

        τ ȧ_ij = M_ij d_j − a_ij,        Md = Σ_j a_ij,  e = (d − Md − p) − d = −Md − p
        τ ḃ_ij = M_ji e_j − b_ij,        λ ḋ = e + Σ_j b_ij      (time in λ)

    solved exactly by the eigendecomposition of the linear system (checked at the end
    against its matrix exponential)."""
    M, p, k = lvi.M, lvi.p, lvi.k
    n = k + 2 * k * k
    A = np.zeros((n + 1, n + 1))
    ia = lambda i, j: k + i * k + j  # noqa: E731
    ib = lambda i, j: k + k * k + i * k + j  # noqa: E731
    # e_i as a row over the states (+ constant in the last column)
    e = np.zeros((k, n + 1))
    for i in range(k):
        for j in range(k):
            e[i, ia(i, j)] = -1.0
        e[i, n] = -p[i]
    for i in range(k):
        A[i] = e[i]
        for j in range(k):
            A[i, ib(i, j)] += 1.0
            A[ia(i, j), j] += M[i, j] / TAU
            A[ia(i, j), ia(i, j)] -= 1.0 / TAU
            A[ib(i, j)] += M[j, i] * e[j] / TAU
            A[ib(i, j), ib(i, j)] -= 1.0 / TAU
    x0 = np.zeros(n + 1)
    x0[n] = 1.0
    for i in range(k):
        for j in range(k):
            x0[ib(i, j)] = -M[j, i] * p[j]  # b at its product for d = 0
    A, c, x0 = A[:n, :n], A[:n, n], x0[:n]
    lam, V = np.linalg.eig(A)
    assert np.max(lam.real) < 0 and np.max(np.abs(lam.imag)) > 0  # a stable, oscillatory board
    x_eq = -np.linalg.solve(A, c)
    z0 = np.linalg.solve(V, x0 - x_eq)
    x = x_eq[None, :] + ((V[None, :, :] * np.exp(np.outer(np.asarray(t) / LAM, lam))[:, None, :]) @ z0).real
    assert np.allclose(x[-1], x_eq + (expm(A * t[-1] / LAM) @ (x0 - x_eq)), atol=1e-12, rtol=0)
    return x[:, :k]


@pytest.mark.parametrize("tool", ["ngspice", "rumoca"])
def test_multiplier_pole_follows_the_closed_form(tool):
    lvi, spec = _linear_board()
    board = emulator.prepare(lvi, spec)
    assert board.kappa == 1.0
    t_end = 15 * LAM
    if tool == "ngspice":
        require_tool("ngspice")
        from pdnn_circuit.crosscheck.ngspice import run_ngspice
        from pdnn_circuit.export.spice import build_deck

        t, D = run_ngspice(build_deck(board, t_end=t_end, max_step=0.002 * LAM))
        tol = 2e-6  # the trapezoidal rule's error ∝ step²: 3e-6 at λ/200, 1.4e-7 at λ/1000 (measured)
    else:
        require("rumoca")
        from pdnn_circuit.crosscheck.rumoca import run_rumoca
        from pdnn_circuit.export.modelica import render_model

        t, D, _ = run_rumoca(render_model(board, "Pole", t_end), t_end, n_out=300)
        tol = 1e-8  # measured 7e-11
    ref = _closed_form(lvi, t)
    assert np.max(np.abs(ref)) > 0.1
    np.testing.assert_allclose(D, ref, atol=tol)
    # the pole matters: the same board without it is far off the closed form
    flat = emulator.prepare(lvi, "ideal")
    run = emulator.run_model(emulator.program(flat), tol=1e-12, t_max=t_end, record=True, stop_on_settle=False)
    ideal = np.column_stack([np.interp(t, run.t, run.ys[:, 0, j]) for j in range(lvi.k)])
    assert np.max(np.abs(ideal - ref)) > 100 * tol


def _small_qp(seed):
    rng = np.random.default_rng([7, seed])
    return random_qp(rng, 3, 4).qp


@pytest.mark.slow
@pytest.mark.parametrize("tool", ["ngspice", "rumoca"])
@pytest.mark.parametrize("circuit", [
    PRESETS["ideal"].with_(name="mul-pole", mul_bandwidth=1e6, scale=1.0),
    # 2 V/µs binds in the first λ (the run differs from the one without it by 0.04 units)
    PRESETS["ideal"].with_(name="mul-pole-slew", mul_bandwidth=1e6, mul_slew_rate=2e6, rail=10.0),
    "analog-multiplier",
], ids=["pole", "pole-slew", "analog-multiplier"])
def test_multiplier_pole_board_agrees_with_emulator(tool, circuit):
    qp = _small_qp(3)
    if tool == "ngspice":
        require_tool("ngspice")
        from pdnn_circuit.crosscheck.ngspice import crosscheck_ngspice as check
    else:
        require("rumoca")
        from pdnn_circuit.crosscheck.rumoca import crosscheck_rumoca as check
    lam = PRESETS["analog-multiplier"].lam if circuit == "analog-multiplier" else LAM
    res = check(qp, circuit=circuit, seed=1, sparse=True, t_end=40 * lam)
    assert res.agrees, res.to_dict()
    if not isinstance(circuit, str) and np.isfinite(circuit.mul_slew_rate):  # the slew limit binds
        runs = [emulator.run_model(emulator.program(emulator.prepare(qp, c, seed=1, sparse=True)), tol=1e-9,
                                   t_max=20 * LAM, record=True, stop_on_settle=False)
                for c in (circuit, circuit.with_(mul_slew_rate=math.inf))]
        at = [np.interp(runs[0].t, r.t, r.ys[:, 0, 0]) for r in runs]
        assert np.max(np.abs(at[0] - at[1])) / res.extra["kappa_V_per_unit"] > 10 * res.value_tol


# ------------------------------------------------------------ (b) onset of oscillation
# A random QP (n = 4, m = 6, k = 10, Ruiz-scaled so that |w| ≤ 1) on AD633-class
# multipliers: the ``analog-multiplier`` preset at λ = 2.5 µs and 3 µs, either side of its
# stability limit (pole_stability: +0.162/λ at 329 kHz, −0.135/λ at 309 kHz). The lane-change
# board behaves alike (unstable at λ = 1 µs) but costs ngspice minutes per run.
LAM_UNSTABLE = 2.5e-6
LAM_STABLE = 3e-6
DELTA = 1e-5           # start: the equilibrium plus this on every integrator (problem units),
#                        small against the limiters' 5 mV knee so the board stays linear
ONSET_T_END = 20       # λ simulated: 16 periods


def _onset_qp():
    from pdnn_circuit.core.precondition import precondition

    rng = np.random.default_rng([7, 3])
    return precondition(random_qp(rng, 4, 6).qp).scaled


@pytest.fixture(scope="module")
def onset():
    """Per λ: the board, its linearisation, the start and the emulator's run from it."""
    qp = _onset_qp()
    out = {}
    for lam in (LAM_UNSTABLE, LAM_STABLE):
        board = emulator.prepare(qp, PRESETS["analog-multiplier"].with_(lam=lam), sparse=True)
        model = emulator.program(board)
        stab = emulator.pole_stability(model)
        d0 = stab.d_eq + DELTA
        run = emulator.run_model(model, tol=1e-10, t_max=ONSET_T_END * lam, d0=d0, record=True,
                                 stop_on_settle=False, max_wall=600.0)
        assert run.status == "t_end", run.message
        d = run.ys[:, 0, :board.k] / board.kappa
        j = int(np.argmax(np.max(np.abs(d[-len(d) // 4:] - stab.d_eq), axis=0)))  # the mode's largest swing
        out[lam] = dict(board=board, stab=stab, d0=d0, t=run.t, d=d, j=j)
    return out


def _tool_run(tool, case, lam):
    board, t_end = case["board"], ONSET_T_END * lam
    if tool == "ngspice":
        require_tool("ngspice")
        from pdnn_circuit.crosscheck.ngspice import run_ngspice
        from pdnn_circuit.export.spice import build_deck

        # 60 steps a period: the trapezoidal rule's phase error is then ~0.1 %
        t, V = run_ngspice(build_deck(board, t_end=t_end, max_step=0.02 * lam, d0=case["d0"]), timeout=600)
    else:
        require("rumoca")
        from pdnn_circuit.crosscheck.rumoca import run_rumoca
        from pdnn_circuit.export.modelica import render_model

        t, V, _ = run_rumoca(render_model(board, "Onset", t_end, d0=case["d0"]), t_end, n_out=50 * ONSET_T_END,
                             max_wall=600)
    return t, V / board.kappa


@pytest.mark.slow
@pytest.mark.parametrize("tool", ["ngspice", "rumoca"])
def test_onset_of_oscillation(tool, onset):
    """Measured: the emulator and rumoca within 1e-4 of the linearisation's rate and
    frequency, ngspice within 0.3 % (its trapezoidal rule at λ/50)."""
    from pdnn_circuit.crosscheck.common import oscillation

    for lam, case in onset.items():
        stab, j, eq = case["stab"], case["j"], case["stab"].d_eq
        t_tool, d_tool = _tool_run(tool, case, lam)
        emu = oscillation(case["t"], case["d"][:, j], eq[j], t_from=5 * lam)
        got = oscillation(t_tool, d_tool[:, j], eq[j], t_from=5 * lam)
        assert stab.stable == (lam == LAM_STABLE)
        assert emu.half_periods >= 20 and got.half_periods == emu.half_periods
        # the linearisation's mode in the emulator, and the tool's run reproduces it
        assert emu.rate * lam == pytest.approx(stab.rate, rel=0.01), (emu, stab)
        assert emu.freq == pytest.approx(stab.freq, rel=0.01), (emu, stab)
        assert got.rate == pytest.approx(emu.rate, rel=0.02), (got, emu)
        assert got.freq == pytest.approx(emu.freq, rel=0.01), (got, emu)
        grew = abs(d_tool[-1, j] - eq[j]) / DELTA
        assert grew > 3 if lam == LAM_UNSTABLE else grew < 0.3, grew

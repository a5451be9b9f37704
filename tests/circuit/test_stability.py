"""circuit.stability: boards that will not settle end ``unstable`` early, boards that settle are left alone.

The oscillating board: the typical preset with 200 kHz summer op-amps on the paper's circle
QP (its linearisation grows at 0.029/λ, 76 kHz). Without the watch its run goes on to the
budget (1e5 λ, 200 000 steps or 60 s of wall time); the verdicts are asserted on circuit time
and steps, which do not depend on the machine's load.
"""

from __future__ import annotations

import json
from types import SimpleNamespace

import numpy as np
import pytest

from pdnn_circuit.circuit import stability
from pdnn_circuit.circuit.emulator import CircuitModel, pole_stability, prepare, run_model
from pdnn_circuit.circuit.solve import solve
from pdnn_circuit.circuit.spec import get_spec
from pdnn_circuit.circuit.stability import Instability, InstabilityWatch
from pdnn_circuit.loop.examples import example_problem

LAM = 1e-6
SLOW_SUMMERS = {"preset": "typical", "summer": {"gbw": 200e3}}


@pytest.fixture(scope="module")
def oscillating():
    """(model, board) of the oscillating board and its pole_stability."""
    board = prepare(example_problem("paper-circle"), get_spec("typical").with_(gbw=200e3))
    model = CircuitModel(board)
    d_eq = stability._equilibrium(model, 1e-6)  # solved digitally: the run that pole_stability makes is slower
    assert d_eq is not None
    return model, board, pole_stability(model, d_eq=d_eq)


def test_the_board_is_linearly_unstable(oscillating):
    _, _, ps = oscillating
    assert ps.rate > 0.01 and 50e3 < ps.freq < 100e3, ps


def test_oscillating_board_ends_unstable_within_a_fraction_of_the_budget(oscillating):
    model, board, ps = oscillating
    run = run_model(model, tol=board.quiescence_tol(1e-6), t_max=1e5 * LAM, max_wall=600.0)
    assert run.status == "unstable", run.message
    inst = run.instability
    assert inst.kind == "linearised mode"
    assert inst.rate_per_lambda == pytest.approx(ps.rate, rel=1e-6)
    assert inst.frequency_Hz == pytest.approx(ps.freq, rel=1e-6)
    # budget 1e5 λ and 200 000 steps: the verdict comes within 20 λ and 200 steps
    assert run.t_reached <= 20 * LAM and run.steps < 200, (run.t_reached, run.steps)
    assert inst.t_detected == pytest.approx(run.t_reached)
    assert "76.15 kHz" in inst.message and "0.0291/λ" in inst.message and "larger λ" in inst.message
    assert run.instabilities == [inst]
    d = inst.to_dict()
    assert d["kind"] == "linearised mode" and d["frequency_Hz"] == inst.frequency_Hz
    json.dumps(d)


def test_unwatched_or_reporting_runs_go_on(oscillating):
    model, board, _ = oscillating
    tol = board.quiescence_tol(1e-6)
    off = run_model(model, tol=tol, t_max=12 * LAM, watch=False)
    assert off.status == "t_end" and off.instability is None
    rep = run_model(model, tol=tol, t_max=12 * LAM, watch="report")
    assert rep.status == "t_end" and rep.instability is not None and rep.instability.kind == "linearised mode"


@pytest.mark.parametrize("name,circuit", [("paper-circle", "typical"),
                                          pytest.param("paper-lane-change", "typical", marks=pytest.mark.slow),
                                          pytest.param("paper-circle", "analog-multiplier", marks=pytest.mark.slow)])
def test_settling_boards_are_not_flagged(name, circuit):
    """Healthy boards settle in 12–43 λ; the watch stays silent and changes nothing."""
    board = prepare(example_problem(name), circuit)
    model = CircuitModel(board)
    tol = board.quiescence_tol(1e-6)
    on = run_model(model, tol=tol, t_max=1e5 * LAM)
    off = run_model(model, tol=tol, t_max=1e5 * LAM, watch=False)
    assert on.status == "settled" and on.instability is None, on.message
    assert on.steps == off.steps and np.array_equal(on.d, off.d)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["paper-circle", "paper-lane-change"])
def test_slowly_settling_boards_are_not_flagged(name):
    """The ideal sparse board on the N = 10 QPs, preconditioned, settles in 190–240 λ: its
    envelope decays too slowly at 5 λ, so it is linearised — found stable, it runs on."""
    from pdnn_circuit.core.precondition import precondition
    from pdnn_circuit.loop.examples import mpc_example
    from pdnn_circuit.loop.mpc import MPCConfig

    qp = precondition(mpc_example(name, MPCConfig(N=10, Nu=5)).qp).scaled
    board = prepare(qp, "ideal", sparse=True)
    run = run_model(CircuitModel(board), tol=board.quiescence_tol(1e-6), t_max=1e5 * LAM, max_wall=600.0)
    assert run.status == "settled" and run.t_reached > 150 * LAM and run.instability is None, run.message


# ---------------------------------------------------------------- the transient detector (b)
def _watch(monkeypatch, linear=None, B=1):
    """A watch on a stand-in board (λ = 1 µs, ς = 1) whose linearisation is ``linear``
    (``(rate/λ, Hz)`` or None: not available)."""
    fake = SimpleNamespace(B=B, real=SimpleNamespace(spec=SimpleNamespace(lam=LAM)),
                           lvi=SimpleNamespace(settle_scale=1.0))
    w = InstabilityWatch(fake, tol=1e-6)
    lin = None if linear is None else stability._Linear(linear[0], linear[1], stability.RATE_FLOOR_PER_LAMBDA)
    monkeypatch.setattr(w, "_linearise", lambda b: lin)
    return w


def _feed(w, q_of_t, t_end, d_of_t=None, dt=0.05):
    for tl in np.arange(dt, t_end, dt):
        got = w.observe(tl * LAM, [q_of_t(tl)], None if d_of_t is None else [[d_of_t(tl)]])
        if got is not None:
            return got
    return None


def test_limit_cycle_without_a_linearisation(monkeypatch):
    f = 0.05  # cycles per λ: 50 kHz
    w = _watch(monkeypatch, None)
    got = _feed(w, lambda t: 1.0 + 0.5 * np.cos(2 * np.pi * f * t) ** 2, 3000,
                d_of_t=lambda t: np.cos(2 * np.pi * f * t), dt=0.2)
    assert got is not None and got.kind == "limit cycle", got
    assert stability.SPAN_UNKNOWN_LAMBDA * LAM <= got.t_detected / 2 <= 1.2 * stability.SPAN_UNKNOWN_LAMBDA * LAM
    assert got.frequency_Hz == pytest.approx(50e3, rel=0.02)
    assert abs(got.rate_per_lambda) < 1e-3 and "(50 kHz)" in got.message and "limit cycle" in got.message


def test_limit_cycle_frequency_from_q_alone(monkeypatch):
    """Without the integrator outputs: q = ‖λḋ‖ of a mode swings at twice its frequency."""
    f = 0.05
    w = _watch(monkeypatch, (-0.5, 0.0))  # a stable linearisation: (b) needs 10/0.5 = 20 λ → SPAN_MIN
    got = _feed(w, lambda t: 1.0 + 0.5 * np.cos(2 * np.pi * f * t) ** 2, 500)
    assert got is not None and got.kind == "limit cycle"
    assert got.t_detected / 2 == pytest.approx(stability.SPAN_MIN_LAMBDA * LAM, rel=0.1)
    assert got.frequency_Hz == pytest.approx(50e3, rel=0.02)


def test_growth_is_a_divergence(monkeypatch):
    w = _watch(monkeypatch, None)
    got = _feed(w, lambda t: 1e-3 * np.exp(0.01 * t), 4000, dt=0.5)
    assert got is not None and got.kind == "divergence"
    assert got.rate_per_lambda == pytest.approx(0.01, rel=0.05)


def test_slow_decay_is_not_flagged(monkeypatch):
    """A damped oscillation decaying at 1e-3/λ, with its linearisation saying so, stays
    unjudged over 5000 λ (it would need 10 000 λ of second half); a decay faster than the
    flat-envelope factor is never judged."""
    rate, f = -1e-3, 0.05
    w = _watch(monkeypatch, (rate, f / LAM))
    assert _feed(w, lambda t: np.exp(rate * t) * (1 + 0.5 * np.cos(2 * np.pi * f * t)), 5000, dt=0.5) is None
    w = _watch(monkeypatch, None)
    assert _feed(w, lambda t: np.exp(-0.01 * t), 5000, dt=0.5) is None


def test_settled_boards_are_never_judged(monkeypatch):
    w = _watch(monkeypatch, (1.0, 1e5))  # even with an unstable linearisation
    assert _feed(w, lambda t: 1.0 if t < 5 else 1e-7, 200) is None
    assert w.settled[0] and w.verdicts == [None]


def test_a_batch_ends_when_every_board_is_settled_or_unstable(monkeypatch):
    w = _watch(monkeypatch, None, B=2)
    monkeypatch.setattr(w, "_linearise", lambda b: stability._Linear(0.1, 1e5, 1e-3) if b == 0 else None)
    got = None
    for tl in np.arange(0.05, 100, 0.05):
        got = w.observe(tl * LAM, [1.0, 1.0 if tl < 30 else 1e-9])
        if got is not None:
            break
    assert got is not None and got.board == 0 and tl >= 30 and w.settled[1]


def test_watch_rejects_a_bad_tol():
    fake = SimpleNamespace(B=1, real=SimpleNamespace(spec=SimpleNamespace(lam=LAM)),
                           lvi=SimpleNamespace(settle_scale=1.0))
    with pytest.raises(ValueError, match="tol"):
        InstabilityWatch(fake, tol=0.0)


def test_instability_to_dict():
    d = Instability("limit cycle", 0.0, 1e5, 1e-4, "m").to_dict()
    assert d == {"kind": "limit cycle", "rate_per_lambda": 0.0, "frequency_Hz": 1e5, "t_detected_s": 1e-4,
                 "board": 0, "message": "m"}


# ----------------------------------------------------------------------------- commands
def test_solve_says_unstable(oscillating):
    _, _, ps = oscillating
    sol = solve(example_problem("paper-circle"), circuit=SLOW_SUMMERS, check=False)
    assert sol.status == "unstable" and sol.extra["stop"]["reason"] == "unstable"
    assert sol.extra["instability"]["frequency_Hz"] == pytest.approx(ps.freq, rel=1e-6)
    assert sol.message == sol.extra["instability"]["message"]
    assert sol.extra["pole_stability"]["stable"] is False
    assert sol.extra["t_reached_s"] <= 20 * LAM and sol.steps < 200


def test_cli_solve_exit_3_with_the_instability(solve_cli, tmp_path, oscillating):
    _, _, ps = oscillating
    spec = tmp_path / "slow.toml"
    spec.write_text('preset = "typical"\n[summer]\ngbw = 200e3\n')
    r = solve_cli(["solve", "--example", "paper-circle", "--circuit", spec, "--no-check", "--json", "-q"])
    assert r.code == 3, r.err
    d = json.loads(r.out)
    assert d["status"] == "unstable" and d["instability"]["kind"] == "linearised mode"
    assert d["instability"]["frequency_Hz"] == pytest.approx(ps.freq, rel=1e-6)
    assert d["instability"]["rate_per_lambda"] == pytest.approx(ps.rate, rel=1e-6)
    assert d["stop"]["reason"] == "unstable" and "76.15 kHz" in d["message"]


def test_simulate_reports_the_verdict_and_runs_on():
    from pdnn_circuit.studies.transient import simulate

    tr = simulate(example_problem("paper-circle"), SLOW_SUMMERS, t_end=15 * LAM)
    assert tr.status == "unstable" and tr.instability["kind"] == "linearised mode"
    assert tr.t_end == pytest.approx(15 * LAM) and tr.to_dict()["instability"] == tr.instability


def test_montecarlo_counts_unstable_boards():
    from pdnn_circuit.studies.montecarlo import monte_carlo

    mc = monte_carlo(example_problem("paper-circle"), circuit=SLOW_SUMMERS, samples=1, seed=0, chunk=1,
                     progress=False, engine="emulator")
    assert mc.to_dict()["unstable_count"] == 1 and mc.settled_fraction == 0.0
    assert "judged unstable" in mc.to_text()


def test_emulator_backend_sample_on_an_unstable_board():
    from pdnn_circuit.loop.backends import make_backend
    from pdnn_circuit.loop.examples import mpc_example

    be = make_backend("emulator", circuit=SLOW_SUMMERS, seed=0, tol=1e-6, record=False)
    try:
        res = be.solve(mpc_example("paper-circle"))
    finally:
        be.close()
    assert res.status == "unstable" and "linearised mode grows" in res.message and "kHz" in res.message


def test_cosim_counts_an_unstable_sample_as_failed_with_its_reason():
    from pdnn_circuit.loop.backends.base import Backend, SampleResult
    from pdnn_circuit.loop.cosim import run_closed_loop
    from pdnn_circuit.loop.trajectory import Circle

    class Shaky(Backend):
        name = "shaky"

        def __init__(self):
            self.calls = 0

        def solve(self, problem, record=None):
            self.calls += 1
            bad = self.calls == 2
            return SampleResult(du=np.zeros(problem.qp.n), status="unstable" if bad else "solved",
                                message="unstable: a limit cycle (50 kHz)" if bad else "")

    res = run_closed_loop(Circle(), duration=0.3, pose0=(2.05, -0.02, 1.5), backend=Shaky(), keep_transients=0)
    s = res.summary()
    assert s["failed_steps"] == 1 and s["unstable_steps"] == 1
    assert s["unstable_reason"].startswith("sample 1 (t = 0.1 s): unstable: a limit cycle")

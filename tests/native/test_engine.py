"""The engines (pdnn_circuit.native.engine): the compiled runner against the numpy model.

Tolerances (docs/engines.md): both stop when ``‖λḋ‖₂ ≤ tol·ς``, on different step
sequences, so the final ``d`` of each lies within about ``tol/rate`` of the equilibrium —
they are compared at ``20·tol``; settle times are the quiescence threshold's crossing,
interpolated at each engine's step points: within 1 % (2 % with per-product multiplier
lags, whose error norm the core sums in another order); the rate fit within 2 %; the
status and the saturation report identical.
"""

from __future__ import annotations

import numpy as np
import pytest

from helpers import random_qp, require_tool
from pdnn_circuit.circuit.emulator import CircuitModel, prepare, run_model
from pdnn_circuit.loop.examples import example_problem
from pdnn_circuit.native import engine as E

TOL = 1e-6


@pytest.fixture(scope="module")
def gcc():
    return require_tool("gcc")


def _pair(qp, circuit, seed=0, **kw):
    bd = prepare(qp, circuit, seed=seed)
    model = CircuitModel(bd)
    tol = bd.quiescence_tol(TOL)
    kw.setdefault("t_max", 1e5 * bd.spec.lam)
    a = run_model(model, tol=tol, record=True, **kw)
    c = E.run_compiled(model, tol=tol, record=True, **kw)
    return bd, model, tol * bd.lvi.settle_scale, a, c


def _agree(bd, model, floor, a, c):
    assert c.status == a.status
    assert np.max(np.abs(c.d - a.d)) <= 20 * TOL * max(1.0, float(np.max(np.abs(a.d))))
    if a.status == "settled":
        # per-product multiplier lags: the core's IMEX steps sum their weighted error norm in
        # another order, which can flip a rejection near err = 1 (measured 1.1 %)
        np.testing.assert_allclose(c.settle_time, a.settle_time, rtol=0.02 if model.per_product else 0.01)
        assert model.clipped_at_rest(c.ys[-1]) == model.clipped_at_rest(a.ys[-1])
        ra, rc = a.convergence_rate(tol=floor), c.convergence_rate(tol=floor)
        if np.isfinite(ra):
            assert abs(rc / ra - 1) <= 0.02
    assert c.ys.shape[1:] == a.ys.shape[1:]  # the numpy layout: (T, B, n_states)


@pytest.mark.parametrize("circuit", ["ideal", "typical"])
def test_compiled_matches_numpy_on_paper_circle(gcc, circuit):
    _agree(*_pair(example_problem("paper-circle"), circuit))


@pytest.mark.slow
@pytest.mark.parametrize("example", ["paper-circle", "paper-lane-change"])
@pytest.mark.parametrize("circuit", ["ideal", "typical", "analog-multiplier"])
def test_compiled_matches_numpy_on_paper_qps(gcc, example, circuit):
    _agree(*_pair(example_problem(example), circuit))


@pytest.mark.slow
@pytest.mark.parametrize("seed", [1, 2, 3])
@pytest.mark.parametrize("circuit", ["ideal", "typical", "analog-multiplier"])
def test_compiled_matches_numpy_on_random_qps(gcc, seed, circuit):
    qp = random_qp(np.random.default_rng(seed), 4, 7).qp
    _agree(*_pair(qp, circuit, seed=seed))


def test_state_layout_round_trips(gcc):
    """The core's state read back into the numpy layout (per-product multiplier lags of the
    sparse analog-multiplier board included, whose absent products only the numpy model
    holds) is the numpy model's: the start from d0 is the numpy
    initial state, and the core's quiescence at every recorded point is the numpy model's
    quiescence of the recorded state."""
    qp = example_problem("paper-lane-change")
    bd = prepare(qp, "analog-multiplier", seed=0, sparse=True)
    model = CircuitModel(bd)
    assert model.per_product and E.state_index(model).size < model.n_states
    d0 = np.linspace(-0.1, 0.1, model.k)
    lam = bd.spec.lam
    run = E.run_compiled(model, tol=1e-6, t_max=3 * lam, d0=d0, record=True, stop_on_settle=False)
    np.testing.assert_allclose(run.ys[0], model.initial_state(d0), rtol=0, atol=1e-12)
    q_numpy = np.array([model.quiescence(y)[0] for y in run.ys]) / model.kappa
    np.testing.assert_allclose(run.qs[:, 0], q_numpy, rtol=1e-9, atol=1e-15)
    assert run.t[-1] == pytest.approx(3 * lam) and run.status == "t_end"


def test_batch_and_requested_times(gcc):
    qp = example_problem("paper-circle")
    bd = prepare(qp, "typical", seed=0, batch=2)
    model = CircuitModel(bd)
    lam = bd.spec.lam
    grid = np.array([1, 2, 5, 10]) * lam
    run = E.run_compiled(model, tol=1e-6, t_max=20 * lam, record=True, stop_on_settle=False, t_record=grid)
    np.testing.assert_allclose(run.t, np.r_[0.0, grid, 20 * lam])
    assert run.ys.shape == (6, 2, model.n_states) and run.qs.shape == (6, 2)
    with pytest.raises(ValueError, match="t_record"):
        E.run_compiled(model, tol=1e-6, t_max=20 * lam, record=True, t_record=grid[::-1])


def test_budgets_end_the_run(gcc):
    qp = example_problem("paper-circle")
    model = CircuitModel(prepare(qp, "typical", seed=0))
    lam = model.real.spec.lam
    run = E.run_compiled(model, tol=1e-6, t_max=1e5 * lam, max_steps=20)
    assert run.status == "max_steps" and "step budget of 20" in run.message
    run = E.run_compiled(model, tol=1e-6, t_max=2 * lam)
    assert run.status == "t_end" and run.t_reached == pytest.approx(2 * lam)


class _Inst:
    message = "a mode grows"

    def to_dict(self):
        return {"message": self.message}


class _Watch:
    """Judges the board unstable once it has run 3 λ (the contract's stub)."""

    def __init__(self, lam):
        self.lam, self.seen = lam, []

    def observe(self, t, q, d=None):
        self.seen.append((t, q.copy()))
        return _Inst() if t >= 3 * self.lam else None


def test_watch_is_called_between_chunks_and_stops_the_run(gcc):
    qp = example_problem("paper-circle")
    model = CircuitModel(prepare(qp, "typical", seed=0))
    lam = model.real.spec.lam
    w = _Watch(lam)
    run = E.run_compiled(model, tol=1e-6, t_max=1e5 * lam, watch=w)
    assert run.status == "unstable" and run.message == "a mode grows"
    ts = [t for t, _ in w.seen]
    assert ts == sorted(ts) and ts[-1] >= 3 * lam and all(q.shape == (1,) for _, q in w.seen)
    assert run.t_reached == pytest.approx(ts[-1])


def test_resolve_engine(monkeypatch):
    assert E.resolve_engine("numpy").name == "numpy"
    assert E.resolve_engine("emulator").name == "numpy"
    with pytest.raises(ValueError, match="engine"):
        E.resolve_engine("gpu")
    monkeypatch.setenv("CC", "no-such-compiler-xyz")
    eng = E.resolve_engine("auto")
    assert eng.name == "numpy" and "no-such-compiler-xyz" in eng.reason
    with pytest.raises(ValueError, match="compiled"):
        E.resolve_engine("compiled")


def test_solve_states_the_engine_and_agrees(gcc):
    from pdnn_circuit import solve

    qp = example_problem("paper-circle")
    a = solve(qp, circuit="typical", engine="numpy")
    c = solve(qp, circuit="typical")
    assert c.extra["engine"]["name"] == "compiled" and a.extra["engine"]["name"] == "numpy"
    assert a.status == c.status == "solved"
    assert np.max(np.abs(a.u - c.u)) <= 20 * TOL
    assert c.settle_time == pytest.approx(a.settle_time, rel=0.01)
    assert solve(qp).extra["engine"]["name"] == "ideal"


def _verdicts(text):
    return [ln.split("(")[0].strip() for ln in text.splitlines() if ln.startswith(("status", "verdict", "saturated"))]


@pytest.mark.parametrize("argv", [["solve", "--example", "paper-circle", "--circuit", "typical"],
                                  ["simulate", "--example", "paper-lane-change", "--circuit", "ideal"]])
def test_cli_engine_numpy_and_default_print_the_same_verdicts(gcc, solve_cli, argv):
    a = solve_cli(argv + ["--engine", "numpy"])
    b = solve_cli(argv)
    assert a.code == b.code == 0
    assert _verdicts(a.out) == _verdicts(b.out) and _verdicts(a.out)
    assert "engine       numpy" in a.out and "engine       compiled" in b.out


@pytest.mark.slow
def test_simulate_waveforms_within_the_crosscheck_tube(gcc):
    """The compiled engine's waveforms lie in the tube the cross-checks use (value band
    0.1 % of the peak, time band λ/2) around the numpy model's."""
    from pdnn_circuit.crosscheck.common import tube_violations
    from pdnn_circuit.studies.transient import simulate

    for circuit in ("typical", "analog-multiplier"):
        qp = example_problem("paper-circle")
        a = simulate(qp, circuit=circuit, engine="numpy")
        c = simulate(qp, circuit=circuit, t_end=a.t_end, engine="compiled")
        peak = float(np.max(np.abs(a.values)))
        assert tube_violations(a.t, a.values, c.t, c.values, value_tol=1e-3 * peak, time_tol=0.5 * a.lam) == 0
        assert c.status == a.status and c.saturated == a.saturated


def test_scenario_key_and_backend_carry_the_engine():
    from pdnn_circuit.loop.backends import make_backend
    from pdnn_circuit.loop.scenario import scenario_from_mapping

    sc = scenario_from_mapping({"solver": {"backend": "emulator", "engine": "numpy"}}, source="test")
    assert sc.engine == "numpy" and sc.to_dict()["engine"] == "numpy"
    with pytest.raises(ValueError, match="solver.engine"):
        scenario_from_mapping({"solver": {"engine": "gpu"}}, source="test")
    assert make_backend("emulator", engine="numpy").engine.name == "numpy"


def _per_point(model, tol, t_max, grid, *, stop_on_settle):
    """The reference the block runner keeps: one ``pdnn_k_advance`` per requested time (the
    communication points cut the core's steps exactly so), the state read after each."""
    import ctypes

    from pdnn_circuit.native.constants import KERNEL_STATE_OUTPUTS
    from pdnn_circuit.native.header import pack_inputs, parameter_values
    from pdnn_circuit.native.kernel import board_draws, load_kernel

    lib = load_kernel(model.board)
    L, dp = lib.lib, ctypes.POINTER(ctypes.c_double)
    par = np.ascontiguousarray(parameter_values(model.real.spec, model.kappa, tol * model.lvi.settle_scale, "auto"))
    inp, xi = pack_inputs(model.lvi), np.ascontiguousarray(board_draws(model.real)[0])
    msg, ts = ctypes.create_string_buffer(512), ctypes.c_double()
    h = lib.new(model.board)
    try:
        assert L.pdnn_k_set_parameters(h, par.ctypes.data_as(dp), 10**6, msg, 512) == 0
        L.pdnn_k_set_board(h, xi.ctypes.data_as(dp))
        assert L.pdnn_k_set_inputs(h, inp.ctypes.data_as(dp), msg, 512) == 0
        assert L.pdnn_k_start(h, None, msg, 512) == 0
        y, out = np.empty(E.state_index(model).size), np.empty(len(KERNEL_STATE_OUTPUTS))
        flags = 2 | (0 if stop_on_settle else 1)  # PDNN_ADVANCE_EVEN, PDNN_ADVANCE_RUN_ON
        t, rows = 0.0, []
        for t_next in np.append(grid, t_max):
            steps = int(out[3]) if rows else 0
            assert L.pdnn_k_advance(h, float(t_next - t), flags, 10**6 - steps, ctypes.byref(ts), msg, 512) == 0
            L.pdnn_k_state(h, y.ctypes.data_as(dp), out.ctypes.data_as(dp))
            rows.append((ts.value, y.copy(), out[1]))
            t = float(t_next)
            if stop_on_settle and out[4]:
                break
        return rows
    finally:
        L.pdnn_k_free(h)


@pytest.mark.parametrize("circuit,stop", [("ideal", False), ("typical", False), ("typical", True)])
def test_requested_times_are_run_in_blocks_as_point_by_point(gcc, circuit, stop, monkeypatch):
    """Requested times (thousands: a cross-check records at ngspice's points) run in blocks of
    one C call each; the states at every point are those of one pdnn_k_advance per point,
    to the last bit, whatever the block size."""
    model = CircuitModel(prepare(example_problem("paper-circle"), circuit))
    lam, tol = model.real.spec.lam, 1e-6
    grid = np.linspace(0.0, 40 * lam, 2001)[1:-1]
    runs = [E.run_compiled(model, tol=tol, t_max=40 * lam, record=True, stop_on_settle=stop, t_record=grid,
                           watch="report")]
    monkeypatch.setattr(E, "_BLOCK_MIN", 7)
    monkeypatch.setattr(E, "_BLOCK_WALL", 0.0)  # blocks of 7 points
    runs.append(E.run_compiled(model, tol=tol, t_max=40 * lam, record=True, stop_on_settle=stop, t_record=grid,
                               watch="report"))
    ref = _per_point(model, tol, 40 * lam, grid, stop_on_settle=stop)
    idx = E.state_index(model)
    for run in runs:
        assert run.status == ("settled" if stop else "t_end") and run.ys.shape[0] == len(ref) + 1
        np.testing.assert_array_equal(run.ys[1:, 0][:, idx], np.array([r[1] for r in ref]))
        np.testing.assert_array_equal(run.qs[1:, 0], np.array([r[2] for r in ref]) / model.kappa)
        if not stop:
            np.testing.assert_array_equal(run.t[1:], np.append(grid, 40 * lam))
        assert run.t_reached == ref[-1][0]
    a, b = runs
    np.testing.assert_array_equal(a.settle_time, b.settle_time)
    np.testing.assert_array_equal(a.step_t[0], b.step_t[0])
    assert (a.steps, a.rejected, a.message) == (b.steps, b.rejected, b.message)


def test_watch_takes_a_block_as_sample_by_sample():
    """InstabilityWatch.observe_many gives the verdict observe gives, at the same sample."""
    from pdnn_circuit.circuit.stability import InstabilityWatch

    model = CircuitModel(prepare(example_problem("paper-circle"), "ideal"))
    lam = model.real.spec.lam
    t = np.linspace(0.0, 400 * lam, 20001)[1:]
    q = (1e-2 * (1.5 + np.sin(2 * np.pi * t / (7 * lam))))[:, None]  # a limit cycle: q never settles
    d = np.stack([np.sin(2 * np.pi * t / (7 * lam))] * model.k, axis=1)[:, None, :]
    one, many = InstabilityWatch(model, tol=1e-6), InstabilityWatch(model, tol=1e-6)
    seen = next((i, v) for i in range(t.size) if (v := one.observe(t[i], q[i], d[i])) is not None)
    got = many.observe_many(t[:3000], q[:3000], d[:3000]) or many.observe_many(t[3000:], q[3000:], d[3000:])
    assert got[1].to_dict() == seen[1].to_dict() and got[0] + 3000 == seen[0]
    assert seen[1].kind == "limit cycle"


@pytest.mark.slow
def test_stability_check_on_the_compiled_core_agrees(gcc):
    """``solve``'s stability pre-warning runs the board's equilibrium on the engine that
    solved: the compiled core's equilibrium (to 1e-9) linearises to the numpy one's mode."""
    from pdnn_circuit.studies.design import check_problem

    qp = example_problem("paper-circle")
    a, c = (check_problem(qp, "typical", engine=e) for e in ("numpy", "compiled"))
    assert a.checked and c.checked and a.stable is c.stable is True
    assert c.lin.rate == pytest.approx(a.lin.rate, rel=1e-6) and c.lin.freq == pytest.approx(a.lin.freq, abs=1.0)

"""Honest verdicts: saturation is not a solution, settling is judged at the problem's scale,
the pre-check never calls a feasible problem infeasible, and the JSON/number surface is exact."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest
from helpers import random_qp
from hypothesis import given, settings
from hypothesis import strategies as st

from pdnn_circuit import QP, CircuitSpec, load_qp, solve
from pdnn_circuit.cli.main import main
from pdnn_circuit.core.ideal import min_tol

# optimum u* = [0, 1]; at scale 10 V/unit the limiter input of u₂ needs 10 V > rail 1 V
QP01 = QP(W=np.eye(2), c=[0.0, -1.0])
OVERSCALED = CircuitSpec(name="overscaled", rail=1.0, scale=10.0)


def run_cli(argv, capsys):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


# --------------------------------------------------------------------- saturation
def test_rail_clipped_rest_point_is_saturated_not_solved():
    sol = solve(QP01, circuit=OVERSCALED)
    assert sol.status == "saturated"
    assert not sol.solved
    assert "s[2]" in sol.extra["clipped_at_rest"]
    # the message names the nets and a scale that fits (auto: 0.5·rail / peak 1 = 0.25 V/unit)
    assert "s[2]" in sol.message and "0.25 V/unit" in sol.message
    # and the output is indeed wrong: the clipped rest point is not u* = [0, 1]
    assert abs(sol.u[1] - 1.0) > 0.5


def test_tiny_rail_is_saturated():
    sol = solve(QP01, circuit=CircuitSpec(name="tiny-rail", rail=1e-3, scale=1.0))
    assert sol.status == "saturated"


def test_auto_scaled_board_with_rails_still_solves():
    sol = solve(QP01, circuit=CircuitSpec(name="auto", rail=1.0))
    assert sol.status == "solved" and sol.extra["clipped_at_rest"] == []
    np.testing.assert_allclose(sol.u, [0.0, 1.0], atol=1e-5)


def test_limiter_input_clipped_beyond_an_inner_threshold_is_not_saturation():
    # u ≤ 0.05 is active; the limiter input of u sits at the rail, beyond the threshold
    # 0.05·κ inside the rail: the limiter output is the threshold either way
    qp = QP(W=[[1.0]], c=[-100.0], ub=[0.05])
    sol = solve(qp, circuit=CircuitSpec(name="fixed", rail=1.0, scale=1.0))
    assert sol.status == "solved", sol.message
    np.testing.assert_allclose(sol.u, [0.05], atol=1e-6)


@pytest.mark.parametrize("circuit", [CircuitSpec(name="r1", rail=1.0, scale=1.0), OVERSCALED])
@pytest.mark.parametrize("qp", [QP(W=[[1.0]], c=[0.0], E=[[1.0], [-1.0]], b=[-1.0, -1.0]),
                                QP(W=[[0.0]], c=[-1.0])], ids=["infeasible", "unbounded"])
def test_no_check_never_solves_an_infeasible_or_unbounded_qp(qp, circuit):
    sol = solve(qp, circuit=circuit, check=False, max_wall=10.0)
    assert sol.status in ("saturated", "not_settled")


def test_cli_saturated_exit_code(tmp_path, capsys):
    path = tmp_path / "qp.npz"
    QP01.to_npz(path)
    toml = tmp_path / "overscaled.toml"
    toml.write_text("[signals]\nrail = 1.0\nscale = 10.0\n")
    code, out, _ = run_cli(["solve", path, "--circuit", toml, "--json"], capsys)
    obj = json.loads(out)
    assert code == 3 and obj["status"] == "saturated" and "s[2]" in obj["clipped_at_rest"]


def test_closed_loop_counts_saturated_samples_as_failed():
    from pdnn_circuit.loop.cosim import run_closed_loop
    from pdnn_circuit.loop.trajectory import Circle

    res = run_closed_loop(Circle(), duration=0.3, pose0=(2.05, -0.02, 1.5), solver="emulator",
                          circuit=CircuitSpec(name="overscaled", rail=1.0, scale=100.0))
    s = res.summary()
    assert s["saturated_steps"] > 0
    assert s["failed_steps"] >= s["saturated_steps"]
    assert set(res.log["status"]) <= {"saturated", "solved", "not_settled"}
    assert "saturated" in set(res.log["status"])


def test_rest_status_of_a_clean_board_is_solved():
    from pdnn_circuit.loop.backends.base import rest_status
    from pdnn_circuit.circuit.emulator import prepare, program

    lvi = QP01.to_lvi()
    board = prepare(lvi, CircuitSpec(name="auto", rail=1.0))
    real, kappa = board.real, board.kappa
    model = program(real, lvi, kappa)
    assert rest_status(model, np.array([0.0, 1.0]), True) == ("solved", [])
    assert rest_status(model, np.array([0.0, 1.0]), False) == ("not_settled", [])
    status, clipped = rest_status(model, np.array([0.0, 1.0 / kappa]), True)  # d₂ at the rail
    assert status == "saturated" and "d[2]" in clipped


# ------------------------------------------------------------- scale-aware settling
TINY = QP(W=1e-7 * np.eye(2), c=-1e-7 * np.array([1.0, 2.0]))  # optimum [1, 2]


def test_tiny_data_is_not_solved_at_the_start():
    sol = solve(TINY)
    if sol.status == "solved":
        np.testing.assert_allclose(sol.u, [1.0, 2.0], rtol=1e-4)
    else:
        assert sol.status == "not_settled"
    assert not (sol.solved and np.allclose(sol.u, 0.0))


def test_tiny_data_preconditioned_is_solved_at_the_optimum():
    sol = solve(TINY, precondition=True)
    assert sol.status == "solved"
    np.testing.assert_allclose(sol.u, [1.0, 2.0], rtol=1e-5)


def test_settle_scale_is_one_for_unit_data_and_relative_for_small_data():
    assert QP01.to_lvi().settle_scale == 1.0
    assert TINY.to_lvi().settle_scale == pytest.approx(2e-7)


def test_tol_below_double_precision_is_refused(capsys):
    lvi = QP01.to_lvi()
    with pytest.raises(ValueError, match="tol"):
        solve(QP01, tol=min_tol(lvi) / 2)
    assert solve(QP01, tol=min_tol(lvi) * 2).status in ("solved", "not_settled")


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 10_000), exp=st.integers(-8, 8))
def test_solved_implies_residual_below_tol(seed, exp):
    rng = np.random.default_rng(seed)
    qp = random_qp(rng, n=3, m=2).qp
    s = 10.0 ** exp
    scaled = QP(W=s * qp.W, c=s * qp.c, E=qp.E, b=qp.b, lb=qp.lb, ub=qp.ub)
    if 1e-7 < min_tol(scaled.to_lvi()):
        with pytest.raises(ValueError, match="tol"):
            solve(scaled, tol=1e-7)
        return
    sol = solve(scaled, tol=1e-7, max_wall=5.0)
    if sol.status == "solved":
        assert sol.residual <= 1e-7


# ------------------------------------------------------------------- pre-check
@pytest.mark.parametrize("big", [1e15, 1e100, 1e300])
def test_badly_scaled_feasible_rows_are_feasible(big):
    qp = QP(W=np.eye(2), c=[0.0, 0.0], E=[[big, 1.0]], b=[1.0])
    assert qp.check_feasibility().status == "feasible"
    sol = solve(qp, precondition=True)  # rows of 1e300 overflow ‖M‖² unless equilibrated
    assert sol.status == "solved", sol.message
    np.testing.assert_allclose(sol.u, [0.0, 0.0], atol=1e-6)


@pytest.mark.parametrize("big", [1.0, 1e15, 1e300])
def test_badly_scaled_infeasible_rows_stay_infeasible(big):
    qp = QP(W=np.eye(1), c=[0.0], E=[[big], [-big]], b=[-big, -big])  # u ≤ −1 and u ≥ 1
    assert qp.check_feasibility().status == "infeasible"


# ------------------------------------------------------------------ input surface
@pytest.mark.parametrize("key", ["W", "c"])
def test_complex_arrays_are_refused(tmp_path, capsys, key):
    arrays = {"W": np.eye(2), "c": np.ones(2)}
    arrays[key] = arrays[key] * (1 + 0.5j)
    path = tmp_path / "cplx.npz"
    np.savez(path, **arrays)
    with pytest.raises(ValueError, match=f"{key}: complex"):
        load_qp(path)
    code, out, err = run_cli(["solve", path, "--json"], capsys)
    assert code == 2 and out == "" and "complex" in err and "Traceback" not in err


def test_complex_values_in_the_api_are_refused():
    with pytest.raises(ValueError, match="c: complex"):
        QP(W=np.eye(1), c=[1 + 1j])


def test_objective_includes_the_npz_constant(tmp_path, capsys):
    path = tmp_path / "const.npz"
    np.savez(path, W=np.eye(2), c=[1.0, 1.0], constant=5.0)
    qp = load_qp(path)
    assert qp.constant == 5.0
    code, out, _ = run_cli(["solve", path, "--json", "--tol", "1e-9"], capsys)
    obj = json.loads(out)
    assert code == 0
    assert obj["objective"] == pytest.approx(-1.0 + 5.0, abs=1e-8)
    copy = tmp_path / "copy.npz"
    qp.to_npz(copy)
    assert load_qp(copy).constant == 5.0


def test_json_stdout_holds_only_the_object_when_a_library_prints():
    # a library printing at the C level (as LAPACK's DLASCL does) and through print()
    code = textwrap.dedent("""
        import os, sys
        import pdnn_circuit.circuit.solve as pdnn
        real = pdnn.solve
        def noisy(*a, **k):
            os.write(1, b" ** On entry to DLASCL parameter number  4 had an illegal value\\n")
            print("a banner")
            return real(*a, **k)
        pdnn.solve = noisy
        from pdnn_circuit.cli.main import main
        sys.exit(main(["solve", "--example", "paper-circle", "--json"]))
    """)
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120,
                          env=dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path)))
    assert proc.returncode == 0, proc.stderr
    obj = json.loads(proc.stdout)
    assert obj["status"] == "solved"
    assert "DLASCL" in proc.stderr and "a banner" in proc.stderr


def test_wall_time_excludes_the_pre_check(monkeypatch):
    real = QP.check_feasibility

    def slow(self):
        time.sleep(0.5)
        return real(self)

    monkeypatch.setattr(QP, "check_feasibility", slow)
    sol = solve(QP01)
    assert sol.status == "solved"
    assert sol.extra["pre_check_time_s"] >= 0.5
    assert sol.wall_time < 0.4


@pytest.mark.parametrize("engine", ["emulator", "kernel"])
def test_monte_carlo_counts_saturated_boards_apart(engine):
    from pdnn_circuit import monte_carlo

    if engine == "kernel":
        from helpers import require_tool

        require_tool("gcc")
    over = CircuitSpec(name="overscaled", rail=1.0, scale=10.0, mul_gain_tol=0.01)
    r = monte_carlo(QP01, circuit=over, samples=3, engine=engine, progress=False)
    assert r.saturated.all() and not r.settled.any()
    assert r.to_dict()["saturated_count"] == 3
    ok = monte_carlo(QP01, circuit="typical", samples=3, engine=engine, progress=False)
    assert ok.settled.all() and not ok.saturated.any()


def test_fmu_closed_loop_reports_saturated_samples():
    from helpers import require_tool

    from pdnn_circuit.loop.cosim import run_closed_loop
    from pdnn_circuit.loop.trajectory import Circle

    require_tool("gcc")
    res = run_closed_loop(Circle(), duration=0.2, pose0=(2.05, -0.02, 1.5), solver="fmu",
                          circuit=CircuitSpec(name="overscaled", rail=1.0, scale=100.0))
    s = res.summary()
    assert s["saturated_steps"] > 0 and s["failed_steps"] >= s["saturated_steps"]


def test_huge_npz_is_refused_from_its_headers(tmp_path, capsys):
    # a small file whose W header claims 12000 × 12000 (1.15 GB): refused before loading
    import io
    import zipfile

    path = tmp_path / "huge.npz"
    with zipfile.ZipFile(path, "w") as zf:
        for key, shape in (("W", (12000, 12000)), ("c", (12000,))):
            buf = io.BytesIO()
            np.lib.format.write_array_header_1_0(
                buf, {"descr": "<f8", "fortran_order": False, "shape": shape})
            zf.writestr(key + ".npy", buf.getvalue())
    t0 = time.perf_counter()
    code, out, err = run_cli(["solve", path], capsys)
    assert code == 2 and "MAX_K" in err and "PDNN_LIMIT_MAX_K" in err
    assert time.perf_counter() - t0 < 5.0
    with pytest.raises(ValueError, match="MAX_K"):
        QP(W=np.eye(2001), c=np.zeros(2001))


def test_max_wall_bounds_the_whole_solve_including_the_stability_diagnosis():
    # an infeasible QP on a board with summer poles: the run ends on the wall budget, and
    # the pole-stability diagnosis that follows a non-settling run shares that budget
    qp = QP(W=[[1.0]], c=[0.0], E=[[1.0], [-1.0]], b=[-1.0, -1.0])
    solve(qp, circuit="typical", check=False, max_wall=0.01)  # the compiled core of this size built (not timed)
    t0 = time.perf_counter()
    sol = solve(qp, circuit="typical", check=False, max_wall=2.0)
    assert sol.status == "not_settled"
    assert time.perf_counter() - t0 < 10.0


def test_realtime_margin_is_not_claimed_when_a_sample_failed():
    from pdnn_circuit.loop.cosim import run_closed_loop
    from pdnn_circuit.loop.trajectory import Circle

    res = run_closed_loop(Circle(), duration=0.2, pose0=(2.05, -0.02, 1.5), solver="emulator",
                          circuit=CircuitSpec(name="overscaled", rail=1.0, scale=100.0))
    s = res.summary()
    assert s["failed_steps"] > 0
    assert np.isnan(s["realtime_margin"])
    ok = run_closed_loop(Circle(), duration=0.2, pose0=(2.05, -0.02, 1.5), solver="emulator").summary()
    assert ok["failed_steps"] == 0 and ok["realtime_margin"] > 1


def test_saturated_at_rest_agrees_with_clipped_at_rest_board_by_board():
    from pdnn_circuit.circuit.emulator import prepare, program

    qp = QP(W=[[2.0, 0.5], [0.5, 1.0]], c=[-1.0, 0.5], E=[[1.0, 1.0]], b=[0.5], lb=[-1, -1], ub=[1, 1])
    model = program(prepare(qp, "typical", seed=3, batch=6))
    rail = model.real.spec.rail
    rng = np.random.default_rng(0)
    y = model.initial_state(rng.uniform(-0.3, 0.3, size=(6, model.k)))
    y[1, 0] = rail            # an integrator at the rail
    y[3, :model.k] *= 200.0   # nets far beyond the rails (clipped)
    per_board = [bool(model.clipped_at_rest(y, b)) for b in range(6)]
    assert per_board[1] and per_board[3] and not all(per_board)
    np.testing.assert_array_equal(model.saturated_at_rest(y), per_board)
    only = np.array([True, False, True, False, False, False])
    np.testing.assert_array_equal(model.saturated_at_rest(y, boards=only), np.array(per_board) & only)

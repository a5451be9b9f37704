"""CLI of the closed loop (cosim, scenario files, CSV trajectories)."""

import json
import math

import numpy as np
import pytest

from pdnn_circuit.cli.main import main
from pdnn_circuit.loop.cosim import run_closed_loop
from pdnn_circuit.loop.scenario import default_scenario_path, load_scenario
from pdnn_circuit.loop.trajectory import Circle, CsvTrajectory


def _run(capsys, argv):
    code = main(argv)
    out, err = capsys.readouterr()
    return code, out, err


def test_cosim_json_contract(capsys, tmp_path):
    code, out, err = _run(capsys, ["cosim", "--solver", "emulator", "--duration", "2", "--out",
                                   str(tmp_path), "--json"])
    assert code == 0, err
    s = json.loads(out)
    for key in ("steps", "rms_position_error_m", "max_position_error_m", "final_position_error_m",
                "max_abs_heading_error_rad", "max_constraint_violation", "infeasible_steps",
                "max_settle_time_s", "sample_time_s", "realtime_margin", "min_convergence_rate_per_s",
                "wall_time_s", "wall_per_step_s"):
        assert key in s, key
    assert s["steps"] == 20 and s["sample_time_s"] == 0.1
    assert s["realtime_margin"] == pytest.approx(0.1 / s["max_settle_time_s"])
    for name in ("log.csv", "summary.md", "path.png", "errors.png", "inputs.png", "convergence.png"):
        assert (tmp_path / name).stat().st_size > 0, name
    assert err == ""  # progress is off under --json


@pytest.mark.parametrize("body,key", [
    ('duration = -1\n', "duration"),
    ('bogus = 1\n', "bogus"),
    ('[trajectory]\nkind = "spiral"\n', "trajectory.kind"),
    ('[trajectory]\nkind = "circle"\nradiuss = 2\n', "trajectory.radiuss"),
    ('[mpc]\nN = 2\nNu = 3\n', "Nu"),
    ('[mpc]\nhorizon = 3\n', "mpc.horizon"),
    ('[solver]\nbackend = "cvx"\n', "solver.backend"),
    ('[initial_pose]\nz = 1\n', "initial_pose.z"),
    ('[circuit]\npreset = "typical"\n[circuit.summer]\ngainn = 1\n', "summer.gainn"),
    ('[circuit]\n[circuit.integrator]\nlam = -1\n', "integrator.lam"),
])
def test_bad_scenarios_exit_2_naming_the_key(capsys, tmp_path, body, key):
    path = tmp_path / "bad.toml"
    path.write_text(body)
    code, out, err = _run(capsys, ["cosim", str(path), "--solver", "osqp", "--json"])
    assert code == 2
    assert key in err and "Traceback" not in err and len(err.strip().splitlines()) == 1
    assert out == ""


def test_builtin_scenarios_load():
    for name in ("paper_circle", "paper_lane_change", "paper_circle_typical", "figure_eight"):
        sc = load_scenario(default_scenario_path(name))
        assert sc.duration > 0
    assert load_scenario(default_scenario_path("paper_circle_typical")).circuit.name == "typical"


def test_csv_trajectory_equals_builtin_circle(tmp_path):
    circ = Circle()
    t = np.arange(0.0, 12.0 + 1e-9, 0.05)
    rows = [circ.derivatives(ti)[:2] for ti in t]
    path = tmp_path / "circle.csv"
    path.write_text("t,x,y\n" + "".join(f"{ti:.17g},{x:.17g},{y:.17g}\n" for ti, (x, y) in zip(t, rows)))
    kw = dict(duration=10.0, pose0=(2.3, -0.2, 1.5), solver="osqp")
    a = run_closed_loop(CsvTrajectory.from_file(path), **kw).log
    b = run_closed_loop(circ, **kw).log
    # A not-a-knot cubic spline through samples h = 0.05 s apart reproduces the circle's
    # velocity to ~R w⁴ h³ and acceleration to ~R w⁴ h² (≈ 2e-5); over 100 samples the
    # poses then differ by well under a millimetre.
    for c in ("x", "y", "theta"):
        assert np.max(np.abs(a[c] - b[c])) < 1e-3


def test_csv_trajectory_bad_files(tmp_path):
    p = tmp_path / "a.csv"
    p.write_text("t,x\n0,1\n")
    with pytest.raises(ValueError, match="lacks column"):
        CsvTrajectory.from_file(p)
    p.write_text("t,x,y\n0,0,0\n1,1,1\n0.5,2,2\n3,3,3\n")
    with pytest.raises(ValueError, match="increasing"):
        CsvTrajectory.from_file(p)


@pytest.mark.slow
@pytest.mark.parametrize("name,shrink", [("paper_circle", 0.5), ("paper_lane_change", 0.8),
                                         ("figure_eight", 0.05)])
def test_tracking_converges_from_offset_start(name, shrink):
    # The paper's N = 3 (0.3 s look-ahead) with |Δu| ≤ 0.1 corrects a lateral offset
    # slowly (≈ 1 % per second on the circle); the figure-eight scenario's N = 10, Nu = 3
    # converges to millimetres. The factors are what each horizon achieves.
    sc = load_scenario(default_scenario_path(name))
    r = run_closed_loop(sc.make_trajectory(), duration=sc.duration, config=sc.mpc, pose0=sc.pose0,
                        solver="osqp")
    pe = r.position_error()
    assert pe[-1] < shrink * pe[0]
    assert np.all(np.diff(pe[len(pe) // 4:]) < 1e-3)  # no growth after the first quarter


def test_trajectory_flag_starts_on_the_new_reference(capsys, tmp_path):
    # the default scenario's pose belongs to the circle; another reference starts on itself
    code, out, err = _run(capsys, ["cosim", "--trajectory", "lane_change", "--duration", "1", "--solver",
                                   "osqp", "--out", str(tmp_path), "--no-figures", "--json"])
    assert code == 0, err
    s = json.loads(out)
    assert s["scenario"]["name"] == "cosim_lane_change"
    assert s["infeasible_steps"] == 0 and s["max_position_error_m"] < 0.05
    code, out, _ = _run(capsys, ["cosim", "--trajectory", "lane_change", "--x0", "0", "--y0", "-0.3",
                                 "--theta0", "0", "--duration", "1", "--solver", "osqp", "--out",
                                 str(tmp_path), "--no-figures", "--json"])
    assert json.loads(out)["scenario"]["pose0"] == [0.0, -0.3, 0.0]


# ------------------------------------------------------------------ reproduce: the horizons
def test_reproduce_shows_the_paper_horizon_beside_n10_and_n20(solve_cli, tmp_path, monkeypatch):
    """reproduce runs the circle at N = 10 and N = 20 with the circuit and OSQP beside the
    paper's N = 3 and tabulates one row per horizon (the runs are short stand-ins: OSQP for
    every backend, 0.3 s, so the circuit rows equal OSQP's and the difference is 0)."""
    import pdnn_circuit.cli.loop as cl

    ran = []

    def run(sc, *, solver=None, progress=False):
        ran.append((sc.name, solver))
        return run_closed_loop(sc.make_trajectory(), duration=0.3, config=sc.mpc, pose0=sc.pose0, solver="osqp")

    monkeypatch.setattr(cl, "run_scenario", run)
    monkeypatch.setattr(cl, "write_outputs", lambda *a, **k: {})
    from helpers import require

    require("osqp")
    r = solve_cli(["reproduce", "--no-typical", "--out", tmp_path, "--json"])
    assert r.code == 0, r.err
    d = json.loads(r.out)
    assert ("circle_N10", "fmu") in ran and ("circle_N10", "osqp") in ran and ("circle_N20", "fmu") in ran
    hs = d["horizons"]
    assert [(h["N"], h["Nu"], h["k"]) for h in hs] == [(3, 2, 30), (10, 5, 90), (20, 10, 180)]
    for h in hs:
        assert h["failed_steps"] == 0 and h["max_position_difference_to_osqp_m"] == 0.0
        assert h["rms_position_error_m"] > 0
    labels = [row["experiment"] for row in d["rows"]]
    assert "circle, N = 10, N_u = 5" in labels and "circle, N = 20, N_u = 10" in labels
    md = (tmp_path / "summary.md").read_text()
    assert "| N | N_u | k |" in md and "| 20 | 10 | 180 |" in md and "![horizons](horizons.png)" in md
    assert (tmp_path / "horizons.png").read_bytes().startswith(b"\x89PNG")
    ran.clear()
    r = solve_cli(["reproduce", "--no-typical", "--no-horizons", "--out", tmp_path / "short", "--json"])
    assert r.code == 0 and json.loads(r.out)["horizons"] == []
    assert not {name for name, _ in ran} & {"circle_N10", "circle_N20"}
    assert "| N | N_u | k |" not in (tmp_path / "short" / "summary.md").read_text()
    r = solve_cli(["reproduce", "--no-typical", "--out", tmp_path / "text"])
    assert r.code == 0 and "| 10 | 5 | 90 |" in r.out  # the printed summary has the horizons too

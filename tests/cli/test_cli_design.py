"""``pdnn-circuit design`` and the stability warnings of solve, export-fmu and cosim.

The scenario is a 0.2 s lane change with N = N_u = 1 (k = 12: quick); on the
analog-multiplier board (scaled programming) its lambda_c is about 0.78 µs.
"""

import json

import pytest

from helpers import require_tool

LANE = """\
name = "lane_short"
duration = 0.2

[trajectory]
kind = "lane_change"
speed = 0.5
height = 2.0
steepness = 2.0
center = 2.0

[initial_pose]
x = 0.0
y = -0.3
theta = 0.0

[mpc]
N = 1
Nu = 1
q = 5.0
r = 1.0

[solver]
backend = "emulator"

[circuit]
preset = "ideal"
seed = 0
"""


@pytest.fixture(scope="module")
def scenario(tmp_path_factory):
    path = tmp_path_factory.mktemp("design") / "lane_short.toml"
    path.write_text(LANE)
    return path


def test_design_json_shape(solve_cli, scenario):
    r = solve_cli(["design", "--circuit", "analog-multiplier", "--scenario", scenario, "--no-verify",
                   "--check-lambda", "1e-6", "--json"])
    assert r.code == 0, r.err
    d = json.loads(r.out)
    for key in ("ok", "reason", "lambda_s", "lambda_c", "margin", "margin_definition", "rtol", "lambda_range_s",
                "limited_by", "samples", "least_stable", "critical", "limit", "tried", "checks", "closed_loop",
                "cross_check", "spec_lambda_s", "spec_lambda_stable", "scenario", "circuit", "seed"):
        assert key in d, key
    assert d["ok"] and d["samples"] == 2 and d["limited_by"] == "stability"
    assert d["lambda_s"] == pytest.approx(2 * d["lambda_c"])
    assert 3e-7 < d["lambda_c"] < 1e-4
    assert {"sample", "t_s", "rate_per_lambda", "rate_per_s", "frequency_Hz", "stable"} <= set(d["least_stable"])
    # the paper's λ: between lambda_c and lambda_s, stable without the margin
    assert d["checks"][0]["lambda"] == 1e-6 and d["checks"][0]["stable"] is True
    assert d["checks"][0]["with_margin"] is False
    assert d["closed_loop"] is None
    assert d["critical"]["stable"] and d["critical"]["frequency_Hz"] > 0  # an oscillatory mode limits λ
    assert d["cross_check"]["agrees"]


@pytest.mark.parametrize("flags, why", [
    (["--lambda-max", "6e-7"], "no λ up to lambda_max"),  # lambda_c ≈ 0.78e-6 s
    (["--lambda-max", "1.2e-6"], "exceeds lambda_max"),
])
def test_design_exit_3_with_the_reason(solve_cli, scenario, flags, why):
    r = solve_cli(["design", "--circuit", "analog-multiplier", "--scenario", scenario, "--no-verify", *flags])
    assert r.code == 3, r.err
    assert "no design" in r.out and why in r.out


def test_design_ideal_any_lambda(solve_cli, scenario):
    r = solve_cli(["design", "--circuit", "ideal", "--scenario", scenario, "--no-verify", "--json"])
    assert r.code == 0, r.err
    d = json.loads(r.out)
    assert d["limited_by"] == "no_lags" and d["ok"]


@pytest.mark.parametrize("argv, flag", [
    (["--circuit", "typical", "--margin", "-1"], "--margin"),
    (["--circuit", "typical", "--lambda-min", "1e-3", "--lambda-max", "1e-6"], "--lambda-min"),
    (["--circuit", "typical", "--rtol", "2"], "--rtol"),
    (["--scenario", "x.toml"], "--circuit"),
])
def test_design_usage_errors(solve_cli, scenario, argv, flag):
    if "--scenario" not in argv:
        argv = argv + ["--scenario", str(scenario)]
    r = solve_cli(["design", *argv])
    assert r.code == 2
    assert flag in r.err and "Traceback" not in r.err


@pytest.mark.slow
def test_design_verifies_the_closed_loop(solve_cli, scenario):
    r = solve_cli(["design", "--circuit", "analog-multiplier", "--scenario", scenario, "--json"])
    assert r.code == 0, r.err
    v = json.loads(r.out)["closed_loop"]
    assert v["failed_steps"] == 0 and v["realtime_margin"] > 1
    assert v["max_settle_time_s"] > 0 and v["backend"] == "emulator"


# ------------------------------------------------------------------ warnings
def test_solve_warns_at_an_unstable_lambda(solve_cli):
    r = solve_cli(["solve", "--example", "paper-lane-change", "--circuit", "analog-multiplier", "--lambda", "1e-6",
                   "--max-wall", "1", "--json"])
    d = json.loads(r.out)
    assert len(d["warnings"]) == 1 and "unstable" in d["warnings"][0]
    assert "unstable" in r.err


def test_solve_no_warning_when_stable_or_ideal(solve_cli):
    r = solve_cli(["solve", "--example", "paper-circle", "--json"])
    assert r.code == 0 and json.loads(r.out)["warnings"] == []
    r = solve_cli(["solve", "--example", "paper-lane-change", "--circuit", "analog-multiplier", "--lambda", "3e-5",
                   "--json"])
    assert json.loads(r.out)["warnings"] == [], r.err


def test_export_fmu_warns(solve_cli, tmp_path):
    require_tool("gcc")
    r = solve_cli(["export-fmu", "--example", "paper-lane-change", "--circuit", "analog-multiplier",
                   "--lambda", "1e-6", "-o", tmp_path / "a.fmu", "--json"])
    assert r.code == 0, r.err
    d = json.loads(r.out)
    assert len(d["warnings"]) == 1 and "unstable" in d["warnings"][0]


def test_cosim_digital_has_no_warnings(solve_cli, tmp_path):
    r = solve_cli(["cosim", "--solver", "osqp", "--duration", "0.2", "--no-figures", "--out", tmp_path, "--json"])
    if r.code == 2 and "osqp" in r.err:
        pytest.skip("osqp not installed")
    assert json.loads(r.out)["warnings"] == []


@pytest.mark.slow
def test_cosim_warns_at_an_unstable_lambda(solve_cli, tmp_path, scenario):
    spec = tmp_path / "am05us.toml"
    spec.write_text('preset = "analog-multiplier"\nname = "am05us"\n[integrator]\nlam = 5e-7\n')
    r = solve_cli(["cosim", str(scenario), "--circuit", spec, "--duration", "0.1", "--no-figures",
                   "--out", tmp_path / "o", "--json"])
    d = json.loads(r.out)
    assert len(d["warnings"]) == 1 and "first sample" in d["warnings"][0]


# ------------------------------------------------------------------ reproduce
def test_reproduce_adds_the_designed_runs(solve_cli, tmp_path, monkeypatch):
    """reproduce runs the circle and lane change on analog-multiplier at the designed λ
    (here the design and the runs are stand-ins: the plumbing, rows and labels)."""
    from dataclasses import replace

    import pdnn_circuit.cli.loop as cl
    import pdnn_circuit.studies.design as design
    from pdnn_circuit.circuit.spec import get_spec
    from pdnn_circuit.loop.scenario import default_scenario_path, load_scenario

    short = load_scenario(default_scenario_path("paper_circle")).with_(duration=0.2, solver="slsqp")
    res = cl.run_scenario(short)
    ran = []

    def fake_run(sc, solver=None, progress=False):
        ran.append((sc.name, sc.circuit.name, sc.circuit.lam, solver))
        return res

    class Fake:
        ok, lambda_s, reason, unsolved = True, 2.5e-5, "", []

    def fake_design(sc, circuit, progress=False):
        if sc.name == "paper_lane_change":
            return None, type("R", (), {"ok": False, "reason": "no λ up to lambda_max", "lambda_s": None})()
        return replace(sc, name=sc.name + "_am", circuit=get_spec(circuit).with_(lam=2.5e-5)), Fake()

    monkeypatch.setattr(cl, "run_scenario", fake_run)
    monkeypatch.setattr(cl, "write_outputs", lambda *a, **k: {})  # no figures: the rows are the point
    monkeypatch.setattr(design, "designed_scenario", fake_design)
    r = solve_cli(["reproduce", "--out", tmp_path, "--json"])
    assert r.code == 3  # the lane change has no designed λ
    rows = json.loads(r.out)["rows"]
    am = [row for row in rows if "analog-multiplier" in row["experiment"]]
    assert len(am) == 2
    assert am[0]["experiment"] == "circle, analog-multiplier at designed λ = 2.5e-05 s" and am[0]["lambda_s"] == 2.5e-5
    assert "no λ designed (no λ up to lambda_max)" in am[1]["experiment"]
    assert ("paper_circle_am", "analog-multiplier", 2.5e-5, "fmu") in ran
    assert "designed λ = 2.5e-05 s" in (tmp_path / "summary.md").read_text()
    r = solve_cli(["reproduce", "--out", tmp_path, "--no-analog-multiplier", "--json"])
    assert not [row for row in json.loads(r.out)["rows"] if "analog-multiplier" in row["experiment"]]


def test_design_exit_3_when_the_loop_gives_no_samples(solve_cli, scenario):
    r = solve_cli(["design", "--circuit", "analog-multiplier", "--scenario", scenario, "--no-verify",
                   "--max-wall", "1e-6", "--json"])
    assert r.code == 3, r.err
    d = json.loads(r.out)
    assert not d["ok"] and d["limited_by"] == "samples" and "wall-time budget" in d["reason"]

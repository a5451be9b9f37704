"""``pdnn-circuit montecarlo --scenario``: the closed-loop mode's JSON, outputs, flag
validation (exit 2, one line naming the flag) and exit 3 for boards that could not be judged."""

from __future__ import annotations

import csv
import json

import pytest

from pdnn_circuit.circuit.spec import PRESETS
from pdnn_circuit.loop.backends.emulator import EmulatorBackend

INF = float("inf")
FAST = PRESETS["typical"].with_(gbw=INF, int_gbw=INF, mul_bandwidth=INF, name="typical-fast")


@pytest.fixture
def fast_toml(tmp_path):
    path = tmp_path / "fast.toml"
    path.write_text(FAST.to_toml())
    return path


def one_error_line(res, *needles):
    assert res.code == 2, (res.code, res.out[-500:], res.err[-2000:])
    lines = res.err.strip().splitlines()
    assert len(lines) == 1, res.err
    assert "Traceback" not in res.err and res.out == ""
    for needle in needles:
        assert needle.lower() in lines[0].lower(), (needle, lines[0])


def test_json_shape_and_outputs(solve_cli, fast_toml, tmp_path):
    out = tmp_path / "mc"
    r = solve_cli(["montecarlo", "--scenario", "paper_circle", "--circuit", fast_toml, "--boards", "2",
                   "--duration", "0.2", "--target", "1", "--seed", "2", "--no-reference", "--out", out, "--json"])
    assert r.code == 0, r.err
    d = json.loads(r.out)
    for key in ("scenario", "boards", "seed", "metric", "target_m", "ok_count", "failed_count", "error_count",
                "pass_count", "yield", "yield_interval", "distribution", "reference", "failures", "rows",
                "outputs", "wall_time_s"):
        assert key in d, key
    assert (d["boards"], d["seed"], d["metric"], d["target_m"]) == (2, 2, "rms", 1.0)
    assert d["scenario"]["circuit"] == "typical-fast" and d["scenario"]["duration"] == 0.2
    assert d["yield"] == 1.0 and d["pass_count"] == 2 and d["failures"] == [] and d["reference"] is None
    assert set(d["yield_interval"]) == {"low", "high", "confidence", "method"}
    assert set(d["distribution"]["rms_position_error_m"]) >= {"n", "p50", "p95", "max"}
    assert [row["board"] for row in d["rows"]] == [0, 1]
    with open(d["outputs"]["boards"], newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert [int(x["board"]) for x in rows] == [0, 1] and all(x["status"] == "ok" for x in rows)
    assert float(rows[1]["rms_position_error_m"]) == pytest.approx(d["rows"][1]["rms_position_error_m"], rel=1e-9)
    assert (out / "tracking_error.png").stat().st_size > 5000
    assert "tracking_error.png" in (out / "summary.md").read_text()
    assert r.err == ""  # no progress with --json


def test_text_and_progress(solve_cli, fast_toml, tmp_path):
    r = solve_cli(["montecarlo", "--scenario", "paper_circle", "--circuit", fast_toml, "--boards", "1",
                   "--duration", "0.1", "--target", "0.5", "--metric", "max", "--interval", "wilson",
                   "--no-reference", "--out", tmp_path / "o", "--progress"])
    assert r.code == 0, r.err
    assert "[1/1] board 0:" in r.err
    assert "yield        1/1" in r.out and "wilson" in r.out and "max error" in r.out


def test_prediction_sets_the_scenarios_mpc(solve_cli, fast_toml, tmp_path):
    r = solve_cli(["montecarlo", "--scenario", "paper_circle", "--circuit", fast_toml, "--boards", "1",
                   "--duration", "0.1", "--prediction", "paper", "--no-reference", "--out", tmp_path / "o", "--json"])
    assert r.code == 0, r.err
    assert json.loads(r.out)["scenario"]["mpc"]["prediction"] == "paper"


def test_unjudged_board_exits_3_and_says_why(solve_cli, fast_toml, tmp_path, monkeypatch):
    solve = EmulatorBackend.solve

    def broken(self, problem, record=None):
        if self.board == 1:
            raise RuntimeError("probe lost")
        return solve(self, problem, record)

    monkeypatch.setattr(EmulatorBackend, "solve", broken)
    r = solve_cli(["montecarlo", "--scenario", "paper_circle", "--circuit", fast_toml, "--boards", "2",
                   "--duration", "0.1", "--target", "1", "--no-reference", "--out", tmp_path / "o", "--json"])
    assert r.code == 3, r.err
    d = json.loads(r.out)
    assert d["error_count"] == 1 and d["pass_count"] == 1 and d["yield"] == 0.5
    assert d["failures"] == [{"board": 1, "status": "error", "reason": "RuntimeError: probe lost"}]
    assert "1 of 2 boards could not be judged" in r.err and "probe lost" in r.err


@pytest.mark.parametrize("argv,needles", [
    (["--boards", "0"], ["--boards"]),
    (["--boards", "x"], ["--boards"]),
    (["--boards", "20000"], ["--boards", "MAX_BOARDS"]),
    (["--target", "-1"], ["--target"]),
    (["--target", "0"], ["--target"]),
    (["--target", "nan"], ["--target"]),
    (["--confidence", "1"], ["--confidence"]),
    (["--confidence", "0"], ["--confidence"]),
    (["--metric", "mean"], ["--metric"]),
    (["--interval", "normal"], ["--interval"]),
    (["--duration", "-1"], ["--duration"]),
    (["--duration", "1e9"], ["--duration", "MAX_COSIM_SAMPLES"]),
    (["--seed", "-1"], ["--seed"]),
    (["--samples", "10"], ["--samples", "QP mode"]),
    (["--chunk", "10"], ["--chunk"]),
    (["--engine", "kernel"], ["--engine"]),
    (["--example", "paper-circle"], ["--example"]),
    (["--N", "4"], ["--N"]),
    (["--plot", "x.png"], ["--plot"]),
    (["--sparse"], ["--sparse"]),
    (["--out", "/nonexistent-folder/mc"], ["--out"]),
])
def test_closed_loop_flags_are_validated(solve_cli, argv, needles):
    one_error_line(solve_cli(["montecarlo", "--scenario", "paper_circle", "--no-reference"] + argv), *needles)


@pytest.mark.parametrize("scenario,needle", [("no_such_scenario", "built-in"), ("missing.toml", "no such file")])
def test_unknown_scenario(solve_cli, scenario, needle):
    one_error_line(solve_cli(["montecarlo", "--scenario", scenario]), "--scenario", needle)


def test_bad_scenario_file_names_the_key(solve_cli, tmp_path):
    p = tmp_path / "bad.toml"
    p.write_text('name = "bad"\nduration = 1.0\n[mpc]\nNx = 3\n')
    one_error_line(solve_cli(["montecarlo", "--scenario", p]), "mpc.Nx")


@pytest.mark.parametrize("flag,value", [("--boards", "3"), ("--target", "0.1"), ("--metric", "final"),
                                        ("--confidence", "0.9"), ("--interval", "wilson"), ("--duration", "1"),
                                        ("--out", "x"), ("--no-reference", None)])
def test_closed_loop_flags_need_a_scenario(solve_cli, flag, value):
    argv = ["montecarlo", "--circuit", "ideal", "--samples", "2", flag] + ([value] if value else [])
    one_error_line(solve_cli(argv), flag, "--scenario")


def test_qp_mode_keeps_its_defaults(solve_cli):
    r = solve_cli(["montecarlo", "--samples", "2", "--json"])
    assert r.code == 0, r.err
    d = json.loads(r.out)
    assert (d["circuit"], d["seed"], d["tol"], d["chunk"], d["samples"]) == ("typical", 0, 1e-6, 100, 2)

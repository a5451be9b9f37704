"""``--programming scaled|raw`` on the commands that program a circuit."""

from __future__ import annotations

import json

import pytest

from pdnn_circuit.cli.main import build_parser
from pdnn_circuit.loop.scenario import default_scenario_path, load_scenario, scenario_from_mapping

PROGRAMMING_COMMANDS = ("solve", "simulate", "montecarlo", "crosscheck", "export-fmu", "export-spice",
                        "export-modelica", "cosim", "reproduce")


def _error_line(res, *needles):
    assert res.code == 2, (res.code, res.out, res.err)
    lines = res.err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in res.err, res.err
    for needle in needles:
        assert needle in lines[0], (needle, lines[0])


@pytest.mark.parametrize("command", PROGRAMMING_COMMANDS)
def test_every_circuit_command_takes_programming(command):
    sub = build_parser().commands[command]
    opt = {a.dest: a for a in sub.arguments}["programming"]
    assert tuple(opt.choices) == ("scaled", "raw")
    assert opt.default == ("scaled" if command != "cosim" else None)  # cosim: the scenario's


@pytest.mark.parametrize("command", ["solve", "export-spice", "cosim"])
def test_an_unknown_programming_is_a_usage_error(solve_cli, command, tmp_path):
    extra = ["-o", str(tmp_path / "x.cir")] if command == "export-spice" else []
    _error_line(solve_cli([command, "--programming", "scale", *extra]), "--programming", "invalid choice")


def test_solve_json_reports_the_programming(solve_cli):
    res = solve_cli(["solve", "--example", "paper-lane-change", "--circuit", "typical", "--json"])
    out = json.loads(res.out)
    assert res.code == 0 and out["status"] == "solved"
    assert out["programming"] == "scaled" and 0.99 < out["max_abs_weight"] <= 1.0  # as programmed
    ideal = json.loads(solve_cli(["solve", "--example", "paper-lane-change", "--json"]).out)
    assert ideal["max_abs_weight"] == pytest.approx(3.403, abs=1e-3)  # the ideal circuit has no range


def test_solve_raw_beyond_range_names_the_weight(solve_cli):
    res = solve_cli(["solve", "--example", "paper-lane-change", "--circuit", "typical", "--programming", "raw"])
    _error_line(res, "M[", "is beyond multiplier.range = 1", "scaled")


def test_scenario_key_solver_programming():
    sc = load_scenario(default_scenario_path("paper_lane_change"))
    assert sc.programming == "scaled" and sc.to_dict()["programming"] == "scaled"
    raw = scenario_from_mapping({"solver": {"programming": "raw"}})
    assert raw.programming == "raw"
    with pytest.raises(ValueError, match=r"^solver\.programming: expected one of scaled, raw, got 'none'"):
        scenario_from_mapping({"solver": {"programming": "none"}})

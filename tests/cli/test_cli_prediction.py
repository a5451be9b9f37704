"""``--prediction paper|condensed`` and the scenario key ``[mpc] prediction``: on every
command that builds MPC QPs, validated, recorded in the JSON outputs."""

import json

import numpy as np
import pytest

from helpers import require
from pdnn_circuit.cli.common import UsageError, problem_from_args
from pdnn_circuit.cli.main import build_parser
from pdnn_circuit.loop.examples import mpc_example
from pdnn_circuit.loop.mpc import PAPER_CIRCLE, MPCConfig
from pdnn_circuit.loop.scenario import load_scenario

PARSER = build_parser()
MPC_COMMANDS = ("cosim", "reproduce", "solve", "simulate", "montecarlo", "crosscheck", "export-spice",
                "export-modelica", "export-fmu")
REQUIRED = {"crosscheck": ["--tool", "ngspice"], "export-spice": ["-o", "x.cir"], "export-modelica": ["-o", "x"],
            "export-fmu": ["-o", "x.fmu"]}
SCENARIO = """\
[trajectory]
kind = "circle"
[initial_pose]
x = 2.3
y = 0.0
theta = 1.5707963267948966
[solver]
backend = "osqp"
"""


def _args(command, *argv):
    return PARSER.parse_args([command, *REQUIRED.get(command, []), *map(str, argv)])


@pytest.mark.parametrize("command", MPC_COMMANDS)
def test_every_mpc_command_has_the_flag_defaulting_to_none(command):
    sub = PARSER.commands[command]
    action = next(a for a in sub.arguments if "--prediction" in a.option_strings)
    assert tuple(action.choices) == ("condensed", "paper") and action.default is None
    assert "default condensed" in action.help or "condensed unless" in action.help


@pytest.mark.parametrize("command", ["solve", "export-fmu"])
def test_bad_value_is_a_usage_error_naming_the_flag(command):
    with pytest.raises(UsageError, match="--prediction"):
        _args(command, "--example", "paper-circle", "--prediction", "exact")


@pytest.mark.parametrize("command, default_source", [("solve", "example paper-circle"),
                                                     ("export-spice", "example paper-circle (N = 3, Nu = 2)")])
def test_example_problem_with_the_paper_prediction(command, default_source):
    qp, source = problem_from_args(_args(command, "--example", "paper-circle"))
    assert source == default_source
    ref = mpc_example("paper-circle").qp  # the default: unchanged
    for name in ("W", "c", "E", "b"):
        np.testing.assert_array_equal(getattr(qp, name), getattr(ref, name))
    qp, source = problem_from_args(_args(command, "--example", "paper-circle", "--prediction", "paper"))
    assert source == (default_source + " (paper prediction)" if "(" not in default_source
                      else default_source[:-1] + ", paper prediction)")
    paper = mpc_example("paper-circle", MPCConfig(prediction="paper")).qp
    np.testing.assert_array_equal(qp.W, paper.W)
    assert not np.array_equal(qp.W, ref.W)
    _, source = problem_from_args(_args(command, "--example", "paper-lane-change", "--N", 4, "--Nu", 1,
                                        "--prediction", "paper"))
    assert source == "example paper-lane-change (N = 4, Nu = 1, paper prediction)"


def test_prediction_with_a_problem_file_is_refused(tmp_path):
    from pdnn_circuit import QP

    path = tmp_path / "qp.npz"
    QP(np.eye(2), np.ones(2)).to_npz(path)
    with pytest.raises(UsageError, match="^--prediction: "):
        problem_from_args(_args("solve", path, "--prediction", "condensed"))


def test_scenario_key(tmp_path):
    path = tmp_path / "s.toml"
    path.write_text(SCENARIO + '[mpc]\nprediction = "paper"\n')
    sc = load_scenario(path)
    assert sc.mpc.prediction == "paper" and sc.to_dict()["mpc"]["prediction"] == "paper"
    path.write_text(SCENARIO)
    assert load_scenario(path).mpc == PAPER_CIRCLE  # absent: condensed


@pytest.mark.parametrize("value", ['"papr"', '1', 'true', '["paper"]'])
def test_bad_scenario_value_exits_2_naming_the_key(solve_cli, tmp_path, value):
    path = tmp_path / "bad.toml"
    path.write_text(SCENARIO + f"[mpc]\nprediction = {value}\n")
    r = solve_cli(["cosim", path, "--json"])
    assert r.code == 2 and r.out == ""
    assert "mpc.prediction" in r.err and "Traceback" not in r.err and len(r.err.strip().splitlines()) == 1


def test_cosim_records_the_prediction(solve_cli, tmp_path):
    require("osqp")
    path = tmp_path / "s.toml"
    path.write_text(SCENARIO + '[mpc]\nprediction = "paper"\n')
    runs = {"default": ["cosim", "--solver", "osqp"], "flag": ["cosim", "--solver", "osqp", "--prediction", "paper"],
            "toml": ["cosim", path], "override": ["cosim", path, "--prediction", "condensed"]}
    got = {}
    for name, argv in runs.items():
        r = solve_cli([*argv, "--duration", "0.3", "--no-figures", "--out", tmp_path / name, "--json"])
        assert r.code == 0, r.err
        got[name] = json.loads(r.out)["scenario"]["mpc"]["prediction"]
        summary = (tmp_path / name / "summary.md").read_text()
        assert f"{got[name]} prediction" in summary
    assert got == {"default": "condensed", "flag": "paper", "toml": "paper", "override": "condensed"}
    r = solve_cli(["cosim", "--solver", "osqp", "--prediction", "paper", "--duration", "0.3", "--no-figures",
                   "--out", tmp_path / "text"])
    assert r.code == 0 and "prediction   paper: the paper's printed G" in r.out


def test_reproduce_runs_every_experiment_with_the_prediction(solve_cli, tmp_path, monkeypatch):
    """The experiments themselves are stubbed: this checks what reproduce passes and records."""
    import pdnn_circuit.cli.loop as loop
    from pdnn_circuit.loop.cosim import run_closed_loop

    require("osqp")
    seen = []

    def run(sc, *, solver=None, progress=False):
        seen.append(sc.mpc.prediction)
        return run_closed_loop(sc.make_trajectory(), duration=0.2, config=sc.mpc, pose0=sc.pose0, solver="osqp")

    monkeypatch.setattr(loop, "run_scenario", run)
    monkeypatch.setattr(loop, "write_outputs", lambda *a, **k: {})
    for flag, want in (([], "condensed"), (["--prediction", "paper"], "paper")):
        seen.clear()
        r = solve_cli(["reproduce", "--no-typical", "--out", tmp_path / want, "--json", *flag])
        assert r.code == 0, r.err
        rows = json.loads(r.out)["rows"]
        assert rows and {row["prediction"] for row in rows} == {want} and set(seen) == {want}

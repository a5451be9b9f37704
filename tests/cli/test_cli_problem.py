"""One problem loader for every command that takes a QP: the same flags, the same errors."""

import numpy as np
import pytest

from pdnn_circuit import QP
from pdnn_circuit.cli.common import UsageError, problem_from_args
from pdnn_circuit.cli.main import build_parser

PROBLEM_COMMANDS = ("solve", "simulate", "montecarlo", "crosscheck", "export-spice", "export-modelica",
                    "export-fmu")
REQUIRED = {"crosscheck": ["--tool", "ngspice"], "export-spice": ["-o", "x.cir"], "export-modelica": ["-o", "x"],
            "export-fmu": ["-o", "x.fmu"]}


def _flags(sub):
    return {o for a in sub.arguments for o in a.option_strings} | {a.metavar for a in sub.arguments
                                                                    if not a.option_strings}


PARSER = build_parser()


def _args(command, *argv):
    return PARSER.parse_args([command, *REQUIRED.get(command, []), *map(str, argv)])


@pytest.fixture(scope="module")
def qp_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("qp") / "qp.npz"
    QP(np.array([[2.0, 0.0], [0.0, 1.0]]), np.array([-1.0, 1.0]), lb=-np.ones(2), ub=np.ones(2)).to_npz(path)
    return path


def test_every_problem_command_has_the_same_flags():
    parser = PARSER
    have = {name for name, sub in parser.commands.items() if "--qp" in _flags(sub)}
    assert have == set(PROBLEM_COMMANDS)
    for name in PROBLEM_COMMANDS:
        assert {"QP.npz", "--qp", "--example", "--N", "--Nu"} <= _flags(parser.commands[name]), name


@pytest.mark.parametrize("command", PROBLEM_COMMANDS)
def test_file_positional_or_qp_flag(command, qp_file):
    for argv in ([qp_file], ["--qp", qp_file]):
        qp, source = problem_from_args(_args(command, *argv))
        assert qp.n == 2 and source == str(qp_file)


@pytest.mark.parametrize("command", PROBLEM_COMMANDS)
def test_example_with_horizons(command):
    qp, source = problem_from_args(_args(command, "--example", "paper-lane-change", "--N", 4, "--Nu", 1))
    assert source == "example paper-lane-change (N = 4, Nu = 1)"
    assert qp.n == 2 and qp.n + qp.m + qp.meq == 6 * 4 + 6 * 1


@pytest.mark.parametrize("command, source", [("solve", None), ("simulate", None),
                                             ("montecarlo", "example paper-circle"),
                                             ("export-spice", "example paper-circle (N = 3, Nu = 2)"),
                                             ("crosscheck", "example paper-circle (N = 3, Nu = 2)")])
def test_default_problem(command, source):
    if source is None:
        with pytest.raises(UsageError, match="QP.npz, --qp FILE.npz or --example NAME"):
            problem_from_args(_args(command))
    else:
        assert problem_from_args(_args(command))[1] == source


@pytest.mark.parametrize("command", PROBLEM_COMMANDS)
@pytest.mark.parametrize("argv, flag", [
    (["{qp}", "--qp", "{qp}"], "--qp"),
    (["{qp}", "--example", "paper-circle"], "--example"),
    (["--qp", "{qp}", "--N", "4"], "--N"),
    (["{qp}", "--Nu", "1"], "--Nu"),
    (["--example", "nope"], "--example"),
    (["--example", "paper-circle", "--N", "2", "--Nu", "3"], "--Nu"),
])
def test_errors_name_the_flag(command, argv, flag, qp_file):
    args = _args(command, *[a.format(qp=qp_file) for a in argv])
    with pytest.raises(UsageError, match=f"^{flag}: "):
        problem_from_args(args)


def test_cli_exit_2_one_line(solve_cli, qp_file):
    r = solve_cli(["export-spice", qp_file, "--qp", qp_file, "-o", "x.cir"])
    assert r.code == 2 and r.out == "" and r.err.count("\n") == 1 and "--qp" in r.err

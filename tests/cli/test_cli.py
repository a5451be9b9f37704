"""The command-line interface ``pdnn-circuit solve`` (exit codes, JSON, error lines)."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest
from helpers import random_qp

from pdnn_circuit import QP, __version__, solve
from pdnn_circuit.loop.examples import example_problem

JSON_KEYS = {"status", "u", "y", "residual", "settle_time_s", "lambda_s", "objective",
             "wall_time_s", "settle_time_lambda", "violation"}


def one_json(out: str) -> dict:
    """The whole of stdout must be exactly one JSON object."""
    obj = json.loads(out)
    assert isinstance(obj, dict)
    return obj


def one_error_line(res, *needles):
    assert res.code == 2, (res.code, res.out, res.err)
    lines = res.err.strip().splitlines()
    assert len(lines) == 1, res.err
    assert "Traceback" not in res.err
    low = lines[0].lower()
    for needle in needles:
        assert needle.lower() in low, (needle, lines[0])
    assert res.out == "", res.out  # nothing (in particular no JSON) on stdout


# -------------------------------------------------------------------------- success
def test_solve_example_text(solve_cli):
    res = solve_cli(["solve", "--example", "paper-circle"])
    assert res.code == 0, res.err
    assert "solved" in res.out and res.err == ""
    assert "k = 30" in res.out


@pytest.mark.parametrize("example", ["paper-circle", "paper-lane-change"])
def test_solve_example_json(solve_cli, example):
    res = solve_cli(["solve", "--example", example, "--json", "--lambda", "2e-6", "--tol", "1e-7"])
    assert res.code == 0, res.err
    obj = one_json(res.out)
    assert JSON_KEYS <= set(obj), JSON_KEYS - set(obj)
    assert obj["status"] == "solved"
    assert obj["lambda_s"] == 2e-6
    assert 0 <= obj["residual"] <= 1e-7
    assert obj["settle_time_s"] > 0 and obj["wall_time_s"] > 0
    # circuit time = λ · (time in units of λ), to rounding
    assert obj["settle_time_s"] == pytest.approx(2e-6 * obj["settle_time_lambda"], rel=1e-12)
    qp = example_problem(example)
    assert len(obj["u"]) == qp.n and len(obj["y"]) == qp.m
    # the objective recomputed from the (exactly round-tripped) u: rounding only
    assert obj["objective"] == pytest.approx(qp.objective(obj["u"]), rel=1e-12, abs=1e-15)
    assert obj["violation"] <= 1e-6  # residual ≤ 1e-7 and ρ = O(1e-2) on the paper QPs


@pytest.mark.parametrize("seed", range(2))
def test_file_round_trip_gives_the_python_solution(solve_cli, tmp_path, seed):
    rq = random_qp(np.random.default_rng([51, seed]), 4, 6, kkt=True, inf_bounds=True)
    path = tmp_path / "qp.npz"
    rq.qp.to_npz(path)
    res = solve_cli(["solve", path, "--json", "--tol", "1e-9"])
    assert res.code == 0, res.err
    obj = one_json(res.out)
    sol = solve(rq.qp, tol=1e-9)
    # the same deterministic computation; JSON floats round-trip exactly
    np.testing.assert_allclose(obj["u"], sol.u, rtol=0, atol=1e-12)
    assert obj["status"] == sol.status == "solved"


def test_version_and_help(solve_cli):
    res = solve_cli(["--version"])
    assert res.code == 0 and __version__ in res.out
    res = solve_cli(["--help"])
    assert res.code == 0 and "usage" in res.out.lower() and "solve" in res.out
    res = solve_cli(["solve", "--help"])
    assert res.code == 0 and "--lambda" in res.out and "--json" in res.out


def test_no_command_is_a_usage_error(solve_cli):
    res = solve_cli([])
    assert res.code == 2


# --------------------------------------------------------------------------- errors
W = np.eye(2)
C = np.array([1.0, -1.0])
E = np.array([[1.0, 1.0]])
B = np.array([0.5])

BAD_FILES = {
    "no-W": (dict(c=C), ["W", "missing"]),
    "no-c": (dict(W=W), ["c", "missing"]),
    "W-not-square": (dict(W=np.ones((2, 3)), c=C), ["W"]),
    "c-wrong-length": (dict(W=W, c=np.ones(3)), ["c"]),
    "E-wrong-columns": (dict(W=W, c=C, E=np.ones((1, 3)), b=B), ["E"]),
    "b-wrong-length": (dict(W=W, c=C, E=E, b=np.ones(2)), ["b"]),
    "lb-wrong-length": (dict(W=W, c=C, lb=np.zeros(3)), ["lb"]),
    "E-without-b": (dict(W=W, c=C, E=E), ["E", "b"]),
    "b-without-E": (dict(W=W, c=C, b=B), ["b", "E"]),
    "nan-W": (dict(W=np.array([[np.nan, 0.0], [0.0, 1.0]]), c=C), ["W", "nan"]),
    "nan-c": (dict(W=W, c=np.array([np.nan, 0.0])), ["c", "nan"]),
    "nan-E": (dict(W=W, c=C, E=np.array([[np.nan, 1.0]]), b=B), ["E", "nan"]),
    "nan-b": (dict(W=W, c=C, E=E, b=np.array([np.nan])), ["b", "nan"]),
    "inf-W": (dict(W=np.array([[np.inf, 0.0], [0.0, 1.0]]), c=C), ["W", "inf"]),
    "W-asymmetric": (dict(W=np.array([[1.0, 0.5], [0.4, 1.0]]), c=C), ["W", "symmetric"]),
    "W-not-psd": (dict(W=np.array([[1.0, 0.0], [0.0, -1.0]]), c=C), ["W", "semidefinite"]),
    "lb-above-ub": (dict(W=W, c=C, lb=np.array([1.0, 0.0]), ub=np.array([0.0, 1.0])), ["lb", "ub"]),
}


@pytest.mark.parametrize("case", list(BAD_FILES))
def test_bad_file_exits_2_with_one_line(solve_cli, tmp_path, case):
    arrays, needles = BAD_FILES[case]
    path = tmp_path / f"{case}.npz"
    np.savez(path, **arrays)
    one_error_line(solve_cli(["solve", path, "--json"]), *needles)


def test_missing_file(solve_cli, tmp_path):
    one_error_line(solve_cli(["solve", tmp_path / "nope.npz"]), "nope.npz", "no such file")


@pytest.mark.parametrize("content", [b"\x00\x01garbage bytes\xff" * 10, b"", b"PK\x03\x04 truncated"],
                         ids=["garbage", "empty", "truncated-zip"])
def test_file_that_is_not_an_npz(solve_cli, tmp_path, content):
    path = tmp_path / "garbage.npz"
    path.write_bytes(content)
    one_error_line(solve_cli(["solve", path]), "garbage.npz", "npz")


def test_plain_npy_is_not_an_npz(solve_cli, tmp_path):
    path = tmp_path / "plain.npy"
    np.save(path, W)
    one_error_line(solve_cli(["solve", path]), "plain.npy", "npz")


@pytest.mark.parametrize("argv,needles", [
    (["solve", "--example", "paper-circle", "--bogus"], ["--bogus"]),
    (["frobnicate"], ["frobnicate"]),
    (["solve", "--example", "paper-circle", "--lambda", "-1e-6"], ["lam"]),
    (["solve", "--example", "paper-circle", "--lambda", "0"], ["lam"]),
    (["solve", "--example", "paper-circle", "--lambda", "abc"], ["--lambda"]),
    (["solve", "--example", "paper-circle", "--tol", "-1e-6"], ["tol"]),
    (["solve", "--example", "paper-circle", "--tol", "nan"], ["tol"]),
    (["solve", "--example", "no-such-example"], ["no-such-example"]),
    (["solve"], ["npz", "example"]),
])
def test_usage_errors_exit_2_with_one_line(solve_cli, argv, needles):
    one_error_line(solve_cli(argv), *needles)


def test_both_file_and_example(solve_cli, tmp_path):
    path = tmp_path / "qp.npz"
    QP(W, C).to_npz(path)
    one_error_line(solve_cli(["solve", path, "--example", "paper-circle"]), "example")


def test_infeasible_exits_3(solve_cli, tmp_path):
    path = tmp_path / "infeasible.npz"
    np.savez(path, W=W, c=C, E=np.array([[1.0, 0.0], [-1.0, 0.0]]), b=np.array([0.0, -1.0]))
    res = solve_cli(["solve", path, "--json"])
    assert res.code == 3, res.err
    obj = one_json(res.out)
    assert obj["status"] == "infeasible"
    res = solve_cli(["solve", path])
    assert res.code == 3 and "infeasible" in res.out


def test_unbounded_exits_3(solve_cli, tmp_path):
    path = tmp_path / "unbounded.npz"
    np.savez(path, W=np.zeros((1, 1)), c=np.array([-1.0]))
    res = solve_cli(["solve", path, "--json"])
    assert res.code == 3
    assert one_json(res.out)["status"] == "unbounded"


# ------------------------------------------------------------------ real entry point
def test_module_entry_point_subprocess():
    proc = subprocess.run([sys.executable, "-m", "pdnn_circuit", "solve", "--example", "paper-circle",
                           "--json"], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    obj = one_json(proc.stdout)
    assert obj["status"] == "solved" and JSON_KEYS <= set(obj)
    assert "Traceback" not in proc.stderr


def test_module_entry_point_error_subprocess(tmp_path):
    proc = subprocess.run([sys.executable, "-m", "pdnn_circuit", "solve", str(tmp_path / "x.npz")],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2
    assert len(proc.stderr.strip().splitlines()) == 1 and "Traceback" not in proc.stderr
    assert "no such file" in proc.stderr

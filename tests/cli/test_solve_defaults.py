"""``pdnn-circuit solve`` with its defaults on the Maros–Mészáros peer set: it chooses
equilibration, integrator and budgets itself, states them, and never claims a wrong answer.

The problems are read from ``$PDNN_PEER_DIR`` or ``../shared/peer/maros_meszaros`` next
to the repository (never copied into it); without them these tests skip, or fail under
``PDNN_REQUIRE_TOOLS=1``. The two large problems (DUALC1, DUALC2: k ≈ 230, tens of
seconds on a loaded machine) run with the whole set in the slow test.
"""

from __future__ import annotations

import json
import os

import numpy as np
import pytest

from pdnn_circuit.studies.peer import OBJ_TOL, VIOL_TOL, load_peer, peer_dir

PEER = peer_dir()
NAMES = sorted(p.stem for p in PEER.glob("*.npz")) if PEER.is_dir() else []
HARD_FAST = ["HS268", "S268"]  # hit the fixed 1e5 λ horizon before the defaults were scaled
FAST = ["HS21", "HS35", "HS76", "QPTEST", "TAME", "ZECEVIC2"]


def _need_peer():
    if not NAMES:
        msg = f"peer problems not found in {PEER} (set PDNN_PEER_DIR)"
        if os.environ.get("PDNN_REQUIRE_TOOLS"):
            pytest.fail(msg)
        pytest.skip(msg)


def _solve_defaults(solve_cli, name, *extra):
    _need_peer()
    res = solve_cli(["solve", PEER / f"{name}.npz", "--tol", "1e-9", "--json", *extra])
    obj = json.loads(res.out)
    return res, obj


def _check_against_reference(name, res, obj):
    assert res.code == 0, (name, obj["status"], obj["message"])
    assert obj["status"] == "solved"
    prob = load_peer(PEER / f"{name}.npz")
    f = prob.objective(np.array(obj["u"]))
    err = abs(f - prob.objective_ref) / max(1.0, abs(prob.objective_ref))
    assert err <= OBJ_TOL, (name, err)
    assert obj["violation"] <= VIOL_TOL, (name, obj["violation"])
    assert obj["residual_rel"] <= 1e-9, (name, obj["residual_rel"])
    b = obj["budgets"]
    assert obj["settle_time_lambda"] <= b["t_max_lambda"]


@pytest.mark.parametrize("name", HARD_FAST + FAST)
def test_defaults_settle_and_agree(solve_cli, name):
    res, obj = _solve_defaults(solve_cli, name)
    _check_against_reference(name, res, obj)


@pytest.mark.slow
def test_defaults_settle_all_18(solve_cli):
    _need_peer()
    assert len(NAMES) == 18
    for name in NAMES:
        res, obj = _solve_defaults(solve_cli, name)
        _check_against_reference(name, res, obj)


def test_hard_problem_states_choices_and_budgets(solve_cli):
    res, obj = _solve_defaults(solve_cli, "HS268")
    assert res.code == 0
    ch = obj["choices"]
    assert ch["precondition"]["applied"] is True and "stiffness" in ch["precondition"]["reason"]
    assert ch["method"]["name"] == "pwl" and "k = 10" in ch["method"]["reason"]
    b = obj["budgets"]
    # the horizon is scaled to the problem: its slow mode (W's smallest eigenvalue) needs
    # ~1e6 λ, beyond the old fixed 1e5 λ, and the budget says where it came from
    assert 1e6 < b["t_max_lambda"] <= 1e7
    assert b["slow_rate_per_lambda"] == pytest.approx(1.39e-5, rel=0.05)
    assert "slowest rate" in b["t_max_basis"]
    assert b["max_steps"] >= 1 and b["max_wall_s"] == 60.0 and b["max_steps_basis"]
    assert obj["stop"]["reason"] == "settled"
    assert obj["settle_time_lambda"] > 1e5
    # the text output states the same
    res = solve_cli(["solve", PEER / "HS268.npz", "--tol", "1e-9"])
    assert res.code == 0
    assert "choices      equilibration Ruiz" in res.out and "budgets      t_max = 7.9" in res.out


def test_budget_end_is_exit_3_with_reason(solve_cli):
    res, obj = _solve_defaults(solve_cli, "HS268", "--t-max", "2e5")
    assert res.code == 3
    assert obj["status"] == "not_settled"
    stop = obj["stop"]
    assert stop["reason"] == "t_max" and "2e+05 λ" in stop["text"]
    assert "--t-max" in stop["advice"]  # and what to try: a horizon the present region needs
    suggested = float(stop["advice"].split("--t-max")[1].split()[0])
    assert 1e6 < suggested <= 1e7
    res = solve_cli(["solve", PEER / "HS268.npz", "--tol", "1e-9", "--t-max", "2e5"])
    assert res.code == 3 and "stopped      t_max: " in res.out


def test_step_budget_end_names_the_budget(solve_cli):
    res = solve_cli(["solve", "--example", "paper-circle", "--method", "dopri5", "--max-steps", "50", "--json"])
    assert res.code == 3
    obj = json.loads(res.out)
    assert obj["stop"]["reason"] == "max_steps"
    assert "--max-steps 500" in obj["stop"]["advice"] and "--method pwl" in obj["stop"]["advice"]
    assert obj["budgets"]["max_steps"] == 50 and obj["budgets"]["max_steps_basis"] == "as given"


def test_paper_qp_is_run_as_posed(solve_cli):
    res = solve_cli(["solve", "--example", "paper-circle", "--json"])
    assert res.code == 0
    obj = json.loads(res.out)
    assert obj["choices"]["precondition"]["applied"] is False
    assert "precondition" not in obj  # no scaling report: the problem ran as posed
    assert obj["budgets"]["t_max_lambda"] == 1e5  # the floor: its estimate is far shorter


@pytest.mark.slow
def test_board_keeps_its_defaults(solve_cli):
    res = solve_cli(["solve", "--example", "paper-circle", "--circuit", "typical", "--seed", "3", "--json"])
    assert res.code == 0
    obj = json.loads(res.out)
    assert obj["choices"]["precondition"]["applied"] is False
    assert "programming" in obj["choices"]["precondition"]["reason"]
    assert obj["budgets"]["t_max_lambda"] == 1e5 and obj["budgets"]["max_steps"] == 200_000

"""Stage 7: the Maros–Mészáros peer set, preconditioning and the exact PWL integrator.

The problems are read from ``$PDNN_PEER_DIR`` or ``../shared/peer/maros_meszaros`` next
to the repository (never copied into it); without them the tests skip, or fail under
``PDNN_REQUIRE_TOOLS=1``.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import pytest

from pdnn_circuit import QP, solve
from pdnn_circuit.loop.examples import example_problem
from pdnn_circuit.studies.peer import (OBJ_TOL, VIOL_TOL, load_peer, run_problem, split_equalities)
from pdnn_circuit.core.precondition import precondition


def _peer_dir() -> Path:
    env = os.environ.get("PDNN_PEER_DIR")
    return Path(env) if env else Path(__file__).resolve().parents[2].parent / "shared/peer/maros_meszaros"


PEER = _peer_dir()
NAMES = sorted(p.stem for p in PEER.glob("*.npz")) if PEER.is_dir() else []


@pytest.fixture(scope="module")
def peer():
    if not NAMES:
        msg = f"peer problems not found in {PEER} (set PDNN_PEER_DIR)"
        if os.environ.get("PDNN_REQUIRE_TOOLS"):
            pytest.fail(msg)
        pytest.skip(msg)
    return {n: load_peer(PEER / f"{n}.npz") for n in NAMES}


# ------------------------------------------------------------------ the whole set
@pytest.mark.slow
def test_peer_set_settles_and_is_correct(peer):
    rows = [run_problem(p, compare=False)[0] for p in peer.values()]
    settled = [r for r in rows if r.status == "solved"]
    print("\nproblem   settle/λ   obj err   violation")
    for r in rows:
        print(f"{r.name:9s} {r.settle_lambda or float('nan'):9.4g} {r.objective_error or 0:9.2e} "
              f"{r.violation or 0:9.2e}  {r.status}")
    assert len(rows) == 18
    assert len(settled) >= 16, [r.name for r in rows if r.status != "solved"]
    for r in settled:
        # HS268/S268 need 1.1e6 λ until the answer meets tol on the problem as posed
        assert r.settle_lambda <= 2e6
        assert r.objective_error <= OBJ_TOL, (r.name, r.objective_error)
        assert r.violation <= VIOL_TOL, (r.name, r.violation)
    for r in rows:
        if r.status != "solved":  # never a wrong "solved": an honest budget end
            assert r.status == "not_settled" and r.t_reached_lambda is not None


def test_budget_ends_not_settled_with_time_reached(peer):
    qp = peer["HS268"].qp  # plain: slow mode ~1e-6 per λ
    sol = solve(qp, tol=1e-9, t_max=100e-6, method="pwl", check=False)
    assert sol.status == "not_settled"
    assert "t_end" in sol.message
    assert sol.extra["t_reached_s"] == pytest.approx(100e-6, rel=0.3)
    sol = solve(qp, tol=1e-9, t_max=1.0, max_wall=0.0, method="pwl", check=False)
    assert sol.status == "not_settled" and "wall-time" in sol.message


# --------------------------------------------------------------- preconditioning
@pytest.mark.slow
@pytest.mark.parametrize("name, plain_wall", [("QAFIRO", 10.0), ("LOTSCHD", 5.0), ("DUALC1", 12.0)])
def test_preconditioning_reduces_settling_time(peer, name, plain_wall):
    row, _ = run_problem(peer[name], max_wall_plain=plain_wall)
    assert row.status == "solved" and row.correct
    plain = row.settle_lambda_plain if row.settle_lambda_plain is not None else row.t_reached_lambda_plain
    print(f"\n{name}: settle {plain:.4g} λ{'' if row.settle_lambda_plain else ' (not settled)'} → "
          f"{row.settle_lambda:.4g} λ (factor {plain / row.settle_lambda:.3g}); peak |net| "
          f"{row.peak_net_plain:.3g} → {row.peak_net:.3g}")
    if row.settle_lambda_plain is not None:
        assert row.settle_lambda < row.settle_lambda_plain
    else:  # the plain circuit did not settle in its wall budget (where it got to depends on the machine's load)
        assert row.settle_lambda is not None
    assert row.peak_net <= row.peak_net_plain


def test_precondition_unscale_roundtrip(peer):
    qp = peer["HS21"].qp
    pre = precondition(qp)
    lvi, slvi = qp.to_lvi(), pre.scaled.to_lvi()
    assert np.max(np.abs(slvi.M)) <= 1.0 + 1e-12
    # d solves the original LVI iff d / T solves the scaled one
    sol = solve(qp, tol=1e-10, method="pwl", check=False)
    assert slvi.residual(pre.scale(sol.d)) < 1e-7
    assert np.allclose(pre.unscale(pre.scale(sol.d)), sol.d)
    assert pre.report["after"]["row_ratio"] < pre.report["before"]["row_ratio"]


# ------------------------------------------------------------- native equalities
@pytest.mark.parametrize("name", ["GENHS28", "HS51", "HS52", "HS53", "TAME"])
def test_native_equalities_same_answer(peer, name):
    prob = peer[name]
    qp_eq = split_equalities(prob.qp)
    if name == "TAME" and qp_eq.meq == 0:
        # INDEX.md lists one equality, but the stored rows are x+y ≤ 1 and −x−y ≤ 255
        pytest.skip("TAME.npz holds no opposite row pair (its rows bound x+y to [-255, 1])")
    assert qp_eq.meq > 0 and qp_eq.m == prob.qp.m - 2 * qp_eq.meq
    paired = solve(prob.qp, tol=1e-9, method="pwl", precondition=True, t_max=1.0)
    native = solve(qp_eq, tol=1e-9, method="pwl", precondition=True, t_max=1.0)
    assert paired.solved and native.solved
    scale = max(1.0, float(np.max(np.abs(paired.u))))
    assert np.max(np.abs(native.u - paired.u)) <= 1e-6 * scale
    f_ref = prob.objective_ref
    assert abs(prob.objective(native.u) - f_ref) / max(1.0, abs(f_ref)) <= OBJ_TOL
    assert native.violation <= VIOL_TOL


def test_infeasible_equalities_exit_3(tmp_path, solve_cli, peer):
    prob = peer["HS51"]
    qp = split_equalities(prob.qp)
    assert qp.meq > 0
    bad = QP(W=qp.W, c=qp.c, E=qp.E if qp.m else None, b=qp.b if qp.m else None, lb=qp.lb, ub=qp.ub,
             Aeq=np.vstack([qp.Aeq, qp.Aeq[:1]]), beq=np.concatenate([qp.beq, qp.beq[:1] + 1.0]))
    bad.to_npz(tmp_path / "BAD.npz")
    sol = solve(bad, method="pwl", precondition=True)
    assert sol.status == "infeasible"
    res = solve_cli(["peer", tmp_path, "--json"])
    assert res.code == 3
    out = json.loads(res.out)
    assert out["rows"][0]["status"] == "infeasible" and out["summary"]["correct"] == 0


def test_cli_peer_table(tmp_path, solve_cli, peer):
    for n in ("HS21", "QPTEST"):
        (tmp_path / f"{n}.npz").write_bytes((PEER / f"{n}.npz").read_bytes())
    res = solve_cli(["peer", tmp_path, "--plot", tmp_path / "p.png"])
    assert res.code == 0, res.err
    assert "summary: 2/2" in res.out and "HS21" in res.out
    assert (tmp_path / "p.png").stat().st_size > 0


# ------------------------------------------------------ PWL integrator vs DOPRI5
def _wellcond(peer):
    probs = {"paper-circle": example_problem("paper-circle"),
             "paper-lane-change": example_problem("paper-lane-change")}
    probs.update({n: peer[n].qp for n in ("HS21", "HS35", "HS76", "ZECEVIC2")})
    return probs


@pytest.mark.parametrize("name", ["paper-circle", "paper-lane-change", "HS21", "HS35", "HS76", "ZECEVIC2"])
def test_pwl_matches_dopri5(peer, name):
    qp = _wellcond(peer)[name]
    ref = solve(qp, tol=1e-9, method="dopri5", check=False)
    pwl = solve(qp, tol=1e-9, method="pwl", check=False)
    assert ref.solved and pwl.solved
    assert np.max(np.abs(pwl.d - ref.d)) < 1e-7
    # DOPRI5 sees quiescence only at its step points (an upper bound); 6 % covers that
    assert pwl.settle_time == pytest.approx(ref.settle_time, rel=0.06)
    assert pwl.settle_time <= ref.settle_time * 1.001
    assert pwl.extra["method"] == "pwl" and pwl.steps > 0


def test_solve_rejects_unknown_method():
    with pytest.raises(ValueError, match="method"):
        solve(example_problem("paper-circle"), method="rk4")
    with pytest.raises(ValueError, match="precondition"):
        solve(example_problem("paper-circle"), precondition="sometimes")

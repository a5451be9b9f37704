"""Run a folder of peer QPs (Maros–Mészáros format) through the ideal circuit.

A problem file is an ``.npz`` with ``W, c, E, b, lb, ub`` (±inf where a bound is
absent), optionally ``Aeq, beq``, and optionally a reference ``x_ref``,
``objective_ref`` (including the constant term) and ``constant`` (added to ``½xᵀWx +
cᵀx``). Equalities may appear as two opposite rows of ``E``; :func:`split_equalities`
turns such pairs into native ``Aeq, beq``.

Each problem runs twice on the ideal circuit with the exact piecewise-linear integrator
(:mod:`pdnn_circuit.core.pwl`): *after* — preconditioned (always on here, see
:mod:`pdnn_circuit.core.precondition`), the reported status — and *before* — the plain
problem, for the comparison of settling time and signal range only. The peak |net| is
the largest value of any net of Fig. 1 over the ideal transient from ``d = 0``
(:func:`pdnn_circuit.circuit.scaling.ideal_nets`) in the units programmed onto the circuit: what
the signal scaling must fit into the rails (κ = headroom·rail / peak).
"""

from __future__ import annotations

import os
import time
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from pdnn_circuit.core.qp import QP

__all__ = ["PeerProblem", "PeerRow", "load_peer", "split_equalities", "run_problem", "run_folder",
           "OBJ_TOL", "VIOL_TOL", "peer_dir"]

OBJ_TOL = 1e-6
"""A settled problem is *correct* when ``|f − f_ref| / max(1, |f_ref|) ≤ OBJ_TOL``..."""
VIOL_TOL = 1e-6
"""...and its largest constraint violation is ``≤ VIOL_TOL``."""


def peer_dir() -> Path:
    """``$PDNN_PEER_DIR`` or ``../shared/peer/maros_meszaros`` next to the repository."""
    env = os.environ.get("PDNN_PEER_DIR")
    if env:
        return Path(env)
    return Path(__file__).resolve().parents[2].parent / "shared" / "peer" / "maros_meszaros"


@dataclass(frozen=True, eq=False)
class PeerProblem:
    """A peer problem: the QP and what is known about its solution."""

    name: str
    qp: QP
    x_ref: np.ndarray | None
    objective_ref: float | None
    constant: float

    def objective(self, u) -> float:
        """The objective including the file's constant term (``QP.objective`` adds it)."""
        return self.qp.objective(u)


def load_peer(path) -> PeerProblem:
    """Read a peer ``.npz`` (see the module docstring)."""
    path = Path(path)
    from pdnn_circuit.core.qp import load_qp

    qp = load_qp(path)
    with np.load(path, allow_pickle=False) as z:
        x_ref = np.asarray(z["x_ref"], float) if "x_ref" in z.files else None
        f_ref = float(z["objective_ref"]) if "objective_ref" in z.files else None
    return PeerProblem(path.stem, qp, x_ref, f_ref, qp.constant)


def split_equalities(qp: QP, rtol: float = 1e-12) -> QP:
    """Turn pairs of opposite rows ``a·x ≤ b``, ``−a·x ≤ −b`` of ``E`` into ``Aeq, beq``."""
    E, b = qp.E, qp.b
    used = np.zeros(qp.m, dtype=bool)
    eq_rows, eq_rhs = [], []
    for i in range(qp.m):
        if used[i]:
            continue
        scale = max(1.0, float(np.max(np.abs(E[i]))), abs(b[i]))
        for j in range(i + 1, qp.m):
            if (not used[j] and np.max(np.abs(E[i] + E[j])) <= rtol * scale
                    and abs(b[i] + b[j]) <= rtol * scale):
                used[i] = used[j] = True
                eq_rows.append(E[i])
                eq_rhs.append(b[i])
                break
    keep = ~used
    Aeq = np.vstack([qp.Aeq] + ([np.array(eq_rows)] if eq_rows else []))
    beq = np.concatenate([qp.beq, np.array(eq_rhs)])
    return QP(W=qp.W, c=qp.c, E=E[keep] if keep.any() else None, b=b[keep] if keep.any() else None,
              lb=qp.lb, ub=qp.ub, Aeq=Aeq if Aeq.shape[0] else None, beq=beq if beq.size else None,
              constant=qp.constant)


@dataclass
class PeerRow:
    """One line of the peer table (``None`` where not applicable)."""

    name: str
    n: int
    m: int
    meq: int
    status: str
    correct: bool
    objective: float | None
    objective_error: float | None
    violation: float | None
    settle_lambda: float | None        # preconditioned circuit (the reported solve)
    t_reached_lambda: float | None
    settle_lambda_plain: float | None  # the same circuit without preconditioning
    t_reached_lambda_plain: float | None
    status_plain: str
    peak_net_plain: float | None
    peak_net: float | None
    max_weight_plain: float
    max_weight: float
    wall_s: float
    wall_plain_s: float
    message: str
    tol_plain: float | None = None     # the plain run's tol: raised to what double precision certifies

    def to_dict(self) -> dict:
        from pdnn_circuit.core.solution import jsonable

        return jsonable(asdict(self))


def _peak(lvi, traj) -> float | None:
    from pdnn_circuit.circuit.scaling import ideal_nets, net_peaks

    if traj is None or len(traj) == 0:
        return None
    D = np.asarray(traj)
    D = D[np.all(np.isfinite(D), axis=1)]
    if not D.size:
        return None
    # thin very long records: the peak of a smooth transient is kept by every other point
    if D.shape[0] > 4000:
        D = D[np.linspace(0, D.shape[0] - 1, 4000).astype(int)]
    return max(net_peaks(ideal_nets(lvi, D)).values())


def _lam(sol, key="settle"):
    if key == "settle":
        v = sol.settle_time_lambda
    else:
        v = sol.extra.get("t_reached_s", np.nan) / sol.lam
    return float(v) if np.isfinite(v) else None


def run_problem(prob: PeerProblem | str | os.PathLike, *, precondition: bool = True,
                compare: bool = True, native_equalities: bool = False, tol: float = 1e-9,
                t_max_lambda: float | None = None, max_wall: float = 30.0, max_wall_plain: float = 10.0,
                method: str = "pwl", lam: float = 1e-6) -> tuple[PeerRow, object]:
    """Solve one peer problem on the ideal circuit; returns ``(row, solution)``.

    ``precondition=False`` makes the plain circuit the reported solve; ``compare`` runs
    the other variant as well (budget ``max_wall_plain``) for the before/after columns.
    ``t_max_lambda`` ``None`` (default) gives each run the circuit-time budget ``solve``
    scales to the programmed problem (:func:`pdnn_circuit.core.budgets.horizon`).
    """
    from pdnn_circuit.circuit.solve import solve
    from pdnn_circuit.core.precondition import precondition as _precondition

    if not isinstance(prob, PeerProblem):
        prob = load_peer(prob)
    qp = split_equalities(prob.qp) if native_equalities else prob.qp
    wall0 = time.perf_counter()
    feas = qp.check_feasibility()
    kw = dict(lam=lam, tol=tol, t_max=None if t_max_lambda is None else t_max_lambda * lam, method=method,
              check=False,
              record=True, max_steps=10 ** 7)
    pre = _precondition(qp)
    plain_lvi, scaled_lvi = qp.to_lvi(), pre.scaled.to_lvi()
    wmax_plain = float(np.max(np.abs(plain_lvi.M)))
    wmax = float(np.max(np.abs(scaled_lvi.M))) if precondition else wmax_plain
    if feas.status not in ("feasible", "undecided"):
        return PeerRow(prob.name, qp.n, qp.m, qp.meq, feas.status, False, None, None, None, None, None,
                       None, None, feas.status, None, None, wmax_plain, wmax,
                       time.perf_counter() - wall0, 0.0, feas.message), None
    from pdnn_circuit.core.ideal import min_tol

    # the plain circuit at the finest tolerance double precision certifies for it
    tol_plain = max(tol, min_tol(plain_lvi))

    def run(pre, wall_budget):
        return solve(qp, precondition=pre, max_wall=wall_budget, **dict(kw, tol=tol if pre else tol_plain))

    sol = run(precondition, max_wall)
    wall = time.perf_counter() - wall0
    other = None
    wall_other = 0.0
    if compare:
        t1 = time.perf_counter()
        other = run(not precondition, max_wall_plain)
        wall_other = time.perf_counter() - t1
    plain, prec = (other, sol) if precondition else (sol, other)
    peak_plain = _peak(plain_lvi, plain.trajectory) if plain is not None else None
    peak_prec = (_peak(scaled_lvi, pre.scale(prec.trajectory))
                 if prec is not None and prec.trajectory is not None else None)
    f = prob.objective(sol.u) if np.all(np.isfinite(sol.u)) else np.nan
    err = (abs(f - prob.objective_ref) / max(1.0, abs(prob.objective_ref))
           if prob.objective_ref is not None and np.isfinite(f) else None)
    viol = float(sol.violation) if np.isfinite(sol.violation) else None
    correct = (sol.status == "solved" and viol is not None and viol <= VIOL_TOL
               and (err is None or err <= OBJ_TOL))
    row = PeerRow(
        name=prob.name, n=qp.n, m=qp.m, meq=qp.meq, status=sol.status, correct=bool(correct),
        objective=float(f) if np.isfinite(f) else None, objective_error=err, violation=viol,
        settle_lambda=_lam(prec) if prec is not None else None,
        t_reached_lambda=_lam(prec, "t") if prec is not None else None,
        settle_lambda_plain=_lam(plain) if plain is not None else None,
        t_reached_lambda_plain=_lam(plain, "t") if plain is not None else None,
        status_plain=plain.status if plain is not None else "",
        peak_net_plain=peak_plain, peak_net=peak_prec, max_weight_plain=wmax_plain,
        max_weight=float(np.max(np.abs(scaled_lvi.M))), wall_s=wall,
        wall_plain_s=(wall_other if precondition else wall), message=sol.message,
        tol_plain=tol_plain)
    for s in (sol, other):  # the recorded transients are large; the row has what is needed
        if s is not None:
            s.trajectory = None
            s.t = None
    return row, sol


def run_folder(folder, **kw) -> list[PeerRow]:
    """:func:`run_problem` for every ``*.npz`` of ``folder`` (sorted by name)."""
    folder = Path(folder)
    if not folder.is_dir():
        raise ValueError(f"{folder}: not a folder")
    files = sorted(folder.glob("*.npz"))
    if not files:
        raise ValueError(f"{folder}: no .npz problems")
    return [run_problem(f, **kw)[0] for f in files]


def summary(rows) -> dict:
    """``{"total", "settled", "correct", "all_correct"}``."""
    total = len(rows)
    settled = sum(r.status == "solved" for r in rows)
    correct = sum(r.correct for r in rows)
    return {"total": total, "settled": settled, "correct": correct, "all_correct": correct == total}

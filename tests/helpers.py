"""Helpers shared by the test modules of every folder (import them: ``from helpers import random_qp``).

Test modules never import each other; what two of them share lives here (plain functions and
classes) or in ``conftest.py`` (fixtures, hooks, the hypothesis profile), which also puts this
folder on ``sys.path``.

* :func:`require` / :func:`require_tool`: an optional module or executable; skip without it,
  fail when ``PDNN_REQUIRE_TOOLS`` is set;
* :func:`random_qp`, a generator of random *feasible* convex QPs with a mix of active
  and inactive constraints (feasible by construction; singular-W problems are bounded
  because every variable then has a finite box);
* :func:`kkt_duals`, solver-independent multipliers of ``E u ≤ b`` at a given optimum;
* :func:`scaled_error`; :func:`record_error` and :data:`STATS`, the accuracy figures that
  ``conftest.py`` prints at the end of the run;
* :class:`Slave`, a driver of an FMI 2 FMU by variable name, and :func:`expect_error`.
"""

from __future__ import annotations

import importlib
import os
import shutil
from dataclasses import dataclass

import numpy as np
import pytest

from pdnn_circuit import QP


# ------------------------------------------------------------------------ optional tools
def require(module: str):
    """Import an optional test dependency; skip without it, fail under ``PDNN_REQUIRE_TOOLS``."""
    try:
        return importlib.import_module(module)
    except ImportError:
        if os.environ.get("PDNN_REQUIRE_TOOLS"):
            pytest.fail(f"{module} is required (PDNN_REQUIRE_TOOLS is set) but not installed")
        pytest.skip(f"{module} not installed")


def require_tool(name: str) -> str:
    """Path of an executable; skip without it, fail under ``PDNN_REQUIRE_TOOLS``."""
    path = shutil.which(name)
    if path is None:
        if os.environ.get("PDNN_REQUIRE_TOOLS"):
            pytest.fail(f"{name} is required (PDNN_REQUIRE_TOOLS is set) but not on PATH")
        pytest.skip(f"{name} not on PATH")
    return path


# ----------------------------------------------------------------------- random QPs
@dataclass
class RandomQP:
    """A generated problem and what the generator knows about it."""

    qp: QP
    x0: np.ndarray          # a feasible point (``E x0 ≤ b``, ``lb ≤ x0 ≤ ub``)
    tight: np.ndarray       # rows of E with zero slack at x0
    singular: bool
    kkt_optimum: bool       # True when x0 was made an optimum by the choice of c


def random_qp(rng: np.random.Generator, n: int, m: int, *, singular: bool = False,
              kkt: bool | None = None, inf_bounds: bool | None = None,
              equal_bounds: bool = False, eig_range=(0.2, 2.0), row_norm=1.0) -> RandomQP:
    """A random feasible convex QP ``min ½uᵀWu + cᵀu s.t. Eu ≤ b, lb ≤ u ≤ ub``.

    Construction: a point ``x0`` is drawn, the box is put around it (``lb ≤ x0 ≤ ub``;
    with ``equal_bounds`` some components get ``lb = ub = x0``), and
    ``b = E x0 + slack`` with about a third of the slacks exactly 0, so that those rows
    pass through ``x0`` and can be active at the optimum. Feasibility is therefore by
    construction.

    ``c`` is chosen one of two ways (``kkt``; random when None):

    * ``kkt=True``: ``c = −W x0 − E_Tᵀ y − z`` with ``y > 0`` on part of the tight rows and
      ``z`` the multipliers of the box components that sit on a bound, so ``x0`` satisfies
      the KKT conditions: it is *an* optimum with strictly active constraints (and, for PD
      ``W``, *the* optimum);
    * ``kkt=False``: ``c`` is a random vector large enough that the unconstrained minimiser
      usually lies outside the feasible set, so some constraints are active and others not;
      rows that are nearly (but not) active at the optimum are then moved outwards by
      0.05 (found with DAQP), which does not change the optimum.

    ``W = V diag(λ) Vᵀ`` with eigenvalues in ``eig_range`` and ``E`` scaled to spectral
    norm ``e_norm`` (random in [0.5, 2] by default), so that ‖M‖ and the circuit's
    convergence rate stay moderate; with ``singular`` about half of them are exactly 0 and every
    variable gets a finite box, so the problem is bounded. Otherwise, with ``inf_bounds``
    (random when None) some bounds are ±inf.
    """
    Q, _ = np.linalg.qr(rng.standard_normal((n, n)))
    eig = rng.uniform(*eig_range, size=n)
    if singular:
        r = int(rng.integers(0, max(1, n // 2) + 1)) if n > 1 else 0  # rank r < n
        eig[r:] = 0.0
    W = (Q * eig) @ Q.T
    W = 0.5 * (W + W.T)
    if singular:
        W[np.abs(W) < 1e-15] = 0.0
    x0 = rng.uniform(-1.0, 1.0, size=n)
    lb = x0 - rng.uniform(0.05, 1.5, size=n)
    ub = x0 + rng.uniform(0.05, 1.5, size=n)
    at_lb = rng.random(n) < 0.2          # x0 sits on some bounds so that they can be active
    at_ub = (~at_lb) & (rng.random(n) < 0.2)
    lb[at_lb] = x0[at_lb]
    ub[at_ub] = x0[at_ub]
    if equal_bounds:
        fixed = rng.random(n) < 0.3
        fixed[int(rng.integers(n))] = True
        lb[fixed] = ub[fixed] = x0[fixed]
        at_lb = at_lb & ~fixed
        at_ub = at_ub & ~fixed
    if inf_bounds is None:
        inf_bounds = bool(rng.random() < 0.5)
    if inf_bounds and not singular:
        free_lo = (rng.random(n) < 0.4) & ~at_lb & (lb < ub)
        free_hi = (rng.random(n) < 0.4) & ~at_ub & (lb < ub)
        lb[free_lo] = -np.inf
        ub[free_hi] = np.inf
        at_lb &= ~free_lo
        at_ub &= ~free_hi
    E = rng.standard_normal((m, n))
    if m:
        E *= row_norm / np.linalg.norm(E, axis=1, keepdims=True)
    # Rows through x0: at most about n/2 of them, so that the constraints active at the
    # optimum stay linearly independent (LICQ) and the multipliers unique; more would
    # make the LVI solution set non-singleton and its convergence rate arbitrarily slow.
    n_tight = min(m, int(rng.integers(0, max(1, (n - int(at_lb.sum() + at_ub.sum())) // 2) + 1)))
    tight = np.zeros(m, dtype=bool)
    tight[rng.choice(m, size=n_tight, replace=False)] = True
    slack = rng.uniform(0.05, 1.0, size=m)
    slack[tight] = 0.0
    b = E @ x0 + slack
    if kkt is None:
        kkt = bool(rng.random() < 0.5)
    if kkt:
        y = np.where(tight & (rng.random(m) < 0.7), rng.uniform(0.1, 2.0, size=m), 0.0)
        z = np.zeros(n)  # multiplier of the box: + on an active upper, − on an active lower
        z[at_ub] = rng.uniform(0.1, 2.0, size=int(at_ub.sum()))
        z[at_lb] = -rng.uniform(0.1, 2.0, size=int(at_lb.sum()))
        if equal_bounds:
            z[fixed] = rng.uniform(-2.0, 2.0, size=int(fixed.sum()))
        c = -(W @ x0) - E.T @ y - z
    else:
        c = 1.5 * rng.standard_normal(n)
    qp = QP(W=W, c=c, E=E if m else None, b=b if m else None, lb=lb, ub=ub)
    if not kkt and m:
        # Keep the problem away from degeneracy: a row that is *nearly* active at the
        # optimum (slack ε ≪ 1) makes the circuit slide for a time ∝ 1/ε while its
        # multiplier drains (a property of eq. (32), not of the integrator). Moving such a
        # row outwards by a margin leaves the optimum unchanged (the row is inactive).
        require("daqp")
        from pdnn_circuit.core.baselines import solve_daqp

        ref = solve_daqp(qp)
        if ref.solved:
            gap = b - E @ ref.u
            near = (gap > 1e-7) & (gap < 0.05)
            if near.any():
                b = b + np.where(near, 0.05, 0.0)
                qp = QP(W=W, c=c, E=E, b=b, lb=lb, ub=ub)
    return RandomQP(qp=qp, x0=x0, tight=tight, singular=singular, kkt_optimum=kkt)


# ----------------------------------------------------------------------- references
def kkt_duals(qp: QP, u, act_tol: float = 1e-7) -> np.ndarray:
    """Multipliers ``y ≥ 0`` of ``E u ≤ b`` at an optimum ``u`` (independent of any solver).

    Nonnegative least squares on the stationarity condition
    ``W u + c + E_Aᵀ y_A + z⁺ − z⁻ = 0`` over the rows ``A`` active at ``u`` and the
    variables sitting on their upper (``z⁺ ≥ 0``) or lower (``z⁻ ≥ 0``) bound.
    """
    from scipy.optimize import nnls

    u = np.asarray(u, dtype=float)
    n, m = qp.n, qp.m
    act = np.flatnonzero(qp.E @ u - qp.b >= -act_tol) if m else np.zeros(0, int)
    at_ub = np.flatnonzero(u >= qp.ub - act_tol)
    at_lb = np.flatnonzero(u <= qp.lb + act_tol)
    cols = [qp.E[act].T, np.eye(n)[:, at_ub], -np.eye(n)[:, at_lb]]
    A = np.hstack(cols)
    g = qp.W @ u + qp.c
    y = np.zeros(m)
    if A.shape[1]:
        sol, _ = nnls(A, -g, maxiter=50 * A.shape[1] + 100)
        y[act] = sol[: act.size]
    return y


def scaled_error(u, u_ref) -> float:
    """``‖u − u_ref‖∞ / max(1, ‖u_ref‖∞)``: absolute for small solutions, relative for big."""
    u, u_ref = np.asarray(u, float), np.asarray(u_ref, float)
    return float(np.max(np.abs(u - u_ref)) / max(1.0, float(np.max(np.abs(u_ref)))))


# ------------------------------------------------------------- accuracy bookkeeping
STATS: dict[str, list[float]] = {}
"""Scaled errors against the digital references, by category; printed at session end."""


def record_error(category: str, value: float) -> None:
    STATS.setdefault(category, []).append(float(value))


# ------------------------------------------------------------------------ FMU driver
class Slave:
    """A small driver over fmpy's FMU2Slave that speaks variable names and records log messages."""

    def __init__(self, path, name="inst", tol=None, params=None, init=True):
        from fmpy import extract, read_model_description
        from fmpy.fmi2 import FMU2Slave

        from pdnn_circuit.export.fmu.runner import fmi2_callbacks

        self.md = read_model_description(str(path))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.k = next(int(v.start) for v in self.md.modelVariables if v.name == "k")
        self.dir = extract(str(path))
        self.messages = []

        def logger(env, inst, status, cat, msg):
            self.messages.append((status, msg.decode()))

        self._cb = cb = fmi2_callbacks(logger)
        self.s = FMU2Slave(guid=self.md.guid, unzipDirectory=self.dir,
                           modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=name)
        self.s.instantiate(callbacks=cb)
        self.t = 0.0
        if init:
            self.s.setupExperiment(startTime=0.0)
            self.s.enterInitializationMode()
            p = dict(params or {})
            if tol is not None:
                p["tol"] = tol
            for key, val in p.items():
                self.set(key, val)
            self.s.exitInitializationMode()

    def names(self, fam):
        return [f"{fam}[{i + 1}]" for i in range(self.k)]

    def set(self, name, value):
        self.s.setReal([self.vr[name]], [float(value)])

    def program(self, lvi):
        big = 1e30
        vrs = [self.vr[f"M[{i + 1},{j + 1}]"] for i in range(self.k) for j in range(self.k)]
        self.s.setReal(vrs, list(lvi.M.reshape(-1)))
        self.s.setReal([self.vr[n] for n in self.names("p")], list(lvi.p))
        self.s.setReal([self.vr[n] for n in self.names("lo")], list(np.maximum(lvi.lo, -big)))
        self.s.setReal([self.vr[n] for n in self.names("hi")], list(np.minimum(lvi.hi, big)))

    def step(self, h):
        self.s.doStep(self.t, h)
        self.t += h

    def step_to(self, t):
        self.s.doStep(self.t, t - self.t)
        self.t = t

    @property
    def d(self):
        return np.array(self.s.getReal([self.vr[n] for n in self.names("d")]))

    def real(self, name):
        return self.s.getReal([self.vr[name]])[0]

    @property
    def settled(self):
        return bool(self.s.getBoolean([self.vr["settled"]])[0])

    @property
    def steps(self):
        return self.s.getInteger([self.vr["steps"]])[0]

    def free(self):
        self.s.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


def expect_error(s, fn, *args):
    """Call ``fn(*args)`` on :class:`Slave` ``s``: it must fail with an FMI error and log a
    message; returns the last message logged."""
    from fmpy.fmi1 import FMICallException

    before = len(s.messages)
    with pytest.raises(FMICallException):
        fn(*args)
    assert len(s.messages) > before, "an error must come with a log message"
    return s.messages[-1][1]


# ------------------------------------------------------------------ documentation
REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
"""The repository's top folder (README.md, docs/)."""


def doc_files() -> list[str]:
    """Paths of the user documentation: README.md, then every ``docs/*.md`` in name order."""
    docs = os.path.join(REPO, "docs")
    pages = sorted(f for f in os.listdir(docs) if f.endswith(".md")) if os.path.isdir(docs) else []
    return [os.path.join(REPO, "README.md")] + [os.path.join(docs, f) for f in pages]


def doc_text() -> str:
    """The text of README.md and of every ``docs/*.md`` page, concatenated (pages joined by a newline)."""
    parts = []
    for path in doc_files():
        with open(path, encoding="utf-8") as fh:
            parts.append(fh.read())
    return "\n".join(parts)


def package_modules(root) -> dict:
    """``{dotted module name: path}`` of every module of ``root/pdnn_circuit`` (packages by their ``__init__``)."""
    import pathlib

    root = pathlib.Path(root)
    mods = {}
    for f in sorted((root / "pdnn_circuit").rglob("*.py")):
        parts = f.relative_to(root).with_suffix("").parts
        if parts[-1] == "__init__":
            parts = parts[:-1]
        mods[".".join(parts)] = f
    return mods


# ------------------------------------------------------------- the circuit's effects
def effect_boards() -> dict:
    """Circuit specs with each multiplier, integrator and limiter effect alone on an
    otherwise ideal board, and all of them (the ``analog-multiplier`` preset), by name."""
    from pdnn_circuit.circuit.spec import get_spec

    ideal = get_spec("ideal")
    return {
        "bits": ideal.with_(name="bits", mul_range=1.0, mul_bits=8),
        "input-clip": ideal.with_(name="input-clip", mul_input_range=0.3),
        "mul-poles": ideal.with_(name="mul-poles", mul_bandwidth=1e6),
        "mul-slew": ideal.with_(name="mul-slew", mul_bandwidth=1e6, mul_slew_rate=2e5),
        "int-pole": ideal.with_(name="int-pole", int_gbw=1e6),
        "recovery": ideal.with_(name="recovery", lim_recovery=2e-7),
        "analog-multiplier": get_spec("analog-multiplier"),
    }


def unit_weight_lvi(seed: int, n: int = 4, m: int = 3):
    """A random QP's LVI with its weights and sources divided by ``max |M|``: within every
    preset's multiplier range (any LVI is a valid program of the board)."""
    from pdnn_circuit.core.lvi import LVI

    lvi = random_qp(np.random.default_rng(seed), n, m, inf_bounds=False).qp.to_lvi()
    c = float(np.max(np.abs(lvi.M)))
    return LVI(M=lvi.M / c, p=lvi.p / c, lo=lvi.lo, hi=lvi.hi, n=lvi.n)

"""QP solver backends of the closed loop: one small interface, swappable.

A backend turns one sample's :class:`~pdnn_circuit.loop.mpc.MPCProblem` into a
:class:`SampleResult`. The circuit backends keep their state between samples — the
integrators keep their charge (the physical warm start) and the board (its sampled
component values) stays the same while it is re-programmed with each sample's QP.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from pdnn_circuit.loop.mpc import MPCProblem

__all__ = ["SampleResult", "Programmed", "Backend", "EmulatorBackend", "DigitalBackend", "make_backend", "BACKENDS",
           "closed_loop_kappa", "rest_status"]

BACKENDS = ("fmu", "emulator", "slsqp", "osqp")


def closed_loop_kappa(spec, lvi) -> float:
    """The signal scale (V/unit) of a board that serves a whole closed loop.

    The scale is a design decision, fixed for the board: a numeric ``signals.scale`` is
    used as it is; ``"auto"`` takes the first sample's auto scale with a further factor
    2 of headroom, since later samples' QPs differ.
    """
    from pdnn_circuit.circuit.scaling import choose_scale

    if spec.scale != "auto":
        return float(spec.scale)
    if not np.isfinite(spec.rail):
        return 1.0  # what choose_scale gives without rails, without its ideal run
    kappa, _ = choose_scale(lvi, spec.rail, spec.headroom)
    return 0.5 * kappa


@dataclass(frozen=True, eq=False)
class Programmed:
    """What a circuit backend ran for one recorded sample, enough to run it again on the
    emulator (:func:`pdnn_circuit.circuit.convergence.sample_convergence`, for the convergence figure).

    Attributes
    ----------
    real : Realization — the board (its sampled component values)
    lvi : LVI — the sample's programmed problem (problem units)
    kappa : float — signal scale, V per problem unit
    d0 : ndarray (k,) — integrator outputs at the start of the sample, problem units
    tol : float — the backend's settling tolerance (problem units)
    y0 : ndarray (n_states,) or None — the whole circuit state at the start, V, where it is
        not ``CircuitModel.initial_state(d0)`` (summer outputs carried over from the previous
        sample's programming, as the FMU does)
    """

    real: object
    lvi: object
    kappa: float
    d0: np.ndarray
    tol: float
    y0: np.ndarray | None = None


@dataclass
class SampleResult:
    """Outcome of one sample's QP.

    Attributes
    ----------
    du : ndarray (2 N_u,) — input increments Δu
    status : str — ``"solved"`` or the failure status (``"saturated"``: the circuit settled
        with nets held at the rails, so its output is not the QP's solution)
    settle_time : float — circuit settling time, s (nan for digital solvers)
    residual : float — projection residual of the nominal LVI at the output
    rate : float — fitted exponential convergence rate of the circuit, 1/s (nan: digital)
    wall_time : float — wall-clock seconds spent on this sample
    t, d : ndarray — the circuit's transient (circuit s, problem units), when recorded
    programmed : Programmed — board, problem, scale and start of a recorded sample
    clipped : list of str — nets held at the rails when the sample came to rest
    """

    du: np.ndarray
    status: str
    settle_time: float = np.nan
    residual: float = np.nan
    rate: float = np.nan
    wall_time: float = 0.0
    t: np.ndarray | None = field(default=None, repr=False)
    d: np.ndarray | None = field(default=None, repr=False)
    programmed: Programmed | None = field(default=None, repr=False)
    clipped: list = field(default_factory=list, repr=False)


def rest_status(model, d, settled: bool):
    """``(status, clipped)`` of a circuit sample whose integrators ended at ``d`` (problem
    units): ``"saturated"`` when it settled with nets held at the rails
    (:meth:`~pdnn_circuit.circuit.emulator.CircuitModel.clipped_at_rest`), else ``"solved"`` /
    ``"not_settled"``. ``model`` is the programmed board (one instance)."""
    if not settled:
        return "not_settled", []
    clipped = model.clipped_at_rest(model.initial_state(d))
    return ("saturated" if clipped else "solved"), clipped


class Backend:
    """Contract: ``solve(problem, record=None) -> SampleResult``; ``close()`` frees resources.

    ``record`` asks a circuit backend to return this sample's transient (``t``, ``d``) for
    the figures; ``None`` means the backend's own ``record`` setting. Digital backends
    ignore it.
    """

    name = "backend"
    is_circuit = False

    def solve(self, problem: MPCProblem, record=None) -> SampleResult:  # pragma: no cover - interface
        raise NotImplementedError

    def close(self) -> None:
        pass


class EmulatorBackend(Backend):
    """The netlist emulator (:mod:`pdnn_circuit.circuit.emulator`) as the MPC's QP solver.

    Parameters
    ----------
    circuit : preset name, TOML path or CircuitSpec
    seed : int — the board's component values
    tol : float — settling tolerance (problem units)
    record : bool — keep every sample's transient (for the convergence figure)
    warm_start : bool — start each sample from the previous integrator outputs
    """

    name = "emulator"
    is_circuit = True

    def __init__(self, circuit="ideal", *, seed=0, tol=1e-6, record=True, warm_start=True,
                 lam=None, max_wall=30.0):
        from pdnn_circuit.circuit.spec import get_spec

        self.spec = get_spec(circuit)
        if lam is not None:
            self.spec = self.spec.with_(lam=float(lam))
        self.seed, self.tol, self.record, self.warm = seed, float(tol), record, warm_start
        self.max_wall = max_wall
        self._real = None
        self._kappa = None
        self._d = None
        self._rows = None

    def _board(self, lvi):
        from pdnn_circuit.circuit.emulator import prepare

        if self._real is None or self._real.k != lvi.k:
            self._real = prepare(lvi, self.spec.with_(scale=1.0), seed=self.seed).real
            self._kappa = closed_loop_kappa(self.spec, lvi)
            self._d = None
        return self._real, self._kappa

    def solve(self, problem: MPCProblem, record=None) -> SampleResult:
        from pdnn_circuit.circuit.emulator import program, run_model

        t0 = time.perf_counter()
        lvi = problem.qp.to_lvi()
        real, kappa = self._board(lvi)
        model = program(real, lvi, kappa)
        rows = tuple(problem.state_rows)
        d0 = self._d if (self.warm and self._d is not None and rows == self._rows) else None
        run = run_model(model, tol=self.tol, t_max=1e5 * self.spec.lam, d0=d0, record=True,
                        max_wall=self.max_wall)
        d = run.d[0]
        self._d, self._rows = d.copy(), rows
        clipped = model.clipped_at_rest(run.ys[-1]) if run.status == "settled" else []
        status = ("saturated" if clipped else "solved") if run.status == "settled" else "not_settled"
        rec = self.record if record is None else bool(record)
        start = np.zeros(lvi.k) if d0 is None else np.array(d0, dtype=float)
        return SampleResult(du=d[:problem.qp.n].copy(), status=status, clipped=clipped,
                            settle_time=float(run.settle_time[0]), residual=lvi.residual(d),
                            rate=run.convergence_rate(0, self.tol), wall_time=time.perf_counter() - t0,
                            t=run.t if rec else None,
                            d=(run.ys[:, 0, :lvi.k] / kappa) if rec else None,
                            programmed=Programmed(real, lvi, kappa, start, self.tol) if rec else None)


class DigitalBackend(Backend):
    """A digital QP solver (``slsqp``, the paper's SQP comparison, or ``osqp``, exact
    reference), warm-started from the previous sample's solution."""

    is_circuit = False

    def __init__(self, solver="osqp"):
        from pdnn_circuit.core.baselines import BASELINES

        if solver not in BASELINES:
            raise ValueError(f"solver: unknown digital solver {solver!r}")
        self.name = solver
        self._fn = BASELINES[solver]
        self._prev = None

    def solve(self, problem: MPCProblem, record=None) -> SampleResult:
        t0 = time.perf_counter()
        kw = {}
        if self._prev is not None and self._prev.shape == (problem.qp.n,):
            kw = {"x0": self._prev} if self.name == "slsqp" else ({"warm": self._prev} if self.name == "osqp" else {})
        try:
            res = self._fn(problem.qp, **kw)
        except MemoryError:
            raise
        except Exception as exc:  # the solver gave up on this sample (e.g. OSQP's setup on huge data)
            self._prev = None
            return SampleResult(du=np.full(problem.qp.n, np.nan), status=f"failed ({type(exc).__name__})",
                                wall_time=time.perf_counter() - t0, residual=np.nan)
        self._prev = res.u.copy()
        return SampleResult(du=res.u.copy(), status=res.status, wall_time=time.perf_counter() - t0,
                            residual=np.nan)


def make_backend(name: str, *, circuit="ideal", seed=0, tol=1e-6, record=True, **kw) -> Backend:
    """Backend by name: ``fmu``, ``emulator``, ``slsqp``, ``osqp``."""
    if name == "emulator":
        return EmulatorBackend(circuit, seed=seed, tol=tol, record=record, **kw)
    if name in ("slsqp", "osqp"):
        return DigitalBackend(name)
    if name == "fmu":
        try:
            from pdnn_circuit.loop.backends.fmu import FMUBackend
        except ImportError as exc:
            raise ValueError(f"solver: the fmu backend is not available ({exc})") from None
        return FMUBackend(circuit, seed=seed, tol=tol, record=record, **kw)
    raise ValueError(f"solver: unknown backend {name!r} (choose from {', '.join(BACKENDS)})")

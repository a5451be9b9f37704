"""Closed-loop co-simulation: plant ⇄ MPC sampler ⇄ QP solver (circuit or digital).

One loop, per sample k (τ apart)::

    pose → reference at t_k → tracking error (3) → MPC QP (26)-(28) → program the
    circuit → run it → Δu → u_e(k) = u_e(k−1) + Δu(k) → (v, ω) by (5) → hold (v, ω)
    for τ → integrate the unicycle (1)

An infeasible sample (e.g. an initial error outside the state bounds) is solved with
the state constraints dropped (``soften_state``), counted, and the run goes on.
"""

from __future__ import annotations

import math
import sys
import time
from dataclasses import dataclass, field

import numpy as np

from pdnn_circuit.loop.backends import make_backend
from pdnn_circuit.loop.backends.base import Backend
from pdnn_circuit.loop.mpc import MPCConfig, build_qp
from pdnn_circuit.loop.plant import Unicycle, inputs_from_error_inputs, tracking_error

__all__ = ["CosimResult", "RecordedSample", "run_closed_loop", "position_difference"]

LOG_COLUMNS = ("t", "x", "y", "theta", "x_r", "y_r", "theta_r", "x_e", "y_e", "theta_e",
               "u1", "u2", "du1", "du2", "v", "omega", "settle_time_s", "residual", "rate_per_s",
               "status", "softened")


@dataclass(eq=False)
class RecordedSample:
    """A sample whose circuit transient was kept for the convergence figure.

    Attributes
    ----------
    k : int — sample index
    t, d : ndarray (T,), (T, k) — the points the backend recorded (circuit s, problem units)
    status : str — the backend's status of the sample
    settle_time : float — the backend's settling time, s (nan: not settled)
    rate : float — the backend's fitted convergence rate, 1/s
    programmed : Programmed or None — what the circuit ran (to run the sample again)
    qp : QP — the sample's QP
    """

    k: int
    t: np.ndarray
    d: np.ndarray
    status: str
    settle_time: float
    rate: float
    programmed: object
    qp: object


@dataclass
class CosimResult:
    """A closed-loop run.

    Attributes
    ----------
    log : dict of ndarray — per-sample columns (:data:`LOG_COLUMNS`)
    config : MPCConfig
    solver : str
    tau : float — sampling interval, s
    wall_time : float — s
    transients : list of RecordedSample — the circuit transients kept for the figures
    """

    log: dict
    config: MPCConfig
    solver: str
    tau: float
    wall_time: float
    infeasible_steps: int
    failed_steps: int
    max_violation: float
    saturated_steps: int = 0
    transients: list = field(default_factory=list, repr=False)
    unstable_steps: int = 0
    unstable_reason: str | None = None

    @property
    def steps(self) -> int:
        return len(self.log["t"])

    def position_error(self) -> np.ndarray:
        return np.hypot(self.log["x_r"] - self.log["x"], self.log["y_r"] - self.log["y"])

    def summary(self) -> dict:
        """The JSON summary of ``pdnn-circuit cosim``."""
        pe = self.position_error()
        st = self.log["settle_time_s"]
        rates = self.log["rate_per_s"]
        max_settle = float(np.nanmax(st)) if np.any(np.isfinite(st)) else float("nan")
        return {
            "solver": self.solver,
            "steps": self.steps,
            "sample_time_s": self.tau,
            "rms_position_error_m": float(np.sqrt(np.mean(pe ** 2))),
            "max_position_error_m": float(np.max(pe)),
            "final_position_error_m": float(pe[-1]),
            "max_abs_heading_error_rad": float(np.max(np.abs(self.log["theta_e"]))),
            "max_constraint_violation": self.max_violation,
            "infeasible_steps": self.infeasible_steps,
            "failed_steps": self.failed_steps,
            "saturated_steps": self.saturated_steps,
            # samples whose board was judged unstable (failed ones too), and the first one's reason
            "unstable_steps": self.unstable_steps,
            "unstable_reason": self.unstable_reason,
            "max_settle_time_s": max_settle,
            # τ / worst settling time — only when every sample settled: a sample that did not
            # (or came to rest saturated) leaves the worst case unknown
            "realtime_margin": (self.tau / max_settle if max_settle > 0 and self.failed_steps == 0
                                else float("nan")),
            "min_convergence_rate_per_s": float(np.nanmin(rates)) if np.any(np.isfinite(rates)) else float("nan"),
            "wall_time_s": self.wall_time,
            "wall_per_step_s": self.wall_time / max(self.steps, 1),
        }

    def to_csv(self, path) -> None:
        import csv

        from pdnn_circuit.core.atomic import atomic_write

        with atomic_write(path, newline="") as fh:
            w = csv.writer(fh)
            w.writerow(LOG_COLUMNS)
            for i in range(self.steps):
                w.writerow([self.log[c][i] if c == "status" else f"{self.log[c][i]:.10g}" for c in LOG_COLUMNS])


def position_difference(a: CosimResult, b: CosimResult) -> float:
    """How far two runs of one scenario drove apart: ``max_k ‖p_a(k) − p_b(k)‖₂``, m.

    ``p(k) = (x, y)`` is the robot's position at sample ``k``. The runs must have the same
    number of samples (the same scenario, e.g. with the circuit and with OSQP).

    Raises
    ------
    ValueError — ``b``: the runs have different numbers of samples
    """
    if a.steps != b.steps:
        raise ValueError(f"b: {b.steps} samples, but a has {a.steps} (runs of one scenario are compared)")
    return float(np.max(np.hypot(a.log["x"] - b.log["x"], a.log["y"] - b.log["y"])))


def _fmt3(v) -> str:
    return "(" + ", ".join(f"{float(x):.3g}" for x in v) + ")"


def _feasible(prob, last_du) -> bool:
    """Is the sample's QP feasible? Cheap certificates first (Δu = 0, the previous
    increments shifted by one sample), the phase-1 LP only when both fail."""
    qp = prob.qp
    cands = [np.zeros(qp.n)]
    if last_du is not None and last_du.shape == (qp.n,):
        cands.append(np.concatenate([last_du[2:], np.zeros(2)]))
    for u in cands:
        if qp.violation(u) <= 0.0:
            return True
    return qp.check_feasibility().status != "infeasible"  # "undecided": the circuit decides


def run_closed_loop(trajectory, *, duration: float, config: MPCConfig = MPCConfig(),
                    pose0=(0.0, 0.0, 0.0), solver="emulator", circuit="ideal", seed=0, tol=1e-6,
                    backend: Backend | None = None, progress=None, keep_transients=4,
                    programming="scaled", engine="auto") -> CosimResult:
    """Run the closed loop for ``duration`` seconds.

    Parameters
    ----------
    trajectory : Trajectory — the reference (``reference(t)``)
    duration : float — s; ``round(duration/τ)`` samples
    config : MPCConfig — horizons, weights, bounds, τ
    pose0 : (x, y, θ) — initial pose (m, m, rad)
    solver : str — backend name (``emulator``, ``fmu``, ``slsqp``, ``osqp``), unless ``backend``
    circuit, seed, tol : the circuit backends' specification, board seed, settling tolerance
    progress : bool — a progress bar on stderr (default False)
    keep_transients : int — how many circuit transients to keep for the figures
    programming : {"scaled", "raw"} — how the circuit backends program each sample's QP
    engine : {"auto", "compiled", "numpy"} — what runs the ``emulator`` backend's board
        (:func:`pdnn_circuit.native.engine.resolve_engine`)
    """
    from pdnn_circuit.core import limits

    if isinstance(duration, bool) or not (isinstance(duration, (int, float)) and math.isfinite(duration)
                                          and duration > 0):
        raise ValueError(f"duration: must be a finite number > 0, got {duration!r}")
    if isinstance(tol, bool) or not (isinstance(tol, (int, float)) and math.isfinite(tol) and tol > 0):
        raise ValueError(f"tol: must be a finite number > 0, got {tol!r}")
    tau = config.tau
    limits.check("MAX_COSIM_SAMPLES", duration / tau,
                 f"duration: {duration:g} s at τ = {tau:g} s is {duration / tau:.3g} samples, which")
    steps = max(1, int(round(duration / tau)))
    covers = getattr(trajectory, "covers", None)
    if covers is not None:
        why = covers(0.0, (steps - 1) * tau)
        if why:
            raise ValueError(f"duration: {duration:g} s, but {why} (no extrapolation: shorten the run "
                             f"or hold the last point)")
    owned = backend is None
    backend = backend or make_backend(solver, circuit=circuit, seed=seed, tol=tol, programming=programming,
                                      engine=engine)
    plant = Unicycle()
    pose = np.asarray(pose0, dtype=float).reshape(3)
    u_prev = np.zeros(2)
    log = {c: [] for c in LOG_COLUMNS}
    infeasible = failed = saturated = unstable = 0
    unstable_reason = None
    max_viol = 0.0
    transients = []
    last_du = None
    keep_at = set(np.linspace(0, steps - 1, max(keep_transients, 1)).astype(int).tolist())
    t0 = time.perf_counter()
    show = progress if progress is not None else False
    try:
        for k in range(steps):
            t = k * tau
            ref = trajectory.reference(t)
            x_e = tracking_error(pose, ref)
            try:
                with np.errstate(over="ignore", invalid="ignore"):  # an overflow is reported below
                    prob = build_qp(x_e, u_prev, ref.v, ref.omega, config)
                softened = False
                if not _feasible(prob, last_du):
                    prob = build_qp(x_e, u_prev, ref.v, ref.omega, config, soften_state=True)
                    softened = True
                    infeasible += 1
            except ValueError as exc:  # e.g. weights so large that the QP overflows double precision
                raise ValueError(f"the MPC QP of sample {k} (t = {t:g} s) is not valid: {exc} (q = {config.q:g}, "
                                 f"r = {config.r:g}, tracking error {_fmt3(x_e)})") from None
            res = backend.solve(prob, record=k in keep_at)  # transients only for the figures
            du = np.asarray(res.du, dtype=float)
            if res.status != "solved" or not np.all(np.isfinite(du)):
                failed += 1  # a saturated sample is a failed one: its Δu is not the QP's solution
                saturated += res.status == "saturated"
                if res.status == "unstable":
                    unstable += 1
                    if unstable_reason is None:
                        unstable_reason = f"sample {k} (t = {t:g} s): {res.message}"
                du = np.where(np.isfinite(du), du, 0.0)
            max_viol = max(max_viol, prob.qp.violation(du))
            last_du = du
            u_e = u_prev + du[:2]
            v, w = inputs_from_error_inputs(u_e, x_e[2], ref.v, ref.omega)
            row = dict(t=t, x=pose[0], y=pose[1], theta=pose[2], x_r=ref.x, y_r=ref.y, theta_r=ref.theta,
                       x_e=x_e[0], y_e=x_e[1], theta_e=x_e[2], u1=u_e[0], u2=u_e[1], du1=du[0],
                       du2=du[1], v=v, omega=w, settle_time_s=res.settle_time, residual=res.residual,
                       rate_per_s=res.rate, status=res.status, softened=float(softened))
            for c in LOG_COLUMNS:
                log[c].append(row[c])
            if k in keep_at and res.t is not None:
                transients.append(RecordedSample(k, res.t, res.d, res.status, res.settle_time, res.rate,
                                                 res.programmed, prob.qp))
            pose = plant.step(pose, v, w, tau)
            u_prev = u_e
            if show and (k % 10 == 0 or k == steps - 1):
                frac = (k + 1) / steps
                bar = "#" * int(30 * frac)
                sys.stderr.write(f"\r[{bar:<30}] {k + 1}/{steps} samples ({backend.name})")
                sys.stderr.flush()
    finally:
        if show:
            sys.stderr.write("\n")
        if owned:
            backend.close()
    wall = time.perf_counter() - t0
    arr = {c: (np.asarray(v, dtype=object) if c == "status" else np.asarray(v, dtype=float))
           for c, v in log.items()}
    return CosimResult(log=arr, config=config, solver=backend.name, tau=tau, wall_time=wall,
                       infeasible_steps=infeasible, failed_steps=failed, max_violation=max_viol,
                       saturated_steps=saturated,
                       transients=transients, unstable_steps=unstable, unstable_reason=unstable_reason)

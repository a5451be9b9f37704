"""Closed-loop Monte Carlo: the tracking error of a scenario over sampled boards, and its yield.

:func:`loop_monte_carlo` runs a scenario's closed loop (:func:`~pdnn_circuit.loop.cosim.run_closed_loop`)
once per board: board ``b`` of ``seed`` is drawn from ``(seed, b)``
(:func:`~pdnn_circuit.circuit.realization.realize`), so board 0 is the board ``cosim
--solver emulator --seed seed`` runs, and a board's result does not depend on how many
boards are run. Each board is a fresh circuit (integrators discharged) on the emulator
backend. Per board it records the rms / max / final position error, the worst settling
time, the samples that failed (not settled, or at rest with nets at the rails).

Every board gets one of three statuses:

* ``ok`` — every sample settled to a solution;
* ``failed`` — some sample did not settle or came to rest saturated: the board ran, its
  tracking error is measured (the loop applied what the circuit gave), but it does not
  work as a QP solver, so it never meets the target;
* ``error`` — the run could not be judged (it raised, or its tracking error is not finite).

The **yield** is the fraction of *all* boards whose status is ``ok`` and whose tracking
error (``metric``: rms, max or final position error) is at most ``target``, with a binomial
confidence interval (Clopper–Pearson, exact, by default; or Wilson) from
:func:`yield_interval`.
"""

from __future__ import annotations

import csv
import math
import sys
import time
from dataclasses import dataclass

import numpy as np

from pdnn_circuit.studies.montecarlo import summary_stats

__all__ = ["LoopMonteCarloResult", "loop_monte_carlo", "yield_interval", "run_outcome", "error_outcome", "meets",
           "METRICS", "INTERVALS", "ROW_COLUMNS", "STATUSES"]

METRICS = {"rms": "rms_position_error_m", "max": "max_position_error_m", "final": "final_position_error_m"}
"""Tracking-error metric name → the per-board column it reads (metres)."""

INTERVALS = ("clopper-pearson", "wilson")
"""Binomial confidence intervals :func:`yield_interval` computes."""

ROW_COLUMNS = ("board", "seed", "status", "meets_target", "rms_position_error_m", "max_position_error_m",
               "final_position_error_m", "max_abs_heading_error_rad", "max_settle_time_s", "realtime_margin",
               "steps", "failed_steps", "not_settled_steps", "saturated_steps", "infeasible_steps",
               "wall_time_s", "reason")
"""Columns of a per-board row (and of ``boards.csv``)."""

STATUSES = ("ok", "failed", "error")
"""A board's status (see the module docstring)."""


def yield_interval(k: int, n: int, confidence: float = 0.95, method: str = "clopper-pearson") -> tuple:
    """Two-sided binomial confidence interval of a yield of ``k`` passes in ``n`` trials.

    Parameters
    ----------
    k, n : int — passes and trials, ``0 ≤ k ≤ n``, ``n ≥ 1``
    confidence : float — confidence level, ``0 < confidence < 1``
    method : str — ``"clopper-pearson"`` (exact: the beta quantiles
        ``B⁻¹(α/2; k, n−k+1)``, ``B⁻¹(1−α/2; k+1, n−k)``, α = 1 − confidence, 0 and 1 at
        ``k = 0`` and ``k = n``; never below the stated coverage) or ``"wilson"`` (the score
        interval ``(p̂ + z²/2n ± z √(p̂(1−p̂)/n + z²/4n²)) / (1 + z²/n)``, z the normal
        quantile of 1 − α/2)

    Returns
    -------
    (low, high) : floats in [0, 1]
    """
    for name, v in (("k", k), ("n", n)):
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)):
            raise ValueError(f"{name}: must be an integer, got {v!r}")
    if n < 1 or not 0 <= k <= n:
        raise ValueError(f"k, n: need 0 ≤ k ≤ n and n ≥ 1, got k = {k}, n = {n}")
    if isinstance(confidence, bool) or not isinstance(confidence, (int, float)) or not 0 < confidence < 1:
        raise ValueError(f"confidence: must be a number in (0, 1), got {confidence!r}")
    if method not in INTERVALS:
        raise ValueError(f"method: must be one of {', '.join(INTERVALS)}, got {method!r}")
    from scipy.special import betaincinv, ndtri  # (scipy.stats costs seconds to import)

    k, n, alpha = int(k), int(n), 1.0 - float(confidence)
    if method == "clopper-pearson":
        low = 0.0 if k == 0 else float(betaincinv(k, n - k + 1, alpha / 2))
        high = 1.0 if k == n else float(betaincinv(k + 1, n - k, 1 - alpha / 2))
        return low, high
    z = float(ndtri(1 - alpha / 2))
    p, z2 = k / n, z * z / n
    mid = (p + z2 / 2) / (1 + z2)
    half = z * math.sqrt(p * (1 - p) / n + z2 / (4 * n)) / (1 + z2)
    return max(0.0, mid - half), min(1.0, mid + half)


@dataclass
class LoopMonteCarloResult:
    """Per-board outcomes of a closed-loop Monte Carlo run.

    Attributes
    ----------
    rows : list of dict — one per board, keys :data:`ROW_COLUMNS` (metres, seconds)
    scenario : dict — the scenario as run (``Scenario.to_dict``)
    metric : str — key of :data:`METRICS`
    target : float or None — tracking-error target, m (None: no yield)
    confidence : float; interval : str — of the yield's interval
    seed : int — the base seed (board ``b`` is drawn from ``(seed, b)``)
    reference : dict or None — the same loop with an exact digital QP solver (``solver``,
        the three position errors), the tracking error with no circuit error at all
    wall_time : float — s, every board on this computer
    """

    rows: list
    scenario: dict
    metric: str = "rms"
    target: float | None = None
    confidence: float = 0.95
    interval: str = "clopper-pearson"
    seed: int = 0
    reference: dict | None = None
    wall_time: float = 0.0

    @property
    def boards(self) -> int:
        return len(self.rows)

    def column(self, name) -> np.ndarray:
        """One column of the rows as floats (e.g. ``"rms_position_error_m"``; NaN where not measured)."""
        return np.array([r[name] for r in self.rows], dtype=float)

    def count(self, status) -> int:
        """Boards with this status (``"ok"``, ``"failed"``, ``"error"``)."""
        return sum(r["status"] == status for r in self.rows)

    @property
    def passes(self) -> int:
        """Boards that are ``ok`` and within the target."""
        return sum(bool(r["meets_target"]) for r in self.rows)

    @property
    def yield_(self):
        """Fraction of all boards that are ``ok`` and within the target (None without a target)."""
        return None if self.target is None or not self.boards else self.passes / self.boards

    def yield_ci(self):
        """``(low, high)`` of the yield (:func:`yield_interval`), None without a target."""
        if self.target is None or not self.boards:
            return None
        return yield_interval(self.passes, self.boards, self.confidence, self.interval)

    def reasons(self) -> dict:
        """Board number → reason, for every board that is not ``ok``."""
        return {r["board"]: r["reason"] for r in self.rows if r["status"] != "ok"}

    def to_dict(self) -> dict:
        from pdnn_circuit.core.solution import jsonable

        judged = [r for r in self.rows if r["status"] != "error"]
        stats = {}
        for name in ("rms_position_error_m", "max_position_error_m", "final_position_error_m",
                     "max_settle_time_s"):
            stats[name] = summary_stats([r[name] for r in judged])
        ci = self.yield_ci()
        return jsonable({
            "scenario": self.scenario, "boards": self.boards, "seed": self.seed,
            "metric": self.metric, "metric_column": METRICS[self.metric], "target_m": self.target,
            "ok_count": self.count("ok"), "failed_count": self.count("failed"),
            "error_count": self.count("error"),
            "pass_count": self.passes if self.target is not None else None,
            "yield": self.yield_,
            "yield_interval": ({"low": ci[0], "high": ci[1], "confidence": self.confidence,
                                "method": self.interval} if ci else None),
            "distribution": stats,
            "reference": self.reference,
            "failures": [{"board": r["board"], "status": r["status"], "reason": r["reason"]}
                         for r in self.rows if r["status"] != "ok"],
            "rows": self.rows,
            "wall_time_s": self.wall_time,
        })

    def to_text(self) -> str:
        def g(v, unit=""):
            return "n/a" if v is None or (isinstance(v, float) and not math.isfinite(v)) else f"{v:.5g}{unit}"

        d = self.to_dict()
        col = METRICS[self.metric]
        s = d["distribution"][col]
        st = d["distribution"]["max_settle_time_s"]
        lines = [
            f"boards       {self.boards} (seed {self.seed}; board b drawn from (seed, b)): "
            f"{d['ok_count']} ok, {d['failed_count']} failed, {d['error_count']} could not be judged",
            f"{self.metric + ' error':<12} min {g(s['min'], ' m')}, p50 {g(s['p50'], ' m')}, p95 {g(s['p95'], ' m')}, "
            f"max {g(s['max'], ' m')}, std {g(s['std'], ' m')} (over {s['n']} judged boards)",
            f"worst settle p50 {g(st['p50'], ' s')}, max {g(st['max'], ' s')} (circuit time, per board the worst "
            f"sample)",
        ]
        if self.reference:
            lines.append(f"reference    {self.reference['solver']} (exact QP, no circuit): {self.metric} error "
                         f"{g(self.reference[col], ' m')}")
        if self.target is not None:
            lo, hi = self.yield_ci()
            lines.append(f"yield        {self.passes}/{self.boards} = {100 * self.yield_:.1f} % within "
                         f"{self.metric} error ≤ {self.target:g} m; {100 * self.confidence:g} % interval "
                         f"[{100 * lo:.1f}, {100 * hi:.1f}] % ({self.interval})")
        for b, why in list(self.reasons().items())[:10]:
            lines.append(f"board {b:<6} {why}")
        if len(self.reasons()) > 10:
            lines.append(f"             ... and {len(self.reasons()) - 10} more boards not ok (see boards.csv)")
        lines.append(f"wall time    {self.wall_time:.4g} s (emulation on this computer)")
        return "\n".join(lines)

    def to_csv(self, path) -> None:
        """The per-board rows as CSV (atomic write)."""
        from pdnn_circuit.core.atomic import atomic_write

        with atomic_write(path, newline="") as fh:
            w = csv.writer(fh)
            w.writerow(ROW_COLUMNS)
            for r in self.rows:
                w.writerow([f"{r[c]:.10g}" if isinstance(r[c], float) else r[c] for c in ROW_COLUMNS])

    def plot(self, path) -> None:
        """Histogram and empirical CDF of the tracking error, with the target and the yield (PNG)."""
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        from pdnn_circuit.core.atomic import atomic_savefig

        col = METRICS[self.metric]
        ok = np.array([r[col] for r in self.rows if r["status"] == "ok"], dtype=float)
        bad = np.array([r[col] for r in self.rows if r["status"] == "failed"], dtype=float)
        n_err = self.count("error")
        fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
        ax = axes[0]
        both = np.concatenate([ok, bad])
        if both.size:
            lo, hi = float(both.min()), float(both.max())
            if self.target is not None:
                lo, hi = min(lo, self.target), max(hi, self.target)
            if hi <= lo:
                lo, hi = lo - max(abs(lo), 1e-9) * 1e-3, hi + max(abs(hi), 1e-9) * 1e-3
            bins = np.linspace(lo, hi, min(40, max(6, both.size // 3)) + 1)
            ax.hist([ok, bad], bins=bins, stacked=True, color=["C0", "C3"],
                    label=[f"ok ({ok.size})", f"failed: a sample not solved ({bad.size})"])
        if self.target is not None:
            ax.axvline(self.target, color="k", ls="--", lw=1.2, label=f"target {self.target:g} m")
        if self.reference:
            ax.axvline(self.reference[col], color="C2", ls=":", lw=1.5,
                       label=f"exact QP ({self.reference['solver']})")
        ax.set_xlabel(f"{self.metric} position error, m")
        ax.set_ylabel("boards")
        ax.set_title(f"tracking error over {self.boards} boards" + (f" ({n_err} not judged)" if n_err else ""))
        ax.legend(fontsize=8, loc="best", framealpha=0.8)
        ax.grid(True, alpha=0.3)
        ax = axes[1]
        if ok.size:  # fraction of all boards that are ok and within x: equals the yield at the target
            xs = np.sort(ok)
            ys = np.arange(1, xs.size + 1) / self.boards
            ax.step(np.concatenate([[xs[0]], xs]), np.concatenate([[0.0], ys]), where="post", color="C0",
                    label="ok boards with error ≤ x")
        if self.target is not None:
            y = self.yield_
            lo, hi = self.yield_ci()
            ax.axvline(self.target, color="k", ls="--", lw=1.2)
            ax.errorbar([self.target], [y], yerr=[[y - lo], [hi - y]], fmt="o", color="k", capsize=4,
                        label=f"yield {100 * y:.0f} % [{100 * lo:.0f}, {100 * hi:.0f}] %")
        ax.set_ylim(-0.02, 1.02)
        ax.set_xlabel(f"{self.metric} position error x, m")
        ax.set_ylabel("fraction of all boards")
        ax.set_title("empirical CDF (failed boards never count)")
        ax.legend(fontsize=8, loc="lower right")
        ax.grid(True, alpha=0.3)
        sc = self.scenario
        fig.suptitle(f"closed-loop Monte Carlo: {sc.get('name')}, circuit {sc.get('circuit')}, "
                     f"{sc.get('duration'):g} s, seed {self.seed}", fontsize=10)
        fig.tight_layout()
        atomic_savefig(fig, path, dpi=100)
        plt.close(fig)


def run_outcome(res) -> dict:
    """The figures of a completed closed-loop run and its status (``ok``, ``failed`` or
    ``error``, see the module docstring), as one row: the columns of :data:`ROW_COLUMNS`
    but ``board``, ``seed`` and ``meets_target`` (metres, seconds).

    Parameters
    ----------
    res : CosimResult — :func:`~pdnn_circuit.loop.cosim.run_closed_loop`'s result
    """
    s = res.summary()
    status_col = res.log["status"]
    saturated = int(s["saturated_steps"])
    not_settled = int(sum(1 for x in status_col if x == "not_settled"))
    row = {
        "status": "ok",
        "rms_position_error_m": s["rms_position_error_m"], "max_position_error_m": s["max_position_error_m"],
        "final_position_error_m": s["final_position_error_m"],
        "max_abs_heading_error_rad": s["max_abs_heading_error_rad"],
        "max_settle_time_s": s["max_settle_time_s"], "realtime_margin": s["realtime_margin"],
        "steps": int(s["steps"]), "failed_steps": int(s["failed_steps"]), "not_settled_steps": not_settled,
        "saturated_steps": saturated, "infeasible_steps": int(s["infeasible_steps"]),
        "wall_time_s": s["wall_time_s"], "reason": "",
    }
    if not all(math.isfinite(row[c]) for c in METRICS.values()):
        row.update(status="error", reason="the tracking error is not finite (the loop diverged)")
    elif row["failed_steps"]:
        unstable = int(s.get("unstable_steps", 0))
        other = row["failed_steps"] - not_settled - saturated - unstable
        parts = [f"{not_settled} not settled" if not_settled else "",
                 f"{saturated} at rest with nets at the rails" if saturated else "",
                 f"{unstable} on an unstable board ({s['unstable_reason']})" if unstable else "",
                 f"{other} failed otherwise" if other else ""]
        row.update(status="failed", reason=f"{row['failed_steps']} of {row['steps']} samples failed: "
                                           + ", ".join(p for p in parts if p))
    return row


def error_outcome(exc, wall) -> dict:
    """The row of a run that raised ``exc`` after ``wall`` seconds: status ``error``, the
    reason ``"Type: first line of the message"``, NaN figures (columns as :func:`run_outcome`)."""
    row = {c: math.nan for c in ROW_COLUMNS if c not in ("board", "seed", "meets_target")}
    text = str(exc).strip().splitlines()[0] if str(exc).strip() else ""
    row.update(status="error", steps=0, failed_steps=0, not_settled_steps=0, saturated_steps=0,
               infeasible_steps=0, wall_time_s=wall,
               reason=f"{type(exc).__name__}: {text}" if text else type(exc).__name__)
    return row


def meets(row, metric, target) -> bool:
    """Is a row ``ok`` and its ``metric`` error (:data:`METRICS`) within ``target`` (m; None: never)?"""
    return bool(row["status"] == "ok" and target is not None and row[METRICS[metric]] <= target)


def _board_row(b, seed, res, metric, target) -> dict:
    """The per-board row of a completed closed-loop run."""
    row = dict(run_outcome(res), board=b, seed=seed)
    row["meets_target"] = meets(row, metric, target)
    return {c: row[c] for c in ROW_COLUMNS}


def _error_row(b, seed, exc, wall) -> dict:
    row = dict(error_outcome(exc, wall), board=b, seed=seed, meets_target=False)
    return {c: row[c] for c in ROW_COLUMNS}


def _progress_line(row, done, total) -> str:
    if row["status"] == "error":
        what = f"could not be judged ({row['reason']})"
    else:
        what = (f"rms {row['rms_position_error_m']:.4g} m, max {row['max_position_error_m']:.4g} m, "
                f"worst settle {row['max_settle_time_s']:.3g} s, {row['status']}")
    return f"[{done}/{total}] board {row['board']}: {what} ({row['wall_time_s']:.1f} s)\n"


def _check_inputs(sc) -> None:
    """Refuse, before any board runs, what would make every board's run raise (so that an
    input error is reported as one, not as boards that could not be judged)."""
    from pdnn_circuit.core import limits
    from pdnn_circuit.loop.mpc import build_qp
    from pdnn_circuit.loop.plant import tracking_error

    for name, v in (("duration", sc.duration), ("tol", sc.tol)):
        if not (math.isfinite(v) and v > 0):
            raise ValueError(f"{name}: must be a finite number > 0, got {v!r}")
    tau = sc.mpc.tau
    limits.check("MAX_COSIM_SAMPLES", sc.duration / tau,
                 f"duration: {sc.duration:g} s at τ = {tau:g} s is {sc.duration / tau:.3g} samples, which")
    traj = sc.make_trajectory()
    covers = getattr(traj, "covers", None)
    if covers is not None:
        why = covers(0.0, (max(1, int(round(sc.duration / tau))) - 1) * tau)
        if why:
            raise ValueError(f"duration: {sc.duration:g} s, but {why} (no extrapolation)")
    ref = traj.reference(0.0)
    with np.errstate(all="ignore"):
        try:
            build_qp(tracking_error(np.asarray(sc.pose0, dtype=float), ref), np.zeros(2), ref.v, ref.omega, sc.mpc)
        except ValueError as exc:
            raise ValueError(f"scenario: the MPC QP of the first sample is not valid: {exc}") from None


def loop_monte_carlo(scenario, boards: int = 20, *, seed=None, circuit=None, tol=None, duration=None,
                     target=None, metric: str = "rms", confidence: float = 0.95,
                     interval: str = "clopper-pearson", reference: bool = True, progress=None,
                     backend_factory=None, backend_options=None) -> LoopMonteCarloResult:
    """Run a scenario's closed loop on ``boards`` sampled boards; the tracking error's distribution and yield.

    Parameters
    ----------
    scenario : Scenario — the closed-loop experiment (trajectory, MPC, pose, duration)
    boards : int — boards ``0 … boards−1`` of ``seed``
    seed : int, optional — base seed of the boards (default: the scenario's)
    circuit : str or CircuitSpec, optional — the boards' specification (default: the scenario's)
    tol : float, optional — settling tolerance, problem units (default: the scenario's)
    duration : float, optional — s (default: the scenario's)
    target : float, optional — tracking-error target, m (> 0); without it no yield is computed
    metric : str — ``"rms"``, ``"max"`` or ``"final"`` position error (:data:`METRICS`)
    confidence : float — confidence level of the yield's interval, in (0, 1)
    interval : str — ``"clopper-pearson"`` or ``"wilson"`` (:func:`yield_interval`)
    reference : bool — also run the loop once, first, with an exact digital QP solver (OSQP,
        else SLSQP): the tracking error of the MPC itself, with no circuit error (an error of
        this run is raised: it is not a board's)
    progress : None, bool or callable — one line per board on stderr (None, False: none); a
        callable is called as ``progress(done, total, row)``
    backend_factory : callable, optional — ``backend_factory(b)`` returns the
        :class:`~pdnn_circuit.loop.backends.base.Backend` of board ``b`` (default: the emulator
        backend on board ``b`` of ``seed``); it is closed after the board's run
    backend_options : dict, optional — further keyword arguments of the emulator backend

    Returns
    -------
    LoopMonteCarloResult

    Raises
    ------
    ValueError — a parameter out of range, naming it
    """
    from pdnn_circuit.circuit.spec import get_spec
    from pdnn_circuit.core import limits
    from pdnn_circuit.loop.backends import make_backend
    from pdnn_circuit.loop.cosim import run_closed_loop
    from pdnn_circuit.loop.scenario import Scenario

    if not isinstance(scenario, Scenario):
        raise TypeError(f"scenario: expected a Scenario, got {type(scenario).__name__}")
    if isinstance(boards, bool) or not isinstance(boards, (int, np.integer)) or boards < 1:
        raise ValueError(f"boards: must be an integer ≥ 1, got {boards!r}")
    limits.check("MAX_BOARDS", boards, f"boards: {boards}")
    if metric not in METRICS:
        raise ValueError(f"metric: must be one of {', '.join(METRICS)}, got {metric!r}")
    if target is not None:
        if isinstance(target, bool) or not isinstance(target, (int, float)) or not (
                math.isfinite(target) and target > 0):
            raise ValueError(f"target: must be a finite number > 0 (metres), got {target!r}")
        target = float(target)
    yield_interval(0, 1, confidence, interval)  # validates confidence and interval
    changes = {}
    if circuit is not None:
        changes["circuit"] = get_spec(circuit)
    if seed is not None:
        if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
            raise ValueError(f"seed: must be an integer ≥ 0, got {seed!r}")
        changes["seed"] = int(seed)
    if tol is not None:
        changes["tol"] = float(tol)
    if duration is not None:
        changes["duration"] = float(duration)
    sc = scenario.with_(**changes) if changes else scenario
    seed = int(sc.seed)
    _check_inputs(sc)
    opts = dict(backend_options or {})

    def factory(b):
        if backend_factory is not None:
            return backend_factory(b)
        opts.setdefault("engine", sc.engine)
        return make_backend("emulator", circuit=sc.circuit, seed=seed, tol=sc.tol, record=False, board=b, **opts)

    def run(backend):
        return run_closed_loop(sc.make_trajectory(), duration=sc.duration, config=sc.mpc, pose0=sc.pose0,
                               backend=backend, tol=sc.tol, keep_transients=1)

    if callable(progress):
        say = progress
    elif progress:
        def say(done, total, row):
            sys.stderr.write(_progress_line(row, done, total))
            sys.stderr.flush()
    else:
        def say(done, total, row):
            pass

    wall0 = time.perf_counter()
    ref = None
    if reference:
        from pdnn_circuit.core.baselines import available

        name = "osqp" if available("osqp") else "slsqp"
        backend = make_backend(name)
        try:
            s = run(backend).summary()
        finally:
            backend.close()
        ref = {"solver": name, **{c: s[c] for c in METRICS.values()}, "failed_steps": s["failed_steps"]}
    rows = []
    for b in range(int(boards)):
        t0 = time.perf_counter()
        try:
            backend = factory(b)
            try:
                res = run(backend)
            finally:
                backend.close()
            row = _board_row(b, seed, res, metric, target)
        except (KeyboardInterrupt, MemoryError):
            raise
        except Exception as exc:  # the board's run could not be judged: counted, never dropped
            row = _error_row(b, seed, exc, time.perf_counter() - t0)
        rows.append(row)
        say(len(rows), int(boards), row)
    return LoopMonteCarloResult(rows=rows, scenario=sc.to_dict(), metric=metric, target=target,
                                confidence=float(confidence), interval=interval, seed=seed, reference=ref,
                                wall_time=time.perf_counter() - wall0)

"""Monte Carlo over circuit instances: solution error and settling time at QP level.

:func:`monte_carlo` builds the netlist and the signal scale once, then draws the
component values of ``samples`` boards in chunks of ``chunk`` instances (one
:func:`~pdnn_circuit.circuit.realization.realize` batch per chunk; board ``i`` is drawn from
``(seed, i)`` whatever the chunk size, and board 0 is the one ``solve(seed=seed)`` runs) and
runs every chunk as one batched transient (:func:`~pdnn_circuit.circuit.emulator.run_model`;
all instances of a chunk share the integrator's step size). For each instance it
records

* the solution error ``‖u − u*‖∞`` of the primal outputs against the ideal optimum
  ``u*`` (the ideal PDNN, eq. (32), solved to 1e-10);
* the settling time (first time with ``‖λ ḋ‖₂ ≤ tol·κ``), circuit seconds and in λ;
* whether it settled within the circuit-time budget.

With every tolerance zero all instances are the same board, so the spread is exactly
zero; the spread grows with the tolerances (common random numbers: the unit draws ξ of a
seed do not depend on the tolerances, see :mod:`pdnn_circuit.circuit.realization`).
"""

from __future__ import annotations

import sys
import time
from dataclasses import dataclass, field

import numpy as np

__all__ = ["MonteCarloResult", "monte_carlo", "summary_stats"]

PERCENTILES = (5, 50, 95, 99)


def summary_stats(x) -> dict:
    """``n, mean, std, min, max, p5, p50, p95, p99`` of the finite entries of ``x``."""
    x = np.asarray(x, dtype=float)
    f = x[np.isfinite(x)]
    out = {"n": int(f.size)}
    if f.size == 0:
        out.update({"mean": None, "std": None, "min": None, "max": None})
        out.update({f"p{p}": None for p in PERCENTILES})
        return out
    out.update({"mean": float(f.mean()), "std": float(f.std()), "min": float(f.min()), "max": float(f.max())})
    for p, v in zip(PERCENTILES, np.percentile(f, PERCENTILES)):
        out[f"p{p}"] = float(v)
    return out


class _Bar:
    """``\\r[#####.....] 400/1000`` on stderr, updated per chunk."""

    def __init__(self, total, enabled, width=30):
        self.total, self.width = total, width
        if callable(enabled):
            self.fn, self.on = enabled, False
        else:
            self.fn = None
            self.on = bool(sys.stderr.isatty()) if enabled is None else bool(enabled)

    def update(self, done):
        if self.fn is not None:
            self.fn(done, self.total)
        if self.on:
            n = int(round(self.width * done / max(self.total, 1)))
            sys.stderr.write(f"\r[{'#' * n}{'.' * (self.width - n)}] {done}/{self.total}")
            sys.stderr.flush()

    def close(self):
        if self.on:
            sys.stderr.write("\n")
            sys.stderr.flush()


@dataclass
class MonteCarloResult:
    """Per-instance outcomes of a Monte Carlo run.

    Attributes
    ----------
    errors : ndarray (samples,) — ``‖u − u*‖∞``, problem units
    settle_times : ndarray (samples,) — circuit seconds (nan: did not settle)
    settled : ndarray (samples,) of bool — came to rest with no net held at the rails
    saturated : ndarray (samples,) of bool — came to rest with nets held at the rails
        (:meth:`~pdnn_circuit.circuit.emulator.CircuitModel.clipped_at_rest`): not a solution
    unstable : ndarray (samples,) of bool — judged unstable by the instability watch
        (:mod:`pdnn_circuit.circuit.stability`: a growing mode, a limit cycle, a divergence)
    u : ndarray (samples, n) — primal outputs
    u_ref : ndarray (n,) — ideal optimum u*
    lam : float — nominal λ, s; tol : float; circuit : str; seed : int; chunk : int
    kappa : float — signal scale, V per unit
    t_max : float — circuit-time budget per chunk, s
    wall_time : float — emulation wall-clock seconds (all chunks)
    engine : dict — the engine that ran the boards
        (:meth:`~pdnn_circuit.native.engine.Engine.to_dict`)
    """

    errors: np.ndarray
    settle_times: np.ndarray
    settled: np.ndarray
    u: np.ndarray = field(repr=False)
    u_ref: np.ndarray = field(repr=False)
    lam: float = 1e-6
    tol: float = 1e-6
    circuit: str = "typical"
    seed: int = 0
    chunk: int = 100
    kappa: float = 1.0
    t_max: float = np.nan
    wall_time: float = 0.0
    statuses: list = field(default_factory=list, repr=False)
    saturated: np.ndarray | None = field(default=None, repr=False)
    engine: dict = field(default_factory=dict, repr=False)
    unstable: np.ndarray | None = field(default=None, repr=False)

    def __post_init__(self):
        if self.saturated is None:
            self.saturated = np.zeros(self.errors.shape, dtype=bool)
        if self.unstable is None:
            self.unstable = np.zeros(self.errors.shape, dtype=bool)

    @property
    def samples(self) -> int:
        return int(self.errors.size)

    @property
    def settled_fraction(self) -> float:
        return float(np.mean(self.settled)) if self.samples else np.nan

    def to_dict(self) -> dict:
        from pdnn_circuit.core.solution import jsonable

        return jsonable({
            "circuit": self.circuit, "samples": self.samples, "seed": self.seed, "chunk": self.chunk,
            "tol": self.tol, "lambda_s": self.lam, "kappa_V_per_unit": self.kappa, "t_max_s": self.t_max,
            "settled_fraction": self.settled_fraction,
            "settled_count": int(np.sum(self.settled)),
            "saturated_count": int(np.sum(self.saturated)),
            "unstable_count": int(np.sum(self.unstable)),
            "error": summary_stats(self.errors),
            "settle_time_s": summary_stats(self.settle_times),
            "settle_time_lambda": summary_stats(self.settle_times / self.lam),
            "u_ref": self.u_ref,
            "chunk_statuses": self.statuses,
            "wall_time_s": self.wall_time,
            "engine": self.engine,
        })

    def to_text(self) -> str:
        e, s = summary_stats(self.errors), summary_stats(self.settle_times / self.lam)

        def g(v):
            return "n/a" if v is None else f"{v:.3g}"

        return "\n".join([
            f"circuit      {self.circuit}, {self.samples} instances (seed {self.seed}, chunks of {self.chunk}), "
            f"λ = {self.lam:g} s, tol = {self.tol:g}",
            f"settled      {np.sum(self.settled)}/{self.samples} ({100 * self.settled_fraction:.1f} %)"
            + (f"; {np.sum(self.saturated)} came to rest with nets at the rails (saturated, not solved)"
               if np.any(self.saturated) else "")
            + (f"; {np.sum(self.unstable)} judged unstable (a growing mode or a limit cycle)"
               if np.any(self.unstable) else ""),
            f"error        ‖u − u*‖∞: mean {g(e['mean'])}, std {g(e['std'])}, p50 {g(e['p50'])}, "
            f"p95 {g(e['p95'])}, max {g(e['max'])}",
            f"settle time  mean {g(s['mean'])} λ, p50 {g(s['p50'])} λ, p95 {g(s['p95'])} λ, max {g(s['max'])} λ "
            f"(circuit time; λ = {self.lam:g} s)",
            f"wall time    {self.wall_time:.3g} s (emulation on this computer"
            + (f", {self.engine['name']} engine)" if self.engine else ")"),
        ])

    def plot(self, path) -> None:
        """Histograms of the solution error and of the settling time (PNG)."""
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
        err = self.errors[np.isfinite(self.errors)]
        ax = axes[0]
        if err.size and np.ptp(err) > 0:
            ax.hist(err, bins=min(40, max(5, err.size // 5)), color="C0", alpha=0.8)
        elif err.size:
            ax.axvline(err[0], color="C0", lw=3)
        ax.set_xlabel("solution error ‖u − u*‖∞ (problem units)")
        ax.set_ylabel("instances")
        ax.set_title("solution error")
        ax.grid(True, alpha=0.3)
        st = self.settle_times[np.isfinite(self.settle_times)] * 1e6
        ax = axes[1]
        if st.size and np.ptp(st) > 0:
            ax.hist(st, bins=min(40, max(5, st.size // 5)), color="C1", alpha=0.8)
        elif st.size:
            ax.axvline(st[0], color="C1", lw=3)
        ax.set_xlabel("settling time, µs (circuit time)")
        ax.set_title(f"settling time ({np.sum(self.settled)}/{self.samples} settled)")
        ax.grid(True, alpha=0.3)
        fig.suptitle(f"Monte Carlo: {self.circuit}, {self.samples} instances, seed {self.seed}, tol {self.tol:g}",
                     fontsize=10)
        fig.tight_layout()
        from pdnn_circuit.core.atomic import atomic_savefig

        atomic_savefig(fig, path, dpi=120)  # a complete PNG or none
        plt.close(fig)




def monte_carlo(qp, circuit="typical", samples: int = 1000, seed: int = 0, tol: float = 1e-6,
                chunk: int = 100, progress=None, *, lam=None, sparse: bool = False, t_max=None,
                max_wall: float = 600.0, u_ref=None, engine: str = "auto", threads=None,
                programming: str = "scaled") -> MonteCarloResult:
    """Distribution of solution error and settling time over sampled circuit instances.

    Parameters
    ----------
    qp : QP
    circuit : str or CircuitSpec — preset name, TOML path or spec
    samples : int — number of instances
    seed : int — base seed; chunk ``c`` draws from ``default_rng([seed, c])``
    tol : float — settling tolerance, problem units
    chunk : int — instances per batched transient
    progress : None, bool or callable — progress bar on stderr (None: only on a
        terminal; False: silent); a callable is called as ``progress(done, total)``
    lam : float, optional — integrator time constant override, s
    sparse : bool — use the sparse netlist
    t_max : float, optional — circuit-time budget per chunk, s (default 1e5 λ)
    max_wall : float — wall-time budget per chunk, s
    u_ref : array_like, optional — reference optimum (default: ideal PDNN to 1e-10)
    engine : str — ``"auto"`` (default: ``"compiled"`` when a C compiler is found),
        ``"compiled"`` (the compiled circuit core of the FMUs through ctypes,
        :func:`pdnn_circuit.native.kernel.run_boards`: the same boards — the same ξ from
        ``realize`` — each integrated on its own) or ``"numpy"`` (a chunk shares one step
        size); the older names ``"kernel"`` and ``"emulator"`` are accepted
        (:func:`pdnn_circuit.native.engine.resolve_engine`)
    threads : int, optional — compiled engine: parallel C calls (default: CPU count, ≤ 4)
    programming : {"scaled", "raw"} — how the boards are programmed
        (:func:`pdnn_circuit.circuit.board.lower`); their outputs are unscaled

    Returns
    -------
    MonteCarloResult
    """
    from pdnn_circuit.circuit.emulator import prepare, program, run_model
    from pdnn_circuit.core.ideal import DEFAULT_T_MAX_LAMBDA
    from pdnn_circuit.circuit.solve import solve
    from pdnn_circuit.core.qp import QP
    from pdnn_circuit.circuit.realization import realize
    from pdnn_circuit.circuit.spec import get_spec

    if not isinstance(qp, QP):
        raise TypeError(f"qp: expected a QP, got {type(qp).__name__}")
    from pdnn_circuit.native.engine import resolve_engine

    eng = resolve_engine(engine)
    engine = "kernel" if eng.name == "compiled" else "emulator"
    for name, v in (("samples", samples), ("chunk", chunk)):
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < 1:
            raise ValueError(f"{name}: must be an integer ≥ 1, got {v!r}")
    tol = float(tol)
    if not np.isfinite(tol) or tol <= 0:
        raise ValueError(f"tol: must be a finite number > 0, got {tol!r}")
    wall0 = time.perf_counter()
    spec = get_spec(circuit)
    from pdnn_circuit.core.ideal import AUTO_PWL_MAX_K

    if u_ref is None and engine == "kernel" and qp.to_lvi().k > AUTO_PWL_MAX_K:
        # beyond pwl's range numpy would run DOPRI5: take the compiled core's instead
        from pdnn_circuit.native.kernel import CircuitKernel

        ker = CircuitKernel(qp, "ideal", tol=1e-10, sparse=sparse, lam=lam, max_steps=200_000)
        try:
            out = ker.solve(qp.to_lvi(), DEFAULT_T_MAX_LAMBDA * ker.spec.lam, cold=True)
        finally:
            ker.close()
        if not out.settled:
            raise ValueError("qp: the ideal reference solve did not settle")
        u_ref = out.d[:qp.n]
    if u_ref is None:  # the ideal circuit, exactly integrated (pwl up to k = 400), to 1e-10
        ref = solve(qp, tol=1e-10, check=False)
        if ref.status != "solved":
            raise ValueError(f"qp: the ideal reference solve did not settle ({ref.message})")
        u_ref = ref.u
    u_ref = np.asarray(u_ref, dtype=float)
    n = qp.n
    board0 = prepare(qp, spec, seed=int(seed), sparse=sparse, lam=lam, batch=min(chunk, samples),
                     programming=programming)
    tol_c = board0.quiescence_tol(tol)  # the programmed state's tolerance
    net, spec = board0.netlist, board0.spec
    t_max = DEFAULT_T_MAX_LAMBDA * spec.lam if t_max is None else float(t_max)
    errors, settles, us, statuses, sats, unst = [], [], [], [], [], []
    bar = _Bar(samples, progress)
    done, c = 0, 0
    bar.update(0)
    try:
        while done < samples:
            B = min(chunk, samples - done)
            board = board0 if c == 0 else board0.with_boards(realize(net, spec, seed=int(seed), batch=B,
                                                                            start=done))
            if engine == "kernel":
                from pdnn_circuit.native.kernel import run_boards

                unst.append(np.zeros(B, dtype=bool))  # the compiled runs are not watched

                # the settling threshold tol·ς, as run_model applies it (solve's criterion)
                d, st, _, bad, msg = run_boards(board, tol=tol_c * net.lvi.settle_scale, t_max=t_max,
                                                threads=threads)
                u = board.unscale(d)[:, :n]
                model = program(board)
                st = np.where(bad == 0, st, np.nan)
                status = "settled" if np.all(np.isfinite(st)) else (f"error: {msg}" if np.any(bad) else "t_end")
            else:
                model = program(board)
                run = run_model(model, tol=tol_c, t_max=t_max, max_wall=max_wall)
                u, st, status = board.unscale(run.d)[:, :n], np.asarray(run.settle_time, dtype=float), run.status
                d = run.d
                unst.append(np.array([v is not None for v in (run.instabilities or [None] * B)], dtype=bool))
            rest = model.initial_state(np.where(np.isfinite(d), d, 0.0))
            sats.append(model.saturated_at_rest(rest, boards=np.isfinite(st)))  # all boards in one batch
            errors.append(np.max(np.abs(u - u_ref[None, :]), axis=1) if n else np.zeros(B))
            settles.append(st)
            us.append(u)
            statuses.append(status)
            done += B
            c += 1
            bar.update(done)
    finally:
        bar.close()
    st = np.concatenate(settles)
    sat = np.concatenate(sats)
    return MonteCarloResult(errors=np.concatenate(errors), settle_times=st, settled=np.isfinite(st) & ~sat,
                            saturated=sat, unstable=np.concatenate(unst) & ~np.isfinite(st),
                            u=np.concatenate(us), u_ref=u_ref, lam=spec.lam, tol=tol, circuit=spec.name,
                            seed=int(seed), chunk=int(chunk), kappa=board0.kappa, t_max=t_max,
                            wall_time=time.perf_counter() - wall0, statuses=statuses, engine=eng.to_dict())

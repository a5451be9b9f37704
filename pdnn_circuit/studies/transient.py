"""The circuit's transient: waveforms of chosen nets, settling, headroom (``simulate``).

:func:`simulate` runs the netlist emulator (:mod:`pdnn_circuit.circuit.emulator`) from a
discharged circuit (``d = 0``) to a fixed end time and records every step point, so the
waveforms show the whole approach to equilibrium and some time beyond it (the paper's
Fig. 6 plots the PDNN outputs d(t) the same way).

Settling time
    The last recorded time after which the circuit stays quiescent,
    ``CircuitModel.quiescence ≤ tol·κ`` (the emulator's own measure, recomputed here
    from the recorded states). The emulator's own ``settle_time`` is
    the *first* quiescent time; both agree unless the circuit leaves quiescence again.

Final row vs ``solve``
    :func:`pdnn_circuit.circuit.solve.solve` on the same circuit and seed stops at the first
    quiescent step; :func:`simulate` integrates the same ODE (same realisation, scale
    and step-size control, hence the same steps up to that point) and continues to
    ``t_end``. Both are on the way to the same equilibrium: the circuit's ODE has one
    stable equilibrium (the solution of the circuit's perturbed projection equation),
    and at quiescence the remaining distance to it is about ``tol`` divided by the
    slowest decay rate of the linearised circuit (in units of 1/λ). The two outputs
    therefore differ by a small multiple of ``tol`` (measured on the paper QP at
    tol = 1e-6: below 1e-6 for ideal and typical); the simulate value is the closer one.

Default end time
    ``t_end = 2 × (first settling time)``: the circuit is run once to quiescence (not
    recorded), then again, recorded, to twice that time. If the first run does not
    settle within its budget, ``t_end`` is the time it reached.
"""

from __future__ import annotations

import csv
import re
import time
from dataclasses import dataclass, field

import numpy as np

from pdnn_circuit.circuit.roles import MULTIPLIER_ROLES, NET_ROLES, SUMMER_ROLES

__all__ = ["Transient", "simulate", "NET_FAMILIES", "parse_nets"]

NET_FAMILIES = tuple(role for role in NET_ROLES if role not in MULTIPLIER_ROLES)
"""Net families of every neuron, in signal order (see :mod:`pdnn_circuit.circuit.roles`)."""

_KIND_OF_FAMILY = {"d": "integrator", "g": "limiter", **{role: "summer" for role in SUMMER_ROLES}}

_NAME_RE = re.compile(r"^(" + "|".join(NET_FAMILIES) + r")\[(\d+)\]$")


def parse_nets(nets, k: int) -> list:
    """Net names ``family[i]`` (1-based) from a selection.

    ``nets`` is a family (``"d"``), ``"all"``, a comma-separated string of families and
    names (``"d,e[3]"``) or a sequence of them. Unknown names raise ``ValueError``
    naming ``nets``.
    """
    if isinstance(nets, str):
        items = [s.strip() for s in nets.split(",") if s.strip()]
    else:
        items = [str(s).strip() for s in nets]
    if not items:
        raise ValueError("nets: empty selection")
    out = []
    for it in items:
        if it == "all":
            names = [f"{fam}[{i}]" for fam in NET_FAMILIES for i in range(1, k + 1)]
        elif it in NET_FAMILIES:
            names = [f"{it}[{i}]" for i in range(1, k + 1)]
        else:
            m = _NAME_RE.match(it)
            if not m:
                raise ValueError(f"nets: unknown net {it!r} (families: {', '.join(NET_FAMILIES)}, "
                                 f"'all', or names like d[1],e[3])")
            i = int(m.group(2))
            if not 1 <= i <= k:
                raise ValueError(f"nets: {it!r} out of range (neurons 1…{k})")
            names = [it]
        for n in names:
            if n not in out:
                out.append(n)
    return out


def _split(name):
    m = _NAME_RE.match(name)
    return m.group(1), int(m.group(2)) - 1


@dataclass
class Transient:
    """A recorded circuit transient.

    Attributes
    ----------
    t : ndarray (T,) — circuit time, s (physical seconds; not wall time)
    names : list of str — recorded nets, e.g. ``["d[1]", "d[2]", …]``
    values : ndarray (T, len(names)) — the nets in problem units (volts / κ)
    volts : ndarray (T, len(names)) — the nets in volts
    kappa : float — signal scale, V per problem unit
    lam : float — nominal integrator time constant λ, s
    tol : float — settling tolerance (problem units)
    settle_time : float — last time after which ``‖λ ḋ‖₂ ≤ tol·κ`` holds (nan: not settled), s
    first_settle_time : float — first quiescent time (what ``solve`` reports), s
    d : ndarray (k,) — final integrator outputs, problem units
    n : int — primal variables (the first n neurons)
    residual : float — nominal LVI projection residual of the final ``d``
    saturated : list of str — nets that reached the rail during the run
    peak_family_V : dict — peak |V| per net family
    peak_kind_V : dict — peak |V| per component kind (integrator, limiter, summer, multiplier)
    quiescence : ndarray (T,) — ``‖λ ḋ‖₂ / κ`` at every step, problem units per λ
    circuit : str; seed; status : str (``settled`` / ``not_settled`` / ``unstable``); message : str
    instability : dict or None — the instability watch's verdict
        (:meth:`~pdnn_circuit.circuit.stability.Instability.to_dict`): the run goes on to
        ``t_end`` all the same
    steps : int; wall_time : float — emulation wall-clock seconds
    engine : dict — the engine that ran the board (:meth:`~pdnn_circuit.native.engine.Engine.to_dict`)
    """

    t: np.ndarray
    names: list
    values: np.ndarray
    volts: np.ndarray
    kappa: float
    lam: float
    tol: float
    settle_time: float
    first_settle_time: float
    d: np.ndarray
    n: int
    residual: float
    saturated: list
    peak_family_V: dict
    peak_kind_V: dict
    quiescence: np.ndarray = field(repr=False)
    circuit: str = "ideal"
    seed: object = 0
    status: str = "settled"
    message: str = ""
    steps: int = 0
    wall_time: float = 0.0
    rail: float = np.inf
    engine: dict = field(default_factory=dict)
    instability: dict | None = None

    @property
    def settled(self) -> bool:
        return self.status == "settled"

    @property
    def t_end(self) -> float:
        return float(self.t[-1])

    def to_csv(self, path, *, units: str = "problem") -> None:
        """Write ``t_s,<names…>`` and one row per step; ``units`` ``"problem"`` or ``"volts"``.

        The header carries the units: ``t_s`` (circuit seconds), then the net names as
        they are (``d[1]``: problem units) or with ``_V`` (``d[1]_V``: volts)."""
        if units not in ("problem", "volts"):
            raise ValueError(f"units: must be 'problem' or 'volts', got {units!r}")
        vals = self.values if units == "problem" else self.volts
        suffix = "" if units == "problem" else "_V"
        from pdnn_circuit.core.atomic import atomic_write

        with atomic_write(path, newline="") as fh:
            w = csv.writer(fh)
            w.writerow(["t_s"] + [nm + suffix for nm in self.names])
            for ti, row in zip(self.t, vals):
                w.writerow([repr(float(ti))] + [repr(float(x)) for x in row])

    def plot(self, path, *, duals: bool = False) -> None:
        """PNG like the paper's Fig. 6: the primal neurons' d(t) (and optionally the duals),
        circuit time in µs, the settling time marked by a vertical line."""
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fams = [_split(nm) for nm in self.names]
        d_cols = [j for j, (f, i) in enumerate(fams) if f == "d"]
        prim = [j for j in d_cols if fams[j][1] < self.n]
        dual = [j for j in d_cols if fams[j][1] >= self.n]
        other = [j for j, (f, _) in enumerate(fams) if f != "d"]
        panels = []
        if prim:
            panels.append(("primal neurons d(t) = Δu", prim))
        if duals and dual:
            panels.append(("dual neurons d(t) = y", dual))
        if not panels:  # no d nets recorded: plot whatever was chosen
            panels.append(("nets", other or list(range(len(self.names)))))
        elif other and not (duals and dual):
            panels.append(("other nets", other[:40]))
        fig, axes = plt.subplots(len(panels), 1, figsize=(7, 3.2 * len(panels)), sharex=True, squeeze=False)
        tus = self.t * 1e6
        for ax, (title, cols) in zip(axes[:, 0], panels):
            for j in cols:
                ax.plot(tus, self.values[:, j], label=self.names[j] if len(cols) <= 12 else None)
            if np.isfinite(self.settle_time):
                ax.axvline(self.settle_time * 1e6, color="k", ls="--", lw=1,
                           label=f"settled {self.settle_time * 1e6:.3g} µs")
            ax.set_ylabel("problem units")
            ax.set_title(title)
            ax.grid(True, alpha=0.3)
            if len(cols) <= 12:
                ax.legend(fontsize=7, ncol=2, loc="best")
        axes[-1, 0].set_xlabel("circuit time t, µs")
        fig.suptitle(f"PDNN circuit transient ({self.circuit}, seed {self.seed}, λ = {self.lam:g} s, "
                     f"tol = {self.tol:g})", fontsize=10)
        fig.tight_layout()
        from pdnn_circuit.core.atomic import atomic_savefig

        atomic_savefig(fig, path, dpi=120)  # a complete PNG or none
        plt.close(fig)

    def to_dict(self) -> dict:
        """Summary (no waveforms): settling, final state, residual, headroom."""
        from pdnn_circuit.core.solution import jsonable

        return jsonable({
            "status": self.status, "message": self.message, "circuit": self.circuit, "seed": self.seed,
            "settle_time_s": self.settle_time,
            "settle_time_lambda": self.settle_time / self.lam,
            "first_settle_time_s": self.first_settle_time,
            "t_end_s": self.t_end, "lambda_s": self.lam, "tol": self.tol,
            "samples": int(self.t.size), "steps": self.steps,
            "final_residual": self.residual, "u": self.d[:self.n], "d": self.d,
            "kappa_V_per_unit": self.kappa,
            "rail_V": self.rail if np.isfinite(self.rail) else None,
            "saturated_nets": list(self.saturated),
            "peak_V_by_kind": self.peak_kind_V, "peak_V_by_net": self.peak_family_V,
            "nets": list(self.names), "wall_time_s": self.wall_time, "engine": self.engine,
            "instability": self.instability,
        })


WAVEFORM_POINTS = 400
"""The compiled engine records the waveforms at this many evenly spaced times to ``t_end``
(the numpy model at its own step points)."""


def _settle_from_record(t, q, thr):
    """Last time after which ``q ≤ thr`` holds to the end (nan if the last point is above)."""
    above = np.flatnonzero(q > thr)
    if above.size == 0:
        return float(t[0])
    i = int(above[-1])
    if i == q.size - 1:
        return np.nan
    return float(t[i + 1])


def simulate(qp, circuit="ideal", seed=0, t_end=None, nets=("d",), *, tol: float = 1e-6,
             lam=None, sparse: bool = False, d0=None, max_steps: int = 200_000,
             max_wall: float = 120.0, programming: str = "scaled", engine="auto") -> Transient:
    """Run the netlist's transient and record the chosen nets.

    Parameters
    ----------
    qp : QP or LVI
    circuit : str or CircuitSpec — ``"ideal"``, ``"typical"``, a TOML path or a spec
    seed : int — seed of the per-instance component values
    t_end : float, optional — end time, circuit seconds (default: 2 × settling time)
    nets : str or sequence — see :func:`parse_nets` (default: every ``d[i]``)
    tol : float — settling tolerance, problem units (``‖λ ḋ‖₂ ≤ tol·κ``)
    lam : float, optional — override the spec's integrator time constant, s
    sparse : bool — use the sparse netlist
    d0 : array_like (k,), optional — initial integrator outputs, problem units
    max_steps, max_wall : work budgets of each run
    programming : {"scaled", "raw"} — how the problem is programmed
        (:func:`pdnn_circuit.circuit.board.lower`): the recorded nets are the programmed
        circuit's (``values`` = volts / κ), ``d`` and ``residual`` are unscaled to the problem
    engine : {"auto", "compiled", "numpy"} — what runs the board
        (:func:`pdnn_circuit.native.engine.resolve_engine`): the compiled core records the
        nets at :data:`WAVEFORM_POINTS` evenly spaced times, the numpy model at its own
        step points

    Returns
    -------
    Transient

    Notes
    -----
    The ideal spec runs eq. (32) through the netlist emulator (κ = 1 with infinite
    rails). See the module docstring for the settling time and the default ``t_end``.
    """
    from pdnn_circuit.circuit.emulator import prepare, program
    from pdnn_circuit.core.ideal import DEFAULT_T_MAX_LAMBDA
    from pdnn_circuit.core.qp import QP
    from pdnn_circuit.circuit.spec import get_spec
    from pdnn_circuit.native.engine import resolve_engine

    wall0 = time.perf_counter()
    run_model = resolve_engine(engine)
    tol = float(tol)
    if not np.isfinite(tol) or tol <= 0:
        raise ValueError(f"tol: must be a finite number > 0, got {tol!r}")
    if t_end is not None:
        t_end = float(t_end)
        if not np.isfinite(t_end) or t_end <= 0:
            raise ValueError(f"t_end: must be a finite number of seconds > 0, got {t_end!r}")
    spec = get_spec(circuit)
    board = prepare(qp, spec, seed=seed, sparse=sparse, lam=lam, programming=programming)
    real, kappa, spec, lvi = board.real, board.kappa, board.spec, board.lvi
    tol_c = board.quiescence_tol(tol)  # on the programmed state
    d0 = None if d0 is None else board.scale(np.asarray(d0, dtype=float))
    k = lvi.k
    names = parse_nets(nets, k)
    model = program(board)
    budget = DEFAULT_T_MAX_LAMBDA * spec.lam
    steps = 0
    first = None
    if t_end is None:
        first = run_model(model, tol=tol_c, t_max=budget, d0=d0, max_steps=max_steps, max_wall=max_wall)
        steps += first.steps
        # twice the settle time; on a board judged unstable, twice the time of the verdict
        # and at least four periods of its mode
        t_end = 2.0 * float(first.settle_time[0]) if first.status == "settled" else first.t_reached
        if first.status == "unstable":
            f = first.instability.frequency_Hz
            t_end = max(2.0 * first.t_reached, 4.0 / f if f > 0 else 0.0)
        if not t_end > 0:  # quiescent at t = 0
            t_end = 10.0 * spec.lam
    run = run_model(model, tol=tol_c, t_max=t_end, d0=d0, max_steps=max_steps, max_wall=max_wall,
                    record=True, stop_on_settle=False, t_record=np.arange(1, WAVEFORM_POINTS) * (t_end / WAVEFORM_POINTS))
    steps += run.steps
    t, ys = run.t, run.ys
    thr = tol_c * kappa
    q = model.quiescence(ys[:, 0, :]) if model.B == 1 else np.array([model.quiescence(y)[0] for y in ys])
    settle = _settle_from_record(t, q, thr)
    # the first quiescent point of the trajectory: the probe's when there was one (the
    # compiled engine steps the recorded run to the waveform times, so its steps differ)
    first_settle = float(first.settle_time[0]) if first is not None and first.status == "settled" \
        else float(run.settle_time[0])
    reached = run.t_reached >= t_end * (1 - 1e-9)
    if np.isfinite(settle) and reached:
        status, message = "settled", f"quiescent (‖λḋ‖₂ ≤ {tol:g}·κ) from t = {settle:.6g} s to t_end = {t[-1]:.6g} s"
    else:
        status = "not_settled"
        message = (f"{run.status}: {run.message}" if not reached else
                   f"not quiescent at t_end = {t[-1]:.6g} s (‖λḋ‖₂/κ = {q[-1] / kappa:.3g} > {tol:g})")
    inst = run.instability  # the watch's verdict: the run itself goes on to t_end
    if status != "settled" and inst is not None:
        status, message = "unstable", f"{inst.message} (run on to t = {t[-1]:.6g} s)"
    # waveforms
    cols = [_split(nm) for nm in names]
    volts = np.empty((len(t), len(names)))
    peak_fam = {f: 0.0 for f in NET_FAMILIES}
    peak_mul = 0.0
    MA, MB = board.MA[0], board.MB[0]
    for it, y in enumerate(ys):
        nv = model.nets(y[:1])
        for j, (fam, i) in enumerate(cols):
            volts[it, j] = nv[fam][0, i]
        for fam in NET_FAMILIES:
            peak_fam[fam] = max(peak_fam[fam], float(np.max(np.abs(nv[fam][0]))))
        pa = np.abs(MA * nv["d"][0][None, :] + real.omA[0])
        pb = np.abs(MB * nv["e"][0][None, :] + real.omB[0])
        peak_mul = max(peak_mul, float(pa[real.maskA].max(initial=0.0)), float(pb[real.maskB].max(initial=0.0)))
    rail = spec.rail
    if np.isfinite(rail):
        peak_mul = min(peak_mul, rail)
    peak_kind = {"integrator": peak_fam["d"], "limiter": peak_fam["g"],
                 "summer": max(peak_fam[f] for f in SUMMER_ROLES), "multiplier": peak_mul}
    head = model.headroom(ys)
    d = board.unscale(run.d[0])
    residual = float(board.problem.residual(d)) if np.all(np.isfinite(d)) else np.nan
    n = qp.n if isinstance(qp, QP) else lvi.n
    return Transient(t=np.asarray(t), names=names, values=volts / kappa, volts=volts, kappa=kappa, lam=spec.lam,
                     tol=tol, settle_time=settle, first_settle_time=first_settle, d=d.copy(), n=n,
                     residual=residual, saturated=list(head.saturated), peak_family_V=peak_fam,
                     peak_kind_V=peak_kind, quiescence=q / kappa, circuit=spec.name, seed=seed, status=status,
                     message=message, steps=steps, wall_time=time.perf_counter() - wall0, rail=rail,
                     engine=run_model.to_dict(), instability=None if inst is None else inst.to_dict())

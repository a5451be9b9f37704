"""Benchmarks: the circuit's emulation against digital QP solvers, in one process run.

Every number is a median wall time measured in this run on this machine, and every
target is a *ratio* to a baseline measured in the same run (these machines are shared
and noisy; absolute times are not comparable across runs). Correctness is checked
alongside: a timing counts only for a solve that reached its tolerance.

Sections
--------
``paper``    the paper's QP (N = 3, N_u = 2, k = 30) at several robot states
``scaling``  MPC QPs from (N, N_u) = (3, 2) to (30, 30), k = 30 … 360; exponents fitted
``loop``     the paper's circle in closed loop through the FMU backend
``mc``       Monte Carlo batch throughput (typical circuit) on the paper QP

Compiled paths: ``fmu_*`` is the exported FMU through fmpy (one ``doStep`` per QP);
``kernel_*`` is the same C core through ctypes (:mod:`pdnn_circuit.native.kernel`). Protocols:

* ``…_seq`` and the FMU/kernel rows without a suffix — the QPs of the paper states in a
  cycle, each warm-started from the previous (different) QP's solution, as in the closed
  loop (the circuit keeps its charge; OSQP keeps its iterate). Solving the *same* QP again
  would cost the circuit nothing (it is already quiescent: the FMU only fast-forwards).
* ``osqp_warm`` — OSQP set up once and re-solving each QP warm from its own solution.
* ``…_cold`` — from ``d = 0`` (the circuit discharged), as ``solve`` and SLSQP start.

The compiled paths of a board and their target's baseline (``osqp_warm_seq`` for the ideal
board, ``slsqp_seq`` — SLSQP over the same sequence — for the typical one) are measured in
turns, a pass of each per round (:func:`interleaved_sequence_times`), so that the machine's
changing load falls on both sides of the ratio alike.

The targets on compiled circuit emulation take the fastest compiled path of the same
protocol (``paper.compiled_ideal`` names it in ``paper.compiled_ideal_path``).
"""

from __future__ import annotations

import math
import os
import statistics
import sys
import tempfile
import time
from dataclasses import dataclass, field

import numpy as np

__all__ = ["run_bench", "BenchResult", "TARGETS", "Target", "SECTIONS", "paper_states", "fmu_runner", "kernel_runner", "sequence_time",
           "interleaved_sequence_times"]

SECTIONS = ("paper", "scaling", "loop", "mc")
"""The suite's sections, in the order they run."""


@dataclass(frozen=True)
class Target:
    """One speed target: ``key`` (divided by ``base`` when given) ≤ ``limit``, and every
    ``also`` condition ``(key, base, limit)`` too; ``unit`` ``"x"`` (a ratio) or ``"s"``."""

    name: str
    description: str
    key: str
    base: str | None
    limit: float
    unit: str
    section: str
    also: tuple = ()


TARGETS = (
    Target("compiled_ideal_vs_osqp_warm", "compiled, paper QP ideal, along the closed loop's sequence "
           "≤ 1.0 × OSQP warm on the same sequence", "paper.compiled_ideal", "paper.osqp_warm_seq", 1.0, "x",
           "paper"),
    Target("compiled_typical_vs_slsqp", "compiled, paper QP typical ≤ 1.0 × SLSQP", "paper.compiled_typical",
           "paper.slsqp_seq", 1.0, "x", "paper"),
    Target("k360_compiled", "compiled, k = 360 ideal ≤ 10 ms per QP and ≤ 1.0 × OSQP cold",
           "scaling.kernel_ideal@360", None, 0.010, "s", "scaling",
           also=(("scaling.kernel_ideal@360", "scaling.osqp_cold@360", 1.0),)),
    Target("k_exponent", "growth exponent of the compiled path over k = 30…360 ≤ 2.2",
           "scaling.kernel_ideal.exponent_full", None, 2.2, "exp", "scaling"),
    Target("loop_n20_40s", "40 s closed loop at N = 20, Nu = 10 through the FMU ≤ 2 s", "loop.n20_wall_40s",
           None, 2.0, "s", "loop"),
    Target("mc_1000_wall", "1000 Monte Carlo boards (typical, paper QP) ≤ 0.5 s", "mc.wall_1000", None, 0.5, "s",
           "mc"),
    Target("emulator_ideal_vs_slsqp", "Python emulator, ideal, paper QP ≤ 1.0 × SLSQP", "paper.emulator_ideal",
           "paper.slsqp", 1.0, "x", "paper"),
)
"""The speed targets, in the order of the table (docs/performance.md)."""


def _profile(fn, top=4):
    """Run ``fn()`` under cProfile; ``"name share %, …"`` of the ``top`` functions by own time
    (a C function called through ctypes counts in its Python caller)."""
    import cProfile
    import pstats

    pr = cProfile.Profile()
    pr.enable()
    try:
        fn()
    finally:
        pr.disable()
    st = pstats.Stats(pr)
    total = st.total_tt or float("nan")
    own = {}
    for (fname, _, func), (_, _, tt, _, _) in st.stats.items():
        name = func if fname == "~" else f"{os.path.basename(fname)}:{func}"
        own[name] = own.get(name, 0.0) + tt
    rows = sorted(own.items(), key=lambda kv: kv[1], reverse=True)[:top]
    return ", ".join(f"{name} {100.0 * tt / total:.0f} %" for name, tt in rows)


def _median_time(fn, repeat):
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out


def paper_states(count):
    """``count`` MPC problems of the paper's circle (N = 3, N_u = 2) at random tracking errors
    (|x_e| ≤ 0.3) and previous inputs (|u| ≤ 0.2), from a fixed seed: the benchmark's QPs."""
    from pdnn_circuit.loop.mpc import PAPER_CIRCLE, build_qp

    rng = np.random.default_rng(2016)
    probs = []
    for _ in range(count):
        x_e = rng.uniform([-0.3, -0.3, -0.3], [0.3, 0.3, 0.3])
        u_prev = rng.uniform(-0.2, 0.2, size=2)
        probs.append(build_qp(x_e, u_prev, 0.5, 0.25, PAPER_CIRCLE))
    return probs


class _OsqpWarm:
    """OSQP set up once; each QP updates P, q, A, l, u in place and solves warm."""

    def __init__(self, qp):
        import osqp
        import scipy.sparse as sp

        from pdnn_circuit.core.baselines import quiet_stdout, stack_constraints

        self._quiet, self._stack, self._sp = quiet_stdout, stack_constraints, sp
        A, lo, hi = stack_constraints(qp)
        self._Pmask = np.triu(np.ones_like(qp.W, dtype=bool))
        self._Amask = np.ones_like(A, dtype=bool)
        P = self._full(np.triu(qp.W), self._Pmask)
        self.v1 = int(str(osqp.__version__).split(".")[0]) >= 1
        self.s = osqp.OSQP()
        kw = {"polishing" if self.v1 else "polish": True}
        self.s.setup(P, qp.c, self._full(A, self._Amask), np.maximum(lo, -1e30), np.minimum(hi, 1e30),
                     eps_abs=1e-8, eps_rel=1e-8, verbose=False, warm_starting=True, **kw)

    def _full(self, M, mask):
        rows, cols = np.nonzero(mask.T)  # column-major order of every structural entry
        data = M.T[rows, cols]
        return self._sp.csc_matrix((data, (cols, rows)), shape=M.shape)

    def solve(self, qp):
        """Update to ``qp`` and solve, warm from the present iterate."""
        A, lo, hi = self._stack(qp)
        Px = np.triu(qp.W).T[self._Pmask.T]
        Ax = A.T[self._Amask.T]
        self.s.update(Px=Px, Ax=Ax, q=qp.c, l=np.maximum(lo, -1e30), u=np.minimum(hi, 1e30))
        with self._quiet():
            res = self.s.solve(raise_error=False) if self.v1 else self.s.solve()
        return np.asarray(res.x)


def fmu_runner(qp, circuit, tmp, tol=1e-6):
    """The exported FMU of ``qp``'s structure on board ``circuit`` (written into folder ``tmp``):
    ``(instance, run, export_s)`` where ``run(q)`` programs q, advances 0.1 s and returns
    ``(u, settled)``, and ``export_s`` is the export's wall time, s."""
    from pdnn_circuit.loop.backends.base import closed_loop_kappa
    from pdnn_circuit.export.fmu.writer import export_fmu
    from pdnn_circuit.export.fmu.runner import FMUInstance
    from pdnn_circuit.circuit.spec import get_spec

    lvi = qp.to_lvi()
    path = os.path.join(tmp, f"bench_{lvi.k}_{get_spec(circuit).name}.fmu")
    t0 = time.perf_counter()
    board = export_fmu(qp, path, circuit=circuit, seed=0, tol=tol).board  # scaled programming
    export_s = time.perf_counter() - t0
    kappa = closed_loop_kappa(get_spec(circuit), board.lvi)
    inst = FMUInstance(path, params={"tol": board.quiescence_tol(tol), "kappa": kappa})

    def run(q):
        b = board.programmed(q.to_lvi(), kappa)
        inst.program(b.lvi)
        inst.step(0.1)
        d, _, _, _, settled = inst.outputs()
        return b.unscale(d)[:q.n], settled

    return inst, run, export_s


def kernel_runner(qp, circuit, tol=1e-6, cold=False, max_steps=1_000_000, profile=False):
    """The ctypes kernel of ``qp``'s structure: ``(kernel, run, build_s)`` where ``run(q)``
    programs q, advances 0.1 s and returns ``(u, settled)``; ``build_s`` is the build's wall
    time, s. ``profile``: the profiling build (``kernel.profile()`` after a run)."""
    from pdnn_circuit.loop.backends.base import closed_loop_kappa
    from pdnn_circuit.native.kernel import CircuitKernel
    from pdnn_circuit.circuit.spec import get_spec

    spec = get_spec(circuit)
    if not math.isfinite(spec.rail):  # no rails: any scale gives the same transient in problem units, and
        spec = spec.with_(scale=1.0)  # the auto scale's ideal-net trajectory is k² per step (GBs at k = 360)
    from pdnn_circuit.core.precondition import equilibrate

    t0 = time.perf_counter()
    kappa = closed_loop_kappa(spec, equilibrate(qp.to_lvi(), spec.mul_range).lvi)  # of the programmed LVI
    ker = CircuitKernel(qp, spec, seed=0, tol=tol, kappa=kappa, max_steps=max_steps, profile=profile)
    build_s = time.perf_counter() - t0

    def run(q):
        b = ker.lowered.programmed(q.to_lvi())  # scaled programming, as the kernel's board
        out = ker.solve(b.lvi, 0.1, cold=cold)
        return b.unscale(out.d)[:q.n], out.settled

    return ker, run, build_s


def sequence_time(fn, qs, rounds):
    """Median time per QP of ``fn`` over ``rounds`` passes through ``qs`` in order (each QP
    starts from the previous one's result: the warm start of the closed loop), and the
    outputs of the last pass."""
    fn(qs[-1])  # so that the first QP of every pass starts from the same state
    times, outs = [], []
    for _ in range(rounds):
        outs = []
        for q in qs:
            t0 = time.perf_counter()
            outs.append(fn(q))
            times.append(time.perf_counter() - t0)
    return statistics.median(times), outs


def interleaved_sequence_times(fns: dict, qs, rounds):
    """:func:`sequence_time` of several functions (name → fn) whose passes take turns: round r
    runs one pass of each, in the order of ``fns`` rotated by r, so that a change in the
    machine's load while they run falls on all of them alike and their ratio stays fair on a
    shared machine. Each function keeps its own state (its passes start from the same
    state: its own result for the last QP). Returns ``(medians, outputs)``: name → median time
    per QP, s; name → the outputs of its last pass."""
    names = list(fns)
    if not names or rounds < 1:
        raise ValueError(f"fns and rounds: need a function and a round, got {len(names)} and {rounds}")
    for name in names:
        fns[name](qs[-1])
    times = {name: [] for name in names}
    outs = {}
    for r in range(rounds):
        at = r % len(names)
        for name in names[at:] + names[:at]:
            fn, got = fns[name], []
            for q in qs:
                t0 = time.perf_counter()
                got.append(fn(q))
                times[name].append(time.perf_counter() - t0)
            outs[name] = got
    return {name: statistics.median(v) for name, v in times.items()}, outs


@dataclass
class BenchResult:
    """Medians (s), ratios and targets of one benchmark run."""

    quick: bool
    paper: dict = field(default_factory=dict)
    scaling: dict = field(default_factory=dict)
    loop: dict = field(default_factory=dict)
    mc: dict = field(default_factory=dict)
    targets: list = field(default_factory=list)
    notes: list = field(default_factory=list)
    machine: dict = field(default_factory=dict)
    sections: tuple = SECTIONS
    bounds: dict = field(default_factory=dict)  # target name → what bounds it (a measured profile)
    profiles: dict = field(default_factory=dict)  # k → the compiled path's C profile (KernelProfile.to_dict)

    def value(self, key):
        sec, _, name = key.partition(".")
        d = getattr(self, sec)
        if "@" in name:
            fam, k = name.split("@")
            return d.get(fam, {}).get(int(k), float("nan"))
        for suffix, where in ((".exponent_full", "exponents_full"), (".exponent", "exponents")):
            if name.endswith(suffix):
                return d.get(where, {}).get(name[:-len(suffix)], float("nan"))
        v = d.get(name, float("nan"))
        return v if isinstance(v, (int, float)) else float("nan")

    def evaluate(self):
        """Judge every target (``met`` None in a quick run or for a section not run)."""
        self.targets = []
        for t in TARGETS:
            v = self.value(t.key)
            ratio = v / self.value(t.base) if t.base else v
            ok = bool(np.isfinite(ratio) and ratio <= t.limit)
            also = []
            for key, base, limit in t.also:
                a = self.value(key) / self.value(base) if base else self.value(key)
                also.append({"value": a, "limit": limit, "versus": base})
                ok = ok and bool(np.isfinite(a) and a <= limit)
            ran = t.section in self.sections
            self.targets.append({"target": t.name, "description": t.description, "value": ratio, "unit": t.unit,
                                 "limit": t.limit, "also": also, "time_s": v if t.base else None,
                                 "met": ok if (ran and not self.quick) else None,
                                 "bound": self.bounds.get(t.name, "") if ran else "section not run"})
        return self

    def to_dict(self):
        from pdnn_circuit.core.solution import jsonable

        scal = {fam: {str(k): v for k, v in d.items()} if isinstance(d, dict) else d
                for fam, d in self.scaling.items()}
        return jsonable({"quick": self.quick, "sections": list(self.sections), "machine": self.machine,
                          "paper": self.paper, "scaling": scal, "loop": self.loop, "mc": self.mc,
                          "targets": self.targets, "notes": self.notes,
                          "profiles": {str(k): v for k, v in self.profiles.items()}})

    def table(self) -> str:
        def f(v, unit="ms"):
            if not (isinstance(v, (int, float)) and math.isfinite(v)):
                return "—"
            return f"{v * 1e3:.3g} ms" if unit == "ms" else f"{v:.3g}"

        base = self.paper.get("slsqp", float("nan"))
        lines = ["Paper QP (k = 30), median per QP, ratio to SLSQP / OSQP warm:",
                 f"{'solver':<22}{'median':>12}{'/ SLSQP':>10}{'/ OSQP warm':>12}"]
        for name in ("daqp", "osqp_cold", "osqp_warm", "osqp_warm_seq", "slsqp", "slsqp_seq", "emulator_ideal",
                     "emulator_typical", "fmu_ideal", "fmu_typical", "kernel_ideal", "kernel_typical",
                     "kernel_ideal_cold", "kernel_typical_cold"):
            if name not in self.paper:
                continue
            v = self.paper.get(name, float("nan"))
            lines.append(f"{name:<22}{f(v):>12}{f(v / base, 'x'):>10}"
                         f"{f(v / self.paper.get('osqp_warm', float('nan')), 'x'):>12}")
        ks = sorted({k for fam in self.scaling.values() if isinstance(fam, dict) for k in fam
                     if isinstance(k, int)})
        if ks:
            fams = [f for f in ("osqp_cold", "daqp", "slsqp", "emulator_ideal", "fmu_ideal", "kernel_ideal")
                    if f in self.scaling]
            lines += ["", "Scaling, median per QP:", f"{'k':>6}" + "".join(f"{fam:>16}" for fam in fams)]
            for k in ks:
                lines.append(f"{k:>6}" + "".join(f"{f(self.scaling[fam].get(k, float('nan'))):>16}" for fam in fams))
            ex = self.scaling.get("exponents", {})
            lines.append(f"{'exp.':>6}" + "".join(f"{f(ex.get(fam, float('nan')), 'x'):>16}" for fam in fams))
            lines.append("(fmu_ideal, kernel_ideal: from d = 0; fmu_ideal up to k = 72 only: beyond, kernel_ideal "
                         "times the same C core without fmpy's calls)")
        lines += ["", "Closed loop and Monte Carlo:"]
        for k, v in self.loop.items():
            lines.append(f"  loop.{k} = {v:.4g}" if isinstance(v, (int, float)) else f"  loop.{k} = {v}")
        for k, v in self.mc.items():
            lines.append(f"  mc.{k} = {v:.4g}" if isinstance(v, (int, float)) else f"  mc.{k} = {v}")
        if "compiled_ideal_path" in self.paper:
            lines.append(f"  paper.compiled_ideal_path = {self.paper['compiled_ideal_path']}")
        lines += ["", "Targets" + (" (quick run: not judged)" if self.quick else "") + ":"]
        for t in self.targets:
            met = "" if t["met"] is None else ("  met" if t["met"] else "  MISSED")
            lines.append(f"  {t['description']}")
            lines.append(f"      measured {measured_text(t)} (limit {limit_text(t)}){met}")
            if t["bound"] and t["met"] is not True:
                lines.append(f"      bound: {t['bound']}")
        for n in self.notes:
            lines.append(f"note: {n}")
        return "\n".join(lines)

    def markdown_targets(self) -> str:
        """The targets as a Markdown table: target, measured, limit, verdict, what bounds a miss."""
        rows = ["| target | measured (this run) | limit | | what bounds it |", "|---|---|---|---|---|"]
        for t in self.targets:
            verdict = {True: "**met**", False: "missed", None: "not judged"}[t["met"]]
            bound = "" if t["met"] else t["bound"].replace("|", "\\|")
            rows.append(f"| {t['description']} | {measured_text(t)} | {limit_text(t)} | {verdict} | {bound} |")
        return "\n".join(rows)

    def plot(self, path):
        import matplotlib

        matplotlib.use("Agg", force=False)
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(6.5, 4.5))
        ex = self.scaling.get("exponents", {})
        for fam, d in self.scaling.items():
            if fam == "exponents" or not isinstance(d, dict):
                continue
            ks = sorted(k for k, v in d.items() if math.isfinite(v))
            if not ks:
                continue
            lab = f"{fam} (k^{ex[fam]:.2f})" if fam in ex and math.isfinite(ex[fam]) else fam
            ax.loglog(ks, [d[k] for k in ks], "o-", label=lab)
        ax.set_xlabel("k (neurons = 6 N_u + 6 N)")
        ax.set_ylabel("wall time per QP (s)")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8)
        ax.set_title("Time per QP against problem size")
        fig.tight_layout()
        from pdnn_circuit.core.atomic import atomic_savefig

        atomic_savefig(fig, path, dpi=110)  # a complete PNG or none
        plt.close(fig)


PROFILE_MIN_K = 90
"""The scaling section profiles the compiled path in C (:func:`kernel_profile`) at the sizes
from this k on (in a quick run: its largest size only): below, the parts cost microseconds
and the profile's clock readings would be a visible part of them."""


def kernel_profile(qp, circuit="ideal", tol=1e-6, max_steps=20_000):
    """One cold solve of ``qp`` (as :func:`kernel_runner` ``cold=True``) on the profiling
    build of the kernel: its :class:`~pdnn_circuit.native.kernel.KernelProfile` (a gcc run
    per size the first time, cached); RuntimeError when the solve did not settle."""
    ker, run, _ = kernel_runner(qp, circuit, tol=tol, cold=True, max_steps=max_steps, profile=True)
    try:
        _, settled = run(qp)
        if not settled:  # a profile of a run that did not settle is not the compiled path's
            raise RuntimeError(f"the profiled solve (k = {qp.to_lvi().k}) did not settle within 0.1 s")
        return ker.profile()
    finally:
        ker.close()


_PROFILE_GROUPS = (("Jacobians", ("jacobian", "update")), ("LUs", ("lu",)), ("stage solves", ("solve",)),
                   ("rhs", ("rhs",)), ("rest", ("stiff_other", "outside")))


def profile_growth_text(profiles: dict) -> str:
    """How the parts of the compiled path grow with k: the exponents of least-squares fits of
    log CPU time on log k of each part (:data:`_PROFILE_GROUPS`) and of the whole, and the
    counts at the smallest and largest k (``profiles``: k → KernelProfile)."""
    ks = sorted(profiles)
    if len(ks) < 2:
        return ""
    secs = {k: profiles[k].seconds("cpu") for k in ks}
    fits = []
    for label, names in _PROFILE_GROUPS + (("whole", None),):
        d = {k: (sum(secs[k].values()) if names is None else sum(secs[k][n] for n in names)) for k in ks}
        e = _fit_exponent(d)
        if math.isfinite(e):
            fits.append(f"{label} {e:.2f}")
    lo, hi = profiles[ks[0]].counts, profiles[ks[-1]].counts
    counts = ", ".join(f"{label} {lo[n]} → {hi[n]}" for label, n in
                       (("LUs", "lu"), ("stage solves", "solve"), ("rank updates", "update"),
                        ("full Jacobians", "jacobian")))
    return (f"profile (C) over k = {', '.join(map(str, ks))}: CPU time ∝ k^e with e = " + ", ".join(fits)
            + f"; counts k = {ks[0]} → {ks[-1]}: {counts}")


def _fmt_s(v):
    return f"{v * 1e3:.3g} ms" if v < 1.0 else f"{v:.3g} s"


def measured_text(t) -> str:
    """A target's measured value as text (``t``: an entry of :attr:`BenchResult.targets`)."""
    v = t["value"]
    if not (isinstance(v, (int, float)) and math.isfinite(v)):
        return "—"
    if t["unit"] == "x":
        out = f"{v:.3g} ×" + (f" ({_fmt_s(t['time_s'])})" if t.get("time_s") else "")
    elif t["unit"] == "s":
        out = _fmt_s(v)
    else:
        out = f"{v:.3g}"
    for a in t.get("also", ()):
        if isinstance(a["value"], (int, float)) and math.isfinite(a["value"]):
            out += f", {a['value']:.3g} × {a['versus'].split('.')[-1].split('@')[0]}"
    return out


def limit_text(t) -> str:
    """A target's limit as text."""
    lim = {"x": f"{t['limit']:g} ×", "s": _fmt_s(t["limit"]) if t["unit"] == "s" else "",
           "exp": f"{t['limit']:g}"}[t["unit"]]
    for a in t.get("also", ()):
        lim += f", {a['limit']:g} ×"
    return lim


def _fit_exponent(d):
    ks = sorted(k for k, v in d.items() if isinstance(k, int) and math.isfinite(v) and v > 0)
    if len(ks) < 2:
        return float("nan")
    return float(np.polyfit(np.log(ks), np.log([d[k] for k in ks]), 1)[0])


def run_bench(quick: bool = False, progress=None, fmu: bool = True, sections=SECTIONS) -> BenchResult:
    """Run the benchmark suite (``quick``: a small version that only checks it runs).

    Parameters
    ----------
    quick : bool — small sizes and repeats; no target is judged
    progress : bool, optional — progress lines on stderr (default: on a terminal)
    fmu : bool — run the compiled measurements (FMU, ctypes kernel; need gcc)
    sections : iterable of str — the sections to run, a subset of :data:`SECTIONS`
    """
    import platform

    from pdnn_circuit.core.baselines import solve_daqp

    if isinstance(sections, str):
        sections = (sections,)
    sections = tuple(sections)
    bad = [x for x in sections if x not in SECTIONS]
    if bad or not sections:
        raise ValueError(f"sections: expected some of {', '.join(SECTIONS)}, got {', '.join(bad) or 'none'}")
    sections = tuple(x for x in SECTIONS if x in sections)
    show = sys.stderr.isatty() if progress is None else progress

    def say(msg):
        if show:
            sys.stderr.write(msg + "\n")
            sys.stderr.flush()

    res = BenchResult(quick=quick, machine={"python": platform.python_version(), "cpu_count": os.cpu_count(),
                                            "platform": platform.platform()}, sections=sections)
    tmp = tempfile.mkdtemp(prefix="pdnn_bench_")
    repeat = 3 if quick else 7
    probs = paper_states(2 if quick else 6)
    qps = [p.qp for p in probs]
    ref = [solve_daqp(q).u for q in qps]

    def per_qp(fn, qs=qps, check=None):
        meds = []
        for i, q in enumerate(qs):
            t, out = _median_time(lambda: fn(q), repeat)
            if check is not None and not check(i, out):
                res.notes.append(f"{fn.__name__ if hasattr(fn, '__name__') else fn} did not meet tolerance on QP {i}")
            meds.append(t)
        return statistics.median(meds)

    def close(i, u):
        u = u[0] if isinstance(u, tuple) else getattr(u, "u", u)
        return np.max(np.abs(np.asarray(u) - ref[i])) <= 1e-5

    if "paper" in sections:
        _paper_section(res, qps, per_qp, close, say, tmp, quick, repeat, fmu)
    if "scaling" in sections:
        _scaling_section(res, say, quick, repeat, fmu, tmp)
    if "loop" in sections:
        if fmu:
            _loop_section(res, say, quick)
        else:
            res.bounds["loop_n20_40s"] = "not run (--no-fmu)"
    if "mc" in sections:
        _mc_section(res, qps, say, quick, fmu)
    return res.evaluate()


def _paper_section(res, qps, per_qp, close, say, tmp, quick, repeat, fmu):
    from pdnn_circuit.core.baselines import solve_daqp, solve_osqp, solve_slsqp
    from pdnn_circuit.circuit.solve import solve

    say("paper QP: digital solvers")
    res.paper["daqp"] = per_qp(solve_daqp, check=lambda i, r: close(i, r.u))
    res.paper["osqp_cold"] = per_qp(lambda q: solve_osqp(q, eps=1e-8), check=lambda i, r: close(i, r.u))
    warm = _OsqpWarm(qps[0])
    res.paper["osqp_warm"] = per_qp(warm.solve, check=close)
    res.paper["slsqp"] = per_qp(solve_slsqp, check=lambda i, r: close(i, r.u))
    say("paper QP: Python emulator")
    res.paper["emulator_ideal"] = per_qp(lambda q: solve(q, check=False), check=lambda i, r: close(i, r.u))
    sols = [solve(q, check=False) for q in qps]
    probes = statistics.median(s.steps for s in sols)
    expms = statistics.median(s.extra.get("expms", 0) for s in sols)
    res.paper["emulator_ideal_probes"] = probes
    res.paper["emulator_ideal_expms"] = expms
    prof = _profile(lambda: [solve(q, check=False) for q in qps])
    res.bounds["emulator_ideal_vs_slsqp"] = (
        f"exact piecewise-linear integration in numpy: per QP {probes:.0f} propagator probes and {expms:.0f} "
        f"matrix exponentials (one per limiter region): {res.paper['emulator_ideal'] / max(probes, 1) * 1e6:.0f} µs "
        f"per probe, the regions' exponentials included — numpy calls on 31-vectors; profile: {prof}")
    typ_qs = qps[:1] if quick else qps[:2]
    res.paper["emulator_typical"] = statistics.median(
        _median_time(lambda: solve(q, circuit="typical", check=False), 1)[0] for q in typ_qs)
    rounds = 3 if quick else 7
    seq_warm = _OsqpWarm(qps[0])
    if not fmu:
        say("paper QP: OSQP warm along the sequence of QPs")
        res.paper["osqp_warm_seq"], outs = sequence_time(seq_warm.solve, qps, rounds)
        if not all(close(i, u) for i, u in enumerate(outs)):
            res.notes.append("osqp_warm_seq did not meet tolerance")
        for name in ("compiled_ideal_vs_osqp_warm", "compiled_typical_vs_slsqp"):
            res.bounds[name] = "not run (--no-fmu)"
        return
    profiles = {}
    # each compiled path in turn with its target's baseline (interleaved_sequence_times): OSQP warm
    # on the same sequence for the ideal board, SLSQP (stateless: the same as per QP) for the typical
    baselines = {"ideal": ("osqp_warm_seq", seq_warm.solve), "typical": ("slsqp_seq", lambda q: solve_slsqp(q).u)}
    for circ in ("ideal", "typical"):
        say(f"paper QP: compiled circuit, {circ} (FMU, one doStep per QP; ctypes kernel), in turn with "
            f"{baselines[circ][0]}")
        fns, closers = {baselines[circ][0]: baselines[circ][1]}, []
        inst, run, export_s = fmu_runner(qps[0], circ, tmp)
        closers.append(inst.close)
        fns[f"fmu_{circ}"] = run
        res.paper[f"fmu_{circ}_export_s"] = export_s
        kers = {}
        try:
            for cold in (False, True):
                ker, run, build_s = kernel_runner(qps[0], circ, cold=cold)
                closers.append(ker.close)
                name = f"kernel_{circ}" + ("_cold" if cold else "")
                fns[name], kers[name] = run, ker
                res.paper[name + "_build_s"] = build_s
            meds, outs = interleaved_sequence_times(fns, qps, rounds)
            res.paper.update(meds)
            base = baselines[circ][0]
            if not all(close(i, u) for i, u in enumerate(outs[base])):
                res.notes.append(f"{base} did not meet tolerance")
            for name in fns:
                if name != base and circ == "ideal" and not all(s and close(i, u)
                                                               for i, (u, s) in enumerate(outs[name])):
                    res.notes.append(f"{name} did not meet tolerance")
            profiles[f"fmu_{circ}"] = _profile(lambda: [fns[f"fmu_{circ}"](q) for q in qps])
            for name, ker in kers.items():
                run = fns[name]
                s0 = ker.outputs().steps
                for q in qps:
                    run(q)
                res.paper[name + "_steps_per_qp"] = (ker.outputs().steps - s0) / len(qps)
                if not name.endswith("_cold"):
                    profiles[name] = _profile(lambda: [run(q) for q in qps])
        finally:
            for close_ in closers:
                close_()
    for circ, target, base in (("ideal", "compiled_ideal_vs_osqp_warm", "osqp_warm_seq"),
                               ("typical", "compiled_typical_vs_slsqp", "slsqp_seq")):
        paths = {name: res.paper[name] for name in (f"fmu_{circ}", f"kernel_{circ}") if name in res.paper}
        best = min(paths, key=paths.get)
        res.paper[f"compiled_{circ}"] = paths[best]
        res.paper[f"compiled_{circ}_path"] = best
        steps = res.paper.get(f"kernel_{circ}_steps_per_qp", float("nan"))
        per_step = res.paper[f"kernel_{circ}"] / steps if steps else float("nan")
        res.bounds[target] = (
            f"{best} {res.paper[best] * 1e3:.3g} ms vs {base} {res.paper[base] * 1e3:.3g} ms; the C core takes "
            f"{steps:.0f} explicit steps per QP ({'DOPRI5' if circ == 'ideal' else 'IMEX'}, "
            f"{per_step * 1e6:.2g} µs per step in the kernel) to follow the transient at its local "
            f"tolerance; profile ({best}): {profiles.get(best, '')}"
            + ("" if best == f"kernel_{circ}" else f"; profile (kernel_{circ}): {profiles.get(f'kernel_{circ}', '')}"))
    res.notes.append(f"compiled circuit targets use {res.paper['compiled_ideal_path']} (ideal) and "
                     f"{res.paper['compiled_typical_path']} (typical): the fastest compiled path, QPs in sequence, "
                     f"each warm from the previous QP's solution, its passes taking turns with its baseline's "
                     f"(OSQP warm on the same sequence {res.paper['osqp_warm_seq'] * 1e3:.3g} ms; SLSQP "
                     f"{res.paper['slsqp_seq'] * 1e3:.3g} ms)")


def _scaling_section(res, say, quick, repeat, fmu, tmp):
    from pdnn_circuit.core.baselines import solve_daqp, solve_osqp, solve_slsqp
    from pdnn_circuit.loop.mpc import MPCConfig
    from pdnn_circuit.loop.examples import mpc_example
    from pdnn_circuit.circuit.solve import solve

    sizes = [(3, 2), (5, 3)] if quick else [(3, 2), (5, 3), (8, 4), (10, 5), (15, 8), (20, 10), (30, 30)]
    fmu_k_max = 48 if quick else 72  # beyond, kernel_ideal times the same C core (the FMU adds fmpy's calls)
    profiled = {}  # k → KernelProfile of the compiled path
    for fam in ("osqp_cold", "daqp", "slsqp", "emulator_ideal") + (("fmu_ideal", "kernel_ideal") if fmu else ()):
        res.scaling[fam] = {}
    why = {}
    for N, Nu in sizes:
        q = mpc_example("paper-circle", MPCConfig(N=N, Nu=Nu)).qp
        k = q.to_lvi().k
        say(f"scaling: N = {N}, Nu = {Nu}, k = {k}")
        r = 1 if k > 100 else repeat
        res.scaling["osqp_cold"][k] = _median_time(lambda: solve_osqp(q, eps=1e-8), r)[0]
        res.scaling["daqp"][k] = _median_time(lambda: solve_daqp(q), r)[0]
        res.scaling["slsqp"][k] = _median_time(lambda: solve_slsqp(q), r)[0]
        t, sol = _median_time(lambda: solve(q, check=False, max_wall=10.0 if not quick else 5.0), 1)
        res.scaling["emulator_ideal"][k] = t if sol.status == "solved" else float("nan")
        if sol.status != "solved":
            res.notes.append(f"emulator_ideal at k = {k}: {sol.status} ({sol.message})")
        if not fmu:
            continue
        try:  # a step budget, so that a size that does not settle costs seconds, not minutes
            ker, run, _ = kernel_runner(q, "ideal", cold=True, max_steps=20_000)
            try:
                t, (u, settled) = _median_time(lambda: run(q), repeat)
                res.scaling["kernel_ideal"][k] = t if settled else float("nan")
                if not settled:
                    why[k] = "not settled within 0.1 s of circuit time"
            finally:
                ker.close()
            if settled and (k >= PROFILE_MIN_K if not quick else (N, Nu) == sizes[-1]):
                say(f"scaling: profiling the compiled path at k = {k}")
                try:
                    profiled[k] = kernel_profile(q, "ideal")
                    res.profiles[k] = profiled[k].to_dict()
                except RuntimeError as exc:  # a failing profile is a note, not a lost benchmark
                    res.notes.append(f"kernel profile at k = {k}: {' '.join(str(exc).split())[:160]}")
        except RuntimeError as exc:
            res.scaling["kernel_ideal"][k] = float("nan")
            why[k] = " ".join(str(exc).split())[:200]
            res.notes.append(f"kernel at k = {k}: {why[k]}")
        if k > fmu_k_max:
            continue
        try:
            inst, run, export_s = fmu_runner(q, "ideal", tmp)
        except Exception as exc:  # compile limits at large k are a finding, not a crash
            res.notes.append(f"fmu at k = {k}: export failed ({str(exc)[:120]})")
            res.scaling["fmu_ideal"][k] = float("nan")
            continue
        try:
            t, (u, settled) = _median_time(lambda: run(q), 1)
            res.scaling["fmu_ideal"][k] = t if settled else float("nan")
        except RuntimeError as exc:
            res.scaling["fmu_ideal"][k] = float("nan")
            res.notes.append(f"fmu at k = {k}: {str(exc)[:160]}")
        finally:
            inst.close()
    res.scaling["exponents"] = {fam: _fit_exponent(d) for fam, d in res.scaling.items() if fam != "exponents"}
    # the exponent over the whole range only when every size settled
    res.scaling["exponents_full"] = {
        fam: (res.scaling["exponents"][fam] if all(math.isfinite(v) for v in d.values()) else float("nan"))
        for fam, d in res.scaling.items() if fam not in ("exponents", "exponents_full")}
    if not fmu:
        for name in ("k360_compiled", "k_exponent"):
            res.bounds[name] = "not run (--no-fmu)"
        return
    kd = res.scaling["kernel_ideal"]
    ks = sorted(kd)
    settled = [k for k in ks if math.isfinite(kd[k])]
    failed = [k for k in ks if not math.isfinite(kd[k])]
    kmax = ks[-1]
    if kmax in why:
        res.bounds["k360_compiled"] = (f"does not settle at k = {kmax}: {why[kmax]} — explicit steps are "
                                       "stability-bound (the LVI's fastest rate grows with ‖M‖₂)"
                                       if "not settled" in why[kmax] else f"fails at k = {kmax}: {why[kmax]}")
    elif math.isfinite(kd.get(kmax, float("nan"))):
        res.bounds["k360_compiled"] = (f"kernel {kd[kmax] * 1e3:.3g} ms vs OSQP cold "
                                       f"{res.scaling['osqp_cold'][kmax] * 1e3:.3g} ms at k = {kmax}")
        if kmax in profiled:
            res.bounds["k360_compiled"] += f"; profile (C, k = {kmax}, CPU): {profiled[kmax].text()}"
    if failed:
        ex = res.scaling["exponents"].get("kernel_ideal", float("nan"))
        res.bounds["k_exponent"] = (f"does not settle at k = {', '.join(map(str, failed))}; over the settled "
                                    f"k = {', '.join(map(str, settled))} the exponent is {ex:.3g}")
    else:
        res.bounds["k_exponent"] = "fitted over k = " + ", ".join(map(str, ks))
    growth = profile_growth_text(profiled)
    if growth:
        res.bounds["k_exponent"] += "; " + growth
    elif quick:
        res.bounds["k_exponent"] += "; the parts' growth is profiled in a full run only (a profiling build per size)"


def _loop_section(res, say, quick):
    from pdnn_circuit.loop.cosim import run_closed_loop
    from pdnn_circuit.loop.backends.fmu import FMUBackend
    from pdnn_circuit.loop.mpc import PAPER_CIRCLE, MPCConfig, build_qp
    from pdnn_circuit.loop.trajectory import Circle

    dur = 4.0 if quick else 40.0
    say(f"closed loop: {dur:g} s of the circle through the FMU (N = 3)")
    backend = FMUBackend("ideal")
    try:
        t0 = time.perf_counter()
        backend.instance(build_qp(np.zeros(3), np.zeros(2), 0.5, 0.25, PAPER_CIRCLE).qp.to_lvi())
        res.loop["export_s"] = time.perf_counter() - t0  # one-time build, not part of the loop
        r = run_closed_loop(Circle(), duration=dur, pose0=(2.3, -0.2, 1.5), backend=backend)
    finally:
        backend.close()
    res.loop["wall_s"] = r.wall_time
    res.loop["simulated_s"] = dur
    res.loop["wall_40s"] = r.wall_time * 40.0 / dur
    res.loop["wall_per_sample_s"] = r.summary()["wall_per_step_s"]
    res.loop["faster_than_real_time"] = dur / r.wall_time
    res.loop["failed_steps"] = r.failed_steps

    if quick:  # a k = 180 kernel and FMU (two compiler runs) and a loop for a figure a quick run does not judge
        res.loop["n20_wall_40s"] = float("nan")
        res.bounds["loop_n20_40s"] = "not run in a quick run"
        return
    # N = 20, N_u = 10 (k = 180): first one QP of the loop through the compiled core with a step
    # budget — a board that cannot settle one sample would spend minutes failing 400
    cfg = MPCConfig(N=20, Nu=10)
    q20 = build_qp(np.array([0.25, -0.2, 0.05]), np.zeros(2), 0.5, 0.25, cfg).qp
    k20 = q20.to_lvi().k
    say(f"closed loop: N = 20, Nu = 10 (k = {k20}), probe of one QP through the compiled core")
    why = None
    try:
        ker, run, _ = kernel_runner(q20, "ideal", cold=True, max_steps=20_000)
        try:
            t_probe, (_, settled) = _median_time(lambda: run(q20), 1)
            res.loop["n20_probe_qp_s"] = t_probe
            if not settled:
                why = "one QP does not settle within 0.1 s of circuit time"
        finally:
            ker.close()
    except RuntimeError as exc:
        msg = " ".join(str(exc).split())[:160]
        why = (f"one QP of the loop does not settle: {msg}" if "not settled" in msg
               else f"the compiled core failed on one QP of the loop: {msg}")
    if why:
        res.loop["n20_wall_40s"] = float("nan")
        res.bounds["loop_n20_40s"] = f"not run: {why} (k = {k20})"
        return
    say(f"closed loop: {dur:g} s of the circle through the FMU (N = 20, Nu = 10)")
    backend = FMUBackend("ideal")
    try:
        t0 = time.perf_counter()
        backend.instance(build_qp(np.zeros(3), np.zeros(2), 0.5, 0.25, cfg).qp.to_lvi())
        res.loop["n20_export_s"] = time.perf_counter() - t0
        holder = {}

        def go():
            holder["r"] = run_closed_loop(Circle(), duration=dur, config=cfg, pose0=(2.3, -0.2, 1.5),
                                          backend=backend)
        prof = _profile(go)  # the loop's wall time is the loop's own clock (profiled: an upper bound)
        r = holder["r"]
    finally:
        backend.close()
    res.loop["n20_wall_s"] = r.wall_time
    res.loop["n20_wall_40s"] = r.wall_time * 40.0 / dur
    res.loop["n20_failed_steps"] = r.failed_steps
    res.bounds["loop_n20_40s"] = (f"{r.wall_time / max(r.steps, 1) * 1e3:.3g} ms per sample ({r.failed_steps} "
                                  f"failed), measured under cProfile; profile: {prof}")


def _mc_section(res, qps, say, quick, fmu):
    from pdnn_circuit.studies.montecarlo import monte_carlo

    n_emu = 10 if quick else 50
    say(f"Monte Carlo: {n_emu} typical boards, Python emulator")
    t0 = time.perf_counter()
    mc = monte_carlo(qps[0], circuit="typical", samples=n_emu, seed=0, chunk=min(100, n_emu), progress=False)
    wall = time.perf_counter() - t0
    res.mc["emulator_samples"] = n_emu
    res.mc["emulator_wall_s"] = wall
    res.mc["emulator_wall_1000"] = wall * 1000.0 / n_emu
    res.mc["emulator_settled_fraction"] = float(np.mean(mc.settled))
    res.mc["settled_fraction"] = res.mc["emulator_settled_fraction"]
    res.mc["wall_1000"] = res.mc["emulator_wall_1000"]
    res.mc["engine"] = "emulator"
    if not fmu:
        res.bounds["mc_1000_wall"] = "the Python emulator only (--no-fmu)"
        return
    n_mc = 20 if quick else 1000
    say(f"Monte Carlo: {n_mc} typical boards, compiled kernel")
    monte_carlo(qps[0], circuit="typical", samples=2, seed=0, engine="kernel", progress=False)  # build once
    t0 = time.perf_counter()
    mk = monte_carlo(qps[0], circuit="typical", samples=n_mc, seed=0, chunk=min(250, n_mc), progress=False,
                     engine="kernel")
    wall = time.perf_counter() - t0
    res.mc["kernel_samples"] = n_mc
    res.mc["kernel_wall_s"] = wall
    res.mc["kernel_wall_1000"] = wall * 1000.0 / n_mc
    res.mc["kernel_settled_fraction"] = float(np.mean(mk.settled))
    n_cmp = min(n_emu, n_mc)
    res.mc["kernel_vs_emulator_max_abs_du"] = float(np.max(np.abs(mk.u[:n_cmp] - mc.u[:n_cmp])))
    if res.mc["kernel_wall_1000"] < res.mc["wall_1000"]:
        res.mc["wall_1000"] = res.mc["kernel_wall_1000"]
        res.mc["settled_fraction"] = res.mc["kernel_settled_fraction"]
        res.mc["engine"] = "kernel"
    # where the time goes: the C batch (its CPU time, all threads) against the run's
    from pdnn_circuit.circuit.emulator import prepare
    from pdnn_circuit.native.kernel import run_boards

    n_probe = min(100, n_mc)
    board = prepare(qps[0], "typical", seed=0, batch=n_probe)
    tol_c = board.quiescence_tol(1e-6) * board.netlist.lvi.settle_scale
    c0 = time.process_time()
    _, _, steps, _, _ = run_boards(board, tol=tol_c, threads=1)
    c_board = (time.process_time() - c0) / n_probe
    res.mc["kernel_steps_per_board"] = float(np.mean(steps))
    res.mc["kernel_cpu_per_board_s"] = c_board
    threads = min(4, os.cpu_count() or 1)
    res.mc["kernel_threads"] = threads
    res.bounds["mc_1000_wall"] = (
        f"the C integration: {np.mean(steps):.0f} IMEX steps per board × {c_board / np.mean(steps) * 1e6:.2g} µs "
        f"(the board's summer, op-amp and multiplier poles are states) = {c_board * 1e3:.2g} ms CPU "
        f"per board, {threads} threads: {1000 * c_board / threads:.2g} s of the {res.mc['kernel_wall_1000']:.2g} s "
        "(the rest: the machine's other load, the reference solve, the netlist and the draws)")

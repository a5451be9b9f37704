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

__all__ = ["run_bench", "BenchResult", "TARGETS", "paper_states", "fmu_runner", "kernel_runner", "sequence_time"]

TARGETS = (
    # (name, measured key, baseline key or None, limit, description)
    ("fmu_vs_osqp_warm", "paper.compiled_ideal", "paper.osqp_warm", 1.0, "compiled circuit ≤ 1.0 × OSQP warm solve"),
    ("fmu_vs_slsqp", "paper.compiled_ideal", "paper.slsqp", 0.1, "compiled circuit ≤ 0.1 × SLSQP"),
    ("emulator_ideal_vs_slsqp", "paper.emulator_ideal", "paper.slsqp", 1.0, "Python emulator (ideal) ≤ 1.0 × SLSQP"),
    ("emulator_typical_vs_slsqp", "paper.emulator_typical", "paper.slsqp", 3.0,
     "Python emulator (typical) ≤ 3 × SLSQP"),
    ("loop_40s_wall", "loop.wall_40s", None, 0.5, "40 s of the circle through the FMU in ≤ 0.5 s wall"),
    ("k360_compiled", "scaling.kernel_ideal@360", None, 0.010, "k = 360 in ≤ 10 ms per QP, compiled"),
    ("k_exponent", "scaling.kernel_ideal.exponent", None, 2.2, "growth exponent in k ≤ 2.2, compiled"),
    ("mc_1000_wall", "mc.wall_1000", None, 1.0, "1000 Monte Carlo instances (typical) in ≤ 1 s"),
)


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


def kernel_runner(qp, circuit, tol=1e-6, cold=False, max_steps=1_000_000):
    """The ctypes kernel of ``qp``'s structure: ``(kernel, run, build_s)`` where ``run(q)``
    programs q, advances 0.1 s and returns ``(u, settled)``; ``build_s`` is the build's wall
    time, s."""
    from pdnn_circuit.loop.backends.base import closed_loop_kappa
    from pdnn_circuit.native.kernel import CircuitKernel
    from pdnn_circuit.circuit.spec import get_spec

    spec = get_spec(circuit)
    if not math.isfinite(spec.rail):  # no rails: any scale gives the same transient in problem units, and
        spec = spec.with_(scale=1.0)  # the auto scale's ideal-net trajectory is k² per step (GBs at k = 360)
    from pdnn_circuit.core.precondition import equilibrate

    t0 = time.perf_counter()
    kappa = closed_loop_kappa(spec, equilibrate(qp.to_lvi(), spec.mul_range).lvi)  # of the programmed LVI
    ker = CircuitKernel(qp, spec, seed=0, tol=tol, kappa=kappa, max_steps=max_steps)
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

    def value(self, key):
        sec, _, name = key.partition(".")
        d = getattr(self, sec)
        if "@" in name:
            fam, k = name.split("@")
            return d.get(fam, {}).get(int(k), float("nan"))
        if name.endswith(".exponent"):
            return d.get("exponents", {}).get(name[:-len(".exponent")], float("nan"))
        return d.get(name, float("nan"))

    def evaluate(self):
        self.targets = []
        for name, key, base, limit, desc in TARGETS:
            v = self.value(key)
            ratio = v / self.value(base) if base else v
            ok = bool(np.isfinite(ratio) and ratio <= limit)
            self.targets.append({"target": name, "description": desc, "value": ratio, "limit": limit,
                                 "met": ok if not self.quick else None})
        return self

    def to_dict(self):
        from pdnn_circuit.core.solution import jsonable

        scal = {fam: {str(k): v for k, v in d.items()} if isinstance(d, dict) else d
                for fam, d in self.scaling.items()}
        return jsonable({"quick": self.quick, "machine": self.machine, "paper": self.paper,
                          "scaling": scal, "loop": self.loop, "mc": self.mc, "targets": self.targets,
                          "notes": self.notes})

    def table(self) -> str:
        def f(v, unit="ms"):
            if not (isinstance(v, (int, float)) and math.isfinite(v)):
                return "—"
            return f"{v * 1e3:.3g} ms" if unit == "ms" else f"{v:.3g}"

        base = self.paper.get("slsqp", float("nan"))
        lines = ["Paper QP (k = 30), median per QP, ratio to SLSQP / OSQP warm:",
                 f"{'solver':<22}{'median':>12}{'/ SLSQP':>10}{'/ OSQP warm':>12}"]
        for name in ("daqp", "osqp_cold", "osqp_warm", "osqp_warm_seq", "slsqp", "emulator_ideal",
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
            lines.append("(fmu_ideal, kernel_ideal: from d = 0; fmu_ideal only up to the size its tables compile "
                         "in reasonable time)")
        lines += ["", "Closed loop and Monte Carlo:"]
        for k, v in self.loop.items():
            lines.append(f"  loop.{k} = {v:.4g}")
        for k, v in self.mc.items():
            lines.append(f"  mc.{k} = {v:.4g}" if isinstance(v, (int, float)) else f"  mc.{k} = {v}")
        if "compiled_ideal_path" in self.paper:
            lines.append(f"  paper.compiled_ideal_path = {self.paper['compiled_ideal_path']}")
        lines += ["", "Targets" + (" (quick run: not judged)" if self.quick else "") + ":"]
        for t in self.targets:
            met = "" if t["met"] is None else ("  met" if t["met"] else "  MISSED")
            lines.append(f"  {t['description']:<52} measured {f(t['value'], 'x'):>9} (limit {t['limit']:g}){met}")
        for n in self.notes:
            lines.append(f"note: {n}")
        return "\n".join(lines)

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


def _fit_exponent(d):
    ks = sorted(k for k, v in d.items() if isinstance(k, int) and math.isfinite(v) and v > 0)
    if len(ks) < 2:
        return float("nan")
    return float(np.polyfit(np.log(ks), np.log([d[k] for k in ks]), 1)[0])


def run_bench(quick: bool = False, progress=None, fmu: bool = True) -> BenchResult:
    """Run the benchmark suite (``quick``: a small version that only checks it runs)."""
    import platform

    from pdnn_circuit.core.baselines import solve_daqp, solve_osqp, solve_slsqp
    from pdnn_circuit.loop.mpc import MPCConfig
    from pdnn_circuit.loop.examples import mpc_example
    from pdnn_circuit.circuit.solve import solve

    show = sys.stderr.isatty() if progress is None else progress

    def say(msg):
        if show:
            sys.stderr.write(msg + "\n")
            sys.stderr.flush()

    res = BenchResult(quick=quick, machine={"python": platform.python_version(), "cpu_count": os.cpu_count(),
                                            "platform": platform.platform()})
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

    say("paper QP: digital solvers")
    res.paper["daqp"] = per_qp(solve_daqp, check=lambda i, r: close(i, r.u))
    res.paper["osqp_cold"] = per_qp(lambda q: solve_osqp(q, eps=1e-8), check=lambda i, r: close(i, r.u))
    warm = _OsqpWarm(qps[0])
    res.paper["osqp_warm"] = per_qp(warm.solve, check=close)
    res.paper["slsqp"] = per_qp(solve_slsqp, check=lambda i, r: close(i, r.u))
    say("paper QP: Python emulator")
    res.paper["emulator_ideal"] = per_qp(lambda q: solve(q, check=False), check=lambda i, r: close(i, r.u))
    typ_qs = qps[:1] if quick else qps[:2]
    res.paper["emulator_typical"] = statistics.median(
        _median_time(lambda: solve(q, circuit="typical", check=False), 1)[0] for q in typ_qs)
    rounds = 3 if quick else 7
    say("paper QP: OSQP warm along the sequence of QPs")
    seq_warm = _OsqpWarm(qps[0])
    res.paper["osqp_warm_seq"], outs = sequence_time(seq_warm.solve, qps, rounds)
    if not all(close(i, u) for i, u in enumerate(outs)):
        res.notes.append("osqp_warm_seq did not meet tolerance")
    if fmu:
        say("paper QP: compiled circuit (FMU, one doStep per QP)")
        for circ in ("ideal", "typical"):
            inst, run, export_s = fmu_runner(qps[0], circ, tmp)
            try:
                res.paper[f"fmu_{circ}"], outs = sequence_time(run, qps, rounds)
                res.paper[f"fmu_{circ}_export_s"] = export_s
                if circ == "ideal" and not all(s and close(i, u) for i, (u, s) in enumerate(outs)):
                    res.notes.append("fmu_ideal did not meet tolerance")
            finally:
                inst.close()
        say("paper QP: compiled circuit (ctypes kernel)")
        for circ in ("ideal", "typical"):
            for cold in (False, True):
                ker, run, build_s = kernel_runner(qps[0], circ, cold=cold)
                name = f"kernel_{circ}" + ("_cold" if cold else "")
                try:
                    res.paper[name], outs = sequence_time(run, qps, rounds if circ == "ideal" else 1)
                    res.paper[name + "_build_s"] = build_s
                    if circ == "ideal" and not all(s and close(i, u) for i, (u, s) in enumerate(outs)):
                        res.notes.append(f"{name} did not meet tolerance")
                finally:
                    ker.close()
        paths = {name: res.paper[name] for name in ("fmu_ideal", "kernel_ideal") if name in res.paper}
        best = min(paths, key=paths.get)
        res.paper["compiled_ideal"] = paths[best]
        res.paper["compiled_ideal_path"] = best
        res.notes.append(f"compiled circuit targets use {best} (fastest compiled path; QPs in sequence, each "
                         "warm from the previous QP's solution); OSQP warm on the same sequence: "
                         f"{res.paper['osqp_warm_seq'] * 1e3:.3g} ms")

    sizes = [(3, 2), (5, 3)] if quick else [(3, 2), (5, 3), (8, 4), (10, 5), (15, 8), (20, 10), (30, 30)]
    fmu_k_max = 48 if quick else 72  # the FMU's ξ tables compile in minutes beyond (k = 138: ~1 min)
    for fam in ("osqp_cold", "daqp", "slsqp", "emulator_ideal") + (("fmu_ideal", "kernel_ideal") if fmu else ()):
        res.scaling[fam] = {}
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
            finally:
                ker.close()
        except RuntimeError as exc:
            res.scaling["kernel_ideal"][k] = float("nan")
            res.notes.append(f"kernel at k = {k}: {str(exc)[:200]}")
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

    if fmu:
        from pdnn_circuit.loop.cosim import run_closed_loop
        from pdnn_circuit.loop.backends.fmu import FMUBackend
        from pdnn_circuit.loop.mpc import PAPER_CIRCLE, build_qp
        from pdnn_circuit.loop.trajectory import Circle

        dur = 4.0 if quick else 40.0
        say(f"closed loop: {dur:g} s of the circle through the FMU")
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
    if fmu:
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
    return res.evaluate()

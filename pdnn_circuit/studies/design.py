"""Choosing λ for stability: the smallest integrator time constant at which a board is
stable, with a margin, at every sampled QP of a closed-loop scenario.

Why λ decides stability
-----------------------
In units of λ the circuit's dynamics depend on λ only through its parasitic time
constants: a summer, multiplier or integrator op-amp pole ``τ`` (fixed in seconds by the
part) appears as ``τ/λ``, and the limiter's overdrive recovery as ``recovery/λ``. A larger
λ makes every parasitic pole relatively faster; as λ → ∞ the board tends to the same
board without parasitic poles, whose equilibria are the same (every lag rests at its
target). So stability improves with λ, and the design question is the smallest λ that is
stable.

The margin
----------
``margin = M`` means: the board stays stable if every parasitic time constant were
``1 + M`` times longer than nominal (a part ``1 + M`` times slower: op-amp GBW and
multiplier bandwidth divided by ``1 + M``, recovery times multiplied by it). Since the
parasitic poles enter only as ``τ/λ``, that is the same board at ``λ/(1 + M)``, so the
designed value is

    lambda_s = (1 + M) · lambda_c,

``lambda_c`` the smallest λ (to the search's relative tolerance) at which every sample's
linearisation has all eigenvalues in the open left half-plane. The designed board is
checked stable at ``lambda_c`` and at ``lambda_s`` on every sample. (A margin on the
decay rate, ``Re s ≤ −M/λ``, would mix the parts with the QP: the board without
parasitic poles has its own slowest mode, set by the QP's conditioning, so an M that one
QP meets another cannot meet at any λ.) The default ``M = 1`` is a factor 2 in the
parasitic poles, the analogue of a 6 dB gain margin; it covers the spread of op-amp
GBW and multiplier bandwidth over parts, temperature and supply.

The search
----------
1. The closed loop runs on the board without parasitic poles (the same drawn tolerances,
   the same seed). Its samples are the QPs the designed board sees: the lags do not move
   an equilibrium, and the integrators start each sample from the previous one's.
2. Each sample's equilibrium is refined on that board (tolerance 1e-9), and the board
   with its parasitic poles at λ is linearised there (:func:`linearise`: forward
   differences of the model's right-hand side over every state, then the eigenvalues;
   states that nothing drives or that drive nothing are split off exactly).
3. The board without poles must itself be stable at every sample (its rate is the λ → ∞
   limit); otherwise no λ helps and the design fails.
4. From the specification's λ, the search walks in factors of 2 (down while every sample
   is stable, up while one is not) within ``[lambda_min, lambda_max]``, then bisects the
   last factor 2 in log λ to the relative tolerance ``rtol``. Each λ is tried on the
   samples most likely to fail first; a λ is accepted only after every sample passed.
   The walk finds the lower edge of the stable range that reaches up from the accepted
   λ: a stable island below an unstable λ is not taken.
5. The designed board then runs the scenario's closed loop at ``lambda_s`` (the
   scenario's circuit backend, or the one given), which measures every sample's settling
   time and the real-time margin ``τ / max settle``.

Cross-check: :func:`pdnn_circuit.circuit.emulator.pole_stability`, which finds the
equilibrium again from a cold start, is run on the least-stable sample at ``lambda_s``
and must agree with the search's verdict.
"""

from __future__ import annotations

import math
import sys
import time
from dataclasses import dataclass, field

import numpy as np

__all__ = ["DesignResult", "DesignSample", "Linearisation", "DEFAULT_MARGIN", "DEFAULT_RTOL", "LAMBDA_RANGE",
           "RATE_TOL", "lag_free", "linearise", "equilibrium", "design_lambda", "collect_samples",
           "design_scenario", "StabilityCheck", "check_stability", "check_problem", "check_programmed",
           "verify_closed_loop", "designed_scenario", "MARGIN_TEXT", "DesignFailed",
           "MAX_WALL_SAMPLE"]

DEFAULT_MARGIN = 1.0
"""Default margin ``M``: stable with every parasitic time constant ``1 + M`` = 2 times longer."""
DEFAULT_RTOL = 0.01
"""Relative tolerance of ``lambda_c`` (the bisection stops when hi/lo ≤ 1 + rtol)."""
LAMBDA_RANGE = (1e-9, 1e-2)
"""Default search range of λ, s."""
RATE_TOL = 1e-6
"""A sample counts as stable when its largest real part is below ``−RATE_TOL`` (1/λ): the
forward-difference Jacobian (relative step 1e-7) resolves eigenvalues to about this."""
MAX_ITER = 60
"""Bound on the λ values the search tries (walk plus bisection)."""
MAX_WALL_SAMPLE = 300.0
"""Default wall-time budget of one sample of the pole-free closed loop, s."""
EQ_TOL = 1e-9
"""Settling tolerance of the refined equilibrium (problem units)."""


def lag_free(spec):
    """The same specification without parasitic dynamics: summer, integrator op-amp and
    multiplier poles, multiplier slew and limiter recovery off (tolerances, offsets, rails,
    knee, integrator slew kept). Its equilibria are the board's."""
    return spec.with_(gbw=math.inf, int_gbw=math.inf, mul_bandwidth=math.inf, mul_slew_rate=math.inf,
                      lim_recovery=0.0)


# ------------------------------------------------------------------ linearisation
@dataclass
class Linearisation:
    """The linearised board at an equilibrium.

    Attributes
    ----------
    rate : float — largest real part of the eigenvalues, 1/λ (< 0: stable)
    freq : float — frequency of that mode, Hz (0: a real mode)
    lam : float — λ of the board, s
    n_states : int — states linearised (after the exact split-off)
    """

    rate: float
    freq: float
    lam: float
    n_states: int

    @property
    def growth_per_s(self) -> float:
        """The least-stable mode's real part in 1/s (``rate / λ``)."""
        return self.rate / self.lam

    @property
    def stable(self) -> bool:
        return self.rate < -RATE_TOL

    def to_dict(self) -> dict:
        return {"rate_per_lambda": self.rate, "rate_per_s": self.growth_per_s, "frequency_Hz": self.freq,
                "stable": self.stable, "states": self.n_states}


def _jacobian(model, y0, eps):
    """Forward-difference Jacobian of ``model.rhs`` at ``y0`` (1, n): every column in one
    batched call when the model broadcasts over rows, else column by column."""
    n = y0.shape[1]
    f0 = model.rhs(y0)[0]
    h = eps * np.maximum(1.0, np.abs(y0[0]))
    Y = np.repeat(y0, n, axis=0)
    Y[np.arange(n), np.arange(n)] += h
    try:
        F = model.rhs(Y)
        ok = F.shape == (n, n)
    except (ValueError, IndexError):
        ok = False
    if not ok:
        F = np.empty((n, n))
        for j in range(n):
            F[j] = model.rhs(Y[j:j + 1])[0]
    return ((F - f0) / h[:, None]).T


def _split_eigenvalues(J):
    """Eigenvalues of ``J``: states whose row or column is zero off the diagonal (driven by
    nothing else, or driving nothing else) are split off exactly (their diagonal entry is an
    eigenvalue: the matrix is block triangular), the rest goes to ``numpy.linalg.eigvals``."""
    keep = np.arange(J.shape[0])
    split = []
    while keep.size:
        S = J[np.ix_(keep, keep)]
        off = S - np.diag(np.diag(S))
        lone = ~np.any(off != 0, axis=1) | ~np.any(off != 0, axis=0)
        if not lone.any():
            break
        split.append(np.diag(S)[lone])
        keep = keep[~lone]
    ev = np.linalg.eigvals(J[np.ix_(keep, keep)]) if keep.size else np.zeros(0, complex)
    return np.concatenate([ev.astype(complex)] + [s.astype(complex) for s in split])


def linearise(model, d_eq, *, eps=1e-7) -> Linearisation:
    """Linearise a one-board model at the equilibrium ``d_eq`` (problem units).

    The state is ``model.initial_state(d_eq)`` (every lag at its target: the equilibrium
    of the board with its lags); the Jacobian of ``λ ẏ = model.rhs(y)`` by forward
    differences (relative step ``eps``) over all states. A state that does not move
    (a zero row: a summer without a pole) only adds an eigenvalue 0 that is not a mode; it
    is split off with the others that decouple exactly, and so is not counted.

    Returns
    -------
    Linearisation — rate (1/λ) and frequency (Hz) of the least-stable mode
    """
    if model.B != 1:
        raise ValueError(f"model: expected one board, got {model.B}")
    # at rest no slew limit binds: the small-signal model holds the multiplier poles as row
    # sums (exact; the product combinations no summer sees decay alone at −1/τ_m, stable)
    model = model.without_slew()
    y0 = model.initial_state(np.asarray(d_eq, dtype=float))
    J = _jacobian(model, y0, eps)
    moving = np.any(J != 0, axis=1)  # frozen states (zero rows) carry no mode
    J = J[np.ix_(moving, moving)]
    lam = float(model.real.spec.lam)
    ev = _split_eigenvalues(J)
    if ev.size == 0:
        return Linearisation(rate=-math.inf, freq=0.0, lam=lam, n_states=0)
    top = ev[np.argmax(ev.real)]
    return Linearisation(rate=float(top.real), freq=float(abs(top.imag)) / (2 * np.pi * lam), lam=lam,
                         n_states=int(J.shape[0]))


def equilibrium(model_free, d0=None, *, tol=EQ_TOL, max_wall=60.0, engine="numpy"):
    """The equilibrium (problem units) of a board without parasitic poles, run from ``d0``
    to ``tol`` on ``engine`` (:func:`pdnn_circuit.native.engine.resolve_engine`);
    ``ValueError`` naming the reason when it does not settle."""
    from pdnn_circuit.native.engine import run_model

    lam = float(model_free.real.spec.lam)
    run = run_model(model_free, engine=engine, tol=tol, t_max=1e5 * lam, d0=d0, max_wall=max_wall)
    if run.status != "settled":
        raise ValueError(f"the board without parasitic poles does not settle to {tol:g} ({run.message})")
    return run.d[0]


# ------------------------------------------------------------- one problem's check
@dataclass
class StabilityCheck:
    """Is a board stable at its λ for one problem? (the warnings of ``solve``, ``cosim``,
    ``export-fmu``)

    ``checked`` False: the check could not run (``reason`` says why); then ``stable`` is None.
    """

    checked: bool
    stable: bool | None
    lam: float
    reason: str = ""
    lin: Linearisation | None = None

    def warning(self, what="the problem") -> str | None:
        """The warning text, or None when the board is stable (or has no parasitic poles)."""
        if not self.checked:
            return f"could not check whether λ = {self.lam:g} s is stable for {what}: {self.reason}"
        if self.stable:
            return None
        lin = self.lin
        return (f"λ = {self.lam:g} s is unstable for {what} on this board: a mode at "
                f"{lin.freq / 1e6:.3g} MHz grows at {lin.rate:.3g}/λ ({lin.growth_per_s:.3g}/s); "
                f"`pdnn-circuit design` chooses a stable λ")

    def to_dict(self) -> dict:
        return {"checked": self.checked, "stable": self.stable, "lambda": self.lam, "reason": self.reason,
                "mode": self.lin.to_dict() if self.lin is not None else None}


def check_stability(board, lvi=None, kappa=None, *, d0=None, max_wall=30.0, engine="numpy") -> StabilityCheck:
    """Linearise a lowered one-board :class:`~pdnn_circuit.circuit.board.Board` (programmed
    with ``lvi`` at scale ``kappa``; default: its own) at its equilibrium, at its λ.

    A board without parasitic poles is stable at every λ when it is stable at all: its
    dynamics in units of λ do not depend on λ (``stable`` True, ``reason`` says so).
    Never raises for a board that cannot be checked: ``checked`` is False with the reason.
    ``engine`` runs the board without its poles to its equilibrium (:func:`equilibrium`).
    """
    from pdnn_circuit.circuit.emulator import program
    from pdnn_circuit.circuit.realization import realize

    lam = float(board.spec.lam)
    if not board.spec.has_lags:
        return StabilityCheck(True, True, lam, "no parasitic poles: the stability does not depend on λ")
    try:
        if board.B != 1:
            raise ValueError(f"board: expected one board, got {board.B}")
        free = board.with_boards(realize(board.structure(), lag_free(board.spec), seed=board.seed))
        lvi = board.lvi if lvi is None else lvi
        kappa = board.kappa if kappa is None else kappa
        d_eq = equilibrium(program(free, lvi, kappa), d0, max_wall=max_wall, engine=engine)
        lin = linearise(program(board, lvi, kappa), d_eq)
    except (ValueError, FloatingPointError, np.linalg.LinAlgError) as exc:
        return StabilityCheck(False, None, lam, str(exc))
    return StabilityCheck(True, lin.stable, lam, "", lin)


def check_problem(qp, circuit, *, lam=None, seed=0, sparse=False, precondition=False, kappa=None,
                  max_wall=30.0, engine="numpy") -> StabilityCheck:
    """:func:`check_stability` of a QP as ``solve`` (or ``export-fmu``) programs it: the
    Ruiz-scaled QP when ``precondition`` applies
    (:func:`~pdnn_circuit.core.precondition.should_precondition`), at λ ``lam`` (default
    the circuit's), on board 0 of ``seed``, at scale ``kappa`` (default the board's)."""
    from pdnn_circuit.circuit.emulator import prepare
    from pdnn_circuit.circuit.spec import get_spec
    from pdnn_circuit.core.precondition import precondition as scaled_problem
    from pdnn_circuit.core.precondition import should_precondition

    spec = get_spec(circuit)
    lam_v = float(spec.lam if lam is None else lam)
    if not spec.has_lags:
        return StabilityCheck(True, True, lam_v, "no parasitic poles: the stability does not depend on λ")
    try:
        run = scaled_problem(qp).scaled if should_precondition(qp, precondition) else qp
        board = prepare(run, spec, seed=seed, sparse=sparse, lam=lam_v)
    except (ValueError, FloatingPointError) as exc:
        return StabilityCheck(False, None, lam_v, str(exc))
    return check_stability(board, kappa=kappa, max_wall=max_wall, engine=engine)


def check_programmed(prog, *, max_wall=30.0) -> StabilityCheck:
    """:func:`check_stability` of what a circuit backend ran for one sample
    (:class:`~pdnn_circuit.loop.backends.base.Programmed`: its board, programmed problem,
    scale and start); ``checked`` False when ``prog`` is None."""
    from pdnn_circuit.circuit.board import Board
    from pdnn_circuit.circuit.emulator import prepare

    if prog is None:
        return StabilityCheck(False, None, math.nan, "the backend did not report what it programmed")
    real = prog.real
    lam = float(real.spec.lam)
    if not real.spec.has_lags:
        return StabilityCheck(True, True, lam, "no parasitic poles: the stability does not depend on λ")
    try:
        net = prepare(prog.lvi, real.spec.with_(scale=1.0), seed=real.seed).netlist
        board = Board(netlist=net, real=real, lvi=prog.lvi, kappa=float(prog.kappa))
    except (ValueError, TypeError) as exc:
        return StabilityCheck(False, None, lam, str(exc))
    return check_stability(board, d0=prog.d0, max_wall=max_wall)


# ------------------------------------------------------------------ the design
@dataclass(eq=False)
class DesignSample:
    """One sampled QP of the closed loop, as the circuit was programmed with it.

    Attributes
    ----------
    index : int — sample number; t : float — its time, s
    lvi : LVI — the programmed problem; kappa : float — signal scale, V/unit
    d_eq : ndarray (k,) — the board's equilibrium (problem units, refined to 1e-9)
    netlist : Netlist or None — the board's structure for this sample's size (None: the
        design's netlist; a softened MPC sample has fewer constraints, so another board)
    """

    index: int
    t: float
    lvi: object
    kappa: float
    d_eq: np.ndarray = field(repr=False)
    netlist: object = field(default=None, repr=False)


@dataclass
class DesignResult:
    """What ``pdnn-circuit design`` found.

    Attributes
    ----------
    ok : bool — a λ was designed (exit 0); else ``reason`` says why not (exit 3)
    lambda_s : float or None — designed λ = (1 + margin)·lambda_c, s
    lambda_c : float or None — smallest λ found stable at every sample, s
    margin : float; rtol : float; lambda_range : (float, float), s
    limited_by : str — ``"stability"``, ``"range"`` (stable down to ``lambda_min``, or
        nothing stable up to ``lambda_max``), ``"no_lags"`` (no parasitic poles: stable at
        every λ) or ``"samples"`` (the closed loop gave no samples to design for)
    least_stable : dict — sample index, t, rate (1/λ, 1/s) and frequency of the
        least-stable mode at ``lambda_s``
    critical : dict — the same at ``lambda_c``: the mode that limits λ
    unsolved : list of dict — samples the board fails at any λ (then ``ok`` is False, but
        ``lambda_s`` is still designed over the others)
    limit_rate : dict — the least-stable sample of the board without parasitic poles
        (the λ → ∞ limit)
    tried : list of dict — every λ tried: stable or the sample that failed
    verify : dict or None — the closed loop at ``lambda_s``: settle times, real-time margin
    cross_check : dict or None — ``pole_stability`` on the least-stable sample at ``lambda_s``
    checks : list of dict — the λ values asked about (``check_lambdas``): stable at every
        sample or not (the least-stable sample), and whether that holds with the margin
        (``λ ≥ lambda_s``)
    """

    ok: bool
    reason: str
    lambda_s: float | None
    lambda_c: float | None
    margin: float
    rtol: float
    lambda_range: tuple
    limited_by: str
    samples: int
    least_stable: dict | None = None
    limit_rate: dict | None = None
    tried: list = field(default_factory=list)
    verify: dict | None = None
    cross_check: dict | None = None
    checks: list = field(default_factory=list)
    critical: dict | None = None
    unsolved: list = field(default_factory=list)
    spec_lambda: float | None = None
    wall_time: float = 0.0

    def to_dict(self) -> dict:
        return {"ok": self.ok, "reason": self.reason, "lambda_s": self.lambda_s, "lambda_c": self.lambda_c,
                "margin": self.margin, "margin_definition": MARGIN_TEXT, "rtol": self.rtol,
                "lambda_range_s": list(self.lambda_range), "limited_by": self.limited_by,
                "spec_lambda_s": self.spec_lambda,
                "spec_lambda_stable": self.spec_lambda_stable,
                "samples": self.samples, "least_stable": self.least_stable, "critical": self.critical, "limit": self.limit_rate,
                "tried": self.tried, "checks": self.checks, "unsolved": self.unsolved, "closed_loop": self.verify, "cross_check": self.cross_check,
                "wall_time_s": self.wall_time}

    @property
    def spec_lambda_stable(self):
        """Whether the specification's own λ was found stable at every sample (None: not
        tried)."""
        for t in self.tried:
            if self.spec_lambda is not None and math.isclose(t["lambda"], self.spec_lambda, rel_tol=1e-12):
                return t["stable"]
        return None


MARGIN_TEXT = ("lambda_s = (1 + margin)·lambda_c: stable at every sample with every parasitic time constant "
               "(1 + margin) times longer than nominal")


def _emit(progress, text):
    if progress:
        sys.stderr.write(f"design: {text}\n")
        sys.stderr.flush()


def design_lambda(samples, netlist, spec, *, seed=0, margin=DEFAULT_MARGIN, lambda_range=LAMBDA_RANGE,
                  rtol=DEFAULT_RTOL, lam_start=None, progress=False, cross_check=True,
                  check_lambdas=()) -> DesignResult:
    """The smallest λ with margin at which a board is stable at every sample (module docstring).

    Parameters
    ----------
    samples : list of DesignSample — the programmed QPs and their equilibria
    netlist : Netlist — the board's structure (every sample is programmed on it)
    spec : CircuitSpec — the parts; its λ is where the search starts (or ``lam_start``)
    seed : int — the board's drawn values
    margin : float — ``M ≥ 0``: ``lambda_s = (1 + M)·lambda_c``
    lambda_range : (float, float) — searched λ, s
    rtol : float — relative tolerance of ``lambda_c``, > 0
    progress : bool — one line per λ tried on stderr
    cross_check : bool — run ``pole_stability`` on the least-stable sample at ``lambda_s``
    check_lambdas : sequence of float — further λ values (s) to report on (every sample)

    Returns
    -------
    DesignResult — ``ok`` False with the reason when no λ in the range works or the
    linearisation cannot tell
    """
    check_lambdas = [float(v) for v in check_lambdas]
    for lam in check_lambdas:
        if not (lam > 0 and math.isfinite(lam)):
            raise ValueError(f"check_lambdas: must be finite and > 0, got {lam!r}")
    res, lin_at = _search(samples, netlist, spec, seed=seed, margin=margin, lambda_range=lambda_range, rtol=rtol,
                          lam_start=lam_start, progress=progress, cross_check=cross_check)
    for lam in check_lambdas:
        if lin_at is None:  # no parasitic poles, or the limit itself is unstable
            res.checks.append({"lambda": lam, "stable": res.ok, "with_margin": res.ok, "sample": None})
            continue
        lins = [lin_at(i, lam) for i in range(len(samples))]
        j = int(np.argmax([lin.rate for lin in lins]))
        res.checks.append({"lambda": lam, "stable": lins[j].stable,
                           "with_margin": bool(lins[j].stable and res.ok and lam >= res.lambda_s * (1 - 1e-12)),
                           "sample": samples[j].index, "t_s": samples[j].t, **lins[j].to_dict()})
        _emit(progress, f"λ = {lam:.4g} s asked: {'stable' if lins[j].stable else 'unstable'} "
                        f"(least stable {lins[j].rate:.3g}/λ at sample {samples[j].index})")
    return res


def _search(samples, netlist, spec, *, seed, margin, lambda_range, rtol, lam_start, progress, cross_check):
    """:func:`design_lambda`'s search: ``(result, lin_at)``, ``lin_at(i, λ)`` the cached
    linearisation of sample ``i`` at λ (None when no λ search was needed)."""
    from pdnn_circuit.circuit.emulator import program
    from pdnn_circuit.circuit.realization import realize

    t0 = time.perf_counter()
    lo_l, hi_l = (float(v) for v in lambda_range)
    if not (isinstance(margin, (int, float)) and math.isfinite(margin) and margin >= 0):
        raise ValueError(f"margin: must be a finite number ≥ 0, got {margin!r}")
    if not (0 < lo_l < hi_l and math.isfinite(hi_l)):
        raise ValueError(f"lambda_range: need 0 < lambda_min < lambda_max < inf, got {lambda_range!r}")
    if not (isinstance(rtol, (int, float)) and 0 < rtol < 1):
        raise ValueError(f"rtol: must be in (0, 1), got {rtol!r}")
    if not samples:
        raise ValueError("samples: none to design for")
    base = dict(margin=float(margin), rtol=float(rtol), lambda_range=(lo_l, hi_l), samples=len(samples),
                spec_lambda=float(spec.lam))

    def sample_info(s, lin):
        return {"sample": s.index, "t_s": s.t, **lin.to_dict()}

    # the λ → ∞ limit: the board without parasitic poles, at every sample
    free = lag_free(spec)
    lims = [linearise(program(realize(s.netlist or netlist, free, seed=seed), s.lvi, s.kappa), s.d_eq)
            for s in samples]
    worst = int(np.argmax([lin.rate for lin in lims]))
    limit = sample_info(samples[worst], lims[worst])
    if not lims[worst].stable:
        return DesignResult(ok=False, limited_by="stability", lambda_s=None, lambda_c=None, limit_rate=limit,
                            reason=(f"the board without parasitic poles is not stable at sample "
                                    f"{samples[worst].index} (t = {samples[worst].t:g} s; largest real part "
                                    f"{lims[worst].rate:.3g}/λ ≥ −{RATE_TOL:g}): no λ makes it stable"),
                            wall_time=time.perf_counter() - t0, **base), None
    if not spec.has_lags:
        return DesignResult(ok=True, limited_by="no_lags", lambda_c=lo_l, lambda_s=lo_l * (1 + margin),
                            reason="no parasitic poles: the dynamics in units of λ do not depend on λ, so "
                                   "every λ is stable (λ is then set by the settling time)",
                            limit_rate=limit, least_stable=limit, wall_time=time.perf_counter() - t0, **base), None

    reals, cache, tried = {}, {}, []
    order = list(range(len(samples)))

    def real_at(s, lam):
        net = s.netlist or netlist
        if (id(net), lam) not in reals:
            reals[(id(net), lam)] = realize(net, spec.with_(lam=lam), seed=seed)
        return reals[(id(net), lam)]

    def lin_at(i, lam):
        key = (i, lam)
        if key not in cache:
            s = samples[i]
            cache[key] = linearise(program(real_at(s, lam), s.lvi, s.kappa), s.d_eq)
        return cache[key]

    def stable_at(lam):
        """Every sample stable at λ? Tries the most fragile samples first."""
        for pos, i in enumerate(order):
            lin = lin_at(i, lam)
            if not lin.stable:
                order.insert(0, order.pop(pos))  # the next λ tries it first
                tried.append({"lambda": lam, "stable": False, **sample_info(samples[i], lin)})
                _emit(progress, f"λ = {lam:.4g} s: unstable at sample {samples[i].index} "
                                f"(a {lin.freq / 1e6:.3g} MHz mode grows at {lin.rate:.3g}/λ)")
                return False
        rates = [cache[(i, lam)].rate for i in range(len(samples))]
        order.sort(key=lambda i: -cache[(i, lam)].rate)
        j = int(np.argmax(rates))
        tried.append({"lambda": lam, "stable": True, **sample_info(samples[j], cache[(j, lam)])})
        _emit(progress, f"λ = {lam:.4g} s: stable at all {len(samples)} samples "
                        f"(least stable {rates[j]:.3g}/λ at sample {samples[j].index})")
        return True

    def fail(reason, limited="stability"):
        return DesignResult(ok=False, reason=reason, lambda_s=None, lambda_c=None, limited_by=limited,
                            limit_rate=limit, tried=tried, wall_time=time.perf_counter() - t0, **base), lin_at

    lam0 = min(max(float(lam_start if lam_start is not None else spec.lam), lo_l), hi_l)
    good = bad = None
    if stable_at(lam0):
        good = lam0
        while good > lo_l and len(tried) < MAX_ITER:
            lam = max(good / 2, lo_l)
            if stable_at(lam):
                good = lam
            else:
                bad = lam
                break
    else:
        bad = lam0
        while len(tried) < MAX_ITER:
            if bad >= hi_l:
                return fail(f"no λ up to lambda_max = {hi_l:g} s is stable at every sample (at {hi_l:g} s "
                            f"sample {tried[-1]['sample']} has a {tried[-1]['frequency_Hz'] / 1e6:.3g} MHz mode "
                            f"growing at {tried[-1]['rate_per_lambda']:.3g}/λ)", "range")
            lam = min(bad * 2, hi_l)
            if stable_at(lam):
                good = lam
                break
            bad = lam
    if good is None:
        return fail(f"the search tried {MAX_ITER} values of λ without finding a stable one")
    limited = "stability"
    if bad is None:
        limited = "range"  # stable down to lambda_min
    else:
        while good / bad > 1 + rtol and len(tried) < MAX_ITER:
            mid = math.sqrt(good * bad)
            if stable_at(mid):
                good = mid
            else:
                bad = mid
        if good / bad > 1 + rtol:
            return fail(f"the bisection did not reach rtol = {rtol:g} within {MAX_ITER} values of λ")
    lam_c = good
    lam_s = lam_c * (1 + margin)
    if lam_s > hi_l * (1 + 1e-12):
        return fail(f"lambda_c = {lam_c:.4g} s, but (1 + margin)·lambda_c = {lam_s:.4g} s exceeds "
                    f"lambda_max = {hi_l:g} s", "range")
    lins = [lin_at(i, lam_s) for i in range(len(samples))]
    j = int(np.argmax([lin.rate for lin in lins]))
    least = sample_info(samples[j], lins[j])
    if not lins[j].stable:
        return fail(f"stable at lambda_c = {lam_c:.4g} s but not at lambda_s = {lam_s:.4g} s (sample "
                    f"{samples[j].index}): the stability is not monotonic in λ here; no margin can be claimed")
    _emit(progress, f"lambda_c = {lam_c:.4g} s, lambda_s = {lam_s:.4g} s (margin {margin:g})")
    cross = (_cross_check(program(real_at(samples[j], lam_s), samples[j].lvi, samples[j].kappa), lins[j])
             if cross_check else None)
    if cross is not None and cross["ran"] and not cross["agrees"]:
        return fail(f"cannot tell: at lambda_s = {lam_s:.4g} s sample {samples[j].index} is stable by the "
                    f"linearisation ({lins[j].rate:.3g}/λ) but pole_stability finds {cross['rate_per_lambda']:.3g}/λ")
    crit = next((dict(t) for t in reversed(tried) if t["stable"] and t["lambda"] == lam_c), None)
    if crit is not None:
        crit.pop("lambda")
    return DesignResult(ok=True, reason="", lambda_s=lam_s, lambda_c=lam_c, limited_by=limited,
                        least_stable=least, critical=crit, limit_rate=limit, tried=tried, cross_check=cross,
                        wall_time=time.perf_counter() - t0, **base), lin_at


def _cross_check(model, lin) -> dict:
    """:func:`~pdnn_circuit.circuit.emulator.pole_stability` (its own cold-start equilibrium)
    on one programmed board, against the search's linearisation ``lin`` of it."""
    from pdnn_circuit.circuit.emulator import pole_stability

    try:
        ps = pole_stability(model)
    except ValueError as exc:
        return {"ran": False, "reason": str(exc)}
    return {"ran": True, "rate_per_lambda": ps.rate, "frequency_Hz": ps.freq,
            "agrees": bool(ps.stable == lin.stable), "rate_difference": abs(ps.rate - lin.rate)}


# ------------------------------------------------------------------ a scenario
class DesignFailed(Exception):
    """The closed loop gives no samples to design for (the reason is the message)."""


def collect_samples(sc, spec, *, seed=0, tol=1e-6, max_wall=MAX_WALL_SAMPLE, progress=False):
    """Run a scenario's closed loop on the board without parasitic poles (the emulator)
    and return ``(samples, netlist, cosim_result, unsolved)``: every sample that board
    solves, as the circuit was programmed with it, its equilibrium refined to 1e-9, and
    the samples it does not solve (index, time, status, why).

    ``max_wall`` is each sample's wall-time budget, s (a sample can take thousands of λ
    on a board with large offsets). A sample that board does not solve (not settled within
    the budget, or at rest with nets at the rails) is one no λ can mend: the board with
    poles has the same equilibria. Raises :class:`DesignFailed` when it solves none.
    """
    from pdnn_circuit.circuit.emulator import prepare, program
    from pdnn_circuit.circuit.realization import realize
    from pdnn_circuit.loop.backends import make_backend
    from pdnn_circuit.loop.cosim import run_closed_loop

    free = lag_free(spec)
    rec = _Recorder(make_backend("emulator", circuit=free, seed=seed, tol=tol, record=True, max_wall=max_wall,
                                 engine=getattr(sc, "engine", "auto")))
    _emit(progress, f"closed loop of {sc.name} on the board without parasitic poles "
                    f"({round(sc.duration / sc.mpc.tau)} samples)")
    res = run_closed_loop(sc.make_trajectory(), duration=sc.duration, config=sc.mpc, pose0=sc.pose0,
                          backend=rec, progress=progress, keep_transients=1)
    rec.close()
    unsolved = []
    for k, (prog, status, _) in enumerate(rec.taken):
        if status != "solved" or prog is None:
            why = (f"does not settle within the {max_wall:g} s wall-time budget of a sample"
                   if status == "not_settled" else "comes to rest with nets at the rails" if status == "saturated"
                   else f"gives {status!r}")
            unsolved.append({"sample": k, "t_s": k * sc.mpc.tau, "status": status, "why": why})
    if len(unsolved) == len(rec.taken):
        raise DesignFailed(f"the board without parasitic poles solves none of the {len(unsolved)} samples "
                           f"(sample 0 {unsolved[0]['why']})")
    nets = {}  # one board per problem size: a softened sample has fewer constraints
    for prog, status, _ in rec.taken:
        if status == "solved" and prog.lvi.k not in nets:
            net = prepare(prog.lvi, free.with_(scale=1.0), seed=seed).netlist
            real = realize(net, free, seed=seed)
            if not (np.array_equal(real.maskA, prog.real.maskA) and np.array_equal(real.maskB, prog.real.maskB)):
                raise DesignFailed("the closed loop's board has another structure than its first sample's netlist")
            nets[prog.lvi.k] = (net, real)
    first = next(p for p, status, _ in rec.taken if status == "solved")
    net = nets[first.lvi.k][0]
    samples = []
    for k, (prog, status, d_end) in enumerate(rec.taken):
        if status != "solved" or prog is None:
            continue
        own, free_real = nets[prog.lvi.k]
        try:
            d_eq = equilibrium(program(free_real, prog.lvi, prog.kappa), d_end, max_wall=max_wall)
        except ValueError as exc:
            raise DesignFailed(f"sample {k} (t = {k * sc.mpc.tau:g} s): {exc}") from None
        samples.append(DesignSample(index=k, t=k * sc.mpc.tau, lvi=prog.lvi, kappa=prog.kappa, d_eq=d_eq,
                                    netlist=None if own is net else own))
        if progress and (k % 50 == 49 or k == len(rec.taken) - 1):
            _emit(progress, f"equilibria refined: {k + 1}/{len(rec.taken)}")
    return samples, net, res, unsolved


class _Recorder:
    """A closed-loop backend that runs another one and keeps what each sample programmed."""

    is_circuit = True

    def __init__(self, inner):
        self.inner, self.name, self.taken = inner, inner.name, []

    def solve(self, problem, record=None):
        res = self.inner.solve(problem, record=True)
        end = res.d[-1].copy() if res.d is not None and len(res.d) else None  # where the sample came to rest
        self.taken.append((res.programmed, res.status, end if end is not None else
                           (None if res.programmed is None else res.programmed.d0)))
        if not record:
            res.t = res.d = res.programmed = None
        return res

    def close(self):
        self.inner.close()


def verify_closed_loop(sc, spec, lam, *, backend="emulator", seed=0, tol=1e-6, progress=False) -> dict:
    """The scenario's closed loop with the board at ``lam``: settle times, real-time margin
    (``τ / max settle``), tracking; ``failed_steps`` > 0 means some sample did not settle."""
    from pdnn_circuit.loop.cosim import run_closed_loop

    _emit(progress, f"closed loop at λ = {lam:.4g} s with the parasitic poles ({backend})")
    res = run_closed_loop(sc.make_trajectory(), duration=sc.duration, config=sc.mpc, pose0=sc.pose0,
                          solver=backend, circuit=spec.with_(lam=float(lam)), seed=seed, tol=tol,
                          progress=progress, keep_transients=1, engine=getattr(sc, "engine", "auto"))
    s = res.summary()
    st = res.log["settle_time_s"]
    worst = int(np.nanargmax(st)) if np.any(np.isfinite(st)) else None
    keys = ("steps", "sample_time_s", "max_settle_time_s", "realtime_margin", "failed_steps", "saturated_steps",
            "rms_position_error_m", "max_position_error_m", "final_position_error_m", "wall_time_s")
    return {"backend": backend, "lambda": float(lam), "worst_settle_sample": worst, **{k: s[k] for k in keys}}


def design_scenario(sc, circuit=None, *, margin=DEFAULT_MARGIN, lambda_range=LAMBDA_RANGE, rtol=DEFAULT_RTOL,
                    seed=None, backend=None, verify=True, check_lambdas=(), max_wall=None,
                    progress=False) -> DesignResult:
    """Design λ for a :class:`~pdnn_circuit.loop.scenario.Scenario` (module docstring).

    Parameters
    ----------
    sc : Scenario — trajectory, MPC, duration, board seed and settling tolerance
    circuit : preset name, TOML path or CircuitSpec — default the scenario's
    margin, lambda_range, rtol : see :func:`design_lambda`
    seed : int — board seed (default the scenario's)
    backend : ``"fmu"`` or ``"emulator"`` — runs the closed loop at ``lambda_s`` (default:
        the scenario's circuit backend, else the emulator)
    verify : bool — run that closed loop (settle times, real-time margin)
    check_lambdas : sequence of float — further λ values to report on (e.g. the paper's 1e-6 s)
    max_wall : float — wall-time budget of one sample on the board without poles, s
        (default :data:`MAX_WALL_SAMPLE`)
    """
    from pdnn_circuit.circuit.spec import get_spec

    max_wall = MAX_WALL_SAMPLE if max_wall is None else float(max_wall)
    t0 = time.perf_counter()
    spec = sc.circuit if circuit is None else get_spec(circuit)
    seed = sc.seed if seed is None else int(seed)
    try:
        samples, net, _, unsolved = collect_samples(sc, spec, seed=seed, tol=sc.tol, max_wall=max_wall,
                                                    progress=progress)
    except DesignFailed as exc:
        return DesignResult(ok=False, reason=str(exc), lambda_s=None, lambda_c=None, margin=float(margin),
                            rtol=float(rtol), lambda_range=tuple(lambda_range), limited_by="samples", samples=0,
                            spec_lambda=float(spec.lam), wall_time=time.perf_counter() - t0)
    res = design_lambda(samples, net, spec, seed=seed, margin=margin, lambda_range=lambda_range, rtol=rtol,
                        progress=progress, check_lambdas=check_lambdas)
    res.unsolved = unsolved
    if unsolved and res.ok:
        u = unsolved[0]
        res.ok = False
        res.reason = (f"lambda_s = {res.lambda_s:.4g} s is designed over the {len(samples)} samples the board "
                      f"solves; at {len(unsolved)} sample(s) the board without parasitic poles fails at any λ "
                      f"(sample {u['sample']}, t = {u['t_s']:g} s, {u['why']})")
    if res.lambda_s is not None and verify:
        name = backend or (sc.solver if sc.solver in ("fmu", "emulator") else "emulator")
        res.verify = verify_closed_loop(sc, spec, res.lambda_s, backend=name, seed=seed, tol=sc.tol,
                                        progress=progress)
        if res.verify["failed_steps"] and not unsolved:
            res.ok = False
            res.reason = (f"at lambda_s = {res.lambda_s:.4g} s the linearisation is stable at every sample, but "
                          f"{res.verify['failed_steps']} sample(s) of the closed loop did not settle cleanly "
                          f"({res.verify['saturated_steps']} saturated): the settling is not established")
    res.wall_time = time.perf_counter() - t0
    return res


def designed_scenario(sc, circuit, *, margin=DEFAULT_MARGIN, progress=False):
    """``(scenario, result)``: the scenario on ``circuit`` at its designed λ (named
    ``<name>_<circuit>``; also when some samples fail at any λ, ``result.unsolved``), or
    ``(None, result)`` when no λ was designed (``result.reason``). The closed loop at
    ``lambda_s`` is left to the caller."""
    from dataclasses import replace

    from pdnn_circuit.circuit.spec import get_spec

    spec = get_spec(circuit)
    res = design_scenario(sc, spec, margin=margin, verify=False, progress=progress)
    if res.lambda_s is None:
        return None, res
    tag = spec.name.replace("-", "_")
    return replace(sc, name=f"{sc.name}_{tag}", circuit=spec.with_(lam=res.lambda_s),
                   description=(f"{sc.description} — on the {spec.name} board at its designed "
                                f"λ = {res.lambda_s:.3g} s (margin {margin:g})")), res

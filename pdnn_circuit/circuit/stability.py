"""Early recognition of a board that will not settle: a growing mode, a limit cycle, a divergence.

A board whose poles destabilise its loop oscillates for ever; without a verdict its run would
spend the whole step, circuit-time or wall-time budget. :class:`InstabilityWatch` looks at the
quiescence measure ``q = ‖λ ḋ‖₂`` (problem units) an engine hands it after every accepted step
(or every chunk of steps) and ends the run ``unstable`` with an :class:`Instability` as soon as
one of two detectors is sure (docs/circuit-model.md, "Unstable boards"):

(a) *linearised mode*. Once a board has run :data:`LINEARISE_AFTER_LAMBDA` without settling
    and its envelope (below) has stopped decaying, it is linearised once at its own
    equilibrium (:func:`~pdnn_circuit.circuit.emulator.pole_stability`, the equilibrium solved
    digitally by :mod:`~pdnn_circuit.circuit.effective` where that is exact). A largest real
    part above the margin (:data:`RATE_FLOOR_PER_LAMBDA`, or :data:`RATE_ERROR_FACTOR` times
    the eigenvalue's own difference error) means the equilibrium repels: the board cannot
    settle there.
(b) *limit cycle / divergence*, from the transient alone, where the linearisation is not
    available or says stable but the board still does not settle (a nonlinear limit cycle,
    slew). The envelope is the largest ``q`` in each of :data:`ENVELOPE_WINDOWS` equal windows
    of the run's second half ``[t/2, t]``; a least-squares line through the logarithms of those
    maxima gives its growth rate. A board whose envelope changes by more than the factor
    :data:`ENVELOPE_FLAT` over that half is *not decaying*; it is judged unstable once the half
    is long enough that a stable board would have decayed by far more:
    :data:`SPAN_E_FOLDS` e-folds of its linearisation's slowest rate (at least
    :data:`SPAN_MIN_LAMBDA`), or :data:`SPAN_UNKNOWN_LAMBDA` without a linearisation.
    The frequency is the strongest line of the spectrum of the integrator outputs over
    ``[t/2, t]`` when the engine passes them, else half that of ``q`` (the norm of an
    oscillating vector swings at twice its frequency).

A board that becomes quiescent once (``q ≤ tol·ς``) is settled and never judged.
"""

from __future__ import annotations

import time

from dataclasses import dataclass

import numpy as np

__all__ = ["Instability", "InstabilityWatch", "LINEARISE_AFTER_LAMBDA", "RATE_FLOOR_PER_LAMBDA",
           "RATE_ERROR_FACTOR", "ENVELOPE_WINDOWS", "ENVELOPE_FLAT", "SPAN_E_FOLDS", "SPAN_MIN_LAMBDA",
           "SPAN_UNKNOWN_LAMBDA", "CHECK_FACTOR", "KINDS"]

KINDS = ("linearised mode", "limit cycle", "divergence")
"""What :attr:`Instability.kind` can be."""

LINEARISE_AFTER_LAMBDA = 5.0
"""No verdict before this many λ: the first λ are the transient from the discharged state,
whose ``q`` rises before it decays. By 5 λ a healthy board's envelope is decaying: the
preset boards (typical, analog-multiplier) on the paper's circle and lane-change QPs, which
settle in 12–43 λ, have ``q`` 100–1000 times below its peak at 10 λ and are never
linearised; slowly settling boards (the ideal sparse board on the N = 10 QPs,
preconditioned: 190–240 λ) are linearised once, found stable and run on."""
RATE_FLOOR_PER_LAMBDA = 1e-3
"""Smallest linearised growth rate (1/λ) that counts as unstable. The Jacobian is a forward
difference (relative step 1e-7) of a right-hand side whose entries reach ~10³/λ (the fastest
poles): its rounding and truncation errors move an eigenvalue by ~10⁻⁵–10⁻⁴/λ, and a zero
eigenvalue of a degenerate direction (a singular W) comes out at ±10⁻⁹/λ; 10⁻³/λ is above both,
and a mode growing that slowly needs 1000 λ per e-fold — no board that grows slower has been
seen."""
RATE_ERROR_FACTOR = 10.0
"""... and it must also exceed this many times the eigenvalue's own error estimate, the change
of the largest real part between Jacobians with relative steps 1e-7 and 1e-6."""
ENVELOPE_WINDOWS = 4
"""Windows of ``[t/2, t]`` whose maxima of ``q`` make the envelope."""
ENVELOPE_FLAT = 0.5
"""The envelope is *not decaying* when its fitted change over ``[t/2, t]`` is above this factor."""
SPAN_E_FOLDS = 10.0
"""(b) judges a board whose linearisation is stable (largest real part ``r < 0``) only once
``t/2 ≥ SPAN_E_FOLDS/|r|``: a board in the basin of that equilibrium decays there by ``e^-10``,
so a fitted change above :data:`ENVELOPE_FLAT` would mean a decay ~140 times slower than its
own linearisation's, which a settling board does not show."""
SPAN_MIN_LAMBDA = 40.0
"""Shortest second half ``[t/2, t]`` (λ) that (b) judges (several periods of the slowest
oscillation seen on the presets, 13 λ)."""
SPAN_UNKNOWN_LAMBDA = 1000.0
"""Second half (λ) that (b) needs when the board has no linearisation (its equilibrium could
not be found) or a marginal one (``|r|`` within the margin)."""
CHECK_FACTOR = 1.0625
"""The watch judges at circuit times growing by this factor (between them ``observe`` only
stores the sample): the cost stays a small fraction of a step's."""
LINEARISE_MAX_WALL = 10.0
"""Wall-time budget (s) of the lag-free run that finds an equilibrium the digital solve
cannot (one with nets clipped)."""


@dataclass
class Instability:
    """Why a run ended ``unstable``.

    Attributes
    ----------
    kind : str — ``"linearised mode"``, ``"limit cycle"`` or ``"divergence"`` (:data:`KINDS`)
    rate_per_lambda : float — growth rate of the mode, 1/λ: the linearisation's largest real
        part, or the envelope's fitted rate (≈ 0 for a limit cycle: its amplitude holds)
    frequency_Hz : float — frequency of the mode, Hz (0 for a real mode)
    t_detected : float — circuit time of the verdict, s
    message : str — one line for users: what, frequency, growth, what to change
    board : int — which board of a batch (0 for one board)
    """

    kind: str
    rate_per_lambda: float
    frequency_Hz: float
    t_detected: float
    message: str
    board: int = 0

    def to_dict(self) -> dict:
        return {"kind": self.kind, "rate_per_lambda": float(self.rate_per_lambda),
                "frequency_Hz": float(self.frequency_Hz), "t_detected_s": float(self.t_detected),
                "board": int(self.board), "message": self.message}


@dataclass
class _Linear:
    rate: float      # 1/λ
    freq: float      # Hz
    margin: float    # 1/λ


ADVICE = ("a larger λ (pdnn-circuit design finds the smallest stable one), the sparse netlist or faster "
          "parts (summer.gbw, integrator.gbw, multiplier.bandwidth)")
"""What the message suggests changing."""


class InstabilityWatch:
    """Watches a run's quiescence and says when a board will not settle (module docstring).

    Parameters
    ----------
    model : CircuitModel — the board(s) being run
    tol : float — the run's settling tolerance as :func:`~pdnn_circuit.circuit.emulator.run_model`
        takes it, problem units: a board is quiescent at ``q ≤ tol·ς`` (ς the LVI's
        ``settle_scale``)
    deadline : float, optional — the ``time.perf_counter()`` by which the watched run must end
        (its wall budget): the lag-free run that finds an equilibrium the digital solve cannot
        gets at most what is left of it (and at most :data:`LINEARISE_MAX_WALL`)

    Attributes
    ----------
    verdicts : list — per board, its :class:`Instability` or None
    linear : list — per board, its linearisation ``(rate 1/λ, freq Hz)`` once computed, else None
    """

    def __init__(self, model, *, tol: float, deadline: float | None = None):
        if not (isinstance(tol, (int, float, np.floating)) and np.isfinite(tol) and tol > 0):
            raise ValueError(f"tol: must be a finite number > 0, got {tol!r}")
        self.model = model
        self.B = int(model.B)
        self.lam = float(model.real.spec.lam)
        self.threshold = float(tol) * model.lvi.settle_scale
        self.settled = np.zeros(self.B, dtype=bool)
        self.verdicts = [None] * self.B
        self._lin = [False] * self.B  # False: not computed; None: not available
        self._s = _Samples(self.B)
        self._next = LINEARISE_AFTER_LAMBDA
        self.deadline = deadline  # time.perf_counter() by which the run that watches must end

    # ------------------------------------------------------------------ feed
    def observe(self, t: float, q, d=None) -> Instability | None:
        """Take the sample at circuit time ``t`` (s): ``q`` (B,) the quiescence measure
        ``‖λḋ‖₂`` in problem units, ``d`` (B, k) optionally the integrator outputs (they give
        the frequency of a limit cycle directly). Samples come in increasing ``t``.

        Returns the :class:`Instability` of a board once every board of the run is settled
        or judged unstable and at least one is unstable (for one board: as soon as it is
        judged), else None."""
        q = np.asarray(q, dtype=float).reshape(self.B)
        tl = float(t) / self.lam
        self.settled |= q <= self.threshold
        self._s.add(np.array([tl]), q[None], None if d is None else np.asarray(d, dtype=float).reshape(1, self.B, -1))
        if tl < self._next:
            return None
        self._next = tl * CHECK_FACTOR
        self._forget(tl / 2)
        for b in range(self.B):
            if self.settled[b] or self.verdicts[b] is not None:
                continue
            self.verdicts[b] = self._judge(b, tl)
        pending = ~self.settled & np.array([v is None for v in self.verdicts])
        found = [v for v in self.verdicts if v is not None]
        if found and not pending.any():
            return found[0]
        return None

    @property
    def next_check(self) -> float:
        """Circuit time (s) of the next judgement: :meth:`observe` only stores samples before it."""
        return self._next * self.lam

    def observe_many(self, t, q, d=None):
        """:meth:`observe` of ``N`` samples in turn — ``t`` (N,) s, ``q`` (N, B), ``d``
        (N, B, k) or None — with the same verdicts; the samples between judgements are stored
        at once.

        Returns ``(i, instability)`` for the first sample ``i`` at which :meth:`observe` would
        return an :class:`Instability` (the samples after it are not taken), else None."""
        t = np.asarray(t, dtype=float).reshape(-1)
        n = t.size
        q = np.asarray(q, dtype=float).reshape(n, self.B)
        if d is not None:
            d = np.asarray(d, dtype=float).reshape(n, self.B, -1)
        tl = t / self.lam
        i = 0
        while i < n:
            later = np.flatnonzero(~(tl[i:] < self._next))
            j = n if later.size == 0 else i + int(later[0])
            if j > i:  # stored only, as observe does before the next judgement
                self.settled |= np.any(q[i:j] <= self.threshold, axis=0)
                self._s.add(tl[i:j], q[i:j], None if d is None else d[i:j])
            if j == n:
                return None
            found = self.observe(t[j], q[j], None if d is None else d[j])
            if found is not None:
                return j, found
            i = j + 1
        return None

    def _forget(self, t_from):
        """Drop the samples before ``t_from`` (λ): no later judgement looks at them."""
        i = int(np.searchsorted(self._s.t, t_from)) - 1  # keep one sample before
        if i > 0:
            self._s.drop(i)

    # ------------------------------------------------------------- judgement
    def _envelope(self, b, tl):
        """``(change over [t/2, t], fitted rate 1/λ)`` of board b's envelope, or None (a clearly
        decaying one by the closed-form least-squares line, else by ``np.polyfit``)."""
        ts = self._s.t
        qs = self._s.q[:, b]
        lo = tl / 2
        edges = lo + (tl - lo) * np.arange(ENVELOPE_WINDOWS + 1) / ENVELOPE_WINDOWS
        mx, ctr = [], []
        starts = np.searchsorted(ts, edges[:-1], side="left")  # the samples come in increasing t
        stops = np.searchsorted(ts, edges[1:], side="right")
        for i0, i1 in zip(starts, stops):
            if i1 <= i0:
                return None
            j = i0 + int(np.argmax(qs[i0:i1]))
            mx.append(qs[j])
            ctr.append(ts[j])
        mx = np.maximum(np.asarray(mx), 1e-300)
        ctr = np.asarray(ctr)
        if np.ptp(ctr) <= 0:
            return None
        ly = np.log(mx)
        xc = ctr - ctr.mean()
        fast = float(np.dot(xc, ly - ly.mean()) / np.dot(xc, xc))  # the same line in closed form
        if np.exp(fast * (tl - lo)) < ENVELOPE_FLAT * (1 - 1e-6):
            return float(np.exp(fast * (tl - lo))), fast  # surely decaying: no verdict either way
        slope = float(np.polyfit(ctr, ly, 1)[0])
        return float(np.exp(slope * (tl - lo))), slope

    def _judge(self, b, tl):
        env = self._envelope(b, tl)
        if env is None:
            return None
        change, slope = env
        if change <= ENVELOPE_FLAT:
            return None  # decaying: let it settle
        if self._lin[b] is False:
            self._lin[b] = self._linearise(b)
        lin = self._lin[b]
        t_s = tl * self.lam
        if lin is not None and lin.rate > lin.margin:
            msg = (f"unstable: a linearised mode grows at {lin.rate:.3g}/λ ({_hz(lin.freq)}) at the board's "
                   f"equilibrium, so it oscillates instead of settling (seen at t/λ = {tl:.4g}); try {ADVICE}")
            return Instability("linearised mode", lin.rate, lin.freq, t_s, msg, b)
        span = tl / 2
        if lin is not None and lin.rate < -lin.margin:
            need = max(SPAN_MIN_LAMBDA, SPAN_E_FOLDS / abs(lin.rate))
        else:
            need = SPAN_UNKNOWN_LAMBDA
        if span < need:
            return None
        freq = self._frequency(b, tl)
        kind = "divergence" if change > 1.0 / ENVELOPE_FLAT else "limit cycle"
        lin_txt = "" if lin is None else f"; its linearisation decays at {lin.rate:.3g}/λ"
        if kind == "limit cycle":
            what = (f"a limit cycle ({_hz(freq)}): the amplitude of ‖λḋ‖ holds (fitted {_rate(slope)} over "
                    f"t/λ = {tl / 2:.4g}…{tl:.4g}){lin_txt}")
        else:
            what = (f"a divergence{'' if freq == 0 else ' (' + _hz(freq) + ')'}: ‖λḋ‖ grows at {slope:.3g}/λ "
                    f"(×{change:.3g} over t/λ = {tl / 2:.4g}…{tl:.4g}){lin_txt}")
        return Instability(kind, slope, freq, t_s, f"unstable: {what}; try {ADVICE}", b)

    def _linearise(self, b):
        """Board b's linearisation at its equilibrium, or None when it cannot be had."""
        # the model's own methods (CircuitModel.pole_stability, .jacobian): this module sits
        # below the emulator, which runs the watch
        model = self.model if self.B == 1 else type(self.model)(self.model.board.instance(b))
        d_eq = _equilibrium(model, self.threshold)
        wall = LINEARISE_MAX_WALL
        if self.deadline is not None and d_eq is None:  # the equilibrium's run shares the run's wall budget
            wall = min(wall, self.deadline - time.perf_counter())
            if wall <= 0:
                return None
        try:
            one = model.pole_stability(d_eq=d_eq, max_wall=wall)
            top = complex(one.rate, 2 * np.pi * one.freq * self.lam)
            two = _nearest_eigenvalue(model.jacobian(one.d_eq, eps=1e-6), top)
        except (ValueError, np.linalg.LinAlgError):
            return None
        if not (np.isfinite(one.rate) and np.isfinite(two.real)):
            return None
        margin = max(RATE_FLOOR_PER_LAMBDA, RATE_ERROR_FACTOR * abs(one.rate - two.real))
        return _Linear(one.rate, one.freq, margin)

    @property
    def linear(self) -> list:
        return [None if (x is False or x is None) else (x.rate, x.freq) for x in self._lin]

    def _frequency(self, b, tl):
        """Frequency (Hz) of board b's motion over ``[t/2, t]``: the strongest line of the
        integrator outputs' spectrum (or half that of ``q``), 0 when no line stands out."""
        ts = self._s.t
        sel = ts >= tl / 2
        if np.count_nonzero(sel) < 16:
            return 0.0
        ts = ts[sel]
        if self._s.d is not None:
            D = self._s.d[sel][:, b, :]
            x = D[:, int(np.argmax(np.var(D, axis=0)))]
            half = 1.0
        else:
            x = self._s.q[sel][:, b]
            half = 0.5
        n, pad = 1024, 8  # samples, and zero padding for a finer grid of lines
        grid = np.linspace(ts[0], ts[-1], n)
        xs = np.interp(grid, ts, x)
        xs = xs - xs.mean()
        spec = np.abs(np.fft.rfft(xs * np.hanning(n), n * pad))
        spec[:pad] = 0.0  # the mean's line and its window
        j = int(np.argmax(spec))
        if spec[j] <= 0 or j + 1 >= spec.size or spec[j] < 4.0 * np.median(spec[pad:]):
            return 0.0
        # the peak between grid lines: a parabola through the log magnitudes of its three lines
        a, c, e = np.log(spec[j - 1:j + 2] + 1e-300)
        den = a - 2 * c + e
        shift = 0.5 * (a - e) / den if den < 0 else 0.0
        dt = (grid[-1] - grid[0]) / (n - 1)
        f_per_lambda = (j + shift) / (n * pad * dt)
        return half * f_per_lambda / self.lam


class _Samples:
    """The watch's samples in growing arrays: ``t`` (N,) λ, ``q`` (N, B) and ``d`` (N, B, k),
    the last None unless every sample came with it."""

    def __init__(self, B):
        self._t, self._q, self._d = np.empty(0), np.empty((0, B)), None
        self._lo = self._hi = 0
        self._with_d = True

    def add(self, t, q, d=None):
        n = t.size
        if d is None:
            self._with_d = False
            self._d = None
        if self._hi + n > self._t.size:  # compact, and grow to twice what is kept
            keep = self._hi - self._lo
            cap = max(256, 2 * (keep + n))
            self._t = _moved(self._t, self._lo, self._hi, cap)
            self._q = _moved(self._q, self._lo, self._hi, cap)
            if self._with_d and (self._d is not None or keep == 0):
                self._d = _moved(self._d if self._d is not None else np.empty((0,) + d.shape[1:]), self._lo,
                                 self._hi, cap)
            self._lo, self._hi = 0, keep
        self._t[self._hi:self._hi + n] = t
        self._q[self._hi:self._hi + n] = q
        if self._with_d:
            self._d[self._hi:self._hi + n] = d
        self._hi += n

    def drop(self, i):
        """Forget the first ``i`` samples."""
        self._lo = min(self._lo + i, self._hi)

    @property
    def t(self):
        return self._t[self._lo:self._hi]

    @property
    def q(self):
        return self._q[self._lo:self._hi]

    @property
    def d(self):
        return self._d[self._lo:self._hi] if self._with_d and self._d is not None else None


def _moved(a, lo, hi, cap):
    out = np.empty((cap,) + a.shape[1:])
    out[:hi - lo] = a[lo:hi]
    return out


def _nearest_eigenvalue(J, mu, iterations=8):
    """The eigenvalue of ``J`` nearest to ``mu`` by shifted inverse iteration (one LU
    factorisation, cheaper than all eigenvalues again)."""
    import scipy.linalg as sla

    n = J.shape[0]
    shift = mu + 1e-6 * (1.0 + abs(mu))  # off the eigenvalue itself, so that J − σI is regular
    lu = sla.lu_factor(J.astype(complex) - shift * np.eye(n), check_finite=False)
    x = np.ones(n, dtype=complex) / np.sqrt(n)
    est = mu
    for _ in range(iterations):
        y = sla.lu_solve(lu, x, check_finite=False)
        ny = np.linalg.norm(y)
        if not np.isfinite(ny) or ny == 0:
            break
        est = shift + np.vdot(x, x) / np.vdot(x, y)
        x = y / ny
    return complex(est)


def _equilibrium(model, threshold):
    """The board's equilibrium (problem units) solved digitally
    (:func:`~pdnn_circuit.circuit.effective.effective_lvi`), if it is one of the emulated
    board (no net clipped there); else None (``pole_stability`` then finds it by a run)."""
    from pdnn_circuit.circuit.effective import effective_lvi

    try:
        eff = effective_lvi(model)
        d = eff.to_d(eff.solve())
    except (ValueError, RuntimeError, np.linalg.LinAlgError, FloatingPointError):  # Newton failed
        return None
    if not np.all(np.isfinite(d)):
        return None
    f = model.rhs(model.initial_state(d))
    if float(np.sqrt(np.sum(f[0] ** 2))) > 1e-3 * threshold * model.kappa:
        return None
    return d


def _rate(r):
    """A fitted rate (1/λ) for the message: ``0/λ`` when it is zero to rounding."""
    return "0/λ" if abs(r) < 1e-9 else f"{r:.3g}/λ"


def _hz(f):
    if f <= 0:
        return "a real mode, 0 Hz"
    for div, unit in ((1e6, "MHz"), (1e3, "kHz")):
        if f >= div:
            return f"{f / div:.4g} {unit}"
    return f"{f:.4g} Hz"

"""Agreement between the emulator and an independent simulator (rumoca, ngspice).

Each tool module (:mod:`pdnn_circuit.export.modelica` for rumoca,
:mod:`pdnn_circuit.export.spice` for ngspice) exports the *same* netlist and realisation the
emulator runs, runs the tool, reads its waveforms and returns a :class:`Crosscheck`.
The agreement test is a tube: the tool's trajectory of the integrator outputs must stay
within ``value_tol`` of the emulator's, where the emulator's band is widened by
``time_tol`` seconds either side (limiter switchings may be a little early or late in
another solver), and the final states must agree within ``final_tol``.
"""

from __future__ import annotations

import os
import shutil
from dataclasses import dataclass, field

import numpy as np

__all__ = ["Crosscheck", "tube_violations", "require_tool", "ToolMissing", "Unfinished", "check_finished",
           "EmulatorTransient", "DEFAULT_MAX_WALL", "Oscillation", "oscillation"]

DEFAULT_MAX_WALL = 600.0
"""Default wall-time budget, s, of each of a cross-check's two simulations (the tool's and the emulator's)."""


class ToolMissing(RuntimeError):
    """An external tool (ngspice, rumoca, gcc) is not installed."""


class Unfinished(RuntimeError):
    """A simulation of a cross-check did not reach its stop time (wall-time or step budget,
    divergence): there is nothing to compare, so no verdict. The message says which and why;
    ``who`` names the simulator that did not finish (``"ngspice"``, ``"rumoca"``,
    ``"emulator"``; None when not known)."""

    def __init__(self, message: str = "", *, who: str | None = None):
        super().__init__(message)
        self.who = who


def check_finished(run, t_end: float, who: str = "emulator") -> None:
    """Raise :class:`Unfinished` unless the emulator ``run`` (a ``ModelRun``) reached
    ``t_end`` or settled (then its state holds within the tolerance)."""
    if run.status not in ("t_end", "settled"):
        raise Unfinished(f"{who}: stopped at t = {run.t_reached:.6g} s of t_end = {t_end:.6g} s "
                         f"({run.status}: {run.message})", who=who)


def require_tool(name: str, hint: str) -> str:
    """Path of an executable, or :class:`ToolMissing` with an install hint."""
    path = shutil.which(name)
    if path is None:
        raise ToolMissing(f"{name}: not found on PATH ({hint})")
    return path


def tube_violations(t_ref, y_ref, t, y, *, value_tol: float, time_tol: float) -> int:
    """Count samples of ``(t, y)`` outside the tube around ``(t_ref, y_ref)``.

    The tube at time ``t`` is ``[min, max]`` of the reference over
    ``[t − time_tol, t + time_tol]`` (linear interpolation at the ends), widened by
    ``value_tol``. ``y_ref`` (T_ref, k) and ``y`` (T, k); returns how many (sample,
    component) pairs fall outside.
    """
    t_ref = np.asarray(t_ref, float)
    y_ref = np.asarray(y_ref, float)
    t = np.asarray(t, float)
    y = np.asarray(y, float)
    if t.size == 0:
        return 0
    lo_t, hi_t = t - time_tol, t + time_tol
    # the reference's samples inside each window: rows a[i]:b[i] (t_ref is increasing)
    a = np.searchsorted(t_ref, lo_t, side="left")
    b = np.searchsorted(t_ref, hi_t, side="right")
    inside = b > a
    # min/max over each window in one pass: reduceat over the interleaved bounds [a0, b0,
    # a1, b1, ...] reduces y_ref[a_i:b_i] at the even places (a sentinel row keeps b_i valid)
    ext = np.vstack([y_ref, y_ref[-1:]])
    idx = np.empty(2 * t.size, dtype=np.intp)
    idx[0::2], idx[1::2] = np.minimum(a, len(t_ref)), b
    lo = np.minimum.reduceat(ext, idx, axis=0)[0::2]
    hi = np.maximum.reduceat(ext, idx, axis=0)[0::2]
    lo[~inside], hi[~inside] = np.inf, -np.inf
    # the reference interpolated at both ends of the window and at t itself
    for te in (lo_t, hi_t, t):
        te = np.clip(te, t_ref[0], t_ref[-1])
        yi = np.column_stack([np.interp(te, t_ref, y_ref[:, j]) for j in range(y_ref.shape[1])])
        lo, hi = np.minimum(lo, yi), np.maximum(hi, yi)
    return int(np.count_nonzero((y < lo - value_tol) | (y > hi + value_tol)))


@dataclass
class Oscillation:
    """An oscillation read off a waveform (:func:`oscillation`).

    Attributes
    ----------
    rate : float — exponential growth rate of its amplitude, 1/s (< 0: it decays)
    freq : float — frequency, Hz
    half_periods : int — half periods the fit used
    """

    rate: float
    freq: float
    half_periods: int

    def to_dict(self) -> dict:
        return {"growth_rate_per_s": self.rate, "frequency_Hz": self.freq, "half_periods": self.half_periods}


def oscillation(t, y, ref: float, *, t_from: float = 0.0) -> Oscillation:
    """Growth rate and frequency of the oscillation of ``y`` about ``ref`` after ``t_from``.

    The crossings of ``ref`` (linear interpolation between samples) give the half periods
    (frequency = 1 / (2 × their mean)); the largest ``|y − ref|`` within each half period
    gives the amplitude, whose logarithm, fitted by least squares against the time of
    each peak, gives the growth rate. For a mode ``e^(σt) cos(ωt)`` this is σ and ω/2π.

    Parameters
    ----------
    t : (T,) — time, s; y : (T,) — the waveform (any unit); ref : float — the level it
        oscillates about (an equilibrium); t_from : float — start of the fit, s

    Raises ``ValueError`` when fewer than 3 half periods lie after ``t_from``.
    """
    t = np.asarray(t, float)
    x = np.asarray(y, float) - float(ref)
    sel = t >= t_from
    t, x = t[sel], x[sel]
    sgn = np.signbit(x)
    cross = np.flatnonzero(sgn[1:] != sgn[:-1])
    tc = t[cross] - x[cross] * (t[cross + 1] - t[cross]) / (x[cross + 1] - x[cross])
    if tc.size < 4:
        raise ValueError(f"y: {max(tc.size - 1, 0)} half periods after t_from = {t_from:g} s; need ≥ 3")
    peaks, tp = [], []
    for a, b in zip(cross[:-1], cross[1:]):
        seg = np.abs(x[a + 1:b + 1])
        m = int(np.argmax(seg))
        peaks.append(seg[m])
        tp.append(t[a + 1 + m])
    rate = float(np.polyfit(np.asarray(tp), np.log(np.asarray(peaks)), 1)[0])
    freq = float((tc.size - 1) / (2.0 * (tc[-1] - tc[0])))
    return Oscillation(rate=rate, freq=freq, half_periods=int(tc.size - 1))


@dataclass(frozen=True)
class EmulatorTransient:
    """The emulator's half of a cross-check, run alone (no tool): what it simulated and its
    wall time (``crosscheck.ngspice.emulator_transient``, ``crosscheck.rumoca.emulator_transient``).

    Attributes
    ----------
    tool : str — the cross-check it stands for (``ngspice`` or ``rumoca``)
    k : int — neurons
    t_end : float — circuit seconds simulated
    points : int — recorded times (the start included)
    steps : int — the emulator's ODE steps
    wall_time_s : float — wall time of the recorded run, s
    status : str — the run's status (``t_end`` or ``settled``)
    engine : str — the engine that ran it (``compiled`` or ``numpy``)
    """

    tool: str
    k: int
    t_end: float
    points: int
    steps: int
    wall_time_s: float
    status: str
    engine: str

    def to_dict(self) -> dict:
        return {"tool": self.tool, "k": self.k, "t_end_s": self.t_end, "points": self.points,
                "steps": self.steps, "wall_time_s": self.wall_time_s, "status": self.status, "engine": self.engine}


@dataclass
class Crosscheck:
    """Result of a cross-check.

    Attributes
    ----------
    tool : str — ``rumoca`` or ``ngspice``
    k : int — neurons
    final_max_abs_diff : float — ``‖d_tool(t_end) − d_emulator(t_end)‖∞``, problem units
    tube_violations : int — samples outside the emulator's tube
    tool_wall_time_s, emulator_wall_time_s : float
    final_tol, value_tol, time_tol : float — the stated tolerances
    t_end : float — circuit seconds simulated
    extra : dict — tool-specific details (paths, optimum error, ...)
    """

    tool: str
    k: int
    final_max_abs_diff: float
    tube_violations: int
    tool_wall_time_s: float
    emulator_wall_time_s: float
    final_tol: float
    value_tol: float
    time_tol: float
    t_end: float
    extra: dict = field(default_factory=dict)

    @property
    def agrees(self) -> bool:
        return self.final_max_abs_diff <= self.final_tol and self.tube_violations == 0

    def to_dict(self) -> dict:
        from pdnn_circuit.core.solution import jsonable

        out = {"tool": self.tool, "k": self.k, "agrees": self.agrees,
               "final_max_abs_diff": self.final_max_abs_diff, "tube_violations": self.tube_violations,
               "tool_wall_time_s": self.tool_wall_time_s, "emulator_wall_time_s": self.emulator_wall_time_s,
               "final_tol": self.final_tol, "value_tol": self.value_tol, "time_tol": self.time_tol,
               "t_end_s": self.t_end}
        out.update(self.extra)
        return jsonable(out)


def tools_required() -> bool:
    """True when ``PDNN_REQUIRE_TOOLS=1``: a missing tool is then a failure, not a skip."""
    return os.environ.get("PDNN_REQUIRE_TOOLS", "") == "1"

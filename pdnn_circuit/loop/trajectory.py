"""Reference trajectories and their flat outputs (SPEC §2, eq. (2)).

A reference ``(x_r(t), y_r(t))`` gives, by differential flatness,

    v_r = √(ẋ_r² + ẏ_r²),  θ_r = atan2(ẏ_r, ẋ_r),
    ω_r = (ẋ_r ÿ_r − ẏ_r ẍ_r) / (ẋ_r² + ẏ_r²).

Each trajectory is an object with ``derivatives(t) -> (x, y, ẋ, ẏ, ẍ, ÿ)`` and
``reference(t) -> Reference``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = [
    "Reference",
    "Trajectory",
    "Circle",
    "LaneChange",
    "FigureEight",
    "CsvTrajectory",
    "make_trajectory",
    "TRAJECTORIES",
]


@dataclass(frozen=True)
class Reference:
    """Reference pose and flat inputs at one instant.

    Attributes
    ----------
    t : float — time, s
    x, y : float — position, m
    theta : float — heading, rad
    v : float — linear speed ``v_r``, m/s
    omega : float — angular rate ``ω_r``, rad/s
    """

    t: float
    x: float
    y: float
    theta: float
    v: float
    omega: float

    def to_dict(self) -> dict:
        return dict(t=self.t, x=self.x, y=self.y, theta=self.theta, v=self.v, omega=self.omega)


class Trajectory:
    """Base class: subclasses implement :meth:`derivatives`."""

    name = "trajectory"

    def derivatives(self, t: float):
        """Return ``(x, y, ẋ, ẏ, ẍ, ÿ)`` at time ``t`` (s)."""
        raise NotImplementedError

    def reference(self, t: float) -> Reference:
        """Flat outputs ``(x_r, y_r, θ_r, v_r, ω_r)`` at ``t`` (eq. (2))."""
        x, y, dx, dy, ddx, ddy = (float(a) for a in self.derivatives(t))
        sp2 = dx * dx + dy * dy
        v = math.sqrt(sp2)
        theta = math.atan2(dy, dx)
        omega = (dx * ddy - dy * ddx) / sp2 if sp2 > 1e-24 else 0.0
        return Reference(t=float(t), x=x, y=y, theta=theta, v=v, omega=omega)


@dataclass(frozen=True)
class Circle(Trajectory):
    """The paper's circle ``x_r = R cos(w t)``, ``y_r = R sin(w t)`` (Figs. 4-6).

    Parameters
    ----------
    radius : float — R, m (paper: 2)
    rate : float — w, rad/s; the paper's value is lost in the text extract, we use
        0.25 rad/s (v_r = 0.5 m/s, ω_r = 0.25 rad/s; one lap in 25.1 s).
    """

    radius: float = 2.0
    rate: float = 0.25
    name = "circle"

    def derivatives(self, t):
        R, w = self.radius, self.rate
        c, s = math.cos(w * t), math.sin(w * t)
        return R * c, R * s, -R * w * s, R * w * c, -R * w * w * c, -R * w * w * s


@dataclass(frozen=True)
class LaneChange(Trajectory):
    """The paper's lane change ``y_r = h / (1 + e^{−a(x_r − x_c)})`` (Figs. 7-9).

    ``x_r = x_start + speed·t`` advances at a constant speed.

    Parameters
    ----------
    speed : float — ẋ_r, m/s (not stated in the paper; we use 0.5 m/s)
    height : float — h, m (paper: 2)
    steepness : float — a, 1/m (paper: 2)
    center : float — x_c, m (paper: 2)
    x_start : float — x_r(0), m (we use 0)
    """

    speed: float = 0.5
    height: float = 2.0
    steepness: float = 2.0
    center: float = 2.0
    x_start: float = 0.0
    name = "lane_change"

    def derivatives(self, t):
        a, h, vx = self.steepness, self.height, self.speed
        x = self.x_start + vx * t
        z = a * (x - self.center)
        # logistic σ(z) and its derivatives, written to avoid overflow
        sig = 1.0 / (1.0 + math.exp(-z)) if z >= 0 else math.exp(z) / (1.0 + math.exp(z))
        y = h * sig
        ds = sig * (1 - sig)
        dds = ds * (1 - 2 * sig)
        return x, y, vx, h * a * vx * ds, 0.0, h * (a * vx) ** 2 * dds


@dataclass(frozen=True)
class FigureEight(Trajectory):
    """Lemniscate of Gerono ``x_r = A sin(w t)``, ``y_r = (A/2) sin(2 w t)``.

    Parameters
    ----------
    amplitude : float — A, m (default 2)
    rate : float — w, rad/s (default 0.15; peak speed about 0.42 m/s)
    """

    amplitude: float = 2.0
    rate: float = 0.15
    name = "figure_eight"

    def derivatives(self, t):
        A, w = self.amplitude, self.rate
        s1, c1 = math.sin(w * t), math.cos(w * t)
        s2, c2 = math.sin(2 * w * t), math.cos(2 * w * t)
        return (A * s1, 0.5 * A * s2, A * w * c1, A * w * c2,
                -A * w * w * s1, -2 * A * w * w * s2)


class CsvTrajectory(Trajectory):
    """A reference read from samples ``t, x, y`` (any, increasing, sampling).

    Derivatives come from a cubic smoothing-free interpolating spline (scipy's
    ``CubicSpline`` with not-a-knot ends), which is exact for cubic data and second-order
    accurate in the sample spacing otherwise. The spline is never extrapolated: a time
    before the first sample or after the last raises ``ValueError``, unless
    ``hold_last`` holds the last point after the data (the reference then stands still
    at the last position, with the last heading, ``v_r = ω_r = 0``).

    Parameters
    ----------
    t, x, y : array_like — samples (s, m, m), at least 4, strictly increasing ``t``.
    source : str — where the samples came from (named in messages)
    hold_last : bool — hold the last point after the data instead of refusing
    """

    name = "csv"

    def __init__(self, t, x, y, source: str = "<array>", *, hold_last: bool = False):
        from scipy.interpolate import CubicSpline

        t, x, y = (np.asarray(a, dtype=float).ravel() for a in (t, x, y))
        if not (t.size == x.size == y.size):
            raise ValueError(f"{source}: columns t, x, y have different lengths")
        if t.size < 4:
            raise ValueError(f"{source}: needs at least 4 samples, got {t.size}")
        if not np.all(np.isfinite(np.concatenate([t, x, y]))):
            raise ValueError(f"{source}: contains NaN or infinite values")
        if np.any(np.diff(t) <= 0):
            raise ValueError(f"{source}: column t must be strictly increasing")
        self.source = source
        self.hold_last = bool(hold_last)
        self._sx = CubicSpline(t, x)
        self._sy = CubicSpline(t, y)
        self.t_range = (float(t[0]), float(t[-1]))

    @property
    def span(self) -> float:
        """End of the data, s: the longest run from t = 0 that needs no held point."""
        return self.t_range[1]

    def covers(self, t_from: float, t_to: float) -> str:
        """``""`` when references at ``t_from … t_to`` (s) come from the data (or a held
        last point), else a sentence saying why not."""
        t0, t1 = self.t_range
        if t_from < t0 - 1e-9 * max(1.0, abs(t0)):
            return f"the reference data of {self.source} start at t = {t0:g} s, after t = {t_from:g} s"
        if not self.hold_last and t_to > t1 + 1e-9 * max(1.0, abs(t1)):
            return f"the reference data of {self.source} end at t = {t1:g} s, before t = {t_to:g} s"
        return ""

    def reference(self, t: float) -> Reference:
        why = self.covers(t, t)
        if why:
            raise ValueError(f"trajectory: {why} (no extrapolation; hold the last point with hold_last)")
        if t > self.t_range[1]:  # held: stand still at the last point with the last heading
            last = Trajectory.reference(self, self.t_range[1])
            return Reference(t=float(t), x=last.x, y=last.y, theta=last.theta, v=0.0, omega=0.0)
        return Trajectory.reference(self, t)

    @classmethod
    def from_file(cls, path, *, hold_last: bool = False) -> "CsvTrajectory":
        """Read a CSV with a header line naming at least the columns ``t,x,y``.

        Errors (missing file, not text, bad header or rows) raise ``ValueError`` naming
        the file."""
        import csv
        import os

        path = os.fspath(path)
        if not os.path.isfile(path):
            raise ValueError(f"{path}: no such file")
        try:
            with open(path, newline="", encoding="utf-8") as fh:
                reader = csv.reader(fh)
                try:
                    header = [h.strip() for h in next(reader)]
                except StopIteration:
                    raise ValueError(f"{path}: empty file") from None
                missing = [c for c in ("t", "x", "y") if c not in header]
                if missing:
                    raise ValueError(f"{path}: header lacks column(s) {', '.join(missing)} (need t,x,y)")
                idx = [header.index(c) for c in ("t", "x", "y")]
                rows = []
                for lineno, row in enumerate(reader, start=2):
                    if not row or all(not c.strip() for c in row):
                        continue
                    try:
                        rows.append([float(row[i]) for i in idx])
                    except (ValueError, IndexError):
                        raise ValueError(f"{path}: line {lineno} is not numeric t,x,y") from None
        except UnicodeDecodeError:
            raise ValueError(f"{path}: not a UTF-8 text CSV file") from None
        except csv.Error as exc:
            raise ValueError(f"{path}: not a CSV file ({exc})") from None
        data = np.array(rows, dtype=float).reshape(-1, 3)
        return cls(data[:, 0], data[:, 1], data[:, 2], source=path, hold_last=hold_last)

    def derivatives(self, t):
        sx, sy = self._sx, self._sy
        return sx(t), sy(t), sx(t, 1), sy(t, 1), sx(t, 2), sy(t, 2)


TRAJECTORIES = {"circle": Circle, "lane_change": LaneChange, "figure_eight": FigureEight}


def make_trajectory(name: str, **params) -> Trajectory:
    """Build a named trajectory (``circle``, ``lane_change``, ``figure_eight``).

    Unknown names or parameters raise ``ValueError`` naming them.
    """
    if name not in TRAJECTORIES:
        raise ValueError(f"trajectory: unknown name {name!r} (choose from {', '.join(TRAJECTORIES)})")
    cls = TRAJECTORIES[name]
    fields = set(cls.__dataclass_fields__)
    unknown = sorted(set(params) - fields)
    if unknown:
        raise ValueError(f"trajectory.{unknown[0]}: unknown parameter for {name} "
                         f"(allowed: {', '.join(sorted(fields))})")
    return cls(**{k: float(v) for k, v in params.items()})

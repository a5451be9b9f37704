"""The differential-drive robot (SPEC §1-§2, eqs. (1), (3), (5)).

State ``q = (x, y, θ)`` (m, m, rad), input ``(v, ω)`` (m/s, rad/s)::

    ẋ = v cos θ,  ẏ = v sin θ,  θ̇ = ω                          (1)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = [
    "Unicycle",
    "wrap_angle",
    "tracking_error",
    "inputs_from_error_inputs",
    "wheel_speeds",
]


def wrap_angle(a: float) -> float:
    """Wrap an angle to ``(−π, π]`` (rad)."""
    w = math.remainder(a, 2 * math.pi)
    return math.pi if w == -math.pi else w


def tracking_error(pose, ref) -> np.ndarray:
    """Tracking error in the robot frame, eq. (3).

    Parameters
    ----------
    pose : array_like, shape (3,) — robot ``(x, y, θ)``
    ref : Reference or array_like ``(x_r, y_r, θ_r)``

    Returns
    -------
    ndarray, shape (3,)
        ``(x_e, y_e, θ_e)``: ``x_e = cos θ Δx + sin θ Δy``,
        ``y_e = −sin θ Δx + cos θ Δy``, ``θ_e = wrap(θ_r − θ)``.
    """
    x, y, th = (float(v) for v in pose)
    if hasattr(ref, "theta"):
        xr, yr, thr = ref.x, ref.y, ref.theta
    else:
        xr, yr, thr = (float(v) for v in ref)
    dx, dy = xr - x, yr - y
    c, s = math.cos(th), math.sin(th)
    return np.array([c * dx + s * dy, -s * dx + c * dy, wrap_angle(thr - th)])


def inputs_from_error_inputs(u_e, theta_e: float, v_r: float, omega_r: float):
    """Robot inputs from the error-model inputs, inverse of eq. (5).

    ``u_1 = v_r cos θ_e − v``, ``u_2 = ω_r − ω``, so ``v = v_r cos θ_e − u_1``,
    ``ω = ω_r − u_2``. Returns ``(v, ω)`` in m/s, rad/s.
    """
    u1, u2 = float(u_e[0]), float(u_e[1])
    return v_r * math.cos(theta_e) - u1, omega_r - u2


def wheel_speeds(v: float, omega: float, wheel_base: float = 0.45):
    """Wheel rim speeds ``(v_l, v_r)`` (m/s) from ``v = (v_l + v_r)/2``, ``ω = (v_r − v_l)/B``."""
    return v - 0.5 * wheel_base * omega, v + 0.5 * wheel_base * omega


@dataclass(frozen=True)
class Unicycle:
    """Kinematic unicycle, eq. (1), integrated exactly under a zero-order hold.

    Parameters
    ----------
    wheel_base : float — B, m (paper: 0.45)
    wheel_diameter : float — m (paper: 0.195)
    """

    wheel_base: float = 0.45
    wheel_diameter: float = 0.195

    @staticmethod
    def derivative(pose, v: float, omega: float) -> np.ndarray:
        """``(ẋ, ẏ, θ̇)`` of eq. (1)."""
        th = float(pose[2])
        return np.array([v * math.cos(th), v * math.sin(th), omega])

    @staticmethod
    def step(pose, v: float, omega: float, dt: float) -> np.ndarray:
        """Pose after holding ``(v, ω)`` for ``dt`` seconds (closed-form solution of (1)).

        With constant inputs the unicycle moves on a circular arc; the exact solution is
        used (and its limit ``ω → 0`` the straight line), so no ODE-solver error enters.
        """
        x, y, th = (float(a) for a in pose)
        dth = omega * dt
        if abs(dth) < 1e-9:
            # second-order expansion of the arc about ω = 0
            x += v * dt * (math.cos(th) - 0.5 * dth * math.sin(th))
            y += v * dt * (math.sin(th) + 0.5 * dth * math.cos(th))
        else:
            x += v / omega * (math.sin(th + dth) - math.sin(th))
            y += -v / omega * (math.cos(th + dth) - math.cos(th))
        return np.array([x, y, th + dth])

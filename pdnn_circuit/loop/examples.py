"""Built-in example problems that need no file.

``paper-circle``: the paper's circle MPC QP (N = 3, N_u = 2, Q = I, R = 0.1 I, k = 30) at
t = 0 of the reference ``x_r = 2 cos(0.25 t)``, ``y_r = 2 sin(0.25 t)`` (reference pose
(2, 0, π/2), v_r = 0.5 m/s, ω_r = 0.25 rad/s), with the robot at pose
``(2.05 m, −0.02 m, 1.5 rad)`` and previous input ``u_e(k−1) = 0``. Its solution has
both active and inactive increment bounds.

``paper-lane-change``: the paper's lane-change MPC QP (Q = 5 I, R = I) at t = 2 s of
``y_r = 2/(1 + e^{−2(x_r − 2)})``, ``x_r = 0.5 t``, robot 0.1 m to the side of the
reference pose and 0.1 rad off its heading.
"""

from __future__ import annotations

import math

from pdnn_circuit.loop.mpc import PAPER_CIRCLE, PAPER_LANE_CHANGE, MPCConfig, MPCProblem, build_qp
from pdnn_circuit.loop.plant import tracking_error
from pdnn_circuit.loop.trajectory import Circle, LaneChange

__all__ = ["EXAMPLES", "example_problem", "mpc_example"]

EXAMPLES = {
    "paper-circle": "paper circle MPC QP (N=3, Nu=2, k=30) at t=0, robot at (2.05, -0.02, 1.5 rad)",
    "paper-lane-change": "paper lane-change MPC QP (N=3, Nu=2, Q=5I, R=I) at t=2 s, robot 0.1 m off",
}


def mpc_example(name: str = "paper-circle", config: MPCConfig | None = None) -> MPCProblem:
    """The MPC problem of a named example, optionally with other MPC parameters
    (horizons, weights) at the same robot state."""
    if name == "paper-circle":
        ref = Circle().reference(0.0)
        pose = (2.05, -0.02, 1.5)
        cfg = config or PAPER_CIRCLE
    elif name == "paper-lane-change":
        ref = LaneChange().reference(2.0)
        pose = (ref.x - 0.1 * math.sin(ref.theta), ref.y + 0.1 * math.cos(ref.theta), ref.theta - 0.1)
        cfg = config or PAPER_LANE_CHANGE
    else:
        raise ValueError(f"example: unknown example {name!r} (choose from {', '.join(EXAMPLES)})")
    x_e = tracking_error(pose, ref)
    return build_qp(x_e, (0.0, 0.0), ref.v, ref.omega, cfg)


def example_problem(name: str = "paper-circle"):
    """The QP of a named example (see :data:`EXAMPLES`)."""
    return mpc_example(name).qp

"""pdnn-circuit: the LVI-PDNN analog QP-solver circuit of Li et al. (2016), emulated.

Public API
----------
QP, load_qp : the convex QP and its ``.npz`` reader (SPEC §4)
LVI : the linear variational inequality of a QP (eqs. (29)-(31))
solve, Solution : run the PDNN circuit on a QP (eq. (32))
MPCConfig, build_qp : the paper's MPC QP (eqs. (12)-(28))
"""

from ._version import __version__
from .lvi import LVI
from .mpc import PAPER_CIRCLE, PAPER_LANE_CHANGE, MPCConfig, build_qp
from .pdnn import solve
from .qp import QP, load_qp
from .solution import Solution

__all__ = [
    "__version__",
    "QP",
    "load_qp",
    "LVI",
    "solve",
    "Solution",
    "MPCConfig",
    "build_qp",
    "PAPER_CIRCLE",
    "PAPER_LANE_CHANGE",
]

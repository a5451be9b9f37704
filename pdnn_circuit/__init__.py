"""pdnn-circuit: the LVI-PDNN analog QP-solver circuit of Li et al. (2016), emulated.

Public API (each name is documented in its module)
--------------------------------------------------
QP, load_qp, LVI : the convex QP, its ``.npz`` reader, its LVI (SPEC §4, eqs. (29)-(31))
solve, Solution : run the PDNN circuit on a QP (eq. (32)); ideal or a non-ideal board
    (``engine=``: the compiled core or the numpy model, docs/engines.md)
MPCConfig, build_qp, PAPER_CIRCLE, PAPER_LANE_CHANGE : the paper's MPC QP (eqs. (12)-(28))
CircuitSpec, get_spec, PRESETS : circuit specifications (``ideal``, ``typical``, TOML)
build_netlist, Netlist : Fig. 1 as data
simulate, monte_carlo, complexity_report : transients, tolerance studies, counts
run_closed_loop, load_scenario : the closed-loop co-simulation
loop_monte_carlo : the closed loop over sampled boards: tracking-error distribution and yield
export_fmu (in ``pdnn_circuit.export.fmu``), spice_deck, modelica_model : the exporters
precondition : Ruiz preconditioning of a QP before it is programmed

Also: ``QP.from_qpsolvers`` / ``QP.from_osqp`` (other QP conventions), ``pdnn_circuit.testing``
(assertions for your own test suite, and the pytest plugin), ``FMUSolver`` / ``solve_fmu`` in
``pdnn_circuit.export.fmu`` (your QPs on an exported FMU, through fmpy).
"""

from pdnn_circuit._version import __version__
from pdnn_circuit.loop.cosim import run_closed_loop
from pdnn_circuit.core.lvi import LVI
from pdnn_circuit.export.modelica import modelica_model
from pdnn_circuit.studies.montecarlo import monte_carlo
from pdnn_circuit.studies.loop_montecarlo import loop_monte_carlo
from pdnn_circuit.loop.mpc import PAPER_CIRCLE, PAPER_LANE_CHANGE, MPCConfig, build_qp
from pdnn_circuit.circuit.netlist import Netlist, build_netlist
from pdnn_circuit.native.engine import solve
from pdnn_circuit.core.precondition import precondition
from pdnn_circuit.core.qp import QP, load_qp
from pdnn_circuit.studies.report import complexity_report
from pdnn_circuit.loop.scenario import load_scenario
from pdnn_circuit.core.solution import Solution
from pdnn_circuit.circuit.spec import PRESETS, CircuitSpec, get_spec
from pdnn_circuit.export.spice import spice_deck
from pdnn_circuit.studies.transient import simulate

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
    "CircuitSpec",
    "get_spec",
    "PRESETS",
    "Netlist",
    "build_netlist",
    "simulate",
    "monte_carlo",
    "complexity_report",
    "run_closed_loop",
    "load_scenario",
    "loop_monte_carlo",
    "spice_deck",
    "modelica_model",
    "precondition",
]


def pytest_addoption(parser, pluginmanager):
    """``pytest -p pdnn_circuit`` loads the pytest plugin :mod:`pdnn_circuit.testing.plugin`.

    Registered once, under the name of its ``pytest11`` entry point, so that the installed
    package's automatic loading and an explicit ``-p`` do not register it twice.
    """
    from pdnn_circuit.testing import plugin

    if not pluginmanager.is_registered(plugin) and pluginmanager.get_plugin(plugin.__name__) is None:
        pluginmanager.register(plugin, plugin.__name__)


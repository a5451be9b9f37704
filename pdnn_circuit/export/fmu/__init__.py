"""FMU export of the PDNN circuit (FMI 2.0 and 3.0 co-simulation, generated C).

:func:`export_fmu` renders the netlist and realisation that the Python emulator runs
into a C header of constant tables, compiles it with the hand-written circuit core
(``model.c``, a port of :class:`pdnn_circuit.circuit.emulator.CircuitModel` and of the
integrators of :mod:`pdnn_circuit.core.ode`: Dormand–Prince, ARK5(4)8L[2]SA with summer poles) and
the FMI 2 or FMI 3 layer, and packs a
self-contained ``.fmu``. See docs/fmu.md. :class:`FMUSolver` / :func:`solve_fmu` program and step
an exported FMU from Python (through fmpy) and return a ``Solution``; docs/fmu-import.md.
"""

from pdnn_circuit.export.fmu.solver import FMUSolver, solve_fmu
from pdnn_circuit.export.fmu.writer import PARAMETERS, FmuExport, export_fmu, variable_names

__all__ = ["export_fmu", "FmuExport", "PARAMETERS", "variable_names", "FMUSolver", "solve_fmu"]

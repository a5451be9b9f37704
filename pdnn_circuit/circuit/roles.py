"""The vocabulary of the circuit: net roles, summer roles and multiplier banks.

Every neuron ``i`` of Fig. 1 has one net of each role (``mA``/``mB``: one per multiplier
of the bank). The names are the ones nets carry (``Md[3]``, ``mA[3,7]``), the keys of the
emulator's net dictionaries and of the headroom report, and the fields
:attr:`~pdnn_circuit.circuit.netlist.Component.role` and
:attr:`~pdnn_circuit.circuit.netlist.Component.bank` of the netlist's components. Every
module that needs them imports them from here.

==========  ===========================================  =========================
role        net                                          component that drives it
==========  ===========================================  =========================
``d``       integrator output                            integrator
``mA``      ``M_ij d_j``                                 multiplier of bank A
``Md``      ``(M d)_i``                                  summer Σ1
``s``       ``d_i − Md_i − p_i``, the limiter input      summer Σ2
``g``       ``P(s_i)``                                   limiter
``e``       ``g_i − d_i``                                summer Σ3
``mB``      ``M_ji e_j``                                 multiplier of bank B
``MTe``     ``(Mᵀ e)_i``                                 summer Σ4
``r``       ``e_i + MTe_i``, the integrator input        summer Σ5
==========  ===========================================  =========================
"""

from __future__ import annotations

__all__ = ["NET_ROLES", "SUMMER_ROLES", "STATE_ROLES", "BANKS", "BANK_NET", "BANK_INPUT", "BANK_SUMMER",
           "MULTIPLIER_ROLES", "SUMMER_INPUTS", "SOURCES", "LIMITER", "INTEGRATOR"]

NET_ROLES = ("d", "mA", "Md", "s", "g", "e", "mB", "MTe", "r")
"""Net families of a neuron in signal order (``mA``/``mB`` are the multiplier outputs)."""

SUMMER_ROLES = ("Md", "s", "e", "MTe", "r")
"""The five summers of each neuron, in signal order: the rows of a board's summer arrays
(poles ``tau``, input counts, noise gains) and the order of the summer states."""

STATE_ROLES = ("d",) + SUMMER_ROLES
"""The nets that are states of a board with summer poles, in state-vector order."""

LIMITER = "g"
"""Role (output net) of a limiter."""

INTEGRATOR = "d"
"""Role (output net) of an integrator."""

BANKS = ("A", "B")
"""Multiplier banks: ``A`` forms ``M d`` (into Σ1), ``B`` forms ``Mᵀ e`` (into Σ4)."""

BANK_NET = {"A": "mA", "B": "mB"}
"""Output-net role of a bank's multipliers."""

BANK_INPUT = {"A": "d", "B": "e"}
"""Net role a bank's multipliers multiply."""

BANK_SUMMER = {"A": "Md", "B": "MTe"}
"""The summer that adds a bank's products."""

MULTIPLIER_ROLES = tuple(BANK_NET[b] for b in BANKS)
"""Net roles of the multiplier outputs."""

SUMMER_INPUTS = {"s": ("d", "Md", "p"), "e": ("g", "d"), "r": ("e", "MTe")}
"""Input roles of the summers with fixed inputs, in the column order of their gain
arrays (``g2``, ``g3``, ``g5`` of a realisation). Σ1 and Σ4 add their bank's products."""

SOURCES = ("p", "lo", "hi")
"""The programmable sources of each neuron (besides the weights ``M``)."""

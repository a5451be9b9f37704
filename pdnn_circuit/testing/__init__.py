"""Convergence checks for your own test suite (``pdnn_circuit.testing``).

Assertion helpers that raise :class:`AssertionError` with a readable diagnosis
(:mod:`pdnn_circuit.testing.asserts`), and a pytest plugin
(:mod:`pdnn_circuit.testing.plugin`, loaded automatically when the package is installed)
with the fixtures ``pdnn_scenario`` and ``pdnn_circuit_spec`` and the option
``--pdnn-circuit PRESET|FILE``. See docs/testing-helpers.md.

assert_converges : the circuit settles on a problem, with an exponential tail (Theorem 1)
assert_realtime : every sample of a closed loop settles within the sampling interval
assert_tracks : a closed loop's position error stays small
assert_agrees : two transients agree within a tube
run_scenario, first_problem : run a scenario's closed loop; its first sample's MPC QP
"""

from pdnn_circuit.testing.asserts import (Convergence, assert_agrees, assert_converges, assert_realtime,
                                          assert_tracks, first_problem, run_scenario)

__all__ = ["assert_converges", "assert_realtime", "assert_tracks", "assert_agrees", "run_scenario",
           "first_problem", "Convergence"]

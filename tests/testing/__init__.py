"""Tests of pdnn_circuit.testing (the assertion helpers and the pytest plugin)."""

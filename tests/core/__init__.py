"""Tests of pdnn_circuit.core."""

"""Tests of pdnn_circuit.crosscheck."""

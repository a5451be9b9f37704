"""Tests of pdnn_circuit.export."""

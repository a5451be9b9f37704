"""Tests of pdnn_circuit.loop."""

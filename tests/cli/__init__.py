"""Tests of pdnn_circuit.cli."""

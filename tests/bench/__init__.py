"""Tests of pdnn_circuit.bench."""

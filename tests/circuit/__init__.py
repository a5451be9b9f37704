"""Tests of pdnn_circuit.circuit."""

"""Tests of pdnn_circuit.native."""

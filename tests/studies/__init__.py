"""Tests of pdnn_circuit.studies."""

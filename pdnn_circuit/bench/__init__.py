"""Benchmarks of the circuit's emulation against digital QP solvers."""

"""QP-solver backends of the closed loop: the circuit emulator, the FMU, digital solvers."""

"""Lowest layer: the QP, its LVI, the ideal dynamics and the numerical methods (no circuit)."""

"""QP-solver backends of the closed loop: the circuit emulator, the FMU, digital solvers.

:func:`make_backend` makes one by its name in :data:`BACKENDS`; the interface and the
per-sample result are in :mod:`~pdnn_circuit.loop.backends.base`.
"""

from __future__ import annotations

from pdnn_circuit.loop.backends.base import Backend
from pdnn_circuit.loop.backends.digital import DigitalBackend
from pdnn_circuit.loop.backends.emulator import EmulatorBackend
from pdnn_circuit.loop.backends.fmu import FMUBackend

__all__ = ["BACKENDS", "make_backend"]

BACKENDS = ("fmu", "emulator", "slsqp", "osqp")
"""Names :func:`make_backend` knows (``--solver`` choices, scenario key ``solver.backend``)."""


def make_backend(name: str, *, circuit="ideal", seed=0, tol=1e-6, record=True, programming="scaled",
                 engine="auto", **options) -> Backend:
    """Backend by name: ``fmu``, ``emulator``, ``slsqp``, ``osqp``.

    Parameters
    ----------
    name : str — one of :data:`BACKENDS`
    circuit, seed, tol, record — the circuit backends' board, settling tolerance (problem
        units) and transient recording; the digital solvers do not use them
    programming : {"scaled", "raw"} — how the circuit backends program each QP
        (:func:`pdnn_circuit.circuit.board.lower`); the digital solvers do not use it
    engine : {"auto", "compiled", "numpy"} — what runs the ``emulator`` backend's board
        (:func:`pdnn_circuit.native.engine.resolve_engine`); the others do not use it
    **options — further keyword arguments of the backend's constructor (e.g. ``lam``,
        ``max_wall`` for ``emulator``; ``lam``, ``sub_step`` for ``fmu``)

    Raises
    ------
    ValueError — an unknown ``name``, or an option the backend does not take (named)
    """
    if name == "emulator":
        return EmulatorBackend(circuit, seed=seed, tol=tol, record=record, programming=programming, engine=engine,
                               **options)
    if name in ("slsqp", "osqp"):
        return DigitalBackend(name, **options)
    if name == "fmu":
        return FMUBackend(circuit, seed=seed, tol=tol, record=record, programming=programming, **options)
    raise ValueError(f"solver: unknown backend {name!r} (choose from {', '.join(BACKENDS)})")

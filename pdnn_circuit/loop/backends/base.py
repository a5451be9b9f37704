"""QP solver backends of the closed loop: one small interface, swappable.

The concrete backends live in :mod:`~pdnn_circuit.loop.backends.emulator`,
:mod:`~pdnn_circuit.loop.backends.digital` and :mod:`~pdnn_circuit.loop.backends.fmu`;
:func:`pdnn_circuit.loop.backends.make_backend` makes one by name.

A backend turns one sample's :class:`~pdnn_circuit.loop.mpc.MPCProblem` into a
:class:`SampleResult`. The circuit backends keep their state between samples — the
integrators keep their charge (the physical warm start) and the board (its sampled
component values) stays the same while it is re-programmed with each sample's QP.
"""

from __future__ import annotations

import functools
import inspect
from dataclasses import dataclass, field

import numpy as np

from pdnn_circuit.loop.mpc import MPCProblem

__all__ = ["SampleResult", "Programmed", "Backend", "closed_loop_kappa", "rest_status"]


def closed_loop_kappa(spec, lvi) -> float:
    """The signal scale (V/unit) of a board that serves a whole closed loop.

    The scale is a design decision, fixed for the board: a numeric ``signals.scale`` is
    used as it is; ``"auto"`` takes the first sample's auto scale with a further factor
    2 of headroom, since later samples' QPs differ.
    """
    from pdnn_circuit.circuit.scaling import choose_scale

    if spec.scale != "auto":
        return float(spec.scale)
    if not np.isfinite(spec.rail):
        return 1.0  # what choose_scale gives without rails, without its ideal run
    kappa, _ = choose_scale(lvi, spec.rail, spec.headroom)
    return 0.5 * kappa


@dataclass(frozen=True, eq=False)
class Programmed:
    """What a circuit backend ran for one recorded sample, enough to run it again on the
    emulator (:func:`pdnn_circuit.circuit.convergence.sample_convergence`, for the convergence figure).

    Attributes
    ----------
    real : Realization — the board (its sampled component values)
    lvi : LVI — the sample's programmed problem (problem units)
    kappa : float — signal scale, V per problem unit
    d0 : ndarray (k,) — integrator outputs at the start of the sample, problem units
    tol : float — the backend's settling tolerance (problem units)
    y0 : ndarray (n_states,) or None — the whole circuit state at the start, V, where it is
        not ``CircuitModel.initial_state(d0)`` (summer outputs carried over from the previous
        sample's programming, as the FMU does)
    T : ndarray (k,) or None — with a scaled programming, the map of the circuit's state to
        the problem's, ``d = T d̃`` (:meth:`~pdnn_circuit.circuit.board.Board.unscale`); then
        ``lvi``, ``d0`` and ``tol`` are the programmed problem's (None: raw, ``T = 1``)
    """

    real: object
    lvi: object
    kappa: float
    d0: np.ndarray
    tol: float
    y0: np.ndarray | None = None
    T: np.ndarray | None = None


@dataclass
class SampleResult:
    """Outcome of one sample's QP.

    Attributes
    ----------
    du : ndarray (2 N_u,) — input increments Δu
    status : str — ``"solved"`` or the failure status (``"saturated"``: the circuit settled
        with nets held at the rails, so its output is not the QP's solution)
    settle_time : float — circuit settling time, s (nan for digital solvers)
    residual : float — projection residual of the nominal LVI at the output
    rate : float — fitted exponential convergence rate of the circuit, 1/s (nan: digital)
    wall_time : float — wall-clock seconds spent on this sample
    t, d : ndarray — the circuit's transient (circuit s, problem units), when recorded
    programmed : Programmed — board, problem, scale and start of a recorded sample
    clipped : list of str — nets held at the rails when the sample came to rest
    message : str — why a sample failed, where the backend says (e.g. an ``"unstable"`` board's
        instability: :mod:`pdnn_circuit.circuit.stability`)
    """

    du: np.ndarray
    status: str
    settle_time: float = np.nan
    residual: float = np.nan
    rate: float = np.nan
    wall_time: float = 0.0
    t: np.ndarray | None = field(default=None, repr=False)
    d: np.ndarray | None = field(default=None, repr=False)
    programmed: Programmed | None = field(default=None, repr=False)
    clipped: list = field(default_factory=list, repr=False)
    message: str = ""


def rest_status(model, d, settled: bool):
    """``(status, clipped)`` of a circuit sample whose integrators ended at ``d`` (problem
    units): ``"saturated"`` when it settled with nets held at the rails
    (:meth:`~pdnn_circuit.circuit.emulator.CircuitModel.clipped_at_rest`), else ``"solved"`` /
    ``"not_settled"``. ``model`` is the programmed board (one instance)."""
    if not settled:
        return "not_settled", []
    clipped = model.clipped_at_rest(model.initial_state(d))
    return ("saturated" if clipped else "solved"), clipped


class Backend:
    """Contract: ``solve(problem, record=None) -> SampleResult``; ``close()`` frees resources.

    ``record`` asks a circuit backend to return this sample's transient (``t``, ``d``) for
    the figures; ``None`` means the backend's own ``record`` setting. Digital backends
    ignore it.
    """

    name = "backend"
    is_circuit = False

    def __init_subclass__(cls, **kwargs):
        """A backend's constructor refuses keyword arguments it does not take with a
        ``ValueError`` naming them (they are never silently ignored)."""
        super().__init_subclass__(**kwargs)
        init = cls.__dict__.get("__init__")
        if init is None:
            return
        params = inspect.signature(init).parameters.values()
        known = {p.name for p in params if p.kind in (p.POSITIONAL_OR_KEYWORD, p.KEYWORD_ONLY)} - {"self"}

        @functools.wraps(init)
        def checked(self, *args, **kw):
            unknown = sorted(set(kw) - known)
            if unknown:
                raise ValueError(f"{', '.join(unknown)}: not an option of {cls.__name__} "
                                 f"(options: {', '.join(sorted(known))})")
            init(self, *args, **kw)

        cls.__init__ = checked

    def solve(self, problem: MPCProblem, record=None) -> SampleResult:  # pragma: no cover - interface
        raise NotImplementedError

    def close(self) -> None:
        pass

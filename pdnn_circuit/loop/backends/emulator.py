"""The netlist emulator as the closed loop's QP solver (backend ``emulator``)."""

from __future__ import annotations

import time

import numpy as np

from pdnn_circuit.loop.backends.base import Backend, Programmed, SampleResult, closed_loop_kappa
from pdnn_circuit.loop.mpc import MPCProblem

__all__ = ["EmulatorBackend"]


class EmulatorBackend(Backend):
    """The netlist emulator (:mod:`pdnn_circuit.circuit.emulator`) as the MPC's QP solver.

    Parameters
    ----------
    circuit : preset name, TOML path or CircuitSpec
    seed : int — the board's component values
    board : int — which board of the seed (board ``b`` is drawn from ``(seed, b)``, as in
        :func:`~pdnn_circuit.circuit.realization.realize`; board 0 is the one ``solve --seed`` runs)
    tol : float — settling tolerance (problem units)
    record : bool — keep every sample's transient (for the convergence figure)
    warm_start : bool — start each sample from the previous integrator outputs (the charge
        the integrators keep: the programmed state, as on the FMU)
    programming : {"scaled", "raw"} — how each sample's QP is programmed
        (:func:`pdnn_circuit.circuit.board.lower`); the circuit's output is unscaled
    engine : {"auto", "compiled", "numpy"} — what runs the board
        (:func:`pdnn_circuit.native.engine.resolve_engine`)
    """

    name = "emulator"
    is_circuit = True

    def __init__(self, circuit="ideal", *, seed=0, tol=1e-6, record=True, warm_start=True,
                 lam=None, max_wall=30.0, board=0, programming="scaled", engine="auto"):
        from pdnn_circuit.circuit.board import PROGRAMMINGS
        from pdnn_circuit.circuit.spec import get_spec
        from pdnn_circuit.native.engine import resolve_engine

        self.engine = resolve_engine(engine)

        if programming not in PROGRAMMINGS:
            raise ValueError(f"programming: expected one of {', '.join(PROGRAMMINGS)}, got {programming!r}")
        self.spec = get_spec(circuit)
        if lam is not None:
            self.spec = self.spec.with_(lam=float(lam))
        self.seed, self.tol, self.record, self.warm = seed, float(tol), record, warm_start
        self.max_wall = max_wall
        if isinstance(board, bool) or not isinstance(board, (int, np.integer)) or board < 0:
            raise ValueError(f"board: must be an integer ≥ 0, got {board!r}")
        self.board = int(board)
        self.programming = programming
        self._base = None
        self._kappa = None
        self._d = None
        self._rows = None

    def _board(self, lvi):
        """The board (drawn once per LVI size) programmed with this sample's LVI."""
        from pdnn_circuit.circuit.emulator import prepare
        from pdnn_circuit.circuit.realization import realize

        if self._base is None or self._base.k != lvi.k:
            lowered = prepare(lvi, self.spec.with_(scale=1.0), seed=self.seed, programming=self.programming)
            self._base = (lowered if self.board == 0 else
                          lowered.with_boards(realize(lowered.netlist, lowered.spec, seed=self.seed, batch=1,
                                                      start=self.board)))
            self._kappa = closed_loop_kappa(self.spec, self._base.lvi)
            self._d = None
        return self._base.programmed(lvi, self._kappa)

    def solve(self, problem: MPCProblem, record=None) -> SampleResult:
        from pdnn_circuit.circuit.emulator import program

        t0 = time.perf_counter()
        lvi = problem.qp.to_lvi()
        board = self._board(lvi)
        kappa, model = board.kappa, program(board)
        rows = tuple(problem.state_rows)
        d0 = self._d if (self.warm and self._d is not None and rows == self._rows) else None
        tol = board.quiescence_tol(self.tol)
        run = self.engine.run(model, tol=tol, t_max=1e5 * self.spec.lam, d0=d0, record=True,
                              max_wall=self.max_wall)
        self._d, self._rows = run.d[0].copy(), rows  # the charge, programmed units
        d = board.unscale(run.d[0])
        clipped = model.clipped_at_rest(run.ys[-1]) if run.status == "settled" else []
        status = (("saturated" if clipped else "solved") if run.status == "settled" else
                  "unstable" if run.status == "unstable" else "not_settled")
        rec = self.record if record is None else bool(record)
        start = np.zeros(lvi.k) if d0 is None else np.array(d0, dtype=float)
        T = None if board.programming == "raw" else board.equilibration.T
        return SampleResult(du=d[:problem.qp.n].copy(), status=status, clipped=clipped,
                            settle_time=float(run.settle_time[0]), residual=lvi.residual(d),
                            rate=run.convergence_rate(0, tol), wall_time=time.perf_counter() - t0,
                            t=run.t if rec else None,
                            d=board.unscale(run.ys[:, 0, :lvi.k] / kappa) if rec else None,
                            programmed=Programmed(board.real, board.lvi, kappa, start, tol, T=T) if rec else None,
                            message="" if run.status == "settled" else run.message)

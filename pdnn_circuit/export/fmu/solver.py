"""Solve QPs on an exported PDNN FMU from Python: program its inputs, step it, read a ``Solution``.

:class:`FMUSolver` does for one QP after another what the closed loop's ``fmu`` backend does per
MPC sample, through fmpy (:class:`~pdnn_circuit.export.fmu.runner.FMUInstance`):

1. the problem's LVI ``(M, p, lo, hi)`` is programmed as the export programs it — with the
   default scaled programming, equilibrated so that every weight fits ``multiplier.range``
   (``M̃ = c T M T``, ``p̃ = c T p``, ``Ω̃ = Ω / T``; docs/fmu.md, "Programming");
2. the FMU is advanced until it reports ``settled`` (one ``doStep`` of the budget: the FMU
   stops integrating at quiescence and fast-forwards the rest), or in sub-steps of
   ``sub_step`` λ when the transient is recorded;
3. its outputs ``d̃`` are unscaled, ``d = T d̃``, and returned as a
   :class:`~pdnn_circuit.core.solution.Solution` (status, ``u`` / ``x``, settling time, the
   FMU's convergence rate in ``extra["convergence_rate"]``).

The FMU keeps its integrators' charge between calls: the next problem starts from the last
state (the physical warm start), as the closed loop runs it.
"""

from __future__ import annotations

import os
import time

import numpy as np

from pdnn_circuit.core.infinity import BIG

__all__ = ["FMUSolver", "solve_fmu"]


def _problem_qp(problem):
    """The QP of a QP or of an MPC problem (anything with a ``.qp``, e.g. ``build_qp(...)``)."""
    from pdnn_circuit.core.qp import QP

    if isinstance(problem, QP):
        return problem
    qp = getattr(problem, "qp", None)
    if isinstance(qp, QP):
        return qp
    raise TypeError(f"problem: expected a QP or an MPC problem (build_qp), got {type(problem).__name__}")


class FMUSolver:
    """An exported PDNN FMU (FMI 2 or FMI 3 co-simulation) as a QP solver.

    Parameters
    ----------
    fmu : str, PathLike or FmuExport
        The ``.fmu`` (what :func:`~pdnn_circuit.export.fmu.export_fmu` wrote, or its return
        value), FMI 2 or FMI 3 (at large k prefer FMI 3, which fmpy reads in a fraction of a
        second: docs/fmu.md, "Large k"). With the :class:`~pdnn_circuit.export.fmu.FmuExport`,
        the export's own board programs each problem and a settled run is checked for nets held
        at the rails (status ``"saturated"``); with a path, the problem is equilibrated to the
        FMU's ``mul_range`` (as the export does) and that check cannot be made, so on a board
        with finite rails a settled run is not reported ``"solved"`` (status ``"not_settled"``,
        the message says why).
    tol : float, default 1e-6
        Settling tolerance, problem units. The FMU's ``tol`` parameter (on its programmed
        state, fixed at instantiation) is set from the first problem's programming
        (:meth:`~pdnn_circuit.core.precondition.Equilibrated.quiescence_tol`) and kept for
        the next ones, as the closed loop's ``fmu`` backend does.
    programming : {"scaled", "raw"}, default "scaled"
        With a path: equilibrate each problem (``"scaled"``) or program it as posed.
    kappa : float, optional
        Signal scale, V per problem unit (default: the FMU's start value, chosen at export).
    t_max : float, optional
        Circuit-time budget per problem, s (default 1e5 λ).

    Examples
    --------
    >>> from pdnn_circuit.export.fmu import export_fmu, FMUSolver   # doctest: +SKIP
    >>> exp = export_fmu(qp, "pdnn.fmu", circuit="typical")         # doctest: +SKIP
    >>> with FMUSolver(exp) as fmu:                                  # doctest: +SKIP
    ...     sol = fmu.solve(qp)
    ...     sol.status, sol.x, sol.settle_time
    """

    def __init__(self, fmu, *, tol: float = 1e-6, programming: str = "scaled", kappa=None, t_max=None,
                 name: str = "pdnn"):
        from fmpy import read_model_description

        from pdnn_circuit.circuit.board import PROGRAMMINGS

        self.export = fmu if hasattr(fmu, "board") and hasattr(fmu, "path") else None
        path = self.export.path if self.export is not None else fmu
        if not isinstance(path, (str, os.PathLike)):
            raise TypeError(f"fmu: expected a .fmu path or what export_fmu returned, got {type(fmu).__name__}")
        self.path = os.fspath(path)
        if not os.path.isfile(self.path):
            raise ValueError(f"fmu: {self.path}: no such file")
        if programming not in PROGRAMMINGS:
            raise ValueError(f"programming: expected one of {', '.join(PROGRAMMINGS)}, got {programming!r}")
        if not (isinstance(tol, (int, float)) and np.isfinite(tol) and tol > 0):
            raise ValueError(f"tol: must be a finite number > 0, got {tol!r}")
        try:
            md = read_model_description(self.path)
        except Exception as exc:  # not a zip, no modelDescription.xml, invalid XML
            raise ValueError(f"fmu: {self.path}: not a readable FMU ({exc})") from None
        if not str(md.fmiVersion).startswith(("2", "3")):
            raise ValueError(f"fmu: {self.path} is an FMI {md.fmiVersion} FMU; FMUSolver runs FMI 2 and FMI 3")
        start = {v.name: v.start for v in md.modelVariables}
        for key in ("k", "n", "lambda", "mul_range", "kappa"):
            if key not in start:
                raise ValueError(f"fmu: {self.path} is not a PDNN circuit FMU (no variable {key!r})")
        self._md = md  # read once: FMUInstance takes it
        self.k, self.n = int(start["k"]), int(start["n"])
        self.lam = float(start["lambda"])
        mul_range = float(start["mul_range"])
        self.mul_range = np.inf if mul_range >= BIG else mul_range
        self.kappa = float(start["kappa"]) if kappa is None else float(kappa)
        self.tol = float(tol)
        self.programming = self.export.board.programming if self.export is not None else programming
        from pdnn_circuit.core.ideal import DEFAULT_T_MAX_LAMBDA

        self.t_max = DEFAULT_T_MAX_LAMBDA * self.lam if t_max is None else float(t_max)
        self.name = name
        self.instance = None
        self.fmu_tol = None

    # ----------------------------------------------------------------- lifecycle
    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def close(self) -> None:
        """Free the FMU instance (the next :meth:`solve` instantiates it again, discharged)."""
        if self.instance is not None:
            self.instance.close()
            self.instance = None

    def _programmed(self, lvi):
        """``(programmed LVI, T or None, board or None)`` of a problem's LVI."""
        if self.export is not None:
            board = self.export.board.programmed(lvi, self.kappa)
            T = None if board.equilibration is None else board.equilibration.T
            return board.lvi, T, board
        if self.programming == "raw":
            return lvi, None, None
        from pdnn_circuit.core.precondition import equilibrate

        eq = equilibrate(lvi, self.mul_range)
        return eq.lvi, eq.T, None

    # -------------------------------------------------------------------- solve
    def solve(self, problem, *, record: bool = False, sub_step: float = 2.0, max_sub_steps: int = 1000):
        """Program a problem into the FMU, step it until settled, and read the result.

        Parameters
        ----------
        problem : QP or MPC problem (``build_qp(...)``; its ``.qp``) of the FMU's size
        record : bool — sub-step the transient and return it (``Solution.t``, ``.trajectory``)
        sub_step : float — the recorded sub-step, in λ
        max_sub_steps : int — recorded sub-steps before one step finishes the budget

        Returns
        -------
        Solution — ``status`` ``"solved"`` (settled), ``"not_settled"`` or ``"saturated"``;
        ``settle_time`` from the FMU's ``settle_time`` output (s); ``steps`` the FMU's ODE
        steps; ``extra``: ``convergence_rate`` (1/s, the FMU's output), ``fmu_tol``,
        ``fmu_residual`` (the programmed LVI's), ``programming``, ``kappa_V_per_unit``.
        """
        from pdnn_circuit.core.ideal import finish_solution
        from pdnn_circuit.export.fmu.runner import FMUInstance

        qp = _problem_qp(problem)
        lvi = qp.to_lvi()
        if (lvi.k, lvi.n) != (self.k, self.n):
            raise ValueError(f"problem: k = {lvi.k}, n = {lvi.n}, but the FMU {self.path} has k = {self.k}, "
                             f"n = {self.n} (export an FMU of this problem's size)")
        wall0 = time.perf_counter()
        prog, T, board = self._programmed(lvi)
        if self.mul_range < np.inf and prog.k and np.max(np.abs(prog.M)) > self.mul_range:
            i, j = np.unravel_index(np.argmax(np.abs(prog.M)), prog.M.shape)
            raise ValueError(f"problem: M[{i + 1},{j + 1}] = {prog.M[i, j]:.4g} is beyond the FMU's mul_range = "
                             f"{self.mul_range:g}; use programming 'scaled'")
        if self.instance is None:
            unscaled = 1.0 if T is None else lvi.settle_scale / prog.settle_scale
            self.fmu_tol = self.tol * unscaled
            self.instance = FMUInstance(self.path, params={"tol": self.fmu_tol, "kappa": self.kappa}, name=self.name,
                                        model_description=self._md)
        fmu = self.instance
        steps0 = fmu.integer("steps")
        fmu.program(prog)
        ts, ds, used = None, None, 0.0
        if record:
            ts, ds, used = fmu.step_recording(float(sub_step) * self.lam, self.t_max, max_sub_steps)
        if not (record and fmu.settled):
            fmu.step(self.t_max - used)
        dt, fmu_res, settle, rate, settled = fmu.outputs()
        status, clipped = ("solved" if settled else "not_settled"), []
        if settled and board is not None and np.isfinite(board.spec.rail):
            from pdnn_circuit.circuit.emulator import program

            model = program(board)
            clipped = model.clipped_at_rest(model.initial_state(dt))
            status = "saturated" if clipped else "solved"
        unchecked = settled and board is None and fmu.real("rail") < BIG  # rails, but no board to check them on
        if unchecked:
            status = "not_settled"
        d = dt if T is None else dt * T
        if settled:
            message = f"the FMU settled (its ‖λ ḋ̃‖₂ ≤ tol = {self.fmu_tol:g} on the programmed state) at t/λ = " \
                      f"{settle / self.lam:.6g}"
        else:
            message = f"the FMU did not settle within t_max = {self.t_max:g} s ({self.t_max / self.lam:.3g} λ)"
        if unchecked:
            message += ("; but whether a net rests at the rails (rail = "
                        f"{fmu.real('rail'):g} V) cannot be checked from the .fmu alone: pass the FmuExport "
                        "that export_fmu returned to have a settled run checked and reported solved")
        if clipped:
            message += f"; {len(clipped)} net(s) held at the rails ({', '.join(clipped[:4])}): not the QP's solution"
        extra = {"convergence_rate": rate, "fmu_tol": self.fmu_tol, "fmu_residual": fmu_res,
                 "programming": self.programming, "kappa_V_per_unit": self.kappa, "clipped_at_rest": clipped,
                 "fmu": self.path}
        traj = None
        if record:
            traj = np.asarray(ds) if T is None else np.asarray(ds) * T
        return finish_solution(qp, d, status, message, settle if settled else np.nan, self.lam, wall0,
                               circuit=os.path.basename(self.path), steps=fmu.integer("steps") - steps0,
                               t=np.asarray(ts) if record else None, trajectory=traj, extra=extra)


def solve_fmu(problem, fmu, *, tol: float = 1e-6, record: bool = False, **kw):
    """Solve one problem on an exported FMU (a fresh, discharged instance): see :class:`FMUSolver`.

    Parameters
    ----------
    problem : QP or MPC problem (``build_qp(...)``)
    fmu : .fmu path or FmuExport
    tol : float — settling tolerance, problem units
    record : bool — return the transient (sub-steps of 2 λ)
    **kw : the other :class:`FMUSolver` parameters (``programming``, ``kappa``, ``t_max``)

    Returns
    -------
    Solution
    """
    with FMUSolver(fmu, tol=tol, **kw) as solver:
        return solver.solve(problem, record=record)

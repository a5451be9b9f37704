"""The parts of a lowered board the SPICE and Modelica writers draw beyond the summers.

:func:`board_parts` gathers, for board 0 of a :class:`~pdnn_circuit.circuit.board.Board`,
what the writers need to draw the multipliers as parts (their kind, programmed weights,
input range, output pole and slew limit), the integrator op-amps' pole and the
limiters' overdrive recovery, each in physical units; :func:`initial_lags` reads the
numpy model's initial state of those lags. Every effect that is off is ``None`` here, and
the writers then leave its elements out.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from pdnn_circuit.circuit.roles import SUMMER_ROLES
from pdnn_circuit.circuit.spec import ANALOG_SCALE_V

__all__ = ["Parts", "board_parts", "initial_lags", "ANALOG_SCALE_V"]


@dataclass(frozen=True, eq=False)
class Parts:
    """What board 0 of a board draws beyond the netlist's gains (physical units).

    Attributes
    ----------
    kind : str — ``"mdac"`` (the multiplier is a gain) or ``"analog"`` (``W = X·Y/10 V``
        with a weight voltage ``Y = 10 V·w``)
    gainA, gainB : (k, k) — each multiplier's gain factor ``1 + ε``
    weightA, weightB : (k, k) — each multiplier's programmed (quantised) weight ``w``
        (bank B: ``w[i, j] = W[j, i]``), 0 where the multiplier does not exist
    input_range : float or None — the multipliers' input clip ``±input_range``, V
    mul_tau : float or None — the multipliers' output pole ``1/(2π·bandwidth)``, s
    mul_slew : float or None — the multipliers' output slew-rate limit, V/s
    int_tau : float or None — the integrator op-amps' pole ``1/(2π·GBW)``, s
    lim_tau : float or None — the limiters' overdrive recovery time constant, s
    """

    kind: str
    gainA: np.ndarray
    gainB: np.ndarray
    weightA: np.ndarray
    weightB: np.ndarray
    input_range: float | None
    mul_tau: float | None
    mul_slew: float | None
    int_tau: float | None
    lim_tau: float | None

    @property
    def analog(self) -> bool:
        """Whether the multipliers are drawn as analog ``X·Y/10 V`` multipliers."""
        return self.kind == "analog"

    def bank(self, bank: str):
        """``(gain factors, weights)`` of bank ``A`` or ``B``, each (k, k)."""
        if bank == "A":
            return self.gainA, self.weightA
        if bank == "B":
            return self.gainB, self.weightB
        raise ValueError(f"bank: expected 'A' or 'B', got {bank!r}")


def _finite(x) -> float | None:
    return float(x) if math.isfinite(x) else None


def board_parts(board) -> Parts:
    """The parts of board 0 of ``board`` (a lowered Board), see :class:`Parts`.

    The nominal values (kind, quantised weights, input range, poles, slew rate,
    recovery) are the same on every board; the gain factors are board 0's draws. Time
    constants are the board's (units of λ) times λ.
    """
    R = board.real
    lam = board.lam
    W = np.asarray(board.W, dtype=float)
    t_mul, t_int, t_rec = board.tau_mul, board.tau_int, board.tau_rec
    return Parts(
        kind=board.spec.mul_kind,
        gainA=np.asarray(R.gmA[0]), gainB=np.asarray(R.gmB[0]),
        weightA=W * R.maskA, weightB=W.T * R.maskB,
        input_range=_finite(board.input_range),
        mul_tau=t_mul * lam if t_mul > 0 else None,
        mul_slew=_finite(board.mul_slew_per_lambda / lam) if t_mul > 0 else None,
        int_tau=t_int * lam if t_int > 0 else None,
        lim_tau=t_rec * lam if t_rec > 0 else None)


def initial_lags(board, model, d0=None) -> dict:
    """The numpy model's initial state of board 0, V, by net: ``d`` (k,), the summer outputs
    ``Md, s, e, MTe, r`` (k,) with summer poles, ``ri`` (k,) with an integrator op-amp pole,
    ``q`` (k,) with limiter recovery, ``mA, mB`` (k, k) — each multiplier's output — with a
    multiplier pole: every lag at its target for integrators held at ``d0`` (problem
    units, default 0: discharged), :meth:`CircuitModel.initial_state`.

    The model holds a bank's multiplier poles either per product or (without a slew
    limit, exactly) as the row sums its summer sees; at rest each product is its target
    ``sat((1 + ε) w·clip(x) + o)``, evaluated here on the model's nets.
    """
    k = board.k
    y0 = np.asarray(model.initial_state(d0), dtype=float)[:1]
    out = {"d": y0[0, :k]}

    def blk(name):
        sl = model.block(name)
        return None if sl is None else y0[0, sl]

    summers = blk("sum")
    if summers is not None:
        for i, role in enumerate(SUMMER_ROLES):
            out[role] = summers[i * k:(i + 1) * k]
    for name in ("ri", "q"):
        x = blk(name)
        if x is not None:
            out[name] = x
    if model.block("mA") is not None:
        nets = model.nets(y0)
        xr, rail = board.input_range, board.rail
        for bank, x in (("A", nets["d"][0]), ("B", nets["e"][0])):
            m = blk("m" + bank)
            if m.size == k * k:
                out["m" + bank] = m.reshape(k, k)
                continue
            w, om, _, _ = board.bank(bank, 0)
            P = w * np.clip(x, -xr, xr)[None, :] + om
            out["m" + bank] = np.clip(P, -rail, rail)
    return out

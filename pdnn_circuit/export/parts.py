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


def _quantised(M, spec) -> np.ndarray:
    """The programmed weights ``q·rint(M/q)``, ``q = range·2^(1 − bits)`` (M when bits is inf)."""
    if not math.isfinite(spec.mul_bits):
        return np.asarray(M, dtype=float)
    q = math.ldexp(spec.mul_range, 1 - int(spec.mul_bits))
    return q * np.rint(np.asarray(M, dtype=float) / q)


def board_parts(board) -> Parts:
    """The parts of board 0 of ``board`` (a lowered Board), see :class:`Parts`.

    The nominal values (kind, bits, range, input range, bandwidth, slew rate, GBW,
    recovery) are the same on every board; the gain factors are board 0's draws.
    """
    s = board.spec
    R = board.real
    W = _quantised(board.lvi.M, s)
    bw = _finite(s.mul_bandwidth)
    gbw = _finite(s.int_gbw)
    return Parts(
        kind=s.mul_kind,
        gainA=np.asarray(R.gmA[0]), gainB=np.asarray(R.gmB[0]),
        weightA=W * R.maskA, weightB=W.T * R.maskB,
        input_range=_finite(s.mul_input_range),
        mul_tau=None if bw is None else 1.0 / (2.0 * math.pi * bw),
        mul_slew=None if bw is None else _finite(s.mul_slew_rate),
        int_tau=None if gbw is None else 1.0 / (2.0 * math.pi * gbw),
        lim_tau=float(s.lim_recovery) if s.lim_recovery > 0 else None)


def initial_lags(board, model, d0=None) -> dict:
    """The numpy model's initial state of board 0, V, by net: ``d`` (k,), the summer outputs
    ``Md, s, e, MTe, r`` (k,) with summer poles, ``ri`` (k,) with an integrator op-amp pole,
    ``q`` (k,) with limiter recovery, ``mA, mB`` (k, k) with a multiplier pole — the lags
    at their targets for integrators held at ``d0`` (problem units, default 0:
    discharged) — :meth:`CircuitModel.initial_state`, whose state layout is
    ``[d | Md s e MTe r | ri | q | mA mB]``, blocks present when on.

    Raises ``ValueError`` when the model's state does not have that layout.
    """
    parts = board_parts(board)
    k = board.k
    blocks = [("d", (k,))]
    if board.has_bandwidth:
        blocks += [(role, (k,)) for role in SUMMER_ROLES]
    if parts.int_tau is not None:
        blocks.append(("ri", (k,)))
    if parts.lim_tau is not None:
        blocks.append(("q", (k,)))
    if parts.mul_tau is not None:
        blocks += [("mA", (k, k)), ("mB", (k, k))]
    y0 = np.asarray(model.initial_state(d0)[0], dtype=float)
    size = sum(int(np.prod(shape)) for _, shape in blocks)
    if y0.size != size:
        raise ValueError(f"model: its state has {y0.size} values, the board's lags "
                         f"({', '.join(n for n, _ in blocks)}) need {size}")
    out, at = {}, 0
    for name, shape in blocks:
        n = int(np.prod(shape))
        out[name] = y0[at:at + n].reshape(shape)
        at += n
    return out

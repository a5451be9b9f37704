"""The circuit emulator: a netlist with its component values, as a vectorised ODE.

:class:`CircuitModel` runs a lowered :class:`~pdnn_circuit.circuit.board.Board`: the drawn
component values of ``B`` boards programmed with an LVI's ``M, p, lo, hi`` at a signal
scale κ (V per unit); :func:`prepare` lowers a problem (:func:`~pdnn_circuit.circuit.board.lower`)
and :func:`program` wraps a board, or drawn boards with new inputs. Its state is
the integrator outputs (V) and the lags of the effects that are on: summer outputs
(finite summer GBW), the integrators' op-amp poles, the limiters' stored overdrive and
the multiplier outputs (docs/circuit-model.md, "State"). Time runs in units of the
nominal λ; with every non-ideality off the right-hand side is exactly eq. (32).

Settling: the run stops when the circuit is quiescent, ``‖λ ḋ‖₂ ≤ tol·κ`` over the
integrator outputs (they no longer move by more than ``tol`` problem units per λ) —
with lags, their ``τ ẋ = target − x`` (V) count too. For
an ideal circuit this bounds the projection residual by ``tol`` (see :mod:`pdnn`).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from pdnn_circuit.circuit.board import Board, lower
from pdnn_circuit.circuit.realization import NO_LAGS, Realization, realize_like
from pdnn_circuit.circuit.roles import STATE_ROLES
from pdnn_circuit.circuit.scaling import Headroom, choose_scale
from pdnn_circuit.circuit.spec import get_spec
from pdnn_circuit.core.lvi import LVI
from pdnn_circuit.core.ode import integrate
from pdnn_circuit.core.qp import QP

__all__ = ["CircuitModel", "program", "solve_circuit", "run_model", "ModelRun", "pole_stability", "board_jacobian",
           "PoleStability", "saturation_message"]


def _sat(x, rail):
    if np.isfinite(rail):  # np.clip(x, -rail, rail, out=x), without its wrapper's cost
        np.maximum(x, -rail, out=x)
        return np.minimum(x, rail, out=x)
    return x


def _soft_clip(x, lo, hi, knee):
    """Limiter: hard clip, or with a soft knee of width ``knee`` (V)."""
    if knee <= 0:
        return np.minimum(np.maximum(x, lo), hi)
    out = x.copy()
    fl, fh = np.isfinite(lo), np.isfinite(hi)
    if np.any(fl):
        z = (x - lo) / knee
        out = np.where(fl, lo + knee * np.logaddexp(0.0, z), out)
    if np.any(fh):
        z = (x - hi) / knee
        out = out - np.where(fh, knee * np.logaddexp(0.0, z), 0.0)
    return out


@dataclass(eq=False)
class CircuitModel:
    """A lowered board as a vectorised ODE (volts, time in units of λ).

    Reads only its :class:`~pdnn_circuit.circuit.board.Board`: the drawn values of its
    ``B`` boards, the programmed LVI and the scale.

    Attributes
    ----------
    board : Board — the programmed circuit
    real : Realization — the drawn boards (``board.real``)
    lvi : LVI — the programmed problem, problem units (``board.lvi``)
    kappa : float — signal scale, V per problem unit (``board.kappa``)
    p_v, lo_v, hi_v : ndarray — programmed sources, V (``board.p_v`` (k,), ``board.lo_v``,
        ``board.hi_v`` (B, k); ``±inf`` → ``±rail``)
    """

    board: Board
    real: Realization = field(init=False)
    lvi: LVI = field(init=False)
    kappa: float = field(init=False)
    p_v: np.ndarray = field(init=False)
    lo_v: np.ndarray = field(init=False)
    hi_v: np.ndarray = field(init=False)

    def __post_init__(self):
        bd = self.board
        if not isinstance(bd, Board):
            raise TypeError(f"board: expected a Board, got {type(bd).__name__}")
        self.real, self.lvi, self.kappa = bd.real, bd.lvi, bd.kappa
        self.p_v, self.lo_v, self.hi_v = bd.p_v, bd.lo_v, bd.hi_v
        # the hot path's arrays, looked up once
        self._MA, self._GA, self._cA, self._maxMA = bd.MA, bd.GA, bd.cA, bd.maxMA
        self._MB, self._GB, self._cB, self._maxMB = bd.MB, bd.GB, bd.cB, bd.maxMB
        self._A0 = bd.int_dc_gain
        self._sr = bd.slew_per_lambda  # V per λ
        self._xr = bd.input_range      # V
        # lag states after the integrators (docs/circuit-model.md, "State"): each block is
        # present only when its effect is on; (name, offset, size)
        k = self.k
        self._bw = bd.has_bandwidth            # summer poles
        self._tI, self._tR, self._tM = bd.tau_int, bd.tau_rec, bd.tau_mul
        self._srM = bd.mul_slew_per_lambda     # V per λ
        # Without a slew limit the multiplier poles are held as the row sums Σ_j g_ij m_ij
        # of each bank (k states, not k²): all share one τ and the lag is linear, so the
        # row sum obeys τ ẏ_i = Σ_j g_ij P_ij − y_i exactly (saturated products included).
        self._per_product = self._tM > 0 and np.isfinite(self._srM)
        msize = k * k if self._per_product else k
        blocks, at = {}, k
        for name, on, size in (("sum", self._bw, 5 * k), ("ri", self._tI > 0, k), ("q", self._tR > 0, k),
                               ("mA", self._tM > 0, msize), ("mB", self._tM > 0, msize)):
            if on:
                blocks[name] = slice(at, at + size)
                at += size
        self._blocks = blocks
        self._n = at
        self._lags = at > k
        # τ of every lag state, units of λ (B, n − k): the summers' drawn poles, the rest nominal
        B = self.B
        taus = []
        if self._bw:
            taus.append(self.real.tau.reshape(B, -1))
        for name, t in (("ri", self._tI), ("q", self._tR), ("mA", self._tM), ("mB", self._tM)):
            if name in blocks:
                taus.append(np.full((B, blocks[name].stop - blocks[name].start), t))
        self._tau_lags = np.concatenate(taus, axis=1) if taus else np.zeros((B, 0))

    @property
    def has_bandwidth(self) -> bool:
        """Whether the summers have output poles (then they are states)."""
        return self._bw

    @property
    def has_lags(self) -> bool:
        """Whether the state holds lags besides the integrators (summer, multiplier or
        integrator op-amp poles, limiter recovery)."""
        return self._lags

    @property
    def per_product(self) -> bool:
        """Whether every multiplier output is its own state (a finite multiplier slew rate);
        otherwise each bank's poles are held as its k row sums (exact without slew)."""
        return self._per_product

    def without_slew(self) -> "CircuitModel":
        """The same board without the multipliers' slew limit (its small-signal model: at an
        equilibrium no slew limit binds), whose multiplier poles are row sums."""
        if not self._per_product:
            return self
        return CircuitModel(self.board.with_boards(realize_like(self.real, mul_slew_rate=np.inf)))

    @property
    def error_weights(self):
        """Weights of the states in the integrator's error norm, or None (all 1): with one
        state per multiplier, each of a bank's k² products weighs 1/k, so that the bank
        counts as the k row sums it stands for and its quiet states do not dilute the
        error of the others."""
        if not self._per_product:
            return None
        w = np.ones(self._n)
        for bank in ("mA", "mB"):
            w[self._blocks[bank]] = 1.0 / self.k
        return w

    @property
    def lag_taus(self) -> np.ndarray:
        """Time constants of the lag states (B, n_states − k), units of λ (0: algebraic)."""
        return self._tau_lags

    def pole_stability(self, **options) -> "PoleStability":
        """:func:`pole_stability` of this (one-board) circuit."""
        return pole_stability(self, **options)

    def jacobian(self, d_eq, eps: float = 1e-7) -> np.ndarray:
        """:func:`board_jacobian` of this (one-board) circuit at ``d_eq``."""
        return board_jacobian(self, d_eq, eps=eps)

    def block(self, name: str):
        """The slice of a lag block of the state (``"sum"``: the five summers, ``"ri"``,
        ``"q"``, ``"mA"``, ``"mB"``), or None when the board has no such block."""
        return self._blocks.get(name)

    # ------------------------------------------------------------------ shape
    @property
    def k(self) -> int:
        return self.lvi.k

    @property
    def B(self) -> int:
        return self.real.B

    @property
    def n_states(self) -> int:
        return self._n

    def initial_state(self, d0=None) -> np.ndarray:
        """State (B, n_states) with integrators at ``d0`` (problem units, default 0) and
        every lag at its target for that state (inputs applied while the integrators are
        held in reset, then released at t = 0)."""
        k, B = self.k, self.B
        v = np.zeros((B, k)) if d0 is None else np.broadcast_to(
            self.kappa * np.asarray(d0, dtype=float), (B, k)).copy()
        if not self._lags:
            return v
        y = np.zeros((B, self._n))
        y[:, :k] = v
        return self._chain(y, rest=True)[0]

    # ------------------------------------------------------------- evaluation
    def _clip_in(self, x):
        return np.clip(x, -self._xr, self._xr) if np.isfinite(self._xr) else x

    def _multA(self, v):
        R, rail = self.real, self.real.spec.rail
        v = self._clip_in(v)
        if np.isfinite(rail) and np.any(self._maxMA * np.max(np.abs(v), axis=1, keepdims=True)
                                        + np.abs(R.omA).max() >= rail):
            P = _sat(self._MA * v[:, None, :] + R.omA, rail)
            out = np.einsum("bij,bij->bi", R.gsA, P) + R.o1
        else:
            out = np.einsum("bij,bj->bi", self._GA, v) + self._cA
        return _sat(out, rail) * R.hasMd

    def _multB(self, e):
        R, rail = self.real, self.real.spec.rail
        e = self._clip_in(e)
        if np.isfinite(rail) and np.any(self._maxMB * np.max(np.abs(e), axis=1, keepdims=True)
                                        + np.abs(R.omB).max() >= rail):
            P = _sat(self._MB * e[:, None, :] + R.omB, rail)
            out = np.einsum("bij,bij->bi", R.gsB, P) + R.o4
        else:
            out = np.einsum("bij,bj->bi", self._GB, e) + self._cB
        return _sat(out, rail) * R.hasMTe

    def _products(self, bank, x):
        """Multiplier output targets of a bank (B, k·k), V: ``sat((1+ε) W x_in + o)``."""
        R, rail = self.real, self.real.spec.rail
        G, off = (self._MA, R.omA) if bank == "A" else (self._MB, R.omB)
        P = G * self._clip_in(x)[:, None, :] + off
        return _sat(P, rail).reshape(P.shape[0], -1)

    def _row_sums(self, bank, P):
        """``Σ_j g_ij P_ij`` of a bank's products ``P`` (B, k·k) through its summer's input gains, V."""
        k = self.k
        gs = self.real.gsA if bank == "A" else self.real.gsB
        return (gs * P.reshape(P.shape[0], k, k)).sum(axis=2)

    def _bank_sum(self, bank, m):
        """Σ1 / Σ4 target from the multiplier outputs: ``m`` (B, k·k) per product, or their
        row sums (B, k) through the summer's gains; V."""
        R, rail = self.real, self.real.spec.rail
        o, has = (R.o1, R.hasMd) if bank == "A" else (R.o4, R.hasMTe)
        y = self._row_sums(bank, m) if m.shape[1] != self.k else m
        return _sat(y + o, rail) * has

    def _s(self, v, Md):
        g2 = self.real.g2
        return _sat(g2[..., 0] * v - g2[..., 1] * Md - g2[..., 2] * self.p_v + self.real.o2,
                    self.real.spec.rail)

    def _g(self, s):
        return _soft_clip(s, self.lo_v, self.hi_v, self.real.spec.lim_knee)

    def _overdrive(self, s):
        """How far the limiter input lies beyond its thresholds (hard), V."""
        return s - np.minimum(np.maximum(s, self.lo_v), self.hi_v)

    def _e(self, g, v):
        g3 = self.real.g3
        return _sat(g3[..., 0] * g - g3[..., 1] * v + self.real.o3, self.real.spec.rail)

    def _r(self, e, MTe):
        g5 = self.real.g5
        return _sat(g5[..., 0] * e + g5[..., 1] * MTe + self.real.o5, self.real.spec.rail)

    def nets_algebraic(self, v) -> dict:
        """All nets (V) when every component responds instantly, at integrator outputs ``v``."""
        Md = self._multA(v)
        s = self._s(v, Md)
        g = self._g(s)
        e = self._e(g, v)
        MTe = self._multB(e)
        r = self._r(e, MTe)
        return {"d": v, "Md": Md, "s": s, "g": g, "e": e, "MTe": MTe, "r": r}

    def _chain(self, y, ha=None, rest=False):
        """Walk the signal chain at state ``y`` (B, n_states) with the integrators fixed.

        Returns ``(Y, F, nets, ri)``: ``Y`` the lag states used (``y``'s own; with ``ha``,
        the exact solution of the implicit stage ``Y = y + ha·f_I(Y)``; with ``rest``, every
        lag at its target), ``F`` the lags' ``λ ẋ`` (B, n_states, zero on the integrators),
        the nets (V) and the integrators' input ``ri`` (``r`` behind the op-amp pole). At fixed ``d`` the lags form the feed-forward chain
        mA → Md → s → q → e → mB → MTe → r → ri, so each is solved with its target known.
        """
        k = self.k
        v = y[:, :k]
        Y = y.copy() if (ha is not None or rest) else y
        F = np.zeros_like(y)
        taus = self._tau_lags
        if ha is not None:  # one h·γ per step: the step's stages share the weights
            cached = getattr(self, "_lag_weights", None)
            if cached is None or cached[0] != ha:
                pos_all = taus > 0
                self._lag_weights = cached = (ha, np.where(pos_all, 1.0 / (1.0 + ha / np.where(pos_all, taus, 1.0)),
                                                           0.0))
            weights = cached[1]

        geom = self.__dict__.setdefault("_lag_geometry", {})  # per block: constant for the model

        def lag(sl, tgt, sr=np.inf):
            z = y[:, sl]
            lsl = slice(sl.start - k, sl.stop - k)
            g = geom.get((sl.start, sl.stop))
            if g is None:
                tau = taus[:, lsl]
                pos = tau > 0
                g = geom[(sl.start, sl.stop)] = (pos, np.where(pos, tau, 1.0), bool(pos.all()))
            pos, tp, every = g  # every lag of the block has a pole: np.where(pos, a, b) is a
            if rest:
                x = tgt
            elif ha is None:
                x = z if every else np.where(pos, z, tgt)
            else:
                x = tgt + (z - tgt) * weights[:, lsl]
                if np.isfinite(sr):  # the slew limit binds: x moves at ±sr
                    step = ha * sr
                    x = np.where(np.abs(x - z) > step, z + np.sign(tgt - z) * step, x)
                if not every:
                    x = np.where(pos, x, tgt)
            if Y is not y:
                Y[:, sl] = x
            rate = (tgt - x) / tp if every else np.where(pos, (tgt - x) / tp, 0.0)
            if np.isfinite(sr):
                rate = np.clip(rate, -sr, sr)
            F[:, sl] = rate
            return x

        bl = self._blocks
        sumsl = bl.get("sum")

        def summer(i, tgt):
            if sumsl is None:
                return tgt
            a = sumsl.start + i * k
            return lag(slice(a, a + k), tgt)

        def bank_target(bank, x):
            """Σ1's / Σ4's target: the bank's products of ``x``, through their poles if any."""
            if "m" + bank not in bl:
                return self._multA(x) if bank == "A" else self._multB(x)
            P = self._products(bank, x)
            m = lag(bl["m" + bank], P if self._per_product else self._row_sums(bank, P), self._srM)
            return self._bank_sum(bank, m)

        Md = summer(0, bank_target("A", v))
        s = summer(1, self._s(v, Md))
        if "q" in bl:
            q = lag(bl["q"], self._overdrive(s))
            g = self._g(s + q)
        else:
            g = self._g(s)
        e = summer(2, self._e(g, v))
        MTe = summer(3, bank_target("B", e))
        r = summer(4, self._r(e, MTe))
        ri = lag(bl["ri"], r) if "ri" in bl else r
        nets = {"d": v, "Md": Md, "s": s, "g": g, "e": e, "MTe": MTe, "r": r}
        return Y, F, nets, ri

    def nets(self, y) -> dict:
        """All nets (V) at state ``y`` (B, n_states)."""
        if not self._lags:
            return self.nets_algebraic(y[:, :self.k])
        return self._chain(y)[2]

    def _integrator(self, v, r):
        R = self.real
        dv = r + R.oI
        if np.isfinite(self._A0):
            dv = dv - v / self._A0
        dv = dv / R.lam_ratio
        if np.isfinite(self._sr):
            dv = np.clip(dv, -self._sr, self._sr)
        rail = R.spec.rail
        if np.isfinite(rail):
            dv = np.where(((v >= rail) & (dv > 0)) | ((v <= -rail) & (dv < 0)), 0.0, dv)
        return dv

    def rhs(self, y) -> np.ndarray:
        """``λ ẏ`` at state ``y`` (B, n_states), V per λ."""
        k = self.k
        v = y[:, :k]
        if not self._lags:
            return self._integrator(v, self.nets_algebraic(v)["r"])
        _, F, _, ri = self._chain(y)
        F[:, :k] = self._integrator(v, ri)
        return F

    # ----------------------------------------------- IMEX split (ode.SplitODE)
    def split(self, y):
        """``(f_E, f_I)`` with ``f_E + f_I = rhs(y)``: the integrators (explicit part) and
        the lags (stiff part), each zero on the other's states."""
        k = self.k
        f = self.rhs(y)
        fE = np.zeros_like(f)
        fE[:, :k] = f[:, :k]
        f[:, :k] = 0.0
        return fE, f

    def solve_stage(self, Z, ha):
        """Solve the implicit stage ``Y = Z + ha·f_I(Y)`` exactly (ode.SplitODE).

        At fixed integrator outputs ``v = Z_v`` the lags form a feed-forward chain (see
        :meth:`_chain`); in that order each ``τ ẋ = target − x`` with its target already
        known is a scalar linear equation: ``x = target + (z − target)·w``,
        ``w = 1/(1 + ha/τ)`` (``x = target`` where τ = 0), and where a slew limit binds
        ``x = z ± ha·SR``. Returns ``(Y, f_E(Y), f_I(Y))``.
        """
        k = self.k
        Y, _, _, ri = self._chain(Z, ha=ha)
        fE = np.zeros_like(Z)
        fE[:, :k] = self._integrator(Z[:, :k], ri)
        fI = (Y - Z) * (1.0 / ha)
        fI[:, :k] = 0.0
        return Y, fE, fI

    def quiescence(self, y, f=None) -> np.ndarray:
        """How far from rest each instance is (B,), V: ``‖λ ḋ‖₂`` over the integrators
        and the lags' ``τ ẋ = target − x`` — so that an input change still held back by a
        pole is not taken for rest. ``f = rhs(y)`` if given."""
        f = self.rhs(y) if f is None else f
        k = self.k
        fk = f[:, :k]
        q = np.einsum("bi,bi->b", fk, fk)
        if f.shape[1] > k:
            lag = self._tau_lags * f[:, k:]
            if self._per_product:  # the products count by the motion their summer sees: the row sums
                parts = [lag[:, :self._blocks["mA"].start - k]]
                for bank in ("A", "B"):
                    sl = self._blocks["m" + bank]
                    parts.append(self._row_sums(bank, lag[:, sl.start - k:sl.stop - k]))
                lag = np.concatenate(parts, axis=1)
            q = q + np.einsum("bi,bi->b", lag, lag)
        return np.sqrt(q)

    def clipped_at_rest(self, y, b: int = 0) -> list:
        """Nets of board ``b`` held at the rails in state ``y`` (B, n_states): names, 1-based.

        A settled circuit with such a net is at rest only because a component clips: its
        output is an equilibrium of the clipped circuit, not the LVI's solution. Checked:
        integrator outputs ``d``, the summer outputs ``Md, s, e, MTe, r`` and the
        multiplier products ``mA, mB``. Not counted: limiter outputs ``g`` (clipping is
        their job) and a limiter input ``s`` clipped beyond a threshold that lies inside
        the rails (the limiter's output is that threshold either way).
        """
        rail = self.real.spec.rail
        if not np.isfinite(rail):
            return []
        top = rail * (1.0 - 1e-9)
        y = np.asarray(y, dtype=float)[b:b + 1]
        one = self if self.B == 1 else CircuitModel(self.board.instance(b))
        nets = one.nets(y)
        knee = 10.0 * self.real.spec.lim_knee
        out = []
        for role in STATE_ROLES:
            x = nets[role][0]
            hit = np.abs(x) >= top
            if role == "s":
                inside_hi = one.hi_v[0] < top - knee
                inside_lo = one.lo_v[0] > -top + knee
                hit &= ~(((x > 0) & inside_hi) | ((x < 0) & inside_lo))
            out += [f"{role}[{i + 1}]" for i in np.flatnonzero(hit)]
        R = one.real
        for role, G, off, mask, x in (("mA", one._MA[0], R.omA[0], R.maskA, nets["d"][0]),
                                      ("mB", one._MB[0], R.omB[0], R.maskB, nets["e"][0])):
            P = G * one._clip_in(x)[None, :] + off
            out += [f"{role}[{i + 1},{j + 1}]" for i, j in np.argwhere((np.abs(P) >= top) & mask)]
        return out

    def saturated_at_rest(self, y, boards=None) -> np.ndarray:
        """``(B,)`` bool: board ``b`` has a net held at the rails in state ``y`` (B, n_states),
        i.e. :meth:`clipped_at_rest` ``(y, b)`` is not empty — for all boards in one batched
        evaluation. ``boards`` (bool (B,), optional) limits the check to those boards (the
        others are False)."""
        B = self.B
        out = np.zeros(B, dtype=bool)
        rail = self.real.spec.rail
        sel = np.ones(B, dtype=bool) if boards is None else np.asarray(boards, dtype=bool).reshape(B)
        if not np.isfinite(rail) or not sel.any():
            return out
        top = rail * (1.0 - 1e-9)
        y = np.asarray(y, dtype=float)
        nets = self.nets(y)
        knee = 10.0 * self.real.spec.lim_knee
        for role in STATE_ROLES:
            x = nets[role]
            hit = np.abs(x) >= top
            if role == "s":
                inside_hi = self.hi_v < top - knee
                inside_lo = self.lo_v > -top + knee
                hit &= ~(((x > 0) & inside_hi) | ((x < 0) & inside_lo))
            out |= hit.any(axis=1)
        R = self.real
        for G, off, mask, x in ((self._MA, R.omA, R.maskA, nets["d"]), (self._MB, R.omB, R.maskB, nets["e"])):
            P = G * self._clip_in(x)[:, None, :] + off
            out |= ((np.abs(P) >= top) & mask[None]).any(axis=(1, 2))
        return out & sel

    def clamp(self, y) -> np.ndarray:
        """Keep integrator outputs within the rails (applied after each step)."""
        rail = self.real.spec.rail
        if np.isfinite(rail):
            y[:, :self.k] = np.clip(y[:, :self.k], -rail, rail)
        return y

    def headroom(self, ys, b: int = 0) -> Headroom:
        """Peaks and saturated nets over recorded states ``ys`` (T, B, n_states) of instance ``b``."""
        rail = self.real.spec.rail
        one = self if self.B == 1 else CircuitModel(self.board.instance(b))
        Y = np.asarray(ys)[:, b, :]
        nets = one.nets(Y)  # the T states as a batch of one board
        peaks, sat = {}, []
        for role, val in nets.items():
            a = np.max(np.abs(val), axis=0)
            peaks[role] = float(a.max())
            if np.isfinite(rail):
                sat += [f"{role}[{i + 1}]" for i in np.flatnonzero(a >= rail * (1 - 1e-9))]
        # multiplier outputs mA[i,j] = (1+ε) M_ij d_j + o and mB[i,j] = (1+ε) M_ji e_j + o,
        # in chunks of time points to bound the memory (T × k × k)
        R = one.real
        for role, G, off, x in (("mA", one._MA[0], R.omA[0], nets["d"]), ("mB", one._MB[0], R.omB[0], nets["e"])):
            peak = np.zeros(G.shape)
            step = max(1, 2_000_000 // max(G.size, 1))
            for t0 in range(0, x.shape[0], step):
                P = G[None] * x[t0:t0 + step, None, :] + off[None]
                peak = np.maximum(peak, np.max(np.abs(P), axis=0))
            mask = R.maskA if role == "mA" else R.maskB
            peaks[role] = float(peak[mask].max()) if mask.any() else 0.0
            if np.isfinite(rail):
                sat += [f"{role}[{i + 1},{j + 1}]" for i, j in np.argwhere((peak >= rail * (1 - 1e-9)) & mask)]
        return Headroom(rail=rail, peaks=peaks, saturated=sat)


def program(real, lvi: LVI | None = None, kappa: float | None = None) -> CircuitModel:
    """The numpy model of a board.

    ``program(board)`` runs a :class:`~pdnn_circuit.circuit.board.Board` as it is;
    ``program(board, lvi, kappa)`` re-programs it (:meth:`Board.programmed`);
    ``program(real, lvi, kappa)`` programs drawn boards (a
    :class:`~pdnn_circuit.circuit.realization.Realization`) without their netlist — the
    model needs only the arrays.
    """
    if isinstance(real, Board):
        board = real if lvi is None and kappa is None else real.programmed(
            real.lvi if lvi is None else lvi, kappa)
    else:
        if lvi is None or kappa is None:
            raise ValueError("program: a Realization needs the lvi and kappa to program it with")
        if real.k != lvi.k:
            raise ValueError(f"lvi: has k = {lvi.k}, the circuit has {real.k} neurons")
        board = Board(netlist=None, real=real, lvi=lvi, kappa=float(kappa))
    return CircuitModel(board)


@dataclass
class ModelRun:
    """A circuit transient: problem-unit outputs per instance and what the ODE did."""

    d: np.ndarray            # (B, k) final integrator outputs, problem units
    settle_time: np.ndarray  # (B,) circuit seconds to quiescence (nan: not settled)
    status: str
    message: str
    t_reached: float         # circuit seconds
    steps: int
    nfev: int
    t: np.ndarray | None = None     # (T,) circuit seconds
    ys: np.ndarray | None = None    # (T, B, n_states) volts
    qs: np.ndarray | None = None    # (T, B) quiescence ‖λ ḋ‖₂, problem units
    rejected: int = 0               # rejected ODE steps (``steps`` counts the accepted ones)
    instability: "Instability | None" = None  # why the run ended ``unstable`` (circuit.stability)
    instabilities: list | None = None  # (B,) each board's Instability or None, when watched

    def convergence_rate(self, b: int = 0, tol: float | None = None) -> float:
        """Fitted exponential decay rate α (1/s) of the quiescence measure of instance b.

        Least squares of ``log q(t)`` against circuit time over the tail of the recorded
        run where ``q`` lies between 10 % of its start and the floor ``tol`` (Theorem 1:
        the decay is exponential after a transient). ``nan`` when too few points.
        """
        if self.qs is None:
            raise ValueError("record: the run was not recorded")
        q = self.qs[:, b]
        t = self.t
        top = RATE_FIT_TOP * np.max(q)
        floor = 0.0 if tol is None else tol
        sel = (q < top) & (q > floor) & (t > 0)
        if np.count_nonzero(sel) < RATE_FIT_MIN_POINTS:
            return float("nan")
        slope = np.polyfit(t[sel], np.log(q[sel]), 1)[0]
        return float(-slope)


RATE_FIT_TOP = 0.1
"""The convergence-rate fit (:meth:`ModelRun.convergence_rate`, and the FMU's and kernel's
``convergence_rate`` through ``pdnn_constants.h``) uses the points below this fraction of
the peak quiescence ..."""
RATE_FIT_MIN_POINTS = 4
"""... and gives ``nan`` with fewer points than this."""

INTEGRATORS = ("auto", "dopri5", "ark")
POLE_ATOL_FRACTION = 0.01
POLE_ATOL_MOTION = 1e-4
"""With the IMEX pair, the absolute local error allowed on a summer output per step:
``POLE_ATOL_FRACTION·tol·κ + POLE_ATOL_MOTION·q`` (V), ``q`` the quiescence measure at the
start of the step — tight where settling is decided, looser while the circuit moves fast.
Measured (once, during development) on four paper-circle QPs — the built-in example and
three of the benchmark's robot states — on the typical board (seed 0) against a 0.002 λ-step
DOPRI5 reference (the comparison ``tests/core/test_ark.py`` makes on the built-in example):
settle times within 0.7 %, integrator outputs within 2.5 µV, summer outputs within 70 µV
after the first 0.2 λ, with 126–202 accepted steps (motion term 1e-5:
158–230 steps, the same accuracy; no motion term: 280–410; summer outputs left
uncontrolled: settle times up to 2.5 % off). Defined here only: the compiled core reads both
from the generated header ``pdnn_constants.h`` (:mod:`pdnn_circuit.native.constants`)."""


def run_model(model: CircuitModel, *, tol: float, t_max: float, d0=None, max_steps=200_000,
              max_wall=60.0, record=False, stop_on_settle=True, integrator="auto", watch=True) -> ModelRun:
    """Run a programmed circuit from ``d0`` until quiescent (or ``t_max`` circuit seconds).

    Quiescent: ``‖λḋ‖₂ ≤ tol·ς·κ`` (V) over the integrators and the summer poles' lags,
    ``ς`` the problem's :attr:`~pdnn_circuit.core.lvi.LVI.settle_scale`.

    ``watch``: with ``True`` an :class:`~pdnn_circuit.circuit.stability.InstabilityWatch`
    observes every accepted step and ends a run that will not settle (a growing mode, a
    limit cycle, a divergence) with status ``"unstable"`` and the
    :class:`~pdnn_circuit.circuit.stability.Instability` on the result (``instability``);
    ``"report"`` only records the verdict and runs on (a transient wanted to its end), as
    does ``True`` on a run that does not stop on settling (``stop_on_settle=False``);
    ``False`` runs to quiescence or a budget unwatched.

    ``integrator``: ``"dopri5"`` (explicit), ``"ark"`` (IMEX: the lags — summer, multiplier
    and integrator op-amp poles, limiter recovery — implicit, see :mod:`pdnn_circuit.core.ode`)
    or ``"auto"`` — ``"ark"`` when the board has lags.
    """
    if integrator not in INTEGRATORS:
        raise ValueError(f"integrator: expected one of {', '.join(INTEGRATORS)}, got {integrator!r}")
    if integrator == "ark" and not model._lags:
        raise ValueError("integrator: 'ark' needs lags (a finite summer.gbw, integrator.gbw or "
                         "multiplier.bandwidth, or limiter.recovery > 0); this board has none, use 'auto' or 'dopri5'")
    use_ark = model._lags and integrator in ("auto", "ark")
    lam = model.real.spec.lam
    y0 = model.initial_state(d0)
    tol = tol * model.lvi.settle_scale  # the settling threshold (pdnn: ‖λḋ‖₂ ≤ tol·ς)
    settle_v = tol * model.kappa
    from pdnn_circuit.core.ideal import local_error_tol

    etol = local_error_tol(tol, model.lvi)  # relative to tol: see pdnn.local_error_tol
    rtol, atol = etol, etol * model.kappa
    if use_ark:
        # the lag states (stiff, damped by the L-stable stages) enter λḋ and the lags of
        # the quiescence measure directly: hold each, per step, to POLE_ATOL_FRACTION of the
        # quiescence threshold plus POLE_ATOL_MOTION of the present quiescence (V)
        k, n = model.k, model.n_states
        pole = np.arange(n) >= k
        rtol = np.where(pole, 0.0, etol)
        atol = np.where(pole, POLE_ATOL_FRACTION * settle_v, etol * model.kappa)
        atol_q = np.where(pole, POLE_ATOL_MOTION, 0.0)
    monitor, seen = None, []
    if watch:
        from pdnn_circuit.circuit.stability import InstabilityWatch

        w = InstabilityWatch(model, tol=tol / model.lvi.settle_scale, deadline=time.perf_counter() + max_wall)
        k_ = model.k
        inv_kappa = 1.0 / model.kappa

        def monitor(t, y, q):
            if seen:
                return None
            # the integrator outputs (for a limit cycle's frequency) of one board only: a batch
            # would store B·k values per step
            inst = w.observe(t * lam, q * inv_kappa, y[:, :k_] * inv_kappa if model.B == 1 else None)
            if inst is None:
                return None
            seen.append(inst)
            return inst.message if stop_on_settle and watch != "report" else None
    run = integrate(model.rhs, y0, t_end=t_max / lam, settle_tol=settle_v, rtol=rtol,
                    atol=atol, quiet=model.quiescence, max_steps=max_steps, max_wall=max_wall, record=record,
                    stop_on_settle=stop_on_settle, post_step=model.clamp, split=model if use_ark else None,
                    atol_q=atol_q if use_ark else None, err_weights=model.error_weights, monitor=monitor)
    d = run.y[:, :model.k] / model.kappa
    return ModelRun(d=d, settle_time=run.settle_time * lam, status=run.status, message=run.message,
                    t_reached=run.t * lam, steps=run.steps, nfev=run.nfev, rejected=run.rejected,
                    t=np.asarray(run.ts) * lam if record else None,
                    ys=np.asarray(run.ys) if record else None,
                    qs=np.asarray(run.qs) / model.kappa if record else None,
                    instability=seen[0] if seen else None,
                    instabilities=list(w.verdicts) if watch else None)


def prepare(qp_or_lvi, circuit, *, seed=0, sparse=False, batch=1, lam=None, programming="scaled") -> Board:
    """The lowered board of a problem: :func:`pdnn_circuit.circuit.board.lower`.

    Returns
    -------
    Board — ``.netlist``, ``.real`` (``batch`` drawn boards), ``.kappa`` (V/unit),
    ``.peaks`` (the ideal run's net peaks behind an auto scale, or None), ``.lvi``.
    """
    return lower(qp_or_lvi, circuit, seed=seed, sparse=sparse, batch=batch, lam=lam, programming=programming)


@dataclass
class PoleStability:
    """Small-signal stability of a board with lags (poles) at its own equilibrium.

    ``rate`` is the largest real part of the eigenvalues of the circuit's Jacobian (1/λ;
    > 0: the equilibrium is unstable and the circuit oscillates or drifts away), ``freq``
    the frequency of that mode (Hz, 0 for a real one), ``d_eq`` the equilibrium (problem
    units) — the same board without lags, solved to 1e-9 (lags do not move an
    equilibrium: at rest every lag equals its target).
    """

    rate: float
    freq: float
    d_eq: np.ndarray

    @property
    def stable(self) -> bool:
        return self.rate < 0

    def to_dict(self) -> dict:
        return {"max_real_part_per_lambda": self.rate, "frequency_Hz": self.freq, "stable": self.stable}


def board_jacobian(model: CircuitModel, d_eq, eps: float = 1e-7) -> np.ndarray:
    """Jacobian of ``λ ẏ`` of a one-board circuit at its equilibrium ``d_eq`` (problem units),
    1/λ, over the states that move (the integrators and every lag with τ > 0): forward
    differences of ``rhs`` with relative step ``eps``. A board with a multiplier slew limit
    is linearised without it (at rest no slew limit binds), its multipliers held as row sums
    (see :func:`pole_stability`)."""
    if model.B != 1:
        raise ValueError("model: expected one board")
    if model.per_product:
        model = model.without_slew()
    y0 = model.initial_state(np.asarray(d_eq, dtype=float).reshape(model.k))
    f0 = model.rhs(y0)[0]
    moving = np.concatenate([np.ones(model.k, dtype=bool), model.lag_taus[0] > 0])
    idx = np.flatnonzero(moving)
    J = np.empty((idx.size, idx.size))
    # the perturbed states as a batch of the one board (its arrays broadcast), in chunks
    # that bound the memory (chunk × n_states)
    chunk = max(1, 4_000_000 // max(y0.shape[1], 1))
    for c0 in range(0, idx.size, chunk):
        cols = idx[c0:c0 + chunk]
        Y = np.repeat(y0, cols.size, axis=0)
        h = eps * np.maximum(1.0, np.abs(y0[0, cols]))
        Y[np.arange(cols.size), cols] += h
        J[:, c0:c0 + cols.size] = ((model.rhs(Y)[:, idx] - f0[idx]) / h[:, None]).T
    return J


def pole_stability(model: CircuitModel, t_max: float = 1e5, eps: float = 1e-7,
                   max_wall: float = 60.0, d_eq=None, runner=None) -> PoleStability:
    """Linearise a one-board circuit with lags at its equilibrium (see
    :class:`PoleStability`): forward differences of ``rhs`` (relative step ``eps``) over the
    states that move (integrators, and every summer, multiplier and integrator op-amp pole
    and limiter recovery state with τ > 0), then their eigenvalues.

    ``d_eq``: the equilibrium (problem units) when it is known, e.g. a settled sample;
    otherwise it is found by a run of the board without lags. With ``d_eq`` a board without
    lags is linearised too (its integrators only).

    ``t_max``: budget of the pole-free run that finds the equilibrium, units of λ;
    ``max_wall``: its wall-time budget, s; ``runner``: what runs it (a callable with
    :func:`run_model`'s signature, e.g. an engine of :mod:`pdnn_circuit.native.engine`;
    default :func:`run_model`).
    """
    if model.B != 1 or (not model._lags and d_eq is None):
        raise ValueError("model: expected one board with lags (a finite summer.gbw, integrator.gbw or "
                         "multiplier.bandwidth, or limiter.recovery > 0), or its equilibrium d_eq")
    real = model.real
    if d_eq is None:
        still = CircuitModel(model.board.with_boards(realize_like(real, **NO_LAGS)))
        run = (runner or run_model)(still, tol=1e-9, t_max=t_max * real.spec.lam, max_wall=max_wall)
        if run.status != "settled":
            raise ValueError(f"model: the board without lags does not settle either ({run.message})")
        d_eq = run.d[0]
    d_eq = np.asarray(d_eq, dtype=float).reshape(model.k)
    J = board_jacobian(model, d_eq, eps=eps)
    ev = np.linalg.eigvals(J)
    if model.per_product:
        # the product combinations no summer sees decay alone at −1/τ_m
        ev = np.append(ev, -1.0 / model._tM)
    top = ev[np.argmax(ev.real)]
    return PoleStability(rate=float(top.real), freq=float(abs(top.imag)) / (2 * np.pi * real.spec.lam),
                         d_eq=d_eq)


def saturation_message(clipped, spec, lvi: LVI, kappa: float) -> str:
    """What a ``saturated`` verdict says: the clipped nets and the scale that would fit."""
    names = ", ".join(clipped[:8]) + (f" and {len(clipped) - 8} more" if len(clipped) > 8 else "")
    msg = (f"settled with {len(clipped)} net(s) held at the ±{spec.rail:g} V rails ({names}): the output is "
           "the clipped circuit's rest point, not the QP's solution")
    try:
        fit, _ = choose_scale(lvi, spec.rail, spec.headroom)
    except Exception:  # the advice is optional; the verdict stands without it
        return msg
    if kappa > fit * (1 + 1e-9):
        msg += (f"; a signal scale ≤ {fit:.3g} V/unit (signals.scale, or \"auto\") keeps the ideal circuit's "
                f"nets within {spec.headroom:g}·rail (now {kappa:.3g} V/unit)")
    else:
        msg += (f"; the scale {kappa:.3g} V/unit already fits the ideal circuit's nets, so the board's "
                "non-idealities (offsets, finite gain) drive them to the rails")
    return msg


def solve_circuit(qp: QP, circuit, *, lam=None, tol=1e-6, seed=0, d0=None, t_max=None,
                  max_steps=200_000, max_wall=60.0, record=False, sparse=False, wall0=None,
                  programming="scaled", runner=None):
    """Solve a QP on the emulated netlist with a circuit specification (see ``solve``).

    ``programming``: see :func:`~pdnn_circuit.circuit.board.lower`; ``tol`` and ``d0`` are in
    the problem's units, the output is unscaled (:meth:`~pdnn_circuit.circuit.board.Board.unscale`).
    ``runner``: what runs the board, a callable with :func:`run_model`'s signature (an
    engine of :mod:`pdnn_circuit.native.engine`); default :func:`run_model`, the numpy model."""
    from pdnn_circuit.core.ideal import DEFAULT_T_MAX_LAMBDA, finish_solution

    wall0 = time.perf_counter() if wall0 is None else wall0
    spec = get_spec(circuit)
    board = lower(qp, spec, seed=seed, sparse=sparse, lam=lam, programming=programming)
    net, spec, kappa = board.netlist, board.spec, board.kappa
    model = CircuitModel(board)
    t_max = DEFAULT_T_MAX_LAMBDA * spec.lam if t_max is None else t_max
    runner = runner or run_model
    run = runner(model, tol=board.quiescence_tol(tol), t_max=t_max,
                    d0=None if d0 is None else board.scale(np.asarray(d0, dtype=float)),
                    max_steps=max_steps, max_wall=max_wall, record=True)
    status = {"settled": "solved", "unstable": "unstable"}.get(run.status, "not_settled")
    head = model.headroom(run.ys)
    clipped = model.clipped_at_rest(run.ys[-1]) if status == "solved" else []
    if clipped:
        status = "saturated"
        message = saturation_message(clipped, spec, net.lvi, kappa)
    elif status == "solved":
        message = f"quiescent (‖λ ḋ‖₂ ≤ {tol:g}·ς units) at t/λ = {run.t_reached / spec.lam:.6g}"
    elif status == "unstable":
        message = run.instability.message
    else:
        message = f"{run.status}: {run.message.replace('t = ', 't/λ = ')}"
    extra = {"kappa_V_per_unit": kappa, "headroom": head.to_dict(), "sparse": sparse,
             "seed": seed, "components": net.counts(), "t_reached_s": run.t_reached,
             "clipped_at_rest": clipped, "settle_threshold": tol * board.problem.settle_scale,
             "programming": board.programming, "max_abs_weight": board.max_abs_weight}
    if run.instability is not None:
        extra["instability"] = run.instability.to_dict()
        if run.instability.kind == "linearised mode":  # the watch's linearisation is pole_stability's
            extra["pole_stability"] = {"max_real_part_per_lambda": run.instability.rate_per_lambda,
                                       "frequency_Hz": run.instability.frequency_Hz, "stable": False}
    if status == "not_settled" and model._lags:  # did the poles destabilise the loop?
        try:
            # within what is left of the solve's wall-time budget
            stab = pole_stability(model, max_wall=max(0.0, max_wall - (time.perf_counter() - wall0)), runner=runner)
        except ValueError:
            stab = None
        if stab is not None:
            extra["pole_stability"] = stab.to_dict()
            if not stab.stable:
                message += (f"; the board's equilibrium is unstable with its poles (a mode grows at "
                            f"{stab.rate:.3g}/λ, {stab.freq / 1e6:.3g} MHz: docs/circuit-model.md, 'Finite bandwidth can make the "
                            "circuit oscillate') — a larger λ (pdnn-circuit design), the sparse netlist (faster poles) or "
                            "faster parts may settle")
    return finish_solution(qp, board.unscale(run.d[0]), status, message,
                           float(run.settle_time[0]) if status in ("solved", "saturated") else np.nan,
                           spec.lam, wall0,
                           circuit=spec.name, steps=run.steps, nfev=run.nfev,
                           t=run.t if record else None,
                           trajectory=board.unscale(run.ys[:, 0, :model.k] / kappa) if record else None,
                           extra=extra)

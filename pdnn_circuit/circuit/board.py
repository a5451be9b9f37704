"""The lowered board: one description of a programmed circuit that every renderer reads.

A :class:`Board` is a problem lowered onto the circuit of Fig. 1: the netlist (each
component with its role, bank and index as fields), the sampled component values of
``B`` physical boards (a :class:`~pdnn_circuit.circuit.realization.Realization`), the
LVI the board is programmed with (``M, p, lo, hi``, problem units), the signal scale κ
and what the scale was chosen from. From these it derives, once, the programmed values
in volts that the numpy model (:class:`~pdnn_circuit.circuit.emulator.CircuitModel`), the
FMU's board resource (:func:`pdnn_circuit.native.header.board_resource`), the Modelica writer and
the SPICE writer all use: sources ``κ p``, thresholds ``κ lo + δ``, the multipliers'
``(1 + ε) M`` and the summers' folded gains and offsets.

:func:`lower` is the one function that turns a QP or an LVI into a board; the methods
:meth:`Board.programmed`, :meth:`Board.with_boards` and :meth:`Board.instance` give the
same board re-programmed, with other drawn boards, or one board of a batch.

Data path: QP → LVI (:meth:`~pdnn_circuit.core.qp.QP.to_lvi`) → netlist
(:func:`~pdnn_circuit.circuit.netlist.build_netlist`) → drawn values
(:func:`~pdnn_circuit.circuit.realization.realize`) → scale
(:func:`~pdnn_circuit.circuit.scaling.choose_scale`) → :class:`Board` → numpy model, C,
Modelica, SPICE.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import cached_property

import numpy as np

from pdnn_circuit.circuit.netlist import Component, Netlist, build_netlist
from pdnn_circuit.circuit.realization import Realization, realize
from pdnn_circuit.circuit.roles import BANK_SUMMER, SUMMER_INPUTS, SUMMER_ROLES
from pdnn_circuit.circuit.scaling import choose_scale
from pdnn_circuit.circuit.spec import CircuitSpec, get_spec
from pdnn_circuit.core.lvi import LVI
from pdnn_circuit.core.precondition import Equilibrated, equilibrate
from pdnn_circuit.core.qp import QP

__all__ = ["Board", "lower", "quantise_weights", "time_constant", "PROGRAMMINGS"]

PROGRAMMINGS = ("scaled", "raw")
"""How :func:`lower` programs a problem: ``"scaled"`` (the equilibrated LVI, every weight
within the multipliers' range; the default) or ``"raw"`` (the LVI as posed)."""


def quantise_weights(M, spec: CircuitSpec) -> np.ndarray:
    """The weights a board's multipliers realise for programmed weights ``M``.

    With ``multiplier.bits`` finite, each weight is rounded to the code grid
    ``q·rint(M/q)``, ``q = range / 2^(bits−1)`` (bipolar codes, sign included; ``rint``
    rounds half to even, as C's ``rint``); with ``bits = inf`` the weights are exact.
    """
    M = np.asarray(M, dtype=float)
    if not np.isfinite(spec.mul_bits):
        return M
    q = np.ldexp(spec.mul_range, 1 - int(spec.mul_bits))
    return np.rint(M / q) * q


def time_constant(freq_hz: float, lam: float) -> float:
    """A first-order pole ``τ = 1/(2π f)`` in units of ``λ`` (0 for ``f = inf``: no pole)."""
    return 0.0 if not np.isfinite(freq_hz) else 1.0 / (2 * np.pi * freq_hz) / lam


@dataclass(frozen=True, eq=False)
class Board:
    """A programmed circuit: structure, drawn component values, inputs and scale.

    The fields are fixed at construction; the derived arrays (volts) are computed on first
    use and cached. Arrays of per-board values lead with the board axis ``B``.

    Attributes
    ----------
    netlist : Netlist or None
        The components (each with ``kind``, ``role``, ``bank``, ``index`` and its input
        nets) and the multiplier masks. ``None`` only for a board programmed from a
        realisation alone (:func:`pdnn_circuit.circuit.emulator.program`), which the
        numpy model can run but the renderers cannot draw.
    real : Realization
        The sampled values of ``B`` boards: multiplier gain factors and offsets (V),
        summer input gains, output offsets (V) and poles (units of λ), limiter threshold
        errors (V), each integrator's λ_i/λ and input offset (V), the unit draws ξ, the
        spec and the seed.
    lvi : LVI
        The programmed problem (``M, p, lo, hi``), problem units.
    kappa : float
        Signal scale, V per problem unit.
    peaks : dict or None
        With ``scale = "auto"`` and finite rails: the ideal circuit's peak |value| per
        net family (problem units) that κ was chosen from (κ = headroom·rail / max peak).
    equilibration : Equilibrated or None
        With programming ``"scaled"``: the problem as posed and the map ``d = T d̃`` of
        the circuit's state back to it (``lvi`` is then the equilibrated LVI, ``M̃ = c T M T``);
        ``None``: the problem is programmed raw. Read it through :attr:`programming`,
        :attr:`problem`, :meth:`unscale`, :meth:`scale` and :meth:`quiescence_tol`.

    Derived (cached)
    ----------------
    p_v : (k,) — programmed sources ``κ p``, V
    lo_v, hi_v : (B, k) — realised thresholds ``κ lo + δ_lo``, ``κ hi + δ_hi``, V (with
        finite rails an infinite threshold is the rail)
    W : (k, k) — the weights the multipliers realise (:func:`quantise_weights` of ``M``)
    MA, MB : (B, k, k) — multiplier gain × weight of bank A (``(1 + ε) W_ij``) and B
        (``(1 + ε) W_ji``), 0 where the multiplier does not exist
    GA, GB : (B, k, k) — the same through Σ1's / Σ4's input gains
    cA, cB : (B, k) — Σ1's / Σ4's constant term (its gains × the multiplier offsets +
        its output offset), V
    maxMA, maxMB : (B, k) — per neuron, ``max_j |MA_ij|`` and ``max_j |MB_ij|``
    """

    netlist: Netlist | None
    real: Realization
    lvi: LVI
    kappa: float
    peaks: dict | None = None
    equilibration: Equilibrated | None = None

    def __post_init__(self):
        if not isinstance(self.real, Realization):
            raise TypeError(f"real: expected a Realization, got {type(self.real).__name__}")
        if not isinstance(self.lvi, LVI):
            raise TypeError(f"lvi: expected an LVI, got {type(self.lvi).__name__}")
        if self.real.k != self.lvi.k:
            raise ValueError(f"lvi: has k = {self.lvi.k}, the circuit has {self.real.k} neurons")
        if self.netlist is not None and self.netlist.k != self.real.k:
            raise ValueError(f"netlist: has k = {self.netlist.k}, the realisation has {self.real.k}")
        object.__setattr__(self, "kappa", float(self.kappa))
        _check_range(self.lvi, self.real.spec)

    # ------------------------------------------------------------ programming
    @property
    def programming(self) -> str:
        """``"scaled"`` (the equilibrated problem is programmed) or ``"raw"``."""
        return "raw" if self.equilibration is None else "scaled"

    @property
    def problem(self) -> LVI:
        """The LVI as posed, problem units (``lvi`` is what is programmed)."""
        return self.lvi if self.equilibration is None else self.equilibration.problem

    @property
    def max_abs_weight(self) -> float:
        """``max |M_ij|`` of the programmed LVI (what the multipliers realise)."""
        return float(np.max(np.abs(self.lvi.M))) if self.lvi.k else 0.0

    def unscale(self, d) -> np.ndarray:
        """The circuit's integrator outputs ``d̃`` (programmed units; (..., k)) → the
        problem's ``d = T d̃`` (the identity for a raw board)."""
        return np.asarray(d, dtype=float) if self.equilibration is None else self.equilibration.unscale(d)

    def scale(self, d) -> np.ndarray:
        """Inverse of :meth:`unscale`: a problem-unit state (a warm start) → programmed units."""
        return np.asarray(d, dtype=float) if self.equilibration is None else self.equilibration.scale(d)

    def quiescence_tol(self, tol: float) -> float:
        """The settling tolerance on the programmed LVI that implies ``tol`` on the problem
        (:meth:`~pdnn_circuit.core.precondition.Equilibrated.quiescence_tol`; ``tol`` when raw)."""
        return float(tol) if self.equilibration is None else self.equilibration.quiescence_tol(tol)

    # ---------------------------------------------------------------- identity
    @property
    def spec(self) -> CircuitSpec:
        """The circuit specification the values were drawn for."""
        return self.real.spec

    @property
    def seed(self):
        """The seed of the drawn values (board ``b`` of a batch is board ``start + b`` of it)."""
        return self.real.seed

    @property
    def sparse(self) -> bool:
        """Whether structurally-zero multipliers were pruned."""
        if self.netlist is not None:
            return bool(self.netlist.sparse)
        return not bool(np.all(self.real.maskA))

    @property
    def k(self) -> int:
        """Neurons."""
        return self.real.k

    @property
    def n(self) -> int:
        """Primal variables among the neurons."""
        return self.lvi.n

    @property
    def B(self) -> int:
        """Boards in the batch."""
        return self.real.B

    # ------------------------------------------------------- spec-level values
    @property
    def lam(self) -> float:
        """Nominal integrator time constant λ, s."""
        return self.real.spec.lam

    @property
    def rail(self) -> float:
        """Op-amp output saturation ±rail, V (``inf``: none)."""
        return self.real.spec.rail

    @property
    def knee(self) -> float:
        """Limiter soft-knee width, V (0: hard clip)."""
        return self.real.spec.lim_knee

    @property
    def int_dc_gain(self) -> float:
        """Integrator DC gain A₀ (the leak is ``−d/A₀``; ``inf``: none)."""
        return self.real.spec.int_dc_gain

    @property
    def slew_rate(self) -> float:
        """Integrator slew-rate limit, V/s (``inf``: none)."""
        return self.real.spec.slew_rate

    @property
    def slew_per_lambda(self) -> float:
        """The slew-rate limit in V per λ."""
        return self.real.spec.slew_rate * self.real.spec.lam

    @property
    def headroom(self) -> float:
        """Fraction of the rail the auto scale leaves the ideal circuit's peak net."""
        return self.real.spec.headroom

    @property
    def has_bandwidth(self) -> bool:
        """Whether any summer has an output pole (finite GBW)."""
        return self.real.has_bandwidth

    @property
    def has_lags(self) -> bool:
        """Whether any component besides the integrators has dynamics (summer, multiplier or
        integrator op-amp poles, limiter recovery): then the circuit's state holds them."""
        return self.real.spec.has_lags

    @property
    def tau_int(self) -> float:
        """The integrator op-amp's pole ``1/(2π·integrator.gbw)`` in series with each
        integrator, units of λ (0: none)."""
        return time_constant(self.real.spec.int_gbw, self.real.spec.lam)

    @property
    def tau_mul(self) -> float:
        """Each multiplier's output pole ``1/(2π·multiplier.bandwidth)``, units of λ (0: none)."""
        return time_constant(self.real.spec.mul_bandwidth, self.real.spec.lam)

    @property
    def mul_slew_per_lambda(self) -> float:
        """The multipliers' output slew-rate limit, V per λ (``inf``: none)."""
        return self.real.spec.mul_slew_rate * self.real.spec.lam

    @property
    def tau_rec(self) -> float:
        """The limiters' overdrive recovery time constant, units of λ (0: instant)."""
        return self.real.spec.lim_recovery / self.real.spec.lam

    @property
    def input_range(self) -> float:
        """Largest |x| at a multiplier's signal input, V (``inf``: no clip)."""
        return self.real.spec.mul_input_range

    @property
    def tau(self) -> np.ndarray:
        """Summer output poles (B, 5, k), units of λ, rows in
        :data:`~pdnn_circuit.circuit.roles.SUMMER_ROLES` order."""
        return self.real.tau

    # ----------------------------------------------------- programmed values
    @cached_property
    def p_v(self) -> np.ndarray:
        return self.kappa * self.lvi.p

    @cached_property
    def lo_v(self) -> np.ndarray:
        lo = self.kappa * self.lvi.lo
        rail = self.rail
        if np.isfinite(rail):
            lo = np.where(np.isfinite(lo), lo, -rail)
        return lo[None, :] + self.real.dlo

    @cached_property
    def hi_v(self) -> np.ndarray:
        hi = self.kappa * self.lvi.hi
        rail = self.rail
        if np.isfinite(rail):
            hi = np.where(np.isfinite(hi), hi, rail)
        return hi[None, :] + self.real.dhi

    @cached_property
    def W(self) -> np.ndarray:
        return quantise_weights(self.lvi.M, self.real.spec)

    @cached_property
    def MA(self) -> np.ndarray:
        R = self.real
        return R.gmA * (self.W * R.maskA)[None]

    @cached_property
    def MB(self) -> np.ndarray:
        R = self.real
        return R.gmB * (self.W.T * R.maskB)[None]

    @cached_property
    def GA(self) -> np.ndarray:
        return self.real.gsA * self.MA

    @cached_property
    def GB(self) -> np.ndarray:
        return self.real.gsB * self.MB

    @cached_property
    def cA(self) -> np.ndarray:
        R = self.real
        return np.einsum("bij,bij->bi", R.gsA, R.omA) + R.o1

    @cached_property
    def cB(self) -> np.ndarray:
        R = self.real
        return np.einsum("bij,bij->bi", R.gsB, R.omB) + R.o4

    @cached_property
    def maxMA(self) -> np.ndarray:
        return np.max(np.abs(self.MA), axis=2)

    @cached_property
    def maxMB(self) -> np.ndarray:
        return np.max(np.abs(self.MB), axis=2)

    # ------------------------------------------------------------- by bank
    def bank(self, bank: str, b: int = 0):
        """Bank ``A`` or ``B`` of board ``b``: ``(w, offsets, input_gains, summer_offset)``
        — gain × weight (k, k), multiplier offsets (k, k, V), the input gains of the summer
        that adds them (k, k) and that summer's output offset (k, V)."""
        R = self.real
        if bank == "A":
            return self.MA[b], R.omA[b], R.gsA[b], R.o1[b]
        if bank == "B":
            return self.MB[b], R.omB[b], R.gsB[b], R.o4[b]
        raise ValueError(f"bank: expected 'A' or 'B', got {bank!r}")

    def multiplier(self, comp: Component, b: int = 0):
        """``(w, o)`` of a multiplier component on board ``b``: output ``(1 + ε) M·x + o`` =
        ``w·x + o`` (V), read by its ``bank`` and ``index`` fields."""
        if comp.kind != "multiplier":
            raise ValueError(f"comp: {comp.name} is a {comp.kind}, not a multiplier")
        w, om, _, _ = self.bank(comp.bank, b)
        return w[comp.index], om[comp.index]

    def summer(self, comp: Component, b: int = 0):
        """``(terms, offset)`` of a summer component on board ``b``: its output (before the
        rails) is ``Σ coef·v(net) + offset`` over ``terms = [(coef, net), ...]`` in the
        order of its inputs, ``coef = (1 + ε_j) σ_j`` (σ_j its nominal sign), offset in V.
        Read by the component's ``role``, ``index`` and ``input_roles`` fields."""
        if comp.kind != "summer":
            raise ValueError(f"comp: {comp.name} is a {comp.kind}, not a summer")
        R = self.real
        i = comp.index[0]
        signs = comp.param("signs")
        if comp.role in (BANK_SUMMER["A"], BANK_SUMMER["B"]):
            bank = "A" if comp.role == BANK_SUMMER["A"] else "B"
            G = R.gsA[b] if bank == "A" else R.gsB[b]
            at = self.multiplier_at(bank)
            terms = [(sg * G[at[net]], net) for net, sg in zip(comp.inputs, signs)]
            off = (R.o1 if bank == "A" else R.o4)[b, i]
            return terms, off
        gains, off = {"s": (R.g2, R.o2), "e": (R.g3, R.o3), "r": (R.g5, R.o5)}[comp.role]
        slots = SUMMER_INPUTS[comp.role]
        terms = [(sg * gains[b, i, slots.index(role)], net)
                 for net, sg, role in zip(comp.inputs, signs, comp.input_roles)]
        return terms, off[b, i]

    def multiplier_at(self, bank: str) -> dict:
        """``{output net: index}`` of the netlist's multipliers of ``bank``."""
        cache = self.__dict__.setdefault("_multiplier_at", {})
        if bank not in cache:
            cache[bank] = {c.output: c.index for c in self.structure().components
                           if c.kind == "multiplier" and c.bank == bank}
        return cache[bank]

    def pole(self, comp: Component, b: int = 0) -> float:
        """A summer's output pole on board ``b``, units of λ (0: none)."""
        return float(self.real.tau[b, SUMMER_ROLES.index(comp.role), comp.index[0]])

    def structure(self) -> Netlist:
        """The netlist; ``ValueError`` for a board programmed without one."""
        if self.netlist is None:
            raise ValueError("board: programmed from a realisation without its netlist; lower() the problem "
                             "to render it")
        return self.netlist

    # ---------------------------------------------------------- variations
    def programmed(self, lvi: LVI, kappa: float | None = None) -> "Board":
        """The same boards programmed with another problem (an LVI of the same size, problem
        units) as this board programs (:attr:`programming`), at scale ``kappa`` (default:
        this board's)."""
        eq = None if self.equilibration is None else equilibrate(lvi, self.equilibration.target)
        return Board(netlist=self.netlist, real=self.real, lvi=lvi if eq is None else eq.lvi,
                     kappa=self.kappa if kappa is None else kappa, peaks=None, equilibration=eq)

    def with_boards(self, real: Realization) -> "Board":
        """The same structure and inputs on other drawn boards (e.g. the next Monte Carlo
        chunk of the seed)."""
        return Board(netlist=self.netlist, real=real, lvi=self.lvi, kappa=self.kappa, peaks=self.peaks,
                     equilibration=self.equilibration)

    def instance(self, b: int) -> "Board":
        """Board ``b`` of the batch alone (B = 1)."""
        if self.B == 1 and b == 0:
            return self
        return replace(self, real=self.real.instance(b))


def _check_range(lvi: LVI, spec: CircuitSpec) -> None:
    """``ValueError`` naming the largest programmed weight when it is beyond ``multiplier.range``."""
    top = spec.mul_range
    if lvi.k and np.isfinite(top) and np.max(np.abs(lvi.M)) > top:
        i, j = np.unravel_index(np.argmax(np.abs(lvi.M)), lvi.M.shape)
        raise ValueError(f"M[{i + 1},{j + 1}] = {lvi.M[i, j]:.4g} is beyond multiplier.range = {top:g} (the largest "
                         f"|weight| the {spec.mul_kind} multipliers realise); use programming 'scaled', which "
                         "programs the equilibrated problem within the range")


def lower(qp_or_lvi, circuit, *, seed=0, sparse=False, batch: int = 1, lam=None,
          programming: str = "scaled") -> Board:
    """Lower a problem onto the circuit: netlist, drawn boards and scale, as a :class:`Board`.

    Parameters
    ----------
    qp_or_lvi : QP or LVI
        The problem (a QP is converted with :meth:`~pdnn_circuit.core.qp.QP.to_lvi`); its
        values are the programmed inputs.
    circuit : str or CircuitSpec
        ``ideal``, ``typical``, a TOML file or a specification.
    seed : int
        Seed of the drawn component values; board ``b`` is board ``b`` of the seed.
    sparse : bool
        Prune the multipliers whose weight is structurally zero.
    batch : int
        Boards to draw (``B``).
    lam : float, optional
        Override the specification's λ, s.
    programming : {"scaled", "raw"}, default "scaled"
        ``"scaled"``: program the equilibrated LVI
        (:func:`~pdnn_circuit.core.precondition.equilibrate`: ``M̃ = c T M T``, rows
        attenuated until ``|M̃_ij| ≤ multiplier.range``; a problem that fits is programmed as
        posed), and map the circuit's state back with :meth:`Board.unscale`; ``"raw"``:
        program the LVI as posed (a weight beyond ``multiplier.range`` is then a
        ``ValueError`` naming it).

    Returns
    -------
    Board
        ``kappa`` is the spec's fixed scale, or with ``scale = "auto"`` the largest κ that
        keeps the ideal circuit's peak net within ``headroom × rail`` (1 without rails);
        ``peaks`` the ideal run's peaks it was chosen from (None when no run was needed).
    """
    if not isinstance(qp_or_lvi, (QP, LVI)):
        raise TypeError(f"qp_or_lvi: expected a QP or an LVI, got {type(qp_or_lvi).__name__}")
    spec = get_spec(circuit)
    if lam is not None and lam != spec.lam:
        spec = spec.with_(lam=float(lam))
    if programming not in PROGRAMMINGS:
        raise ValueError(f"programming: expected one of {', '.join(PROGRAMMINGS)}, got {programming!r}")
    lvi = qp_or_lvi.to_lvi() if isinstance(qp_or_lvi, QP) else qp_or_lvi
    eq = equilibrate(lvi, spec.mul_range) if programming == "scaled" else None
    lvi = lvi if eq is None else eq.lvi
    _check_range(lvi, spec)  # before the scale's ideal run
    net = build_netlist(lvi, sparse=sparse)
    real = realize(net, spec, seed=seed, batch=batch)
    peaks = None
    if spec.scale == "auto" and not np.isfinite(spec.rail):
        kappa = 1.0  # what choose_scale gives without rails, without its ideal run
    elif spec.scale == "auto":
        kappa, peaks = choose_scale(lvi, spec.rail, spec.headroom)
    else:
        kappa = float(spec.scale)
    return Board(netlist=net, real=real, lvi=lvi, kappa=kappa, peaks=peaks, equilibration=eq)

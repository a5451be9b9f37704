"""Per-instance component values of a netlist: the circuit as built, drawn from a seed.

A :class:`Realization` holds, for a batch of ``B`` circuit instances of one netlist, every
component's sampled gain errors, offsets, thresholds errors, time constants and
bandwidth poles, laid out as arrays indexed like the components (``Component.index``).
It does not depend on the programmable inputs (``M, p, lo, hi``): the same physical
board is re-programmed at every MPC sample.

Models (per component; ε uniform in ±tolerance, offsets uniform in ± their bound):

* multiplier ``y = sat((1 + ε_m) w x + o_m)`` with ``w`` the realised (quantised) weight
  and ``x`` clipped at the input range; optional output pole and slew limit
* summer ``y = sat(Σ_j (1 + ε_j) σ_j x_j + (1 + n_in) V_os)``, σ_j = ±1 nominal signs,
  optional pole ``τ ẏ = y_target − y`` with ``τ = (1 + n_in)/(2π GBW)``
* limiter: thresholds ``lo + δ_lo``, ``hi + δ_hi``; optional soft knee and overdrive recovery
* integrator ``λ(1 + ε_λ) ḋ = r + V_os − d/A₀``, slew-limited, saturating at the rails,
  optionally behind its op-amp's pole

Poles, slew limits and the recovery time are nominal (the same on every board); the
drawn values are the gain errors, offsets, threshold errors and λ_i.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from pdnn_circuit.circuit.netlist import Netlist
from pdnn_circuit.circuit.roles import BANK_SUMMER, SUMMER_ROLES
from pdnn_circuit.circuit.spec import CircuitSpec

__all__ = ["Realization", "realize", "realize_like", "summer_poles", "XI_ORDER", "XI_SHAPES", "LAG_FIELDS",
           "NO_LAGS"]


@dataclass(frozen=True, eq=False)
class Realization:
    """Sampled component values for ``B`` instances of a netlist (arrays lead with B).

    Attributes (k = neurons)
    ------------------------
    gmA, omA, gsA : (B, k, k) — A multipliers' gain factor and offset (V), Σ1 input gains
    o1 : (B, k) — Σ1 (``Md``) output offset, V
    g2 : (B, k, 3) — Σ2 (``s``) gain factors of inputs ``d, Md, p``; o2 : (B, k)
    dlo, dhi : (B, k) — limiter threshold errors, V
    g3 : (B, k, 2) — Σ3 (``e``) gain factors of inputs ``g, d``; o3 : (B, k)
    gmB, omB, gsB : (B, k, k) — B multipliers and Σ4 (``MTe``) input gains; o4 : (B, k)
    g5 : (B, k, 2) — Σ5 (``r``) gain factors of inputs ``e, MTe``; o5 : (B, k)
    lam_ratio : (B, k) — each integrator's λ_i / λ
    oI : (B, k) — integrator input offsets, V
    tau : (B, 5, k) — summer output poles (Md, s, e, MTe, r) in units of λ (0: none)
    hasMd, hasMTe : (k,) bool — whether neuron i has the Σ1 / Σ4 summer
    noise_gain, n_inputs : (5, k) — each summer's noise gain ``1 + n_in`` and input count
    xi : dict of arrays — the unit draws ξ ∈ [−1, 1] behind every sampled value
        (value = 1 + tol·ξ for gains and λ, bound·ξ for offsets and threshold errors)
    spec : CircuitSpec; seed : int or None; B : int
    """

    spec: CircuitSpec
    seed: object
    B: int
    maskA: np.ndarray
    maskB: np.ndarray
    hasMd: np.ndarray
    hasMTe: np.ndarray
    gmA: np.ndarray
    omA: np.ndarray
    gsA: np.ndarray
    o1: np.ndarray
    g2: np.ndarray
    o2: np.ndarray
    dlo: np.ndarray
    dhi: np.ndarray
    g3: np.ndarray
    o3: np.ndarray
    gmB: np.ndarray
    omB: np.ndarray
    gsB: np.ndarray
    o4: np.ndarray
    g5: np.ndarray
    o5: np.ndarray
    lam_ratio: np.ndarray
    oI: np.ndarray
    tau: np.ndarray
    noise_gain: np.ndarray = field(repr=False)
    n_inputs: np.ndarray = field(repr=False)
    xi: dict = field(repr=False)
    xi_flat: np.ndarray | None = field(default=None, repr=False)  # (B, Σ sizes): ξ in XI_ORDER

    def draws(self) -> np.ndarray:
        """The unit draws of every board as one ``(B, 6k² + 16k)`` array in :data:`XI_ORDER`
        (the order of the C struct ``PdnnXi``). It is the board's own storage (``xi``'s
        arrays are views of it): read it, do not write it."""
        if self.xi_flat is not None:
            return self.xi_flat
        return np.ascontiguousarray(np.concatenate([self.xi[n].reshape(self.B, -1) for n in XI_ORDER], axis=1))

    @property
    def k(self) -> int:
        return int(self.maskA.shape[0])

    @property
    def has_bandwidth(self) -> bool:
        return bool(np.any(self.tau > 0))

    def instance(self, b: int) -> "Realization":
        """The single instance ``b`` of the batch (B = 1)."""
        kw = {}
        for name in self.__dataclass_fields__:
            v = getattr(self, name)
            if name in ("maskA", "maskB", "hasMd", "hasMTe", "spec", "seed", "noise_gain", "n_inputs"):
                kw[name] = v
            elif name == "xi":
                kw[name] = {key: a[b:b + 1] for key, a in v.items()}
            elif name == "xi_flat":
                kw[name] = None if v is None else v[b:b + 1]
            elif name == "B":
                kw[name] = 1
            else:
                kw[name] = v[b:b + 1]
        return Realization(**kw)


def summer_poles(spec: CircuitSpec, noise_gain, n_inputs, B: int) -> np.ndarray:
    """Summer output poles ``τ = (1 + n_in)/(2π·GBW)/λ`` (units of λ) of ``B`` boards,
    ``(B, 5, k)``; 0 for summers without inputs and for an infinite GBW. The compiled core
    computes the same doubles with ``pdnn_summer_pole`` of ``pdnn_constants.h``
    (:mod:`pdnn_circuit.native.constants`)."""
    shape = (int(B),) + np.shape(noise_gain)
    if not np.isfinite(spec.gbw):
        return np.zeros(shape)
    tau1 = np.asarray(noise_gain) / (2 * np.pi * spec.gbw) / spec.lam
    return np.broadcast_to(tau1 * (np.asarray(n_inputs) > 0), shape).copy()


LAG_FIELDS = ("gbw", "int_gbw", "mul_bandwidth", "mul_slew_rate", "lim_recovery")
"""The spec fields that give components dynamics without moving the equilibrium: every lag
rests at its target (:func:`realize_like` may change them on drawn boards)."""
NO_LAGS = {"gbw": np.inf, "int_gbw": np.inf, "mul_bandwidth": np.inf, "mul_slew_rate": np.inf,
           "lim_recovery": 0.0}
"""The values of :data:`LAG_FIELDS` that switch every lag off (the quasi-static board)."""


def realize_like(real: "Realization", **changes) -> "Realization":
    """The same boards (the same unit draws ξ) with other dynamics: keys of
    :data:`LAG_FIELDS` (e.g. ``**NO_LAGS`` for the board without any pole) and ``name``.
    Other keys scale the drawn values (tolerances, offsets) and need ``realize`` again."""
    from dataclasses import replace

    allowed = set(LAG_FIELDS) | {"name"}
    if set(changes) - allowed:
        raise ValueError(f"changes: only {sorted(allowed)} keep the drawn values valid, got {sorted(changes)}")
    spec = real.spec.with_(**changes)
    return replace(real, spec=spec, tau=summer_poles(spec, real.noise_gain, real.n_inputs, real.B))


XI_ORDER = ("gmA", "omA", "gsA", "o1", "g2", "o2", "dlo", "dhi", "g3", "o3",
            "gmB", "omB", "gsB", "o4", "g5", "o5", "lam_ratio", "oI")
"""The unit draws ξ of a board, in the order they are drawn (and of the C ``PdnnXi``,
generated from it into ``pdnn_constants.h`` by :mod:`pdnn_circuit.native.constants`)."""
XI_SHAPES = {"gmA": ("k", "k"), "omA": ("k", "k"), "gsA": ("k", "k"), "g2": ("k", 3), "g3": ("k", 2),
             "gmB": ("k", "k"), "omB": ("k", "k"), "gsB": ("k", "k"), "g5": ("k", 2)}
"""Shape of one board's draws of each name of :data:`XI_ORDER` not of shape ``("k",)``
(``"k"``: the number of neurons): the multipliers and their summer inputs are k × k, the
input gains of the summers s, e and r k × 3, k × 2 and k × 2."""


def realize(netlist: Netlist, spec: CircuitSpec, seed=0, batch: int = 1, start: int = 0) -> Realization:
    """Draw the component values of ``batch`` instances of ``netlist`` from ``seed``.

    The structure (which multipliers and summers exist, each summer's inputs) is read
    from the netlist's components: their ``kind``, ``role``, ``bank`` and ``index``
    fields. Instance ``b`` is board number ``start + b`` of the seed: its values come
    from its own generator ``default_rng([seed, start + b])`` in a fixed order, so a
    board does not depend on the batch it is drawn in — board 0 of a seed is what
    ``solve(..., seed=seed)`` runs, and Monte Carlo samples do not change with the chunk
    size.
    """
    if not isinstance(netlist, Netlist):
        raise TypeError(f"netlist: expected a Netlist, got {type(netlist).__name__}")
    B = int(batch)
    if B < 1:
        raise ValueError(f"batch: must be ≥ 1, got {batch!r}")
    k = netlist.k
    maskA = np.zeros((k, k), dtype=bool)
    maskB = np.zeros((k, k), dtype=bool)
    hasMd = np.zeros(k, dtype=bool)
    hasMTe = np.zeros(k, dtype=bool)
    n_in = np.zeros((len(SUMMER_ROLES), k))
    role_row = {r: i for i, r in enumerate(SUMMER_ROLES)}
    bank_mask = {"A": maskA, "B": maskB}
    has_summer = {BANK_SUMMER["A"]: hasMd, BANK_SUMMER["B"]: hasMTe}
    for comp in netlist.components:
        if comp.kind == "multiplier":
            bank_mask[comp.bank][comp.index] = True
        elif comp.kind == "summer":
            n_in[role_row[comp.role], comp.index[0]] = len(comp.inputs)
            if comp.role in has_summer:
                has_summer[comp.role][comp.index] = True
    noise_gain = 1.0 + n_in  # unit-weight summing amplifiers
    if seed is None:
        seed = int(np.random.SeedSequence().entropy)
    base = [int(x) for x in np.atleast_1d(seed)]
    if any(x < 0 for x in base):
        raise ValueError(f"seed: must be ≥ 0, got {seed!r}")
    rngs = [np.random.default_rng(base + [int(start) + b]) for b in range(B)]
    # Unit draws ξ ∈ [−1, 1], always all of them and in this order, so that a seed fixes
    # the same board whatever tolerances are switched on (common random numbers), and
    # exporters can ship ξ and apply the tolerances as parameters.
    # One call per board: consecutive draws of a Generator concatenate, so this is the
    # same stream as drawing the pieces one by one in this order (and 18× fewer calls).
    # Generator.uniform(-1, 1) is -1 + 2·u with u = random(): 2·u is exact, so filling
    # the rows in place and mapping them gives the same doubles without temporaries.
    shapes = [(name, (B,) + tuple(k if d == "k" else d for d in XI_SHAPES.get(name, ("k",))))
              for name in XI_ORDER]
    sizes = [int(np.prod(shape[1:])) for _, shape in shapes]
    flat = np.empty((B, sum(sizes)))
    for b, r in enumerate(rngs):
        r.random(out=flat[b])
    flat *= 2.0
    flat -= 1.0
    xi, at = {}, 0
    for (name, shape), size in zip(shapes, sizes):
        xi[name] = flat[:, at:at + size].reshape(shape)
        at += size
    s = spec
    ng = noise_gain
    vals = dict(
        gmA=1.0 + s.mul_gain_tol * xi["gmA"],
        omA=s.mul_offset * xi["omA"] * maskA,
        gsA=1.0 + s.sum_gain_tol * xi["gsA"],
        o1=s.sum_offset * xi["o1"] * ng[0] * hasMd,
        g2=1.0 + s.sum_gain_tol * xi["g2"],
        o2=s.sum_offset * xi["o2"] * ng[1],
        dlo=s.lim_threshold_tol * xi["dlo"],
        dhi=s.lim_threshold_tol * xi["dhi"],
        g3=1.0 + s.sum_gain_tol * xi["g3"],
        o3=s.sum_offset * xi["o3"] * ng[2],
        gmB=1.0 + s.mul_gain_tol * xi["gmB"],
        omB=s.mul_offset * xi["omB"] * maskB,
        gsB=1.0 + s.sum_gain_tol * xi["gsB"],
        o4=s.sum_offset * xi["o4"] * ng[3] * hasMTe,
        g5=1.0 + s.sum_gain_tol * xi["g5"],
        o5=s.sum_offset * xi["o5"] * ng[4],
        lam_ratio=1.0 + s.lam_tol * xi["lam_ratio"],
        oI=s.int_offset * xi["oI"],
    )
    tau = summer_poles(spec, noise_gain, n_in, B)
    return Realization(spec=spec, seed=seed, B=B, maskA=maskA, maskB=maskB, hasMd=hasMd, hasMTe=hasMTe,
                       tau=tau, noise_gain=noise_gain, n_inputs=n_in, xi=xi, xi_flat=flat, **vals)

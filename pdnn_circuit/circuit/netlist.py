"""The PDNN of Fig. 1 as a netlist: components and the nets between them.

One builder, :func:`build_netlist`, turns an LVI into the circuit neuron by neuron
(SPEC §5). Neuron ``i`` (1-based in names) consists of

====================  ============================================  =====================
component             function                                      output net
====================  ============================================  =====================
k multipliers  A      ``M_ij · d_j``                                ``mA[i,j]``
summer  Σ1 (``Md``)   ``Σ_j mA[i,j]``  (= ``(M d)_i``)               ``Md[i]``
summer  Σ2 (``s``)    ``d_i − Md_i − p_i``  (the paper's ``F_i − p_i``)  ``s[i]``
limiter               ``P(s_i)`` on ``[lo_i, hi_i]``                 ``g[i]``
summer  Σ3 (``e``)    ``g_i − d_i``                                  ``e[i]``
k multipliers  B      ``M_ji · e_j``                                ``mB[i,j]``
summer  Σ4 (``MTe``)  ``Σ_j mB[i,j]``  (= ``(Mᵀ e)_i``)              ``MTe[i]``
summer  Σ5 (``r``)    ``e_i + MTe_i``  (= ``((I + Mᵀ) e)_i``, the paper's Γ_i e)  ``r[i]``
integrator            ``λ ḋ_i = r_i``                               ``d[i]``
====================  ============================================  =====================

so a dense netlist has exactly the paper's k integrators, k limiters, 2k² multipliers
and 5k summers. The multipliers' weights ``M_ij`` and the sources ``p_i``, ``lo_i``,
``hi_i`` are *programmable inputs* (they change with every MPC sample); the netlist
names them (``M[i,j]``, ``p[i]``, ``lo[i]``, ``hi[i]``, Modelica-style 1-based) and
carries the values of the LVI it was built from. The **sparse** variant prunes the
multipliers whose weight is structurally zero (the zero block of ``M`` and zero entries
of ``W`` and ``E``) and summers left without inputs.
"""

from __future__ import annotations

import functools
from collections import Counter
from dataclasses import dataclass, field

import numpy as np

from pdnn_circuit.circuit.roles import (BANK_INPUT, BANK_NET, BANK_SUMMER, INTEGRATOR, LIMITER, SUMMER_INPUTS,
                                        SUMMER_ROLES)
from pdnn_circuit.core.lvi import LVI

__all__ = ["Component", "Netlist", "build_netlist", "KINDS", "SUMMER_ROLES"]

KINDS = ("integrator", "limiter", "multiplier", "summer")
"""Component kinds of Fig. 1 (sources of the programmable inputs are not counted)."""


@dataclass(frozen=True)
class Component:
    """One circuit component.

    Attributes
    ----------
    kind : str — ``integrator``, ``limiter``, ``multiplier`` or ``summer``
    name : str — unique name, e.g. ``mulA[3,7]``, ``sumMd[3]``, ``lim[3]``, ``int[3]``
    inputs : tuple of str — input nets (programmable sources are nets such as ``p[3]``)
    output : str — output net
    neuron : int — neuron index, 1-based
    params : tuple of (key, value) — nominal parameters: a multiplier's ``weight``
        (the programmable input it multiplies by, e.g. ``M[3,7]``); a summer's ``role``
        and per-input ``signs``; a limiter's ``lo``/``hi`` sources
    index : tuple — position in the lowered arrays (``(i, j)`` or ``(i,)``, 0-based)
    role : str — the role of its output net (:mod:`pdnn_circuit.circuit.roles`): ``mA``/``mB``
        for a multiplier, ``Md``, ``s``, ``e``, ``MTe``, ``r`` for a summer, ``g`` for a
        limiter, ``d`` for an integrator
    bank : str — a multiplier's bank, ``A`` (``M_ij d_j``) or ``B`` (``M_ji e_j``); ``""``
        for the other kinds
    input_roles : tuple of str — the role of each input net, in the order of ``inputs``
        (``p`` for the programmable source of Σ2)

    The renderers and the realisation read a component's role, bank and index from these
    fields; its name is for people (listings, comments in generated files).
    """

    kind: str
    name: str
    inputs: tuple
    output: str
    neuron: int
    params: tuple = ()
    index: tuple = ()
    role: str = ""
    bank: str = ""
    input_roles: tuple = ()

    def param(self, key, default=None):
        for k, v in self.params:
            if k == key:
                return v
        return default

    def __str__(self):
        extra = ", ".join(f"{k}={v}" for k, v in self.params)
        return f"{self.kind:<10} {self.name:<14} {self.output:<10} <- {', '.join(self.inputs)}" + \
            (f"   [{extra}]" if extra else "")


@dataclass(frozen=True, eq=False)
class Netlist:
    """The circuit of Fig. 1 for one LVI size and sparsity pattern.

    Attributes
    ----------
    k : int — neurons
    n : int — primal variables among them
    components : tuple of Component
    sparse : bool — whether structurally-zero weights were pruned
    lvi : LVI — the problem whose values the programmable inputs hold
    maskA, maskB : ndarray (k, k) of bool — which multipliers exist: ``maskA[i, j]`` for
        ``M_ij d_j`` in neuron i, ``maskB[i, j]`` for ``M_ji e_j`` in neuron i
    """

    k: int
    n: int
    components: tuple
    sparse: bool
    lvi: LVI
    maskA: np.ndarray = field(repr=False)
    maskB: np.ndarray = field(repr=False)

    def __iter__(self):
        return iter(self.components)

    def __len__(self):
        return len(self.components)

    def of_kind(self, kind: str) -> list:
        return [c for c in self.components if c.kind == kind]

    def counts(self) -> dict:
        """Components per kind, ``{integrators, limiters, multipliers, summers}``."""
        c = Counter(comp.kind for comp in self.components)
        return {"integrators": c["integrator"], "limiters": c["limiter"],
                "multipliers": c["multiplier"], "summers": c["summer"]}

    def summers_by_role(self) -> dict:
        """Summers per role (``Md``, ``s``, ``e``, ``MTe``, ``r``), in the order met."""
        return dict(Counter(c.role for c in self.of_kind("summer")))

    def operations(self) -> int:
        """Arithmetic operations per evaluation of the circuit's right-hand side,
        counted from the components: one per multiplier, ``inputs − 1`` additions per
        summer, one per limiter and integrator — ``4k² + 4k`` for a dense netlist. (The
        paper's O(7k + 2k²) counts one operation per component, i.e. ``len(netlist)``.)"""
        ops = 0
        for comp in self.components:
            if comp.kind == "summer":
                ops += max(len(comp.inputs) - 1, 1)
            else:
                ops += 1
        return ops

    def nets(self) -> list:
        """All net names, sources first, in a stable order."""
        seen, out = set(), []
        for comp in self.components:
            for net in comp.inputs + (comp.output,):
                if net not in seen:
                    seen.add(net)
                    out.append(net)
        return out

    def neuron(self, i: int) -> list:
        """Components of neuron ``i`` (1-based)."""
        return [c for c in self.components if c.neuron == i]

    def describe(self, neurons=None, max_lines: int = 60) -> str:
        """A readable listing: counts per kind, summers per role, then the components of
        the chosen neurons (default: the first one)."""
        cnt = self.counts()
        lines = [f"PDNN netlist ({'sparse' if self.sparse else 'dense'}): k = {self.k} neurons "
                 f"(n = {self.n} primal, {self.k - self.n} dual)",
                 "  " + ", ".join(f"{v} {k}" for k, v in cnt.items()),
                 "  summers by role: " + ", ".join(f"{r}: {v}" for r, v in self.summers_by_role().items())]
        for i in (neurons or [1]):
            comps = self.neuron(i)
            lines.append(f"neuron {i}: {len(comps)} components")
            for c in comps[:max_lines]:
                lines.append("  " + str(c))
            if len(comps) > max_lines:
                lines.append(f"  ... {len(comps) - max_lines} more")
        return "\n".join(lines)


def _idx(*ij):
    return ",".join(str(a + 1) for a in ij)


_FIELDS = ("kind", "name", "inputs", "output", "neuron", "params", "index", "role", "bank", "input_roles")


def _multiplier(*values) -> Component:
    """A multiplier's :class:`Component` without the frozen dataclass's per-field
    ``object.__setattr__`` (the same object: its fields in ``__dict__``): there are 2k² of them."""
    c = object.__new__(Component)
    c.__dict__.update(zip(_FIELDS, values))
    return c


def _weighted_sum(comps, i, mask_row, bank, transpose, labels) -> bool:
    """Append neuron i's multiplier bank ``bank`` (inputs ``BANK_INPUT[bank][j]``, weights
    ``M[i,j]``, or ``M[j,i]`` when ``transpose``) and the summer ``BANK_SUMMER[bank]`` that adds
    their outputs; False when the bank is empty (then there is no summer either).
    ``labels[j]`` is ``str(j + 1)``."""
    src, role, mrole = BANK_INPUT[bank], BANK_SUMMER[bank], BANK_NET[bank]
    nets = []
    I = labels[i]
    name, srcs, nb = f"mul{bank}[", (src,), i + 1
    for j in np.flatnonzero(mask_row).tolist():
        J = labels[j]
        ij = f"{I},{J}"
        net = f"{mrole}[{ij}]"
        comps.append(_multiplier("multiplier", f"{name}{ij}]", (f"{src}[{J}]",), net, nb,
                                 (("weight", f"M[{J},{I}]" if transpose else f"M[{ij}]"),), (i, j), mrole, bank,
                                 srcs))
        nets.append(net)
    if nets:
        comps.append(Component("summer", f"sum{role}[{I}]", tuple(nets), f"{role}[{I}]", nb,
                               (("role", role), ("signs", (1,) * len(nets))), (i,), role, "",
                               (mrole,) * len(nets)))
    return bool(nets)


def build_netlist(lvi: LVI, *, sparse: bool = False, pattern=None) -> Netlist:
    """Build the netlist of Fig. 1 for an LVI, neuron by neuron (SPEC §5, steps 1-5).

    Parameters
    ----------
    lvi : LVI
        Its size fixes the netlist; its ``M, p, lo, hi`` are the values of the
        programmable inputs.
    sparse : bool
        Prune multipliers whose weight is structurally zero and summers that are left
        without inputs.
    pattern : array_like (k, k) of bool, optional
        With ``sparse``: which weights can be nonzero for the whole problem family the
        board must serve (e.g. :func:`pdnn_circuit.loop.mpc.structural_pattern` for every
        sample of an MPC). Default: this LVI's own nonzeros, ``M != 0``, which may miss
        weights that are zero only at this sample.

    Returns
    -------
    Netlist
    """
    if not isinstance(lvi, LVI):
        raise TypeError(f"lvi: expected an LVI, got {type(lvi).__name__}")
    k = lvi.k
    if sparse and pattern is not None:
        maskA = np.array(pattern, dtype=bool)
        if maskA.shape != (k, k):
            raise ValueError(f"pattern: expected shape ({k}, {k}), got {maskA.shape}")
        missing = np.argwhere((lvi.M != 0.0) & ~maskA)
        if missing.size:
            i, j = missing[0]
            raise ValueError(f"pattern: excludes M[{i + 1},{j + 1}] = {lvi.M[i, j]:g}, a nonzero weight")
    elif sparse:
        maskA = np.asarray(lvi.M != 0.0)
    else:
        maskA = np.ones((k, k), dtype=bool)
    maskB = maskA.T.copy()
    maskA.setflags(write=False)
    maskB.setflags(write=False)
    if k <= _CACHE_MAX_K:
        comps = _cached_components(k, maskA.tobytes())
    else:
        comps = _components(k, maskA, maskB)
    return Netlist(k=k, n=lvi.n, components=comps, sparse=sparse, lvi=lvi, maskA=maskA, maskB=maskB)


_CACHE_MAX_K = 128  # 2k² multiplier records: ~33 000 at k = 128 are worth keeping, 260 000 at k = 360 not


@functools.lru_cache(maxsize=8)
def _cached_components(k, mask_bytes):
    """The component records depend only on k and the multiplier mask (the weights are
    input *names*): the MPC's samples, Monte Carlo chunks and repeated solves share them."""
    maskA = np.frombuffer(mask_bytes, dtype=bool).reshape(k, k)
    return _components(k, maskA, maskA.T)


def _components(k, maskA, maskB) -> tuple:
    comps = []
    s_roles, e_roles, r_roles = SUMMER_INPUTS["s"], SUMMER_INPUTS["e"], SUMMER_INPUTS["r"]
    labels = [str(a + 1) for a in range(k)]
    for i in range(k):
        I = _idx(i)
        nb = i + 1
        # 1. Σ1: (M d)_i from the A multipliers
        s_inputs, s_signs, s_in_roles = [f"d[{I}]"], [1], [s_roles[0]]
        if _weighted_sum(comps, i, maskA[i], "A", False, labels):
            s_inputs.append(f"Md[{I}]")
            s_signs.append(-1)
            s_in_roles.append(s_roles[1])
        s_inputs.append(f"p[{I}]")
        s_signs.append(-1)
        s_in_roles.append(s_roles[2])
        # 2. Σ2: s_i = d_i − Md_i − p_i, the limiter's input
        comps.append(Component("summer", f"sums[{I}]", tuple(s_inputs), f"s[{I}]", nb,
                               (("role", "s"), ("signs", tuple(s_signs))), (i,), "s", "", tuple(s_in_roles)))
        # 3. limiter P(s_i) on [lo_i, hi_i]
        comps.append(Component("limiter", f"lim[{I}]", (f"s[{I}]",), f"g[{I}]", nb,
                               (("lo", f"lo[{I}]"), ("hi", f"hi[{I}]")), (i,), LIMITER, "", ("s",)))
        # 4. Σ3: e_i = g_i − d_i
        comps.append(Component("summer", f"sume[{I}]", (f"g[{I}]", f"d[{I}]"), f"e[{I}]", nb,
                               (("role", "e"), ("signs", (1, -1))), (i,), "e", "", e_roles))
        # 5. Σ4: (Mᵀ e)_i from the B multipliers, Σ5: r_i = e_i + (Mᵀe)_i
        r_inputs, r_signs, r_in_roles = [f"e[{I}]"], [1], [r_roles[0]]
        if _weighted_sum(comps, i, maskB[i], "B", True, labels):
            r_inputs.append(f"MTe[{I}]")
            r_signs.append(1)
            r_in_roles.append(r_roles[1])
        comps.append(Component("summer", f"sumr[{I}]", tuple(r_inputs), f"r[{I}]", nb,
                               (("role", "r"), ("signs", tuple(r_signs))), (i,), "r", "", tuple(r_in_roles)))
        # 6. integrator λ ḋ_i = r_i
        comps.append(Component("integrator", f"int[{I}]", (f"r[{I}]",), f"d[{I}]", nb, (), (i,), INTEGRATOR, "",
                               ("r",)))
    return tuple(comps)

"""The emulator's circuit as Modelica source (simulated by rumoca in :mod:`pdnn_circuit.crosscheck.rumoca`).

One source of truth: the model is rendered from the same object the emulator runs, the
lowered :class:`~pdnn_circuit.circuit.board.Board` of
``emulator.prepare(qp, spec, seed=seed, sparse=sparse)`` (its board 0).
Every array of the model (weights times gain factors, offsets, thresholds, time
constants, poles) is a parameter holding that object's value for board 0 of the seed,
printed repr-exact (``%.17g``), so the same input gives a byte-identical file.

What is rendered (volts, physical seconds; ``sat(x) = min(max(x, −rail), rail)``, left
out when the rail is infinite; ``.*`` elementwise; all per-neuron vectors of length k):

* A multipliers and Σ1 — with a finite rail every multiplier saturates on its own,
  ``PA[i,j] = gsA[i,j]·sat(MA[i,j]·d[j] + omA[i,j])``, ``Md* = sat(PA·1 + o1) .* hasMd``
  (a matrix product, not ``sum``); with an infinite rail the multipliers cannot
  saturate and the exact linear form ``Md* = (GA·d + cA) .* hasMd`` is rendered
  (``GA = gsA .* MA``, ``cA = Σ_j gsA·omA + o1``, the emulator's own arrays);
* with a finite multiplier input range the inputs are ``xA = clip(d, ±inRange)``,
  ``xB = clip(e, ±inRange)`` (scalar equations) in place of ``d`` and ``e``;
* with a finite multiplier bandwidth every multiplier is a part with its own state
  ``mA[i,j]`` (full k×k arrays, nested ``for`` loops): its product
  ``PA[i,j] = sat(WA[i,j]·xA[j] + omA[i,j])`` (a gain: ``WA`` = gain × programmed
  weight), or for an analog multiplier ``sat(gmA[i,j]·xA[j]·YA[i,j]/10 + omA[i,j])`` with
  the weight voltages ``YA = 10 V·w``, and ``der(mA) = clip((PA − mA)/Tmul, ±SRmul)``;
  ``MdSum = (gsA .* mA)·1 + oA`` (and bank B likewise on ``xB``);
* Σ2 ``s* = sat(g2d .* d − g2Md .* Md − g2p .* p + o2)``;
* the limiters: an array of :mod:`PDNNCircuit.Limiter` (hard clip, or the soft knee
  ``lo + w·softplus((x−lo)/w) − w·softplus((x−hi)/w)``, ``softplus`` in numpy's
  ``logaddexp(0, ·)`` form) on ``[lo + δlo, hi + δhi]``;
* Σ3 ``e* = sat(g3g .* g − g3d .* d + o3)``; the B multipliers and Σ4 like Σ1 on ``e``;
  Σ5 ``r* = sat(g5e .* e + g5MTe .* MTe + o5)``;
* the integrators: an array of :mod:`PDNNCircuit.Integrator`,
  ``T der(d) = r + V_os − d/A₀`` with ``T = λ·lam_ratio``, the rate clipped to the
  slew rate and held at zero while the output sits at a rail pushing outwards; with a
  finite op-amp GBW they integrate ``ri``, ``Tri der(ri) = r − ri`` (``Tri = 1/(2π GBW)``);
* limiter overdrive recovery: ``ov = s − clip(s, loV, hiV)``, ``Trec der(q) = ov − q``,
  the limiters act on ``s + q``;
* each summer's net is its target ``X = X*`` when the op-amps are ideal, and with a
  finite GBW a state with the pole ``λτ der(X) = X* − X`` (τ in units of λ, the
  realization's), started at the emulator's initial state (the summers' outputs for
  discharged integrators); so are the multiplier, op-amp and recovery lags. Every part
  is rendered only when its effect is on. A pole of a summer that a sparse netlist does not have is
  rendered as 1 (its target is identically 0 and so is its state).

A sparse netlist is rendered with the full k×k arrays: its pruned multipliers have
weight 0 and offset 0 (the realization masks them), so they add exactly 0. Infinite
values that need a number (the leak, slew rate and rail of the Integrator component,
infinite thresholds of a hard clip) are written 1e300 (:mod:`pdnn_circuit.core.infinity`:
``|x| ≥ 1e30`` is infinite, Modelica writes it as the package's 1e300), which changes no
result in floating point.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from pdnn_circuit.circuit.roles import BANKS, BANK_INPUT, SUMMER_ROLES
from pdnn_circuit.core.atomic import atomic_write
from pdnn_circuit.core.infinity import MODELICA_BIG, render_number
from pdnn_circuit.export.parts import ANALOG_SCALE_V, board_parts, initial_lags

__all__ = ["modelica_model", "export_modelica", "ModelicaExport", "package_dir", "copy_package", "default_t_end",
           "default_name", "render_model", "board_model", "saturable", "BIG"]

BIG = MODELICA_BIG
"""What a Modelica model writes for ∞ (:data:`pdnn_circuit.core.infinity.MODELICA_BIG`)."""

_PKG = "PDNNCircuit"


def package_dir() -> Path:
    """The hand-written Modelica package ``PDNNCircuit`` shipped with pdnn_circuit."""
    return Path(__file__).resolve().parents[1] / "modelica" / _PKG


# ------------------------------------------------------------------ formatting
def _num(x) -> str:
    """A number as Modelica text (``%.17g``; infinite values as ``±1e+300``):
    :func:`pdnn_circuit.core.infinity.render_number`, target ``"modelica"``."""
    return render_number(x, "modelica")


def _term(x) -> str:
    """A number as an operand (negative numbers in parentheses: ``a + -b`` is not Modelica)."""
    t = _num(x)
    return f"({t})" if t.startswith("-") else t


def _vec(v) -> str:
    return "{" + ", ".join(_num(x) for x in np.ravel(v)) + "}"


def _mat(a, indent="    ") -> str:
    a = np.asarray(a, dtype=float)
    rows = [", ".join(_num(x) for x in row) for row in a]
    return "[" + (";\n" + indent + " ").join(rows) + "]"


def _ident(name: str) -> str:
    out = re.sub(r"[^A-Za-z0-9_]", "_", name)
    if not out or not (out[0].isalpha() or out[0] == "_"):
        out = "M_" + out
    return out


def default_t_end(lvi, lam: float, *, tol: float = 1e-9) -> float:
    """Circuit seconds a cross-check simulates: 1.5 × the ideal circuit's settling time
    to ``tol`` (eq. (32) from d = 0), at least 20 λ, rounded up to a whole λ."""
    from pdnn_circuit.core.ideal import ideal_transient

    run = ideal_transient(lvi, tol=tol)
    ts = float(run.settle_time[0]) if run.status == "settled" else float(run.t)
    return float(max(20.0, math.ceil(1.5 * ts))) * lam


# ------------------------------------------------------------------ rendering
def board_model(qp_or_lvi, circuit, seed=0, sparse=False, programming="scaled"):
    """The lowered board (board 0 of the seed) a model renders
    (:func:`pdnn_circuit.circuit.emulator.prepare`)."""
    from pdnn_circuit.circuit.emulator import prepare

    return prepare(qp_or_lvi, circuit, seed=seed, sparse=sparse, programming=programming).instance(0)


_SAT_MARGIN = 1e-6
"""Relative margin of the rail used to prove that a multiplier cannot saturate."""


def saturable(MA, om, rail) -> np.ndarray:
    """Which multipliers can reach the rail: ``|w|·rail·(1 + 1e-6) + |o| ≥ rail``.

    A multiplier's input is an integrator output or a Σ3 output, both held within
    ``±rail``; where ``|w|·rail + |o| < rail`` its output cannot saturate, so its clip
    is the identity and the linear form is exact (the emulator's own fast path rests on
    the same bound, evaluated at the current state).
    """
    if not math.isfinite(rail):
        return np.zeros(np.shape(MA), dtype=bool)
    return np.abs(MA) * rail * (1.0 + _SAT_MARGIN) + np.abs(om) >= rail


def _render(board, name: str, t_end: float | None, d0=None) -> str:
    from pdnn_circuit.circuit.emulator import program

    net = board.structure()
    R = board.real
    s = board.spec
    lvi = board.lvi
    k = board.k
    rail = board.rail
    fin_rail = math.isfinite(rail)
    bw = board.has_bandwidth
    b = 0
    parts = board_parts(board)
    model = program(board)
    y0 = initial_lags(board, model, d0)
    clip_in = parts.input_range is not None
    mpole = parts.mul_tau is not None

    def sat(expr):
        return f"noEvent(min(max({expr}, -rail), rail))" if fin_rail else expr

    # multipliers: linear part (provably unsaturated) and the saturable ones; with an
    # output pole every product is a state (each multiplier a part)
    mult = {}
    for tag in BANKS:
        MA, om, gs, o = board.bank(tag, b)
        sm = saturable(MA, om, rail)
        G = np.where(sm, 0.0, gs * MA)
        c = np.sum(np.where(sm, 0.0, gs * om), axis=1) + o
        x = f"x{tag}" if clip_in else BANK_INPUT[tag]
        mult[tag] = (sm, G, c, MA, om, gs, x)

    L = []
    a = L.append
    a(f"model {name}")
    a(f'  "LVI-PDNN circuit (Fig. 1), k = {k} neurons (n = {lvi.n} primal), circuit {s.name}, '
      f'seed {R.seed}, {"sparse" if net.sparse else "dense"}; generated by pdnn-circuit"')
    a("  // Generated from the board the emulator runs: do not edit.")
    a("  // Volts and physical seconds; d = kappa * (problem-unit solution of the LVI).")
    a(f"  parameter Integer k = {k} \"neurons\";")
    a(f"  parameter Real lam(unit = \"s\") = {_num(s.lam)} \"nominal integrator time constant lambda = RC\";")
    a(f"  parameter Real kappa(unit = \"V\") = {_num(board.kappa)} \"signal scale, volts per problem unit\";")
    if fin_rail:
        a(f"  parameter Real rail(unit = \"V\") = {_num(rail)} \"op-amp output saturation\";")
    a("  // ---- programmed inputs (the LVI: weights dimensionless, sources in volts)")
    a(f"  parameter Real M[k, k] = {_mat(lvi.M)} \"LVI weights M[i,j] (programmed)\";")
    a(f"  parameter Real pV[k](each unit = \"V\") = {_vec(board.p_v)} \"kappa p\";")
    a(f"  parameter Real loV[k](each unit = \"V\") = {_vec(board.lo_v[b])} \"limiter lower thresholds: kappa lo + dlo\";")
    a(f"  parameter Real hiV[k](each unit = \"V\") = {_vec(board.hi_v[b])} \"limiter upper thresholds: kappa hi + dhi\";")
    a("  // ---- the board: sampled component values (Realization, instance 0 of the seed)")
    for tag, sigma, role in (("A", "Sigma1", "M[i,j] d[j]"), ("B", "Sigma4", "M[j,i] e[j]")):
        sm, G, c, MA, om, gs, x = mult[tag]
        if mpole:
            R_o = R.o1[b] if tag == "A" else R.o4[b]
            if parts.analog:
                gain, weight = parts.bank(tag)
                a(f"  parameter Real gm{tag}[k, k] = {_mat(gain)} \"multiplier gain factors 1 + eps ({role})\";")
                a(f"  parameter Real Y{tag}[k, k](each unit = \"V\") = {_mat(ANALOG_SCALE_V * weight)} "
                  f"\"weight voltages Y = {_num(ANALOG_SCALE_V)} V * w (programmed weights)\";")
            else:
                a(f"  parameter Real W{tag}[k, k] = {_mat(MA)} \"multiplier gain x programmed weight ({role})\";")
            a(f"  parameter Real om{tag}[k, k](each unit = \"V\") = {_mat(om)} \"multiplier output offsets\";")
            a(f"  parameter Real gs{tag}[k, k] = {_mat(gs)} \"{sigma} input gains\";")
            a(f"  parameter Real o{tag}[k](each unit = \"V\") = {_vec(R_o)} \"{sigma} output offsets\";")
            continue
        a(f"  parameter Real G{tag}[k, k] = {_mat(G)} \"{sigma} input gain x multiplier gain x weight "
          f"({role}); 0 for the {int(sm.sum())} saturable multipliers\";")
        a(f"  parameter Real c{tag}[k](each unit = \"V\") = {_vec(c)} \"{sigma} output offset + its "
          f"gains x the unsaturable multipliers' offsets\";")
    if clip_in:
        a(f"  parameter Real inRange(unit = \"V\") = {_num(parts.input_range)} \"multiplier input range\";")
    if mpole:
        a(f"  parameter Real Tmul(unit = \"s\") = {_num(parts.mul_tau)} \"multiplier output pole 1/(2 pi bandwidth)\";")
        if parts.mul_slew is not None:
            a(f"  parameter Real SRmul(unit = \"V/s\") = {_num(parts.mul_slew)} \"multiplier output slew rate\";")
    if parts.int_tau is not None:
        a(f"  parameter Real Tri(unit = \"s\") = {_num(parts.int_tau)} \"integrator op-amp pole 1/(2 pi GBW)\";")
    if parts.lim_tau is not None:
        a(f"  parameter Real Trec(unit = \"s\") = {_num(parts.lim_tau)} \"limiter overdrive recovery time\";")
    a(f"  parameter Real hasMd[k] = {_vec(R.hasMd.astype(float))} \"1 where neuron i has Sigma1\";")
    a(f"  parameter Real hasMTe[k] = {_vec(R.hasMTe.astype(float))} \"1 where neuron i has Sigma4\";")
    g2, g3, g5 = R.g2[b], R.g3[b], R.g5[b]
    for nm, val, desc in (("g2d", g2[:, 0], "Sigma2 gain of d"), ("g2Md", g2[:, 1], "Sigma2 gain of Md"),
                          ("g2p", g2[:, 2], "Sigma2 gain of p"), ("o2", R.o2[b], "Sigma2 output offsets"),
                          ("g3g", g3[:, 0], "Sigma3 gain of g"), ("g3d", g3[:, 1], "Sigma3 gain of d"),
                          ("o3", R.o3[b], "Sigma3 output offsets"), ("g5e", g5[:, 0], "Sigma5 gain of e"),
                          ("g5MTe", g5[:, 1], "Sigma5 gain of MTe"), ("o5", R.o5[b], "Sigma5 output offsets"),
                          ("lamRatio", R.lam_ratio[b], "each integrator's lambda_i / lambda"),
                          ("oI", R.oI[b], "integrator input offsets")):
        unit = '(each unit = "V")' if nm[0] == "o" else ""
        a(f"  parameter Real {nm}[k]{unit} = {_vec(val)} \"{desc}\";")
    a("  parameter Real Tint[k](each unit = \"s\") = lam*lamRatio \"each integrator's time constant\";")
    roles = SUMMER_ROLES
    if bw:
        for i, role in enumerate(roles):
            tau = np.where(R.tau[b, i] > 0, R.tau[b, i], 1.0)
            a(f"  parameter Real tau{role}[k] = {_vec(tau)} \"pole of the {role} summers, units of lambda\";")
    a("  // ---- components and nets")
    a(f"  {_PKG}.Limiter lim[k](uMin = loV, uMax = hiV, each knee = {_num(s.lim_knee)});")
    if d0 is not None:
        a(f"  parameter Real d0V[k](each unit = \"V\") = {_vec(y0['d'])} \"integrator outputs at release\";")
    start = "y_start = d0V" if d0 is not None else "each y_start = 0"
    a(f"  {_PKG}.Integrator integ[k](T = Tint, offset = oI, each A0 = {_num(s.int_dc_gain)}, "
      f"each slewRate = {_num(s.slew_rate)}, each yMax = {_num(rail)}, {start});")
    a("  Real d[k](each unit = \"V\") \"integrator outputs\";")
    for i, role in enumerate(roles):
        desc = {"Md": "Sigma1 output (M d)_i", "s": "Sigma2 output, the limiter input",
                "e": "Sigma3 output P(s) - d", "MTe": "Sigma4 output (M^T e)_i",
                "r": "Sigma5 output, the integrator input"}[role]
        if bw:
            a(f"  Real {role}[k](each unit = \"V\", start = {_vec(y0[role])}, "
              f"each fixed = true) \"{desc}\";")
        else:
            a(f"  Real {role}[k](each unit = \"V\") \"{desc}\";")
        a(f"  Real {role}_t[k](each unit = \"V\") \"target of {role}\";")
    a("  Real g[k](each unit = \"V\") \"limiter outputs\";")
    a("  Real MdSum[k](each unit = \"V\") \"Sigma1 before its saturation\";")
    a("  Real MTeSum[k](each unit = \"V\") \"Sigma4 before its saturation\";")
    for tag in BANKS:
        if clip_in:
            a(f"  Real x{tag}[k](each unit = \"V\") \"inputs of the {tag} multipliers, clipped to the input range\";")
        if mpole:
            a(f"  Real m{tag}[k, k](each unit = \"V\", start = {_mat(y0['m' + tag])}, each fixed = true) "
              f"\"{tag} multiplier outputs (output pole)\";")
            a(f"  Real P{tag}[k, k](each unit = \"V\") \"{tag} multiplier products (the outputs' targets)\";")
        elif mult[tag][0].any():
            a(f"  Real lin{tag}[k](each unit = \"V\") \"{'Sigma1' if tag == 'A' else 'Sigma4'}: "
              f"the linear (unsaturable) part\";")
    if parts.int_tau is not None:
        a(f"  Real ri[k](each unit = \"V\", start = {_vec(y0['ri'])}, each fixed = true) "
          f"\"integrator op-amp outputs: r through the op-amp pole\";")
    if parts.lim_tau is not None:
        a(f"  Real q[k](each unit = \"V\", start = {_vec(y0['q'])}, each fixed = true) "
          f"\"stored limiter overdrive\";")
        a("  Real ov[k](each unit = \"V\") \"limiter overdrive s - clip(s, loV, hiV)\";")
    a("equation")
    a("  d = integ.y;")
    if clip_in:
        a("  for i in 1:k loop")
        for tag in BANKS:
            a(f"    x{tag}[i] = noEvent(min(max({BANK_INPUT[tag]}[i], -inRange), inRange));")
        a("  end for;")
    for tag, out in (("A", "MdSum"), ("B", "MTeSum")):
        sm, G, c, MA, om, gs, x = mult[tag]
        if mpole:
            if parts.analog:
                prod = f"gm{tag}[i, j]*{x}[j]*Y{tag}[i, j]/{_num(ANALOG_SCALE_V)} + om{tag}[i, j]"
            else:
                prod = f"W{tag}[i, j]*{x}[j] + om{tag}[i, j]"
            rate = f"(P{tag}[i, j] - m{tag}[i, j])/Tmul"
            if parts.mul_slew is not None:
                rate = f"noEvent(min(max({rate}, -SRmul), SRmul))"
            a("  for i in 1:k loop")
            a("    for j in 1:k loop")
            a(f"      P{tag}[i, j] = {sat(prod)};")
            a(f"      der(m{tag}[i, j]) = {rate};")
            a("    end for;")
            a("  end for;")
            a(f"  {out} = (gs{tag} .* m{tag})*ones(k) + o{tag};")
            continue
        if not sm.any():
            a(f"  {out} = G{tag}*{x} + c{tag};")
            continue
        a(f"  lin{tag} = G{tag}*{x} + c{tag};")
        a(f"  // saturable multipliers: input gain * sat((1 + eps_m) weight * {x}[j] + offset)")
        for i in range(k):
            terms = [f"{_term(gs[i, j])}*{sat(f'{_term(MA[i, j])}*{x}[{j + 1}] + {_term(om[i, j])}')}"
                     for j in np.flatnonzero(sm[i])]
            a(f"  {out}[{i + 1}] = lin{tag}[{i + 1}]" + "".join(f"\n    + {t}" for t in terms) + ";")
    if fin_rail:
        a("  for i in 1:k loop")
        a(f"    Md_t[i] = {sat('MdSum[i]')}*hasMd[i];")
        a(f"    s_t[i] = {sat('g2d[i]*d[i] - g2Md[i]*Md[i] - g2p[i]*pV[i] + o2[i]')};")
        a(f"    e_t[i] = {sat('g3g[i]*g[i] - g3d[i]*d[i] + o3[i]')};")
        a(f"    MTe_t[i] = {sat('MTeSum[i]')}*hasMTe[i];")
        a(f"    r_t[i] = {sat('g5e[i]*e[i] + g5MTe[i]*MTe[i] + o5[i]')};")
        a("  end for;")
    else:
        a("  Md_t = MdSum .* hasMd;")
        a("  s_t = g2d .* d - g2Md .* Md - g2p .* pV + o2;")
        a("  e_t = g3g .* g - g3d .* d + o3;")
        a("  MTe_t = MTeSum .* hasMTe;")
        a("  r_t = g5e .* e + g5MTe .* MTe + o5;")
    for role in roles:
        if bw:
            a(f"  der({role}) = ({role}_t - {role}) ./ (lam*tau{role});")
        else:
            a(f"  {role} = {role}_t;")
    if parts.lim_tau is not None:
        a("  for i in 1:k loop")
        a("    ov[i] = s[i] - noEvent(min(max(s[i], loV[i]), hiV[i]));")
        a("  end for;")
        a("  der(q) = (ov - q)/Trec;")
        a("  lim.u = s + q;")
    else:
        a("  lim.u = s;")
    a("  g = lim.y;")
    if parts.int_tau is not None:
        a("  der(ri) = (r - ri)/Tri;")
        a("  integ.u = ri;")
    else:
        a("  integ.u = r;")
    if t_end is not None:
        a(f"  annotation(experiment(StartTime = 0, StopTime = {_num(t_end)}, Tolerance = 1e-10, "
          f"Interval = {_num(t_end / 1000)}));")
    a(f"end {name};")
    return "\n".join(L) + "\n"


def default_name(spec_name, k, seed, sparse):
    return _ident(f"PDNN_k{k}_{spec_name}_seed{seed}" + ("_sparse" if sparse else ""))


def render_model(board, name=None, t_end=None, d0=None) -> str:
    """Modelica source of board 0 of a lowered :class:`~pdnn_circuit.circuit.board.Board`.

    Parameters
    ----------
    board : Board — from :func:`pdnn_circuit.circuit.board.lower` (it needs its netlist)
    name : str, optional — model name (default ``PDNN_k<k>_<circuit>_seed<seed>``)
    t_end : float, optional — circuit seconds for the ``experiment`` annotation
    d0 : array (k,), optional — the integrators' start, problem units (default 0:
        discharged); every lag starts at its value for it (the emulator's
        ``initial_state(d0)``)

    Returns
    -------
    str — as :func:`modelica_model` (which lowers the problem and calls this)
    """
    board = board.instance(0)
    name = _ident(name) if name else default_name(board.spec.name, board.k, board.seed, board.sparse)
    return _render(board, name, t_end, d0)


def modelica_model(qp_or_lvi, *, circuit="ideal", seed=0, sparse=False, name=None, t_end=None,
                   programming="scaled") -> str:
    """Modelica source of the complete circuit for a QP (or LVI), its data as parameters.

    Parameters
    ----------
    qp_or_lvi : QP or LVI
    circuit : str or CircuitSpec — ``ideal``, ``typical``, a TOML file or a spec
    seed : int — the board (instance 0 of the seed, as ``solve(..., seed=seed)``)
    sparse : bool — the sparse netlist's realization (rendered with full k×k arrays)
    name : str, optional — model name (default ``PDNN_k<k>_<circuit>_seed<seed>``)
    t_end : float, optional — circuit seconds for the ``experiment`` annotation
    programming : {"scaled", "raw"} — how the problem is programmed
        (:func:`pdnn_circuit.circuit.board.lower`); the model's ``d`` is the programmed state

    Returns
    -------
    str — one ``model`` that uses the package ``PDNNCircuit`` (Limiter, Integrator);
    byte-identical for the same input.
    """
    board = board_model(qp_or_lvi, circuit, seed, sparse, programming)
    name = _ident(name) if name else default_name(board.spec.name, board.k, seed, sparse)
    return _render(board, name, t_end)


@dataclass
class ModelicaExport:
    """What :func:`export_modelica` wrote."""

    out_dir: str
    package_dir: str
    model_path: str
    name: str
    k: int
    n: int
    kappa: float
    circuit: str
    seed: int
    sparse: bool
    t_end: float
    files: list

    def to_dict(self) -> dict:
        return {"out_dir": self.out_dir, "package_dir": self.package_dir, "model_path": self.model_path,
                "model": self.name, "k": self.k, "n": self.n, "kappa_V_per_unit": self.kappa,
                "circuit": self.circuit, "seed": self.seed, "sparse": self.sparse, "t_end_s": self.t_end,
                "files": list(self.files)}


def copy_package(out_dir: Path) -> list:
    dst = out_dir / _PKG
    dst.mkdir(parents=True, exist_ok=True)
    files = []
    for src in sorted(package_dir().iterdir()):
        if src.is_file() and (src.suffix == ".mo" or src.name == "package.order"):
            with atomic_write(dst / src.name, "wb") as fh:
                fh.write(src.read_bytes())
            files.append(str(dst / src.name))
    return files


def export_modelica(qp_or_lvi, out_dir, *, circuit="ideal", seed=0, sparse=False, name=None,
                    t_end=None, programming="scaled") -> ModelicaExport:
    """Write ``out_dir/PDNNCircuit/`` (the package) and ``out_dir/<name>.mo`` (the circuit).

    Also writes ``out_dir/simulate_<name>.mos``, an OpenModelica script. ``t_end``
    (circuit seconds, default :func:`default_t_end`) goes into the model's experiment
    annotation and the script. ``programming``: as :func:`modelica_model`.
    """
    board = board_model(qp_or_lvi, circuit, seed, sparse, programming)
    spec = board.spec
    if t_end is None:
        t_end = default_t_end(board.lvi, spec.lam)
    t_end = float(t_end)
    if not (t_end > 0 and math.isfinite(t_end)):
        raise ValueError(f"t_end: must be a finite number > 0, got {t_end!r}")
    name = _ident(name) if name else default_name(spec.name, board.k, seed, sparse)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    files = copy_package(out)
    path = out / f"{name}.mo"
    text = _render(board, name, t_end)
    with atomic_write(path) as fh:
        fh.write(text)
    files.append(str(path))
    mos = out / f"simulate_{name}.mos"
    with atomic_write(mos) as fh:
        fh.write(
            "// OpenModelica: omc simulate_%s.mos  (writes %s_res.csv)\n"
            "loadFile(\"%s/package.mo\"); getErrorString();\n"
            "loadFile(\"%s.mo\"); getErrorString();\n"
            "simulate(%s, startTime = 0, stopTime = %s, numberOfIntervals = 1000, tolerance = 1e-10, "
            "method = \"dassl\", outputFormat = \"csv\"); getErrorString();\n"
            % (name, name, _PKG, name, name, _num(t_end)))
    files.append(str(mos))
    return ModelicaExport(out_dir=str(out), package_dir=str(out / _PKG), model_path=str(path), name=name,
                          k=board.k, n=board.lvi.n, kappa=board.kappa, circuit=spec.name, seed=seed,
                          sparse=sparse, t_end=t_end, files=files)


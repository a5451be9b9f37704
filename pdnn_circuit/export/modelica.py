"""The emulator's circuit as Modelica source, and its cross-check with rumoca.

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
* Σ2 ``s* = sat(g2d .* d − g2Md .* Md − g2p .* p + o2)``;
* the limiters: an array of :mod:`PDNNCircuit.Limiter` (hard clip, or the soft knee
  ``lo + w·softplus((x−lo)/w) − w·softplus((x−hi)/w)``, ``softplus`` in numpy's
  ``logaddexp(0, ·)`` form) on ``[lo + δlo, hi + δhi]``;
* Σ3 ``e* = sat(g3g .* g − g3d .* d + o3)``; the B multipliers and Σ4 like Σ1 on ``e``;
  Σ5 ``r* = sat(g5e .* e + g5MTe .* MTe + o5)``;
* the integrators: an array of :mod:`PDNNCircuit.Integrator`,
  ``T der(d) = r + V_os − d/A₀`` with ``T = λ·lam_ratio``, the rate clipped to the
  slew rate and held at zero while the output sits at a rail pushing outwards;
* each summer's net is its target ``X = X*`` when the op-amps are ideal, and with a
  finite GBW a state with the pole ``λτ der(X) = X* − X`` (τ in units of λ, the
  realization's), started at the emulator's initial state (the summers' outputs for
  discharged integrators). A pole of a summer that a sparse netlist does not have is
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
import os
import re
import shutil
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from pdnn_circuit.circuit.roles import BANKS, BANK_INPUT, SUMMER_ROLES
from pdnn_circuit.core.atomic import atomic_write
from pdnn_circuit.core.infinity import MODELICA_BIG, render_number
from pdnn_circuit.crosscheck.common import Crosscheck, ToolMissing, tube_violations
from pdnn_circuit.core.qp import QP

__all__ = ["modelica_model", "render_model", "board_model", "export_modelica", "ModelicaExport", "run_rumoca",
           "crosscheck_rumoca",
           "package_dir", "default_t_end", "saturable", "BIG"]

BIG = MODELICA_BIG
"""What a Modelica model writes for ∞ (:data:`pdnn_circuit.core.infinity.MODELICA_BIG`)."""

_PKG = "PDNNCircuit"
_INSTALL_HINT = "pip install rumoca"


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
def board_model(qp_or_lvi, circuit, seed=0, sparse=False):
    """The lowered board (board 0 of the seed) a model renders
    (:func:`pdnn_circuit.circuit.emulator.prepare`)."""
    from pdnn_circuit.circuit.emulator import prepare

    return prepare(qp_or_lvi, circuit, seed=seed, sparse=sparse).instance(0)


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


def _render(board, name: str, t_end: float | None) -> str:
    """The Modelica model of board 0 of a lowered :class:`~pdnn_circuit.circuit.board.Board`."""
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

    def sat(expr):
        return f"noEvent(min(max({expr}, -rail), rail))" if fin_rail else expr

    # multipliers: linear part (provably unsaturated) and the saturable ones
    mult = {}
    for tag in BANKS:
        MA, om, gs, o = board.bank(tag, b)
        sm = saturable(MA, om, rail)
        G = np.where(sm, 0.0, gs * MA)
        c = np.sum(np.where(sm, 0.0, gs * om), axis=1) + o
        mult[tag] = (sm, G, c, MA, om, gs, BANK_INPUT[tag])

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
        a(f"  parameter Real G{tag}[k, k] = {_mat(G)} \"{sigma} input gain x multiplier gain x weight "
          f"({role}); 0 for the {int(sm.sum())} saturable multipliers\";")
        a(f"  parameter Real c{tag}[k](each unit = \"V\") = {_vec(c)} \"{sigma} output offset + its "
          f"gains x the unsaturable multipliers' offsets\";")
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
    a(f"  {_PKG}.Integrator integ[k](T = Tint, offset = oI, each A0 = {_num(s.int_dc_gain)}, "
      f"each slewRate = {_num(s.slew_rate)}, each yMax = {_num(rail)}, each y_start = 0);")
    a("  Real d[k](each unit = \"V\") \"integrator outputs\";")
    y0 = program(board).initial_state()[b]
    for i, role in enumerate(roles):
        desc = {"Md": "Sigma1 output (M d)_i", "s": "Sigma2 output, the limiter input",
                "e": "Sigma3 output P(s) - d", "MTe": "Sigma4 output (M^T e)_i",
                "r": "Sigma5 output, the integrator input"}[role]
        if bw:
            a(f"  Real {role}[k](each unit = \"V\", start = {_vec(y0[k * (i + 1):k * (i + 2)])}, "
              f"each fixed = true) \"{desc}\";")
        else:
            a(f"  Real {role}[k](each unit = \"V\") \"{desc}\";")
        a(f"  Real {role}_t[k](each unit = \"V\") \"target of {role}\";")
    a("  Real g[k](each unit = \"V\") \"limiter outputs\";")
    a("  Real MdSum[k](each unit = \"V\") \"Sigma1 before its saturation\";")
    a("  Real MTeSum[k](each unit = \"V\") \"Sigma4 before its saturation\";")
    for tag in BANKS:
        if mult[tag][0].any():
            a(f"  Real lin{tag}[k](each unit = \"V\") \"{'Sigma1' if tag == 'A' else 'Sigma4'}: "
              f"the linear (unsaturable) part\";")
    a("equation")
    a("  d = integ.y;")
    for tag, out in (("A", "MdSum"), ("B", "MTeSum")):
        sm, G, c, MA, om, gs, x = mult[tag]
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
    a("  lim.u = s;")
    a("  g = lim.y;")
    a("  integ.u = r;")
    if t_end is not None:
        a(f"  annotation(experiment(StartTime = 0, StopTime = {_num(t_end)}, Tolerance = 1e-10, "
          f"Interval = {_num(t_end / 1000)}));")
    a(f"end {name};")
    return "\n".join(L) + "\n"


def _default_name(spec_name, k, seed, sparse):
    return _ident(f"PDNN_k{k}_{spec_name}_seed{seed}" + ("_sparse" if sparse else ""))


def render_model(board, name=None, t_end=None) -> str:
    """Modelica source of board 0 of a lowered :class:`~pdnn_circuit.circuit.board.Board`.

    Parameters
    ----------
    board : Board — from :func:`pdnn_circuit.circuit.board.lower` (it needs its netlist)
    name : str, optional — model name (default ``PDNN_k<k>_<circuit>_seed<seed>``)
    t_end : float, optional — circuit seconds for the ``experiment`` annotation

    Returns
    -------
    str — as :func:`modelica_model` (which lowers the problem and calls this)
    """
    board = board.instance(0)
    name = _ident(name) if name else _default_name(board.spec.name, board.k, board.seed, board.sparse)
    return _render(board, name, t_end)


def modelica_model(qp_or_lvi, *, circuit="ideal", seed=0, sparse=False, name=None, t_end=None) -> str:
    """Modelica source of the complete circuit for a QP (or LVI), its data as parameters.

    Parameters
    ----------
    qp_or_lvi : QP or LVI
    circuit : str or CircuitSpec — ``ideal``, ``typical``, a TOML file or a spec
    seed : int — the board (instance 0 of the seed, as ``solve(..., seed=seed)``)
    sparse : bool — the sparse netlist's realization (rendered with full k×k arrays)
    name : str, optional — model name (default ``PDNN_k<k>_<circuit>_seed<seed>``)
    t_end : float, optional — circuit seconds for the ``experiment`` annotation

    Returns
    -------
    str — one ``model`` that uses the package ``PDNNCircuit`` (Limiter, Integrator);
    byte-identical for the same input.
    """
    board = board_model(qp_or_lvi, circuit, seed, sparse)
    name = _ident(name) if name else _default_name(board.spec.name, board.k, seed, sparse)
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


def _copy_package(out_dir: Path) -> list:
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
                    t_end=None) -> ModelicaExport:
    """Write ``out_dir/PDNNCircuit/`` (the package) and ``out_dir/<name>.mo`` (the circuit).

    Also writes ``out_dir/simulate_<name>.mos``, an OpenModelica script. ``t_end``
    (circuit seconds, default :func:`default_t_end`) goes into the model's experiment
    annotation and the script.
    """
    board = board_model(qp_or_lvi, circuit, seed, sparse)
    spec = board.spec
    if t_end is None:
        t_end = default_t_end(board.lvi, spec.lam)
    t_end = float(t_end)
    if not (t_end > 0 and math.isfinite(t_end)):
        raise ValueError(f"t_end: must be a finite number > 0, got {t_end!r}")
    name = _ident(name) if name else _default_name(spec.name, board.k, seed, sparse)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    files = _copy_package(out)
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


# ------------------------------------------------------------------ rumoca
def _rumoca():
    try:
        import rumoca
    except ImportError:
        raise ToolMissing(f"rumoca: not installed ({_INSTALL_HINT})") from None
    return rumoca


def _model_name(text: str) -> str:
    m = re.search(r"^model\s+([A-Za-z_][A-Za-z0-9_]*)", text, flags=re.M)
    if not m:
        raise ValueError("model: no 'model NAME' in the text")
    return m.group(1)


def _rumoca_message(exc) -> str:
    diags = getattr(exc, "diagnostics", None) or []
    parts = [str(exc)] + [f"{d.level}: {d.message}" + (f" (line {d.line})" if d.line else "") for d in diags]
    return "; ".join(p for p in parts if p)


def run_rumoca(model_text_or_dir, t_end: float, *, n_out: int = 1000, rtol: float = 1e-10,
               atol: float | None = None, solver: str = "rk-like", name: str | None = None,
               max_wall: float | None = None):
    """Compile and simulate a generated circuit model with rumoca.

    Parameters
    ----------
    model_text_or_dir : str or path — Modelica text of :func:`modelica_model`, or a
        directory written by :func:`export_modelica` (or the ``.mo`` file in it)
    t_end : float — circuit seconds
    n_out : int — output intervals (``dt = t_end / n_out``)
    rtol, atol : float — rumoca's error tolerances (atol default ``rtol``, volts)
    solver : str — rumoca solver id (``auto``, ``bdf``, ``rk-like``)
    name : str, optional — model name (default: read from the text)

    Returns
    -------
    (t, D, info) — ``t`` (T,) circuit seconds, ``D`` (T, k) integrator outputs in volts,
    ``info`` a dict with ``compile_s`` and ``simulate_s`` wall times.

    Raises
    ------
    ToolMissing — rumoca is not installed; RuntimeError — rumoca failed (its message).
    """
    rm = _rumoca()
    src = Path(model_text_or_dir) if isinstance(model_text_or_dir, os.PathLike) or (
        isinstance(model_text_or_dir, str) and "\n" not in model_text_or_dir) else None
    tmp = None
    try:
        if src is None:
            tmp = tempfile.mkdtemp(prefix="pdnn_modelica_")
            _copy_package(Path(tmp))
            name = name or _model_name(model_text_or_dir)
            mo = Path(tmp) / f"{name}.mo"
            mo.write_text(model_text_or_dir, encoding="utf-8")
        elif src.is_dir():
            cands = sorted(p for p in src.glob("*.mo"))
            if name:
                cands = [p for p in cands if p.stem == name]
            if len(cands) != 1:
                raise ValueError(f"{src}: expected one generated model *.mo, found {len(cands)}")
            mo = cands[0]
        else:
            mo = src
        if not mo.is_file():
            raise ValueError(f"{mo}: no such model file")
        text = mo.read_text(encoding="utf-8")
        name = name or _model_name(text)
        root = str(mo.parent)
        w0 = time.perf_counter()
        try:
            sess = rm.Session(roots=[root])
            model = sess.load(str(mo), model=name)
            w1 = time.perf_counter()
            cfg = rm.SimConfig(solver=solver, rtol=rtol, atol=rtol if atol is None else atol,
                               dt=t_end / n_out, max_wall_seconds=max_wall)
            res = model.simulate(t=(0.0, float(t_end)), config=cfg)
        except rm.RumocaError as exc:
            raise RuntimeError(f"rumoca: {_rumoca_message(exc)}") from None
        except BaseException as exc:  # the native extension raises plain errors too (pyo3 panics)
            if isinstance(exc, (KeyboardInterrupt, SystemExit)):
                raise
            raise RuntimeError(f"rumoca: {type(exc).__name__}: {exc}") from None
        w2 = time.perf_counter()
        k = int(re.search(r"parameter Integer k = (\d+)", text).group(1))
        names = set(res.names)
        cols = []
        for i in range(1, k + 1):
            for cand in (f"d[{i}]", f"integ[{i}].y"):
                if cand in names:
                    cols.append(np.asarray(res[cand], dtype=float))
                    break
            else:
                raise RuntimeError(f"rumoca: result has no d[{i}] (variables: {', '.join(res.names[:8])}, ...)")
        t = np.asarray(res.time, dtype=float)
        D = np.column_stack(cols)
        if D.shape[0] != t.shape[0] or not np.all(np.isfinite(D)):
            raise RuntimeError(f"rumoca: trajectory not finite or of the wrong length "
                               f"(termination: {res.termination})")
        info = {"compile_s": w1 - w0, "simulate_s": w2 - w1, "termination": res.termination,
                "points": int(t.shape[0]), "model": name, "rumoca_version": rm.version()}
        return t, D, info
    finally:
        if tmp is not None:
            shutil.rmtree(tmp, ignore_errors=True)


def crosscheck_rumoca(qp, *, circuit="ideal", seed=0, sparse=False, tol=1e-9, value_tol=None, time_tol=None,
                      final_tol=1e-6, t_end=None, rtol=1e-10, solver="rk-like", out_step=0.02,
                      max_points=20_000, keep_dir=None) -> Crosscheck:
    """Export the circuit, simulate it with rumoca and with the emulator, compare.

    Both run from discharged integrators to ``t_end`` circuit seconds (default
    :func:`default_t_end`); the emulator with ``run_model(model, tol=tol, t_max=t_end,
    record=True, stop_on_settle=False)``. Compared in problem units (V/κ):

    * ``final_max_abs_diff = ‖d_rumoca(t_end) − d_emulator(t_end)‖∞ ≤ final_tol``;
    * the tube: rumoca's trajectory, read at the emulator's recorded step times, must
      lie in the emulator's band widened by ``time_tol`` and ``value_tol``
      (:func:`crosscheck.tube_violations`). rumoca writes a dense grid (every
      ``out_step`` λ) and is interpolated there, not the emulator: the emulator records
      only its adaptive steps (up to ~0.75 λ apart on the paper QP), between which a
      straight line misses the curve by up to ~1e-5 units, while rumoca's grid, 40× finer,
      misses it by ~1e-8.

    Default tolerances and why:

    * ``time_tol`` = half rumoca's output interval, ``out_step/2 · λ`` = 0.01 λ (the
      grid is coarsened to at most ``max_points`` samples for long runs, and the time
      band with it): rumoca's trajectory is known on that grid and read between grid points by linear interpolation, so half the
      grid spacing is the time resolution of the comparison. It also absorbs limiter
      switchings (kinks) that fall a little earlier or later in the other solver
      (rumoca steps over the kinks of ``min``/``max``, ``noEvent``). In the fast first
      λ of the transient the chord between grid points misses the curve by up to
      ~4e-5 units (measured on the paper QP; it falls as the grid spacing squared),
      which the time band covers.
    * ``value_tol = 1e-7`` units: both simulators hold local errors of ~1e-11
      (emulator ``0.01·tol``, rumoca ``rtol``); what remains is the interpolation of
      rumoca's grid, measured on the paper QP after the first 5 λ as 8e-8 at a grid of
      0.02 λ and 4e-9 at 0.005 λ (∝ spacing², so the solvers agree far better); 1e-7 is
      10× tighter than the issue's 1e-6 agreement level, with the time band for the rest.
    * ``final_tol = 1e-6`` units (the issue's figure; met by ~1e-11 on the paper QP).

    Returns
    -------
    Crosscheck — ``extra`` has the model name, κ, rumoca's compile and simulate times,
    ``max_abs_diff_at_emulator_steps``, and the optimum errors
    ``‖d(t_end) − d*‖∞`` of both against the ideal optimum (``pdnn.solve(qp, tol=1e-11)``).
    """
    from pdnn_circuit.circuit.emulator import program, run_model
    from pdnn_circuit.circuit.solve import solve

    if not isinstance(qp, QP):
        raise TypeError(f"qp: expected a QP, got {type(qp).__name__}")
    _rumoca()  # fail early (ToolMissing) before any work
    board = board_model(qp, circuit, seed, sparse)
    model = program(board)
    spec = board.spec
    lam = spec.lam
    if t_end is None:
        t_end = default_t_end(board.lvi, lam)
    t_end = float(t_end)
    value_tol = 1e-7 if value_tol is None else float(value_tol)
    name = _default_name(spec.name, board.k, seed, sparse)
    text = _render(board, name, t_end)
    if keep_dir is not None:
        export_modelica(qp, keep_dir, circuit=circuit, seed=seed, sparse=sparse, t_end=t_end)
    w0 = time.perf_counter()
    run = run_model(model, tol=tol, t_max=t_end, record=True, stop_on_settle=False, max_steps=1_000_000,
                    max_wall=300.0)
    emu_wall = time.perf_counter() - w0
    n_out = min(max(100, int(math.ceil(t_end / (out_step * lam)))), max_points)
    time_tol = 0.5 * t_end / n_out if time_tol is None else float(time_tol)
    w0 = time.perf_counter()
    t_tool, D_tool, info = run_rumoca(text, t_end, rtol=rtol, solver=solver, name=name, n_out=n_out)
    tool_wall = time.perf_counter() - w0
    kap = model.kappa
    k = model.k
    t_emu = run.t
    D_emu = run.ys[:, 0, :k] / kap
    Y_tool = D_tool / kap
    # rumoca may repeat a time point (events): keep the last value of each time for np.interp
    keep = np.r_[np.diff(t_tool) > 0, True]
    tt, YY = t_tool[keep], Y_tool[keep]
    Y_at = np.column_stack([np.interp(t_emu, tt, YY[:, j]) for j in range(k)])
    final_diff = float(np.max(np.abs(Y_tool[-1] - D_emu[-1])))
    viol = tube_violations(t_emu, D_emu, t_emu, Y_at, value_tol=value_tol, time_tol=time_tol)
    ref = solve(qp, tol=1e-11)
    d_star = ref.d
    extra = {"model": name, "circuit": spec.name, "seed": seed, "sparse": sparse, "kappa_V_per_unit": kap,
             "rumoca_compile_s": info["compile_s"], "rumoca_simulate_s": info["simulate_s"],
             "rumoca_version": info["rumoca_version"], "rumoca_points": info["points"], "rumoca_solver": solver,
             "rumoca_rtol": rtol, "emulator_status": run.status, "emulator_steps": run.steps,
             "emulator_tol": tol,
             "max_abs_diff_at_emulator_steps": float(np.max(np.abs(Y_at - D_emu))),
             "max_abs_diff_after_5_lambda": float(np.max(np.abs(Y_at - D_emu)[t_emu >= 5 * lam], initial=0.0)),
             "optimum_error": float(np.max(np.abs(Y_tool[-1] - d_star))),
             "emulator_optimum_error": float(np.max(np.abs(D_emu[-1] - d_star))),
             "reference_status": ref.status}
    if keep_dir is not None:
        extra["dir"] = str(keep_dir)
    return Crosscheck(tool="rumoca", k=k, final_max_abs_diff=final_diff, tube_violations=viol,
                      tool_wall_time_s=tool_wall, emulator_wall_time_s=emu_wall, final_tol=final_tol,
                      value_tol=value_tol, time_tol=time_tol, t_end=t_end, extra=extra)

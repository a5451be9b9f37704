"""SPICE export of the circuit (an ngspice deck; run by :mod:`pdnn_circuit.crosscheck.ngspice`).

:func:`spice_deck` renders the *same* object the emulator runs — the lowered
:class:`~pdnn_circuit.circuit.board.Board` (netlist, drawn values, programmed sources in
volts) — as an ngspice deck: one element group per netlist component (read by its kind,
role, bank and index fields), every value the realised one, written repr-exact
(``%.17g``; an infinite value, ``|x| ≥ 1e30``, is never written: its element is left
out). Elements (node names are the net names in lower case, ``d[3]`` → ``d_3``,
``mA[3,7]`` → ``ma_3_7``):

* programmable sources ``p[i]``, ``lo[i]``, ``hi[i]``: DC voltage sources (the
  thresholds carry the realised value ``κ·lo + δ_lo``; an infinite threshold of an
  ideal, rail-less circuit has no source and no limiter side);
* multiplier: ``B`` voltage source ``V = sat((1 + ε) w·v(x) + o)`` (``w`` the programmed,
  quantised weight; a multiplying DAC is this gain, ``(1 + ε) w`` one number); with a
  finite input range the input is ``clip(v(x), ±X)``; an analog multiplier
  (``multiplier.kind = "analog"``) is drawn as ``sat((1 + ε) v(x)·v(y)/10 V + o)`` with
  its weight voltage a DC source ``y = 10 V·w`` on node ``y<out>``; with a finite
  bandwidth the output is a lag of that product — a 1 F capacitor charged by a ``B``
  current source ``I = clip((P − v)/τ_m, ±SR_m)``, ``τ_m = 1/(2π·bandwidth)`` s,
  ``SR_m`` the multiplier's slew rate (V/s; no clip when infinite);
* summer: ``B`` voltage source ``V = sat(Σ (1 + ε_j) σ_j v(x_j) + V_os)``; with a finite
  GBW a behavioural first-order lag instead — a 1 F capacitor charged by a ``B`` current
  source ``I = (sat(...) − v)/(τ λ)``;
* limiter: ``B`` voltage source, ``min(max(x, lo), hi)`` or the soft knee
  ``lo + w·softplus((x − lo)/w) − w·softplus((x − hi)/w)`` with the overflow-free
  ``softplus(z) = max(z, 0) + ln(1 + exp(−|z|))`` (the emulator's ``logaddexp``); with
  overdrive recovery a lag ``q_i`` (1 F, ``I = (v(s) − clip(v(s), lo, hi) − v(q))/τ_R``)
  stores the overdrive and the limiter acts on ``x = v(s) + v(q)``;
* integrator: a 1 F capacitor charged by a ``B`` current source,
  ``I = clip((v(r) + V_os − v(d)/A₀)/(λ_i), ±SR)`` (V/s); with finite rails the current is
  gated to 0 while the output is at a rail and pushing outward, and the output net is
  the capacitor voltage clamped to ``±rail`` (the emulator's post-step clamp); with a
  finite op-amp GBW it integrates ``v(ri_i)`` instead of ``v(r)``, a lag
  ``I = (v(r) − v(ri))/τ_I``, ``τ_I = 1/(2π·GBW)``.

Each of these parts is drawn only when its effect is on (no input clip, weight source,
multiplier lag, op-amp lag or recovery lag otherwise).

``sat`` is ``min(max(·, −rail), rail)``. The integrators start discharged (``IC=0`` with
``uic``; or charged to a given ``d0``), every lag (band-limited summers, multipliers,
op-amp poles, recovery) at its value for that start (as
:meth:`CircuitModel.initial_state`). A ``.control`` block runs the ``.tran`` and writes
the integrator outputs with ``wrdata`` to ``pdnn_spice.out`` in the working directory.

"""

from __future__ import annotations

import math
import re

from pdnn_circuit.circuit import emulator
from pdnn_circuit.circuit.board import Board
from pdnn_circuit.core.infinity import is_infinite, render_number
from pdnn_circuit.export.parts import ANALOG_SCALE_V, board_parts, initial_lags

__all__ = ["spice_deck", "export_deck", "board_model", "SpiceDeck", "build_deck", "multiplier_part",
           "default_t_end", "stop_time", "OUTPUT_FILE", "T_END_FACTOR", "MAX_STEP_LAMBDA"]

OUTPUT_FILE = "pdnn_spice.out"
"""File (relative to ngspice's working directory) the deck's ``wrdata`` writes."""

T_END_FACTOR = 2.0
"""Default ``.tran`` stop time: this multiple of the emulator's settling time."""

T_END_MIN_LAMBDA = 10.0
"""Lower bound of the default stop time, in units of λ."""

MAX_STEP_LAMBDA = 0.1
"""Default maximum ``.tran`` step, in units of λ (λ/10). The local-truncation-error
control (reltol 1e-6) sets the step during the transient; this bound only matters
near equilibrium and keeps the recorded trajectory dense enough for the tube (λ/50
gave the same final states to 1e-11 on the paper QP at 5x the run time)."""

# Simulator options (trapezoidal rule, ngspice's default method). reltol 1e-6 bounds the
# Newton and local-truncation errors to ~1e-6 of each node's value, vntol/abstol/chgtol
# are far below any signal (the smallest programmed offsets are ~1e-4 V). Every element
# is piecewise linear (or, with a soft knee, smooth), so Newton's last iterate is exact
# to rounding and equilibria are reproduced to ~1e-11 whatever reltol is; reltol only
# shapes the transient. Measured on the paper QP (typical, sparse, 10 λ into the
# transient): reltol 1e-6 → 1.3e-7 from the emulator, 1e-4 → 7e-7; final states 5e-12.
_OPTIONS = ".options reltol=1e-6 abstol=1e-12 vntol=1e-9 chgtol=1e-16"


# --------------------------------------------------------------------- formatting
def _num(x) -> str:
    """A float as repr-exact text (``%.17g``); ``0`` for ±0; infinite values are refused
    (:func:`pdnn_circuit.core.infinity.render_number`, target ``"spice"``)."""
    return render_number(x, "spice")


def _node(net: str) -> str:
    """SPICE node of a net: ``mA[3,7]`` → ``ma_3_7``."""
    return re.sub(r"[\[,]", "_", net).replace("]", "").lower()


def _v(net: str) -> str:
    return f"v({_node(net)})"


def _lin(terms, const=0.0) -> str:
    """``c1*v(a) + c2*v(b) ... + const`` with signs folded (negation is exact)."""
    out = ""
    for coef, net in terms:
        c = float(coef)
        if not out:
            out = f"{_num(c)}*{_v(net)}" if c >= 0 else f"-{_num(-c)}*{_v(net)}"
        else:
            out += f" + {_num(c)}*{_v(net)}" if c >= 0 else f" - {_num(-c)}*{_v(net)}"
    if const != 0.0 or not out:
        c = float(const)
        if not out:
            out = _num(c)
        else:
            out += f" + {_num(c)}" if c >= 0 else f" - {_num(-c)}"
    return out


def _finite(x) -> bool:
    """Not infinite by the one rule of :mod:`pdnn_circuit.core.infinity` (``|x| < BIG``):
    an infinite threshold, leak, slew limit or rail is left out of the deck."""
    return not is_infinite(x)


def _sat(expr: str, rail: float) -> str:
    if _finite(rail):
        r = _num(rail)
        return f"min(max({expr}, -{r}), {r})"
    return expr


def _softplus(z: str) -> str:
    return f"(max({z}, 0) + ln(1 + exp(-abs({z}))))"


def _wrap(line: str, width: int = 100) -> list:
    """Split a long element line at spaces into SPICE continuation lines (``+``)."""
    if len(line) <= width:
        return [line]
    out, cur = [], ""
    for tok in line.split(" "):
        if cur and len(cur) + 1 + len(tok) > width:
            out.append(cur)
            cur = "+ " + tok
        else:
            cur = f"{cur} {tok}" if cur else tok
    out.append(cur)
    return out


def _clip(expr: str, bound) -> str:
    """``min(max(expr, -bound), bound)``; ``expr`` when ``bound`` is None."""
    if bound is None:
        return expr
    b = _num(bound)
    return f"min(max({expr}, -{b}), {b})"


def _lag(out: str, tgt: str, tau: float, ic: float, slew=None) -> list:
    """A first-order lag ``dv/dt = clip((tgt − v)/τ, ±slew)`` (V/s) on node ``out``: a ``B``
    current source into a 1 F capacitor started at ``ic`` (V)."""
    rate = f"(({tgt}) - v({out}))/{_num(tau)}"
    return [*_wrap(f"B{out} 0 {out} I = {_clip(rate, slew)}"), f"C{out} {out} 0 1 IC={_num(ic)}"]


def multiplier_part(out: str, x: str, *, offset: float, rail: float, weight: float, gain: float = 1.0,
                    kind: str = "mdac", input_range=None, tau=None, slew=None, ic: float = 0.0) -> list:
    """The element lines of one multiplier on output node ``out`` with input node ``x``.

    Parameters
    ----------
    out, x : str — SPICE nodes of its output and signal input
    offset : float — output offset, V
    rail : float — output saturation ±rail, V (infinite: none)
    weight, gain : float — programmed weight ``w`` and gain factor ``1 + ε``; a
        multiplying DAC (``kind = "mdac"``) is drawn as the gain ``(gain·w)·x`` with
        ``gain·w`` as one number (the board's realised gain × weight: pass ``gain = 1``);
        an analog multiplier (``"analog"``) as ``gain·x·Y/10 V`` with its weight voltage
        ``Y = 10 V·w`` a DC source on node ``y<out>``
    kind : str — ``"mdac"`` or ``"analog"``
    input_range : float, optional — the input clips at ``±input_range``, V
    tau : float, optional — output pole, s: the output is then a lag of the product
        ``dv/dt = clip((P − v)/τ, ±slew)`` started at ``ic`` (V)
    slew : float, optional — output slew-rate limit, V/s (with ``tau``)

    Returns
    -------
    list of str — deck lines
    """
    xin = _clip(f"v({x})", input_range)
    lines = []
    if kind == "analog":
        y = f"y{out}"
        lines.append(f"V{y} {y} 0 DC {_num(ANALOG_SCALE_V * weight)}")
        prod = f"{_num(gain)}*{xin}*v({y})/{_num(ANALOG_SCALE_V)}"
        prod += f" + {_num(offset)}" if offset >= 0 else f" - {_num(-offset)}"
        prod = _sat(prod, rail)
    elif kind == "mdac":
        w = float(gain * weight)
        if input_range is None:
            prod = _lin([(w, x)], offset)  # today's text: w·v(x) + o, signs folded
        else:
            prod = (f"{_num(w)}*{xin}" if w >= 0 else f"-{_num(-w)}*{xin}") + (
                f" + {_num(offset)}" if offset > 0 else f" - {_num(-offset)}" if offset < 0 else "")
        prod = _sat(prod, rail)
    else:
        raise ValueError(f"kind: expected 'mdac' or 'analog', got {kind!r}")
    if tau is None:
        return lines + _wrap(f"B{out} {out} 0 V = {prod}")
    return lines + [f"* output pole tau = {_num(tau)} s" + (f", slew {_num(slew)} V/s" if slew else "")] + \
        _lag(out, prod, tau, ic, slew)


# ----------------------------------------------------------------------- the deck
class SpiceDeck:
    """A rendered deck and what it was made from.

    Attributes
    ----------
    text : str — the deck
    k, n : int — neurons, primal variables
    kappa : float — signal scale, V per problem unit
    t_end, max_step : float — ``.tran`` stop time and maximum step, s
    nodes : list of str — the recorded integrator output nodes, in order ``d_1 … d_k``
    board : Board — the lowered board the deck renders
    model : CircuitModel — the numpy model of that board
    netlist : Netlist — ``board.netlist``
    """

    def __init__(self, text, board, t_end, max_step, nodes, model=None):
        self.text = text
        self.board = board
        self.model = emulator.program(board) if model is None else model
        self.netlist = board.netlist
        self.kappa = board.kappa
        self.k = board.k
        self.n = board.netlist.n
        self.t_end = t_end
        self.max_step = max_step
        self.nodes = nodes

    def to_dict(self) -> dict:
        return {"k": self.k, "n": self.n, "kappa_V_per_unit": self.kappa, "t_end_s": self.t_end,
                "max_step_s": self.max_step, "lines": self.text.count("\n"),
                "components": self.netlist.counts(), "circuit": self.board.spec.name}


def board_model(qp_or_lvi, circuit, seed=0, sparse=False, programming="scaled") -> Board:
    """The lowered board a deck renders (:func:`pdnn_circuit.circuit.emulator.prepare`; its
    ``programming`` decides the programmed values, which the deck renders as they are)."""
    return emulator.prepare(qp_or_lvi, circuit, seed=seed, sparse=sparse, programming=programming)


def stop_time(settle_time: float, lam: float) -> float:
    """``.tran`` stop time, s, for a circuit that settles in ``settle_time`` s:
    ``T_END_FACTOR`` × it, at least ``T_END_MIN_LAMBDA`` λ."""
    return max(T_END_FACTOR * settle_time, T_END_MIN_LAMBDA * lam)


def default_t_end(board, tol: float = 1e-6) -> float:
    """Default ``.tran`` stop time, s: ``T_END_FACTOR`` × the emulator's settling time of
    ``board`` (a Board, or its CircuitModel) to ``tol`` (problem units), at least
    ``T_END_MIN_LAMBDA`` λ.

    Raises ``ValueError`` when the emulator does not settle within its budget (give
    ``t_end`` explicitly then).
    """
    from pdnn_circuit.core.ideal import DEFAULT_T_MAX_LAMBDA

    model = emulator.program(board) if isinstance(board, Board) else board
    lam = model.real.spec.lam
    run = emulator.run_model(model, tol=tol, t_max=DEFAULT_T_MAX_LAMBDA * lam)
    ts = float(run.settle_time[0])
    if not math.isfinite(ts):
        raise ValueError(f"t_end: the emulator did not settle to tol = {tol:g} ({run.message}); "
                         "give t_end explicitly")
    return stop_time(ts, lam)


def build_deck(board, *, t_end: float, max_step: float | None = None,
               title: str = "pdnn-circuit LVI-PDNN", d0=None) -> SpiceDeck:
    """Render a lowered board (its board 0) as an ngspice deck.

    Parameters
    ----------
    board : Board — the components to render (``board.netlist``: kind, role, bank, index
        of each), their drawn values and the programmed sources, volts
    t_end : float — ``.tran`` stop time, s
    max_step : float, optional — maximum time step, s (default ``MAX_STEP_LAMBDA`` λ)
    d0 : array (k,), optional — the integrators' start, problem units (default 0:
        discharged); every lag starts at its value for it, as the emulator's
        ``initial_state(d0)``
    """
    if not isinstance(board, Board):
        raise TypeError(f"board: expected a Board, got {type(board).__name__}")
    netlist = board.structure()
    board = board.instance(0)
    R = board.real
    spec = board.spec
    lam = board.lam
    rail = board.rail
    k = board.k
    if not (t_end > 0 and math.isfinite(t_end)):
        raise ValueError(f"t_end: must be a finite time > 0 s, got {t_end!r}")
    max_step = MAX_STEP_LAMBDA * lam if max_step is None else float(max_step)
    if not (max_step > 0 and math.isfinite(max_step)):
        raise ValueError(f"max_step: must be a finite time > 0 s, got {max_step!r}")
    model = emulator.program(board)
    bw = board.has_bandwidth
    parts = board_parts(board)
    y0 = initial_lags(board, model, d0)
    ic = [_num(x) for x in y0["d"]]
    has_rail = _finite(rail)
    knee = board.knee
    A0 = board.int_dc_gain
    sr = board.slew_rate

    L = [f"* {title}: k = {k} neurons (n = {netlist.n} primal), "
         f"{'sparse' if netlist.sparse else 'dense'} netlist",
         f"* circuit {spec.name!r}, seed {R.seed!r}, kappa = {_num(board.kappa)} V/unit, "
         f"lambda = {_num(lam)} s, rail = {_num(rail) if has_rail else 'inf'} V",
         "* components: " + ", ".join(f"{v} {c}" for c, v in netlist.counts().items()),
         "* generated by pdnn-circuit from the netlist and board the emulator runs;",
         "* units: volts, seconds; integrator outputs d_i = kappa * d_i(problem units)",
         "",
         "* ---- programmable sources (p: kappa*p; lo/hi: realised thresholds kappa*lo + delta)"]
    lo_v, hi_v = board.lo_v[0], board.hi_v[0]
    for i in range(k):
        I = i + 1
        L.append(f"Vp_{I} p_{I} 0 DC {_num(board.p_v[i])}")
        if _finite(lo_v[i]):
            L.append(f"Vlo_{I} lo_{I} 0 DC {_num(lo_v[i])}")
        if _finite(hi_v[i]):
            L.append(f"Vhi_{I} hi_{I} 0 DC {_num(hi_v[i])}")

    for comp in netlist.components:
        kind = comp.kind
        out = _node(comp.output)
        L.append("")
        L.append(f"* {comp.name}: {kind} {comp.output} <- {', '.join(comp.inputs)}")
        if kind == "multiplier":
            w, o = board.multiplier(comp)
            gain, weight = (a[comp.index] for a in parts.bank(comp.bank))
            if not parts.analog:
                gain, weight = 1.0, w  # the realised gain × weight, one number (as the emulator)
            L += multiplier_part(out, _node(comp.inputs[0]), offset=o, rail=rail, weight=weight, gain=gain,
                                 kind=parts.kind, input_range=parts.input_range, tau=parts.mul_tau,
                                 slew=parts.mul_slew,
                                 ic=y0["m" + comp.bank][comp.index] if parts.mul_tau is not None else 0.0)
        elif kind == "summer":
            # Σ (1 + ε_j) σ_j x_j + V_os, saturated: the summer's (target) output
            tgt = _sat(_lin(*board.summer(comp)), rail)
            i = comp.index[0]
            tau = board.pole(comp)
            if bw and tau > 0:
                tau_s = tau * lam
                L.append(f"* first-order lag, tau = {_num(tau)} lambda = {_num(tau_s)} s")
                L += _wrap(f"B{out} 0 {out} I = (({tgt}) - v({out}))/{_num(tau_s)}")
                L.append(f"C{out} {out} 0 1 IC={_num(y0[comp.role][i])}")
            else:
                L += _wrap(f"B{out} {out} 0 V = {tgt}")
        elif kind == "limiter":
            i = comp.index[0]
            x = _v(comp.inputs[0])
            lo = f"v(lo_{i + 1})" if _finite(lo_v[i]) else None
            hi = f"v(hi_{i + 1})" if _finite(hi_v[i]) else None
            if parts.lim_tau is not None:
                # overdrive recovery: q_i stores the overdrive s - clip(s) with time constant
                # tau_R; the limiter acts on s + q_i
                q = f"q_{i + 1}"
                ov = x
                if lo:
                    ov = f"max({ov}, {lo})"
                if hi:
                    ov = f"min({ov}, {hi})"
                L.append(f"* overdrive recovery, tau = {_num(parts.lim_tau)} s")
                L += _lag(q, f"{x} - {ov}", parts.lim_tau, y0["q"][i])
                x = f"({x} + v({q}))"
            if knee <= 0:
                expr = x
                if lo:
                    expr = f"max({expr}, {lo})"
                if hi:
                    expr = f"min({expr}, {hi})"
            else:
                w = _num(knee)
                expr = f"{lo} + {w}*{_softplus(f'({x} - {lo})/{w}')}" if lo else x
                if hi:
                    expr += f" - {w}*{_softplus(f'({x} - {hi})/{w}')}"
            L += _wrap(f"B{out} {out} 0 V = {expr}")
        elif kind == "integrator":
            i = comp.index[0]
            I = i + 1
            rate = f"{_v(comp.inputs[0])}"
            if parts.int_tau is not None:
                # the op-amp's pole: the integrator integrates ri_i, a lag of its input
                L.append(f"* op-amp pole, tau = {_num(parts.int_tau)} s")
                L += _lag(f"ri_{I}", rate, parts.int_tau, y0["ri"][i])
                rate = f"v(ri_{I})"
            if R.oI[0, i] != 0.0:
                rate += (f" + {_num(R.oI[0, i])}" if R.oI[0, i] > 0 else f" - {_num(-R.oI[0, i])}")
            if _finite(A0):
                rate += f" - v({out})/{_num(A0)}"
            rate = f"({rate})/{_num(R.lam_ratio[0, i])}/{_num(lam)}"
            if _finite(sr):
                rate = f"min(max({rate}, -{_num(sr)}), {_num(sr)})"
            L.append(f"* lambda_i = {_num(R.lam_ratio[0, i])} lambda; dv/dt in V/s into 1 F")
            if has_rail:
                r = _num(rail)
                L += _wrap(f"Bdr_{I} dr_{I} 0 V = {rate}")
                L.append(f"Bi{out} 0 c_{I} I = ((v({out}) >= {r} && v(dr_{I}) > 0) || "
                         f"(v({out}) <= -{r} && v(dr_{I}) < 0)) ? 0 : v(dr_{I})")
                L.append(f"Cc_{I} c_{I} 0 1 IC={ic[i]}")
                L.append(f"B{out} {out} 0 V = min(max(v(c_{I}), -{r}), {r})")
            else:
                L += _wrap(f"Bi{out} 0 {out} I = {rate}")
                L.append(f"C{out} {out} 0 1 IC={ic[i]}")
        else:  # pragma: no cover - the netlist has only these kinds
            raise ValueError(f"netlist: unknown component kind {kind!r}")

    nodes = [f"d_{i + 1}" for i in range(k)]
    state_nodes = [f"c_{i + 1}" for i in range(k)] if has_rail else nodes
    L += ["", "* ---- initial conditions: integrators " + ("discharged" if d0 is None else "charged to d0"),
          *_wrap(".ic " + " ".join(f"v({n})={x}" for n, x in zip(state_nodes, ic))),
          _OPTIONS,
          *_wrap(".save " + " ".join(f"v({n})" for n in nodes)),
          f".tran {_num(max_step)} {_num(t_end)} 0 {_num(max_step)} uic",
          "", ".control", "set noaskquit", "set wr_singlescale", "set wr_vecnames",
          "option numdgt=17", "run",
          *_wrap(f"wrdata {OUTPUT_FILE} " + " ".join(f"v({n})" for n in nodes)),
          "quit", ".endc", ".end", ""]
    return SpiceDeck("\n".join(L), board, float(t_end), max_step, nodes, model=model)


def spice_deck(qp_or_lvi, *, circuit="ideal", seed=0, sparse=False, t_end=None, tol=1e-6,
               max_step=None, programming="scaled") -> str:
    """The ngspice deck of the circuit for a problem (text; see the module docstring).

    Parameters
    ----------
    qp_or_lvi : QP or LVI
    circuit : str or CircuitSpec — ``ideal``, ``typical``, a TOML path or a spec
    seed : int — board number (component values), as for the emulator
    sparse : bool — prune structurally-zero multipliers
    t_end : float, optional — ``.tran`` stop time, s; default ``T_END_FACTOR`` (2) × the
        emulator's settling time to ``tol``, at least 10 λ
    tol : float — settling tolerance (problem units) of that default
    max_step : float, optional — maximum time step, s; default λ/10
    programming : {"scaled", "raw"} — how the problem is programmed
        (:func:`pdnn_circuit.circuit.board.lower`); the deck's ``d_i`` are the programmed
        state ``d̃`` (``d = T d̃``: :meth:`~pdnn_circuit.circuit.board.Board.unscale`)

    Returns
    -------
    str — deterministic: the same input gives byte-identical text.
    """
    return export_deck(qp_or_lvi, circuit=circuit, seed=seed, sparse=sparse, t_end=t_end, tol=tol,
                       max_step=max_step, programming=programming).text


def export_deck(qp_or_lvi, *, circuit="ideal", seed=0, sparse=False, t_end=None, tol=1e-6,
                max_step=None, programming="scaled") -> SpiceDeck:
    """As :func:`spice_deck`, returning the :class:`SpiceDeck` (text, model, t_end, ...)."""
    board = board_model(qp_or_lvi, circuit, seed, sparse, programming)
    if t_end is None:
        t_end = default_t_end(board, board.quiescence_tol(tol))
    return build_deck(board, t_end=float(t_end), max_step=max_step)


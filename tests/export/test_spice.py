"""SPICE export (ngspice deck): determinism, structure, and agreement with the emulator.

The agreement tests run ngspice; they skip without it, or fail when
``PDNN_REQUIRE_TOOLS=1`` (CI installs ``ngspice`` so that nothing is skipped there).
"""

from __future__ import annotations

import argparse
import json
import re

import numpy as np
import pytest

from helpers import random_qp
from pdnn_circuit.circuit import emulator
from pdnn_circuit.export import spice
from pdnn_circuit.crosscheck.ngspice import crosscheck_ngspice, run_ngspice
from pdnn_circuit.crosscheck.common import ToolMissing, require_tool, tools_required
from pdnn_circuit.loop.examples import example_problem, mpc_example
from pdnn_circuit.loop.mpc import MPCConfig
from pdnn_circuit.circuit.solve import solve
from pdnn_circuit.circuit.spec import PRESETS

LAM = 1e-6


@pytest.fixture(scope="module")
def ngspice():
    try:
        return require_tool("ngspice", "apt-get install ngspice")
    except ToolMissing as exc:
        if tools_required():
            pytest.fail(f"ngspice is required (PDNN_REQUIRE_TOOLS=1) but missing: {exc}")
        pytest.skip(f"ngspice not installed ({exc})")


@pytest.fixture(scope="module")
def paper_qp():
    return example_problem("paper-circle")


def small_qp(seed):
    """A random feasible QP with n ≤ 4, m ≤ 6 (tests/conftest.py's generator)."""
    rng = np.random.default_rng([7, seed])
    n, m = int(rng.integers(1, 5)), int(rng.integers(0, 7))
    return random_qp(rng, n, m).qp


def assert_agrees(res, *, final_tol=1e-6):
    d = res.to_dict()
    assert res.final_max_abs_diff <= final_tol, d
    assert res.tube_violations == 0, d
    assert res.agrees


# --------------------------------------------------------------------- the deck
@pytest.mark.parametrize("circuit", ["ideal", "typical"])
def test_deck_is_deterministic(circuit, paper_qp):
    a = spice.spice_deck(paper_qp, circuit=circuit, seed=3, sparse=True, t_end=5e-5)
    b = spice.spice_deck(paper_qp, circuit=circuit, seed=3, sparse=True, t_end=5e-5)
    assert a == b
    assert a.encode() == b.encode()
    c = spice.spice_deck(paper_qp, circuit=circuit, seed=4, sparse=True, t_end=5e-5)
    body = lambda text: [ln for ln in text.splitlines() if not ln.startswith("*")]  # noqa: E731
    assert (body(a) == body(c)) == (circuit == "ideal")  # the seed only matters with tolerances


def test_deck_has_one_element_group_per_component(paper_qp):
    board = emulator.prepare(paper_qp, "typical", seed=0, sparse=True)
    net, real = board.netlist, board.real
    text = spice.spice_deck(paper_qp, circuit="typical", seed=0, sparse=True, t_end=5e-5)
    cnt = net.counts()
    assert len(re.findall(r"^Bm[ab]_\d+_\d+ ", text, flags=re.M)) == cnt["multipliers"]
    assert len(re.findall(r"^Bg_\d+ ", text, flags=re.M)) == cnt["limiters"]
    assert len(re.findall(r"^Bid_\d+ 0 c_\d+ I = ", text, flags=re.M)) == cnt["integrators"]
    # finite GBW: every summer is a lag, a B current source into a 1 F capacitor
    assert len(re.findall(r"^B(md|s|e|mte|r)_\d+ 0 ", text, flags=re.M)) == cnt["summers"]
    assert len(re.findall(r"^C(md|s|e|mte|r)_\d+ ", text, flags=re.M)) == cnt["summers"]
    assert "uic" in text.split(".tran", 1)[1].splitlines()[0]
    assert "wrdata pdnn_spice.out" in text
    assert "ln(1 + exp(-abs(" in text   # the soft knee
    assert "min(max(" in text           # rails and slew
    # repr-exact numbers: the realised integrator ratio of neuron 1 appears verbatim
    assert "%.17g" % real.lam_ratio[0, 0] in text


def test_ideal_deck_has_no_nonidealities(paper_qp):
    text = spice.spice_deck(paper_qp, circuit="ideal", t_end=5e-5)
    lines = [ln for ln in text.splitlines() if re.match(r"B(ma|mb|md|s|e|mte|r)_", ln)]
    assert lines and not any("min(" in ln or "max(" in ln for ln in lines)  # no rails
    assert "exp(" not in text and "Cmd_" not in text and "dr_" not in text


def test_deck_rejects_bad_input(paper_qp):
    with pytest.raises(TypeError, match="qp_or_lvi"):
        spice.spice_deck("not a qp")
    with pytest.raises(ValueError, match="t_end"):
        spice.spice_deck(paper_qp, t_end=-1.0)
    with pytest.raises(ValueError, match="max_step"):
        spice.spice_deck(paper_qp, t_end=1e-5, max_step=0.0)


# ------------------------------------------------------------------ running it
def test_run_ngspice_reports_errors(ngspice, tmp_path):
    bad = "* broken\nVp_1 p_1 0 DC 1\nBx x 0 V = nosuchfunction(v(p_1))\n.tran 1e-9 1e-8\n.end\n"
    with pytest.raises(RuntimeError, match="ngspice"):
        run_ngspice(bad, tmp_path)


def test_run_ngspice_reads_integrators(ngspice, tmp_path):
    qp = small_qp(2)
    deck = spice.export_deck(qp, t_end=20 * LAM)
    t, V = run_ngspice(deck, tmp_path)
    assert t[0] == 0.0 and np.all(np.diff(t) > 0) and abs(t[-1] - 20 * LAM) < 1e-12
    assert V.shape == (t.size, deck.k) and np.all(V[0] == 0.0)
    assert (tmp_path / "deck.cir").read_text() == deck.text


@pytest.mark.slow
def test_paper_qp_ideal_agrees_with_emulator_and_optimum(ngspice, paper_qp):
    res = crosscheck_ngspice(paper_qp, circuit="ideal")
    assert_agrees(res)
    assert res.k == 30
    assert res.extra["optimum_error"] <= 1e-6
    ref = solve(paper_qp, tol=1e-11)
    assert np.max(np.abs(res.extra["d_ngspice"][:paper_qp.n] - ref.u)) <= 1e-6


@pytest.mark.slow
def test_paper_qp_typical_inside_emulator_tube(ngspice, paper_qp):
    res = crosscheck_ngspice(paper_qp, circuit="typical", sparse=True, stop_on_settle=True)
    assert_agrees(res)
    # the typical board does not reach the ideal optimum exactly: the deck renders its errors
    assert res.extra["optimum_error"] > 1e-6


def test_rail_saturation_agrees(ngspice, paper_qp):
    """A 1 V rail at κ = 15 V/unit: integrators hold at the rail and summers clip."""
    spec = PRESETS["ideal"].with_(name="rail1", rail=1.0, scale=15.0)
    board = emulator.prepare(paper_qp, spec, seed=0, sparse=True)
    net, real, kappa = board.netlist, board.real, board.kappa
    model = emulator.program(real, net.lvi, kappa)
    run = emulator.run_model(model, tol=1e-9, t_max=1e-3, record=True)
    sat = model.headroom(run.ys).saturated
    assert any(s.startswith("d[") for s in sat) and any(s.startswith("s[") for s in sat), sat
    res = crosscheck_ngspice(paper_qp, circuit=spec, sparse=True, stop_on_settle=True)
    assert_agrees(res)
    d_sp = res.extra["d_ngspice"] * kappa
    assert np.max(np.abs(d_sp)) == pytest.approx(1.0, abs=1e-12)  # held exactly at the rail


@pytest.mark.parametrize("seed", [1, 3])
def test_offsets_and_bandwidth_agree(ngspice, seed):
    spec = PRESETS["ideal"].with_(name="os-bw", rail=10.0, gbw=20e6, int_offset=1e-3, sum_offset=1e-3,
                                  mul_offset=1e-3, sum_gain_tol=1e-3, int_dc_gain=1e4, scale=1.0)
    qp = small_qp(seed)
    real = emulator.prepare(qp, spec, seed=seed).real
    assert real.has_bandwidth and np.any(real.oI != 0) and np.any(real.o2 != 0)
    res = crosscheck_ngspice(qp, circuit=spec, seed=seed, stop_on_settle=True)
    assert_agrees(res)
    assert res.extra["optimum_error"] > 1e-5  # the offsets move the equilibrium


def test_slew_and_knee_agree(ngspice):
    spec = PRESETS["typical"].with_(name="slew-knee", slew_rate=2e5, lim_knee=2e-2)
    qp = small_qp(6)
    res = crosscheck_ngspice(qp, circuit=spec, seed=1, stop_on_settle=True)
    assert_agrees(res)


@pytest.mark.parametrize("seed", range(20))
def test_random_small_qps_agree(ngspice, seed):
    qp = small_qp(seed)
    res = crosscheck_ngspice(qp, circuit="ideal", seed=seed, max_step=0.5 * LAM, stop_on_settle=True)
    assert_agrees(res)
    assert res.extra["optimum_error"] <= 1e-6


def test_crosscheck_to_dict(ngspice, tmp_path):
    res = crosscheck_ngspice(small_qp(5), keep_deck=tmp_path / "d.cir", stop_on_settle=True)
    d = res.to_dict()
    for key in ("tool", "k", "final_max_abs_diff", "tube_violations", "tool_wall_time_s",
                "emulator_wall_time_s", "deck", "optimum_error"):
        assert key in d
    assert d["tool"] == "ngspice" and d["deck"] == str(tmp_path / "d.cir")
    json.dumps(d, allow_nan=False)


# --------------------------------------------------------------------------- CLI
def _main_with_spice(argv):
    """``cli.main`` with ``export-spice`` registered (the lead adds the hook to cli.py)."""
    from pdnn_circuit.cli import common
    from pdnn_circuit.cli import main as cli
    from pdnn_circuit.cli import spice as cli_spice

    orig = cli.build_parser

    def build():
        p = orig()
        sub = next(a for a in p._actions if isinstance(a, argparse._SubParsersAction))
        if "export-spice" not in sub.choices:
            cli_spice.register(sub, common.circuit_args)
        return p

    cli.build_parser = build
    try:
        return cli.main([str(a) for a in argv])
    finally:
        cli.build_parser = orig


def test_cli_export_spice(tmp_path, capsys):
    out = tmp_path / "deck.cir"
    code = _main_with_spice(["export-spice", "--N", "2", "--Nu", "1", "--t-end", "3e-5", "-o", out, "--json"])
    cap = capsys.readouterr()
    assert code == 0, cap.err
    info = json.loads(cap.out)
    assert info["k"] == 18 and info["t_end_s"] == 3e-5 and info["path"] == str(out)
    qp = mpc_example("paper-circle", MPCConfig(N=2, Nu=1)).qp
    assert out.read_text() == spice.spice_deck(qp, t_end=3e-5)
    assert _main_with_spice(["export-spice", "--t-end", "-1", "-o", out]) == 2
    assert _main_with_spice(["export-spice", "--qp", "x.npz", "--N", "2", "-o", out]) == 2
    assert "--" in capsys.readouterr().err


# ----------------------------------------------------------- the parts of a board
def _lag_step(t, P, tau, slew=None):
    """Closed form of ``v' = clip((P − v)/τ, ±slew)`` from v(0) = 0: a ramp at the slew rate
    until ``|P − v| = slew·τ``, then the exponential."""
    if slew is None or abs(P) / tau <= slew:
        return P * (1.0 - np.exp(-t / tau))
    sg = np.sign(P)
    t1 = (abs(P) - slew * tau) / slew
    return np.where(t < t1, sg * slew * t, P - sg * slew * tau * np.exp(-(t - t1) / tau))


@pytest.mark.parametrize("kind, x, w, gain, offset, in_range, slew", [
    ("mdac", 0.8, -0.75, 1.0, 1e-3, None, None),          # a gain with an output pole
    ("analog", 0.8, -0.75, 1.02, 0.05, None, None),       # X·Y/10 V with its weight voltage
    ("analog", 3.0, 0.5, 0.98, -0.02, 2.0, None),         # the input clips at ±2 V
    ("mdac", 2.0, 1.0, 1.0, 0.0, None, 2e5),              # slew-limited, then the exponential
    ("analog", -2.0, 0.9, 1.0, 0.0, 10.0, 2e5),
])
def test_multiplier_part_step_is_first_order(ngspice, tmp_path, kind, x, w, gain, offset, in_range, slew):
    """The multiplier as drawn in a deck, driven by a DC input from a discharged output:
    the output is the closed-form first-order (slew-limited) step to its product."""
    tau = 1e-6
    lines = spice.multiplier_part("ma_1_1", "d_1", offset=offset, rail=10.0, weight=w, gain=gain, kind=kind,
                                  input_range=in_range, tau=tau, slew=slew, ic=0.0)
    assert (kind == "analog") == any(ln.startswith("Vyma_1_1 yma_1_1 0 DC ") for ln in lines)
    deck = "\n".join(["* multiplier step", "Vp_1 p_1 0 DC 0", f"Vd_1 d_1 0 DC {x!r}", *lines,
                      ".options reltol=1e-7 abstol=1e-12 vntol=1e-10", ".tran 2e-8 8e-6 0 2e-8 uic",
                      ".control", "set wr_singlescale", "set wr_vecnames", "option numdgt=17", "run",
                      "wrdata pdnn_spice.out v(ma_1_1)", "quit", ".endc", ".end", ""])
    t, V = run_ngspice(deck, tmp_path)
    xin = x if in_range is None else float(np.clip(x, -in_range, in_range))
    P = gain * w * xin + offset
    # the trapezoidal rule at steps ≤ τ/50 is exact to ~1e-5 of the step; a pole 1 % off
    # would miss the closed form by ~4e-3 of it
    np.testing.assert_allclose(V[:, 0], _lag_step(t, P, tau, slew), atol=5e-5 * max(1.0, abs(P)))


def _parts_spec(**on):
    return PRESETS["ideal"].with_(name="parts", **on)


@pytest.mark.parametrize("on, present, absent", [
    ({}, [], [r"^Vyma_", r"^Cma_", r"^Bri_", r"^Bq_"]),
    ({"mul_bandwidth": 1e6}, [r"^Bma_1_1 0 ma_1_1 I = ", r"^Cma_1_1 ma_1_1 0 1 IC="], [r"^Vyma_", r"^Bri_", r"^Bq_"]),
    ({"mul_kind": "analog", "mul_range": 1.0, "mul_input_range": 10.0},
     [r"^Vyma_1_1 yma_1_1 0 DC ", r"\*v\(yma_1_1\)/10"], [r"^Cma_", r"^Bri_", r"^Bq_"]),
    ({"int_gbw": 8e6}, [r"^Bri_1 0 ri_1 I = \(\(v\(r_1\)\) - v\(ri_1\)\)/", r"^Bid_1 0 d_1 I = \(v\(ri_1\)"],
     [r"^Cma_", r"^Bq_"]),
    ({"lim_recovery": 1e-6, "rail": 10.0}, [r"^Bq_1 0 q_1 I = \(\(v\(s_1\) - min\(max\(v\(s_1\), v\(lo_1\)\)",
                                            r"^Bg_1 g_1 0 V = .*\(v\(s_1\) \+ v\(q_1\)\)"], [r"^Cma_", r"^Bri_"]),
])
def test_each_part_is_drawn_only_when_on(paper_qp, on, present, absent):
    text = spice.spice_deck(paper_qp, circuit=_parts_spec(**on), sparse=True, t_end=5e-5)
    for pat in present:
        assert re.search(pat, text, flags=re.M), pat
    for pat in absent:
        assert not re.search(pat, text, flags=re.M), pat


def test_deck_draws_quantised_weights_and_input_clip(paper_qp):
    spec = _parts_spec(mul_range=4.0, mul_bits=6, mul_input_range=0.5)
    board = emulator.prepare(paper_qp, spec, sparse=True)
    text = spice.spice_deck(paper_qp, circuit=spec, sparse=True, t_end=5e-5)
    q = 4.0 / 32
    M = paper_qp.to_lvi().M
    i, j = np.argwhere((np.abs(M) > 0) & (np.abs(M / q - np.rint(M / q)) > 0.1))[0]
    w = float(q * np.rint(M[i, j] / q))
    line = next(ln for ln in text.splitlines() if ln.startswith(f"Bma_{i + 1}_{j + 1} "))
    assert f"{abs(w)!r}*min(max(v(d_{j + 1}), -0.5), 0.5)" in line, line
    assert board.MA[0, i, j] in (w, M[i, j])  # the model quantises once it reads mul_bits


def test_deck_with_every_part_is_deterministic(paper_qp):
    a = spice.spice_deck(paper_qp, circuit="analog-multiplier", seed=2, sparse=True, t_end=5e-4)
    assert a == spice.spice_deck(paper_qp, circuit="analog-multiplier", seed=2, sparse=True, t_end=5e-4)

"""The Modelica export (package PDNNCircuit + generated circuit model) checked with rumoca.

rumoca (PyPI) compiles and simulates the generated model; it is compared with the
emulator running the very same CircuitModel, and with the ideal optimum. Without rumoca
these tests skip, unless ``PDNN_REQUIRE_TOOLS=1`` (CI), where they fail.
Tolerances are those of :func:`pdnn_circuit.crosscheck.rumoca.crosscheck_rumoca`
(reasons in its docstring and docs/modelica.md).
"""

from __future__ import annotations

import argparse
import importlib
import json
import math

import numpy as np
import pytest

from pdnn_circuit import QP
from pdnn_circuit.crosscheck.common import ToolMissing, tools_required
from pdnn_circuit.loop.examples import example_problem
from pdnn_circuit.circuit.spec import PRESETS
from pdnn_circuit.crosscheck.rumoca import crosscheck_rumoca, run_rumoca
from pdnn_circuit.export.modelica import export_modelica, modelica_model, package_dir, saturable

from helpers import random_qp


@pytest.fixture(scope="module")
def rumoca():
    try:
        return importlib.import_module("rumoca")
    except ImportError:
        if tools_required():
            pytest.fail("rumoca is required (PDNN_REQUIRE_TOOLS=1) but not installed: pip install rumoca")
        pytest.skip("rumoca not installed (pip install rumoca)")


@pytest.fixture(scope="module")
def paper():
    return example_problem("paper-circle")


def _small_qp():
    return QP(W=np.eye(2), c=[1.0, -1.0], E=[[1.0, 1.0]], b=[0.5], lb=[-1.0, -1.0], ub=[1.0, 1.0])


# ------------------------------------------------------------------ text, no tool needed
def test_export_is_deterministic(tmp_path, paper):
    a = modelica_model(paper, circuit="typical", seed=3)
    b = modelica_model(paper, circuit="typical", seed=3)
    assert a == b
    assert a != modelica_model(paper, circuit="typical", seed=4)
    r1 = export_modelica(paper, tmp_path / "one", circuit="typical", seed=3, t_end=5e-5)
    r2 = export_modelica(paper, tmp_path / "two", circuit="typical", seed=3, t_end=5e-5)
    names = sorted(p.name for p in (tmp_path / "one").rglob("*") if p.is_file())
    assert names == sorted(p.name for p in (tmp_path / "two").rglob("*") if p.is_file())
    for f1 in (tmp_path / "one").rglob("*"):
        if f1.is_file():
            f2 = tmp_path / "two" / f1.relative_to(tmp_path / "one")
            assert f1.read_bytes() == f2.read_bytes(), f1.name
    text = (tmp_path / "one" / f"{r1.name}.mo").read_text()
    assert text == modelica_model(paper, circuit="typical", seed=3, t_end=5e-5)
    assert r1.k == 30 and r2.name == r1.name


def test_model_holds_the_emulator_values(paper):
    """Numbers are repr-exact: the rendered board parses back to the emulator's arrays."""
    from pdnn_circuit.circuit.emulator import prepare, program

    spec = PRESETS["typical"].with_(mul_bandwidth=math.inf)  # the multipliers without their pole
    text = modelica_model(paper, circuit=spec, seed=1)
    board = prepare(paper, spec, seed=1)
    net, real, kappa = board.netlist, board.real, board.kappa
    model = program(real, net.lvi, kappa)

    def vec(name):
        line = next(ln for ln in text.splitlines() if ln.strip().startswith(f"parameter Real {name}["))
        body = line.split("= {", 1)[1].split("}", 1)[0]
        return np.array([float(x) for x in body.split(",")])

    assert np.array_equal(vec("oI"), real.oI[0])
    assert np.array_equal(vec("lamRatio"), real.lam_ratio[0])
    assert np.array_equal(vec("pV"), model.p_v)
    assert np.array_equal(vec("loV"), model.lo_v[0])
    assert f"parameter Real kappa(unit = \"V\") = {kappa!r}" in text or "%.17g" % kappa in text
    # the saturable multipliers are written out one by one, the others as a matrix product
    n_sat = int(saturable(board.MA[0], real.omA[0], real.spec.rail).sum())
    assert 0 < n_sat < 30 * 30
    assert text.count("omA") == 0 and "GA*d + cA" in text


def test_ideal_model_is_linear_matrix_products(paper):
    text = modelica_model(paper)
    assert "noEvent" not in text and "sum(" not in text
    assert "GA*d + cA" in text and "GB*e + cB" in text


# ------------------------------------------------------------------ rumoca
def test_package_components(rumoca, tmp_path):
    """Each component model of the package simulates to its closed form."""
    src = """
model H
  PDNNCircuit.Integrator integ(T = 2, A0 = 10, offset = 0.1, yMax = 5);
  PDNNCircuit.Integrator rail(T = 1, yMax = 0.5, slewRate = 0.25);
  PDNNCircuit.Limiter lim(uMin = -1, uMax = 1, knee = 0.1);
  PDNNCircuit.Limiter hard(uMin = -1, uMax = 1);
  PDNNCircuit.Multiplier mul(k = 2, gainError = 0.01, offset = 0.001, yMax = 1.5);
  PDNNCircuit.Summer sp(nu = 2, k = {1, -1}, offset = 0.01, T = 0.5, y_start = -0.99);
  PDNNCircuit.Summer st(nu = 2, k = {1, -1});
equation
  integ.u = 1;
  rail.u = 1;
  lim.u = time - 2;
  hard.u = time - 2;
  mul.u = time/4;
  sp.u = {1, 1};
  st.u = {time, 1};
end H;
"""
    (tmp_path / "H.mo").write_text(src)
    import shutil

    shutil.copytree(package_dir(), tmp_path / "PDNNCircuit")
    assert [d.message for d in rumoca.validate(str(tmp_path / "H.mo"), model="H")] == []
    m = rumoca.Session(roots=[str(tmp_path)]).load(str(tmp_path / "H.mo"), model="H")
    r = m.simulate(t=(0.0, 4.0), config=rumoca.SimConfig(rtol=1e-10, atol=1e-12, dt=0.5))
    t = np.asarray(r.time)
    y = {n: np.asarray(r[n]) for n in ("integ.y", "rail.y", "lim.y", "hard.y", "mul.y", "sp.y", "st.y")}
    np.testing.assert_allclose(y["integ.y"], 11.0 * (1.0 - np.exp(-t / 20.0)), atol=1e-8)  # leak A0
    np.testing.assert_allclose(y["rail.y"], np.minimum(0.25 * t, 0.5), atol=1e-6)  # slew, then rail hold
    u = t - 2.0
    soft = -1 + 0.1 * np.logaddexp(0, (u + 1) / 0.1) - 0.1 * np.logaddexp(0, (u - 1) / 0.1)
    np.testing.assert_allclose(y["lim.y"], soft, atol=1e-12)
    np.testing.assert_allclose(y["hard.y"], np.clip(u, -1, 1), atol=1e-12)
    np.testing.assert_allclose(y["mul.y"], np.clip(2.02 * t / 4 + 0.001, -1.5, 1.5), atol=1e-12)
    np.testing.assert_allclose(y["sp.y"], 0.01 - np.exp(-t / 0.5), atol=1e-8)  # pole from y_start
    np.testing.assert_allclose(y["st.y"], t - 1.0, atol=1e-12)


def _lag_step(t, P, tau, slew=None):
    """``v' = clip((P − v)/τ, ±slew)`` from 0: a ramp at the slew rate, then the exponential."""
    if slew is None or abs(P) / tau <= slew:
        return P * (1.0 - np.exp(-t / tau))
    sg = np.sign(P)
    t1 = (abs(P) - slew * tau) / slew
    return np.where(t < t1, sg * slew * t, P - sg * slew * tau * np.exp(-(t - t1) / tau))


def test_multiplier_parts_step(rumoca, tmp_path):
    """The package's multipliers with an output pole: a first-order (slew-limited) step to
    their product, the input clipped to its range."""
    src = """
model S
  PDNNCircuit.Multiplier dac(k = -0.75, gainError = 0.01, offset = 0.001, T = 0.5);
  PDNNCircuit.Multiplier clip(k = 0.5, uMax = 2, T = 0.5);
  PDNNCircuit.AnalogMultiplier am(gainError = -0.02, offset = 0.05, T = 0.5, uMax = 10);
  PDNNCircuit.AnalogMultiplier slew(T = 0.5, slewRate = 0.5, uMax = 10);
  PDNNCircuit.AnalogMultiplier flat(uMax = 10);
equation
  dac.u = 0.8;
  clip.u = 3;
  am.x = 0.8; am.w = -7.5;
  slew.x = -2; slew.w = 9;
  flat.x = 12; flat.w = 5;
end S;
"""
    (tmp_path / "S.mo").write_text(src)
    import shutil

    shutil.copytree(package_dir(), tmp_path / "PDNNCircuit")
    m = rumoca.Session(roots=[str(tmp_path)]).load(str(tmp_path / "S.mo"), model="S")
    r = m.simulate(t=(0.0, 4.0), config=rumoca.SimConfig(rtol=1e-10, atol=1e-12, dt=0.05))
    t = np.asarray(r.time)
    np.testing.assert_allclose(r["dac.y"], _lag_step(t, 1.01 * -0.75 * 0.8 + 0.001, 0.5), atol=1e-8)
    np.testing.assert_allclose(r["clip.y"], _lag_step(t, 0.5 * 2.0, 0.5), atol=1e-8)
    np.testing.assert_allclose(r["am.y"], _lag_step(t, 0.98 * 0.8 * -7.5 / 10 + 0.05, 0.5), atol=1e-8)
    np.testing.assert_allclose(r["slew.y"], _lag_step(t, -2 * 9 / 10, 0.5, 0.5), atol=1e-6)
    np.testing.assert_allclose(r["flat.y"], np.full(t.shape, 10 * 5 / 10), atol=1e-12)


def test_generated_model_validates(rumoca, tmp_path, paper):
    res = export_modelica(paper, tmp_path, circuit="typical", t_end=2e-5)
    diags = rumoca.validate(res.model_path, model=res.name)
    assert [d.message for d in diags if d.level == "error"] == []


@pytest.mark.slow
def test_paper_qp_ideal(rumoca, paper):
    cc = crosscheck_rumoca(paper, circuit="ideal")
    assert cc.agrees, cc.to_dict()
    assert cc.final_max_abs_diff <= 1e-6
    assert cc.tube_violations == 0
    assert cc.extra["optimum_error"] <= 1e-6       # the ideal optimum, eq. (32) to 1e-11
    assert cc.extra["emulator_optimum_error"] <= 1e-6
    assert cc.extra["max_abs_diff_after_5_lambda"] <= 1e-6  # linear interpolation of a 0.02 λ grid
    d = cc.to_dict()
    for key in ("tool", "k", "final_max_abs_diff", "tube_violations", "tool_wall_time_s", "emulator_wall_time_s"):
        assert key in d
    assert d["tool"] == "rumoca" and d["k"] == 30


@pytest.mark.slow
def test_paper_qp_typical_inside_tube(rumoca, paper):
    # 45 λ of transient: the typical board is quiescent to 1e-6 at 32 λ (checked here), so the
    # window holds its whole transient and 13 λ at rest. The default window (1.5 × the ideal
    # circuit's settling to 1e-9, 93 λ) shows no more and doubles rumoca's time, whose
    # explicit steps follow the summers' fast poles all the way.
    from pdnn_circuit.circuit.solve import solve

    lam = PRESETS["typical"].lam
    sol = solve(paper, circuit="typical", seed=0, tol=1e-6)
    assert sol.status == "solved" and sol.settle_time < 35 * lam
    cc = crosscheck_rumoca(paper, circuit="typical", seed=0, t_end=45 * lam)
    assert cc.tube_violations == 0, cc.to_dict()
    assert cc.final_max_abs_diff <= 1e-6
    # the non-ideal board settles off the ideal optimum, the same amount in both tools
    assert abs(cc.extra["optimum_error"] - cc.extra["emulator_optimum_error"]) <= 1e-6


def _random_case(seed):
    rng = np.random.default_rng(7000 + seed)
    n = int(rng.integers(1, 5))
    m = int(rng.integers(0, 7))
    return random_qp(rng, n, m, inf_bounds=False).qp


def _random_seeds(count=20, max_settle_lambda=300.0):
    """The first ``count`` generator seeds whose ideal circuit settles within 300 λ.

    Nearly degenerate draws (e.g. seed 18: 7600 λ) agree as well but cost a minute of
    emulation and tube evaluation each; they are left to the cross-check CLI."""
    from pdnn_circuit.circuit.solve import solve

    out, seed = [], 0
    while len(out) < count:
        sol = solve(_random_case(seed), tol=1e-9)
        if sol.status == "solved" and sol.settle_time <= max_settle_lambda * sol.lam:
            out.append(seed)
        seed += 1
    return out


@pytest.mark.slow
@pytest.mark.parametrize("seed", _random_seeds())
def test_random_qps_agree(rumoca, seed):
    qp = _random_case(seed)
    # every 4th case: the typical parts without the summer poles (those make the emulator's
    # explicit integration stiff and slow on small problems; the paper-QP test has them)
    circuit = "ideal" if seed % 4 else PRESETS["typical"].with_(name="typical-nogbw", gbw=math.inf)
    cc = crosscheck_rumoca(qp, circuit=circuit, seed=seed)
    assert cc.agrees, cc.to_dict()
    if circuit == "ideal":
        assert cc.extra["optimum_error"] <= 1e-6
    else:
        assert abs(cc.extra["optimum_error"] - cc.extra["emulator_optimum_error"]) <= 1e-6


def test_sparse_ideal_small(rumoca):
    cc = crosscheck_rumoca(_small_qp(), sparse=True)
    assert cc.agrees, cc.to_dict()
    assert cc.extra["optimum_error"] <= 1e-6


def test_run_rumoca_on_directory(rumoca, tmp_path):
    res = export_modelica(_small_qp(), tmp_path, t_end=3e-5)
    t, D, info = run_rumoca(tmp_path, res.t_end, n_out=300)
    assert t.shape[0] == D.shape[0] and D.shape[1] == 3
    np.testing.assert_allclose(D[-1], [-1.0, 1.0, 0.0], atol=1e-6)
    assert info["compile_s"] >= 0 and info["simulate_s"] >= 0


def test_run_rumoca_reports_errors(rumoca):
    with pytest.raises(RuntimeError, match="rumoca"):
        run_rumoca("model Bad\n  parameter Integer k = 1;\n  Real d[1];\nequation\n  der(d) = undefined_x;\nend Bad;\n",
                   1.0)


def test_tool_missing(monkeypatch):
    import sys

    monkeypatch.setitem(sys.modules, "rumoca", None)  # import rumoca -> ImportError
    with pytest.raises(ToolMissing, match="pip install rumoca"):
        run_rumoca(modelica_model(_small_qp()), 1e-5)
    with pytest.raises(ToolMissing):
        crosscheck_rumoca(_small_qp())


# ------------------------------------------------------------------ CLI
def _cli(argv, capsys):
    from pdnn_circuit.cli.common import UsageError
    from pdnn_circuit.cli.common import circuit_args as _circuit_args
    from pdnn_circuit.cli.modelica import register

    parser = argparse.ArgumentParser(prog="pdnn-circuit")
    sub = parser.add_subparsers(dest="command")
    register(sub, _circuit_args)
    args = parser.parse_args(argv)
    capsys.readouterr()
    try:
        code = args.func(args)
    except UsageError as exc:
        return 2, "", str(exc)
    cap = capsys.readouterr()
    return code, cap.out, cap.err


def test_cli_export_modelica(tmp_path, capsys):
    code, out, _ = _cli(["export-modelica", "--circuit", "typical", "--seed", "2", "--t-end", "4e-5",
                         "-o", str(tmp_path), "--json"], capsys)
    assert code == 0
    obj = json.loads(out)
    assert obj["k"] == 30 and obj["circuit"] == "typical" and obj["seed"] == 2
    assert (tmp_path / f"{obj['model']}.mo").is_file()
    assert (tmp_path / "PDNNCircuit" / "package.mo").is_file()
    assert (tmp_path / f"simulate_{obj['model']}.mos").is_file()
    code, out, _ = _cli(["export-modelica", "--N", "2", "--Nu", "1", "--name", "Small", "-o",
                         str(tmp_path / "b")], capsys)
    assert code == 0 and "Small" in out
    code, _, err = _cli(["export-modelica", "--qp", "x.npz", "--N", "2", "-o", str(tmp_path)], capsys)
    assert code == 2 and "--qp" in err


# ------------------------------------------------------------------ the parts of a board
def _parts_spec(**on):
    return PRESETS["ideal"].with_(name="parts", **on)


@pytest.mark.parametrize("on, present, absent", [
    ({}, [], ["mA[k, k]", "inRange", "Tri", "Trec", "YA"]),
    ({"mul_bandwidth": 1e6}, ["Real mA[k, k](each unit = \"V\", start = [", "der(mA[i, j]) = (PA[i, j] - mA[i, j])/Tmul;",
                              "PA[i, j] = WA[i, j]*d[j] + omA[i, j];", "MdSum = (gsA .* mA)*ones(k) + oA;",
                              "MTeSum = (gsB .* mB)*ones(k) + oB;"], ["SRmul", "YA", "Tri", "Trec", "GA*d"]),
    ({"mul_bandwidth": 1e6, "mul_slew_rate": 2e7, "mul_kind": "analog", "mul_range": 1.0, "mul_input_range": 10.0},
     ["noEvent(min(max((PA[i, j] - mA[i, j])/Tmul, -SRmul), SRmul))", "parameter Real YA[k, k]",
      "PA[i, j] = gmA[i, j]*xA[j]*YA[i, j]/10 + omA[i, j];", "xB[i] = noEvent(min(max(e[i], -inRange), inRange));"],
     ["WA[k, k]", "Tri", "Trec"]),
    ({"mul_input_range": 0.5}, ["xA[i] = noEvent(min(max(d[i], -inRange), inRange));", "MdSum = GA*xA + cA;",
                                "MTeSum = GB*xB + cB;"], ["mA[k, k]", "Tri", "Trec"]),
    ({"int_gbw": 8e6}, ["der(ri) = (r - ri)/Tri;", "integ.u = ri;"], ["integ.u = r;", "Trec", "mA[k, k]"]),
    ({"lim_recovery": 1e-6}, ["ov[i] = s[i] - noEvent(min(max(s[i], loV[i]), hiV[i]));", "der(q) = (ov - q)/Trec;",
                              "lim.u = s + q;"], ["lim.u = s;", "Tri", "mA[k, k]"]),
])
def test_each_part_is_rendered_only_when_on(paper, on, present, absent):
    text = modelica_model(paper, circuit=_parts_spec(**on), sparse=True)
    for frag in present:
        assert frag in text, frag
    for frag in absent:
        assert frag not in text, frag


def test_model_starts_the_lags_at_the_emulator_state(paper):
    """Every lag's start value is the emulator's initial state (inputs applied with the
    integrators held in reset), here the multiplier outputs of bank B."""
    from pdnn_circuit.circuit.emulator import prepare, program
    from pdnn_circuit.export.parts import initial_lags

    spec = PRESETS["analog-multiplier"]
    board = prepare(paper, spec, sparse=True)
    text = modelica_model(paper, circuit=spec, sparse=True)
    y0 = initial_lags(board, program(board))
    start = text.split("Real mB[k, k](", 1)[1].split("each fixed", 1)[0]
    i, j = np.unravel_index(np.argmax(np.abs(y0["mB"])), y0["mB"].shape)
    assert abs(y0["mB"][i, j]) > 0 and repr(float(y0["mB"][i, j])) in start


def test_model_with_every_part_validates(rumoca, tmp_path, paper):
    res = export_modelica(paper, tmp_path, circuit="analog-multiplier", sparse=True, t_end=2e-4)
    diags = rumoca.validate(res.model_path, model=res.name)
    assert [d.message for d in diags if d.level == "error"] == []

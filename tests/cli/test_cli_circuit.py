"""CLI contracts of ``report``, ``simulate`` and ``montecarlo``; bad circuit files → exit 2."""

import json

import numpy as np
import pytest

from pdnn_circuit.circuit.spec import PRESETS

FAST = PRESETS["typical"].with_(gbw=float("inf"), name="typical-no-gbw")


@pytest.fixture
def fast_toml(tmp_path):
    path = tmp_path / "fast.toml"
    path.write_text(FAST.to_toml())
    return path


def test_report_json(solve_cli):
    r = solve_cli(["report", "--N", "3", "--Nu", "2", "--json"])
    assert r.code == 0, r.err
    d = json.loads(r.out)
    assert (d["N"], d["Nu"], d["k"]) == (3, 2, 30)
    assert [d["paper"][k] for k in ("integrators", "limiters", "multipliers", "summers")] == [30, 30, 1800, 150]
    assert d["netlist"]["multipliers"] == 1800 and d["sparse"]["multipliers"] < 1800
    assert d["traditional_qp_operations"] == 32972


def test_report_sweep_plot(solve_cli, tmp_path):
    png = tmp_path / "r.png"
    r = solve_cli(["report", "--Nu", "2", "--sweep", "1:4", "--plot", png, "--json"])
    assert r.code == 0, r.err
    d = json.loads(r.out)
    assert [row["N"] for row in d["table"]] == [1, 2, 3, 4]
    assert [row["Nu"] for row in d["table"]] == [1, 2, 2, 2]
    assert png.stat().st_size > 1000
    r = solve_cli(["report", "--sweep", "3:4"])
    assert r.code == 0 and "ops dense" in r.out


def test_report_lists_the_parts_of_a_spec(solve_cli, tmp_path):
    r = solve_cli(["report", "--circuit", "analog-multiplier", "--json"])
    assert r.code == 0, r.err
    parts = json.loads(r.out)["parts"]
    rows = {row["key"]: row for row in parts["rows"]}
    assert parts["circuit"] == "analog-multiplier"
    assert rows["multiplier.kind"]["value"] == "analog" and rows["multiplier.bandwidth"]["value"] == 1e6
    assert rows["multiplier.bandwidth"]["unit"] == "Hz" and rows["multiplier.bandwidth"]["ideal"] is False
    # every key of the TOML layout is listed, once
    assert len(rows) == len(parts["rows"]) == sum(1 for line in PRESETS["ideal"].to_toml().splitlines()
                                                  if " = " in line and not line.startswith("name"))
    f = tmp_path / "board.toml"
    f.write_text('preset = "typical"\n[limiter]\nrecovery = 2e-7\n')
    r = solve_cli(["report", "--circuit", f])
    assert r.code == 0 and "limiter.recovery" in r.out and "2e-07" in r.out
    assert "multiplier.slew_rate" in r.out and "off" in r.out  # typical has no multiplier slew limit
    r = solve_cli(["report", "--circuit", "ideal"])
    assert all(line.rstrip().endswith("off") for line in r.out.splitlines()
               if line.startswith("  ") and "multiplier.bandwidth" in line)


@pytest.mark.parametrize("argv", [["report", "--sweep", "9:3"], ["report", "--plot", "x.png"],
                                  ["report", "--N", "2", "--Nu", "3"], ["report", "--N", "0"],
                                  ["report", "--circuit", "no-such-part"]])
def test_report_bad_input(solve_cli, argv):
    r = solve_cli(argv)
    assert r.code == 2 and r.out == "" and len(r.err.strip().splitlines()) == 1


def test_simulate_json_csv_plot(solve_cli, tmp_path, fast_toml):
    csv_path, png = tmp_path / "d.csv", tmp_path / "fig6.png"
    r = solve_cli(["simulate", "--example", "paper-circle", "--circuit", fast_toml, "--seed", "2",
                   "--csv", csv_path, "--plot", png, "--json"])
    assert r.code == 0, r.err
    d = json.loads(r.out)
    for key in ("settle_time_s", "final_residual", "saturated_nets", "peak_V_by_kind", "status"):
        assert key in d
    assert d["status"] == "settled" and d["circuit"] == "typical-no-gbw"
    rows = csv_path.read_text().splitlines()
    assert rows[0].startswith("t_s,d[1],d[2]")
    last = np.array(rows[-1].split(","), dtype=float)
    r2 = solve_cli(["solve", "--example", "paper-circle", "--circuit", fast_toml, "--seed", "2", "--json"])
    np.testing.assert_allclose(last[1:], json.loads(r2.out)["d"], atol=1e-5)  # see test_transient.AGREE
    assert png.stat().st_size > 1000


def test_simulate_not_settled_exit_3(solve_cli):
    r = solve_cli(["simulate", "--example", "paper-circle", "--t-end", "1e-6", "--nets", "all", "--json"])
    assert r.code == 3
    d = json.loads(r.out)
    assert d["status"] == "not_settled" and len(d["nets"]) == 7 * 30


@pytest.mark.parametrize("argv", [["simulate", "--example", "paper-circle", "--nets", "q[1]"],
                                  ["simulate", "--example", "nope"], ["simulate"],
                                  ["simulate", "--example", "paper-circle", "--t-end", "-1"]])
def test_simulate_bad_input(solve_cli, argv):
    r = solve_cli(argv)
    assert r.code == 2 and r.out == "" and len(r.err.strip().splitlines()) == 1


def test_montecarlo_json(solve_cli, fast_toml):
    r = solve_cli(["montecarlo", "--example", "paper-circle", "--circuit", fast_toml, "--samples", "8",
                   "--chunk", "4", "--seed", "1", "--json"])
    assert r.code == 0, r.err
    assert r.err == ""  # no progress bar under --json
    d = json.loads(r.out)
    assert d["samples"] == 8 and d["settled_fraction"] == 1.0
    for key in ("mean", "std", "p50", "p95"):
        assert d["error"][key] is not None and d["settle_time_s"][key] is not None


def test_montecarlo_horizons_and_progress(solve_cli, fast_toml, tmp_path):
    png = tmp_path / "mc.png"
    r = solve_cli(["montecarlo", "--N", "3", "--Nu", "1", "--circuit", fast_toml, "--samples", "4",
                   "--chunk", "2", "--plot", png, "--progress"])  # stderr is not a terminal here
    assert r.code == 0, r.err
    assert "4/4" in r.err and "settled" in r.out
    assert png.stat().st_size > 1000


BAD_TOML = [
    ("[integrator]\nlam = -1\n", "integrator.lam"),
    ("[signals]\nrail = -5\n", "signals.rail"),
    ("[summer]\ngainn = 0.001\n", "summer.gainn"),
    ("[summer]\ngain_tol = 1.5\n", "summer.gain_tol"),
]


@pytest.mark.parametrize("command", ["simulate", "montecarlo"])
@pytest.mark.parametrize("text, key", BAD_TOML, ids=[k for _, k in BAD_TOML])
def test_bad_circuit_file_exit_2(solve_cli, tmp_path, command, text, key):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    r = solve_cli([command, "--example", "paper-circle", "--circuit", path, "--samples", "2"]
                  if command == "montecarlo" else [command, "--example", "paper-circle", "--circuit", path])
    assert r.code == 2
    assert r.out == ""
    assert key in r.err and len(r.err.strip().splitlines()) == 1
    assert "Traceback" not in r.err


def test_help_has_examples(solve_cli):
    for cmd in ("report", "simulate", "montecarlo"):
        r = solve_cli([cmd, "--help"])
        assert r.code == 0 and "examples:" in r.out


def test_report_lists_the_netlist_per_neuron(capsys):
    from pdnn_circuit.cli.main import main

    assert main(["report", "--list", "1,30"]) == 0
    out = capsys.readouterr().out
    assert "neuron 1: " in out and "neuron 30: " in out
    assert "integrator int[30]" in out and "limiter    lim[1]" in out
    # dense neuron: k A multipliers + k B multipliers + 5 summers + limiter + integrator
    assert "neuron 1: 67 components" in out
    assert main(["report", "--list", "31"]) == 2

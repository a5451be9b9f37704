"""The command line under hostile input: work limits, one error line (never a traceback),
progress only on a terminal, CSV references never extrapolated, honest summaries."""

from __future__ import annotations

import csv

import numpy as np
import pytest

from pdnn_circuit.loop.trajectory import CsvTrajectory

LIMIT_NAMES = ("MAX_K", "MAX_REPORT_K", "MAX_SWEEP", "MAX_SAMPLES", "MAX_CHUNK", "MAX_BOARDS", "MAX_COSIM_SAMPLES",
               "MAX_T_LAMBDA")


def one_error_line(res, *needles):
    """Exit 2, exactly one line on stderr containing every needle, nothing on stdout."""
    assert res.code == 2, (res.code, res.out[-500:], res.err[-2000:])
    lines = res.err.strip().splitlines()
    assert len(lines) == 1, res.err
    assert "Traceback" not in res.err
    for needle in needles:
        assert needle.lower() in lines[0].lower(), (needle, lines[0])
    assert res.out == "", res.out
    return lines[0]


COSIM = ["cosim", "--solver", "osqp", "--no-figures", "--duration", "0.3"]


@pytest.fixture
def path20(tmp_path):
    """A 2 s straight-line reference at 0.5 m/s along x (samples every 0.25 s)."""
    p = tmp_path / "path2.csv"
    t = np.arange(0.0, 2.0 + 1e-9, 0.25)
    p.write_text("t,x,y\n" + "".join(f"{ti:g},{0.5 * ti:g},0\n" for ti in t))
    return p


def _log(path):
    with open(path, newline="") as fh:
        rows = list(csv.DictReader(fh))
    return {k: np.array([float(r[k]) if k != "status" else 0.0 for r in rows]) for k in rows[0]}


# ------------------------------------------------------------------ work limits
def test_limits_are_named_constants_with_env_override(monkeypatch):
    from pdnn_circuit.core import limits

    assert set(limits.LIMITS) == set(LIMIT_NAMES)
    assert limits.get("MAX_K") == limits.MAX_K
    monkeypatch.setenv("PDNN_LIMIT_MAX_K", "12")
    assert limits.get("MAX_K") == 12
    with pytest.raises(limits.LimitError, match="MAX_K = 12.*PDNN_LIMIT_MAX_K"):
        limits.check("MAX_K", 13, "k = 13")
    monkeypatch.setenv("PDNN_LIMIT_MAX_K", "lots")
    with pytest.raises(ValueError, match="PDNN_LIMIT_MAX_K"):
        limits.get("MAX_K")


def test_report_huge_horizon_refused(solve_cli):
    # today: numpy MemoryError traceback (a 600012² matrix)
    one_error_line(solve_cli(["report", "--N", "100000"]), "k = 600012", "MAX_REPORT_K", "PDNN_LIMIT_MAX_REPORT_K")
    one_error_line(solve_cli(["report", "--N", "100000", "--json"]), "MAX_REPORT_K")


def test_report_sweep_limit(solve_cli, monkeypatch):
    monkeypatch.setenv("PDNN_LIMIT_MAX_SWEEP", "1")
    one_error_line(solve_cli(["report", "--sweep", "3:4"]), "--sweep 3:4", "MAX_SWEEP = 1", "PDNN_LIMIT_MAX_SWEEP")
    monkeypatch.delenv("PDNN_LIMIT_MAX_SWEEP")
    one_error_line(solve_cli(["report", "--sweep", "1:100000"]), "--sweep", "PDNN_LIMIT_")


def test_montecarlo_samples_and_chunk_limits(solve_cli, monkeypatch):
    monkeypatch.setenv("PDNN_LIMIT_MAX_SAMPLES", "3")
    one_error_line(solve_cli(["montecarlo", "--circuit", "ideal", "--samples", "4"]),
                   "--samples 4", "MAX_SAMPLES = 3", "PDNN_LIMIT_MAX_SAMPLES")
    monkeypatch.setenv("PDNN_LIMIT_MAX_CHUNK", "1")
    one_error_line(solve_cli(["montecarlo", "--circuit", "ideal", "--samples", "2", "--chunk", "2"]),
                   "--chunk 2", "MAX_CHUNK")


def test_simulate_t_end_limit(solve_cli, monkeypatch):
    monkeypatch.setenv("PDNN_LIMIT_MAX_T_LAMBDA", "10")
    one_error_line(solve_cli(["simulate", "--example", "paper-circle", "--t-end", "1e-4"]), "100 λ", "MAX_T_LAMBDA = 10")
    monkeypatch.delenv("PDNN_LIMIT_MAX_T_LAMBDA")
    one_error_line(solve_cli(["simulate", "--example", "paper-circle", "--t-end", "1e300"]),
                   "--t-end", "MAX_T_LAMBDA", "PDNN_LIMIT_MAX_T_LAMBDA")


def test_cosim_duration_limit(solve_cli, tmp_path):
    # today: a numpy casting traceback from linspace over 1e20 samples
    one_error_line(solve_cli(["cosim", "--duration", "1e19", "--solver", "osqp", "--out", tmp_path]),
                   "--duration", "MAX_COSIM_SAMPLES", "PDNN_LIMIT_MAX_COSIM_SAMPLES")


def test_scenario_horizon_limit(solve_cli, tmp_path, monkeypatch):
    sc = tmp_path / "big.toml"
    sc.write_text("duration = 0.2\n[mpc]\nN = 3\nNu = 2\n[solver]\nbackend = \"osqp\"\n")
    monkeypatch.setenv("PDNN_LIMIT_MAX_K", "29")  # the paper's QP has k = 30
    one_error_line(solve_cli(["cosim", sc, "--out", tmp_path / "o", "--no-figures"]),
                   "mpc.N", str(sc), "MAX_K = 29", "PDNN_LIMIT_MAX_K")
    one_error_line(solve_cli(["export-spice", "-o", tmp_path / "d.cir"]), "k = 30", "MAX_K")
    monkeypatch.setenv("PDNN_LIMIT_MAX_K", "36")
    one_error_line(solve_cli(COSIM + ["--out", tmp_path / "o", "--N", "5"]), "--N 5", "k = 42", "MAX_K = 36")


def test_help_documents_limits_and_output_flags(solve_cli):
    res = solve_cli(["--help"])
    assert res.code == 0
    for name in LIMIT_NAMES:
        assert name in res.out
    assert "PDNN_LIMIT_" in res.out and "--progress" in res.out and "-v" in res.out


def test_readme_documents_limits():
    from helpers import doc_text

    text = doc_text()  # README.md and docs/*.md
    for name in LIMIT_NAMES:
        assert f"`{name}`" in text, name
    assert "PDNN_LIMIT_" in text and "--hold-last" in text and "--no-progress" in text


# ---------------------------------------------------------- no traceback, ever
@pytest.mark.parametrize("argv,needles", [
    (["solve", "--example", "paper-circle", "--lambda", "nan"], ["--lambda"]),
    (["solve", "--example", "paper-circle", "--lambda", "-1"], ["--lambda"]),
    (["solve", "--example", "paper-circle", "--tol", "inf"], ["--tol"]),
    (["solve", "--example", "paper-circle", "--max-wall", "-1"], ["--max-wall"]),
    (["solve", "--example", "paper-circle", "--max-wall", "0"], ["--max-wall"]),
    (["solve", "--example", "paper-circle", "--max-wall", "nan"], ["--max-wall"]),
    (["solve", "--example", "paper-circle", "--seed", "-1"], ["--seed"]),
    (["export-fmu", "-o", "x.fmu", "--lambda", "nan"], ["--lambda"]),
    (["export-modelica", "-o", "out", "--t-end", "nan"], ["--t-end"]),
    (["export-modelica", "-o", "out", "--name", "bad name"], ["--name"]),
    (["crosscheck", "--tool", "ngspice", "--final-tol", "nan"], ["--final-tol"]),
    (["peer", ".", "--max-wall", "0"], ["--max-wall"]),
    (["peer", ".", "--max-wall-plain", "nan"], ["--max-wall-plain"]),
    (["peer", ".", "--tol", "-1"], ["--tol"]),
    (["report", "--list", "999", "--json"], ["--list", "999"]),
    (["report", "--list", "0"], ["--list"]),
])
def test_flags_refused_by_their_name(solve_cli, argv, needles):
    one_error_line(solve_cli(argv), *needles)


@pytest.mark.parametrize("backend", ["osqp", "slsqp", "emulator"])
@pytest.mark.parametrize("tol", ["-1", "nan", "0", "inf"])
def test_cosim_tol_checked_for_every_backend(solve_cli, tmp_path, backend, tol):
    # today: accepted with the digital backends, and the emulator runs 30 s per sample at -1
    res = solve_cli(["cosim", "--solver", backend, "--duration", "0.2", "--no-figures", "--out", tmp_path,
                     "--tol", tol])
    one_error_line(res, "--tol")


def test_binary_and_bad_toml_name_file_and_key(solve_cli, tmp_path):
    b = tmp_path / "bin.toml"
    b.write_bytes(bytes(range(256)))
    one_error_line(solve_cli(["cosim", b, "--out", tmp_path]), str(b), "not valid TOML")
    one_error_line(solve_cli(["solve", "--example", "paper-circle", "--circuit", b]), str(b))
    u = tmp_path / "umin.toml"
    u.write_text('[mpc]\nu_min = "x"\n')
    one_error_line(solve_cli(["cosim", u, "--out", tmp_path]), str(u), "mpc.u_min")
    d = tmp_path / "neg.toml"
    d.write_text("duration = -1\n")
    one_error_line(solve_cli(["cosim", d, "--out", tmp_path]), str(d), "duration")
    h = tmp_path / "hold.toml"
    h.write_text('[trajectory]\nkind = "csv"\nfile = "p.csv"\nhold_last = "yes"\n')
    one_error_line(solve_cli(["cosim", h, "--out", tmp_path]), "trajectory.hold_last")


def test_bad_csv_names_file(solve_cli, tmp_path):
    c = tmp_path / "bin.csv"
    c.write_bytes(bytes(range(256)) * 4)
    one_error_line(solve_cli(COSIM + ["--out", tmp_path, "--trajectory-csv", c]), str(c))


def test_bad_problem_in_peer_folder_names_file(solve_cli, tmp_path):
    np.savez(tmp_path / "a_good.npz", W=np.eye(2), c=-np.ones(2), lb=-np.ones(2), ub=np.ones(2))
    np.savez(tmp_path / "b_bad.npz", W=np.eye(2), c=np.ones(3))
    one_error_line(solve_cli(["peer", tmp_path]), "b_bad.npz")
    one_error_line(solve_cli(["export-spice", "-o", tmp_path / "d.cir", "--qp", tmp_path / "b_bad.npz"]), "b_bad.npz")


def test_digital_solver_failure_is_a_failed_sample_not_a_crash(solve_cli, tmp_path):
    # a start 1e300 m away makes OSQP's setup raise; today the exception escapes main()
    res = solve_cli(COSIM[:-1] + ["0.1", "--out", tmp_path, "--x0", "1e300"])
    assert res.code in (2, 3), (res.code, res.err)
    assert "Traceback" not in res.err


def test_overflowing_weights_say_which_sample_and_weights(solve_cli, tmp_path):
    res = solve_cli(COSIM + ["--out", tmp_path, "--q", "1e300"])  # warnings may precede the error line
    assert res.code == 2 and "Traceback" not in res.err, res.err
    last = res.err.strip().splitlines()[-1]
    assert last.startswith("pdnn-circuit: error:") and "not valid" in last and "q = 1e+300" in last, last


def test_unexpected_errors_end_in_one_line(solve_cli, monkeypatch):
    import pdnn_circuit.studies.report as report

    def boom(*a, **k):
        raise ZeroDivisionError("division by zero")

    monkeypatch.setattr(report, "complexity_report", boom)
    res = solve_cli(["report"])
    assert res.code == 1 and "Traceback" not in res.err
    assert res.err.strip().splitlines() == [
        "pdnn-circuit: internal error: ZeroDivisionError: division by zero (run with -vv for the traceback)"]
    res = solve_cli(["report", "-vv"])
    assert "Traceback" in res.err  # the debug log carries it


# ------------------------------------------------------ progress, quiet, verbose
LONG = ["reproduce", "cosim", "montecarlo", "peer", "bench", "crosscheck", "simulate"]


@pytest.mark.parametrize("cmd", LONG)
def test_long_commands_have_progress_quiet_verbose(solve_cli, cmd):
    res = solve_cli([cmd, "--help"])
    assert res.code == 0
    for flag in ("--progress", "--no-progress", "-q", "--quiet", "-v", "--verbose"):
        assert f" {flag}" in res.out, (cmd, flag)


def test_no_progress_frames_when_stderr_is_not_a_terminal(solve_cli, tmp_path):
    res = solve_cli(COSIM + ["--out", tmp_path])
    assert res.code == 0, res.err
    assert res.err == ""  # today: \r[####...] frames in a log file
    res = solve_cli(COSIM + ["--out", tmp_path, "--progress"])
    assert "3/3 samples" in res.err
    res = solve_cli(["montecarlo", "--circuit", "ideal", "--samples", "2"])
    assert res.code == 0 and "\r" not in res.err


def test_quiet_and_verbose(solve_cli, tmp_path):
    res = solve_cli(COSIM + ["--out", tmp_path, "-q", "--progress"])
    assert res.code == 0
    res = solve_cli(COSIM + ["--out", tmp_path, "-v"])
    assert res.code == 0
    assert "INFO" in res.err and "cosim" in res.err
    res = solve_cli(["-v", "report"])
    assert res.code == 0


# -------------------------------------------------- CSV references, never extrapolated
def test_csv_duration_defaults_to_span(solve_cli, tmp_path, path20):
    res = solve_cli(["cosim", "--solver", "osqp", "--no-figures", "--out", tmp_path, "--trajectory-csv", path20,
                     "--json"])
    assert res.code == 0, res.err
    import json

    obj = json.loads(res.out)
    assert obj["steps"] == 20 and obj["scenario"]["duration"] == 2.0  # today: 400 (the circle's 40 s)


def test_csv_past_the_data_is_an_error_unless_held(solve_cli, tmp_path, path20):
    base = ["cosim", "--solver", "osqp", "--no-figures", "--out", tmp_path, "--trajectory-csv", path20,
            "--duration", "4"]
    one_error_line(solve_cli(base), "--duration 4", "end at t = 2", "--hold-last")
    res = solve_cli(base + ["--hold-last"])
    assert res.code == 0, res.err
    log = _log(tmp_path / "log.csv")
    assert log["t"].size == 40
    after = log["t"] > 2.0
    assert np.all(log["x_r"][after] == 1.0) and np.all(log["y_r"] == 0.0)  # held, not extrapolated
    one_error_line(solve_cli(COSIM + ["--out", tmp_path, "--hold-last"]), "--hold-last")


def test_csv_starting_after_zero_is_an_error(solve_cli, tmp_path):
    late = tmp_path / "late.csv"
    late.write_text("t,x,y\n" + "".join(f"{t},{t},0\n" for t in range(1, 6)))
    one_error_line(solve_cli(COSIM[:-2] + ["--out", tmp_path, "--trajectory-csv", late]), "start at t = 1", "t ≤ 0")


def test_csv_scenario_keys(solve_cli, tmp_path, path20):
    from pdnn_circuit.loop.scenario import load_scenario

    def scenario(head="", traj=""):
        sc = tmp_path / "s.toml"
        sc.write_text(f'{head}[trajectory]\nkind = "csv"\nfile = "{path20.name}"\n{traj}'
                      '[initial_pose]\nx = 0\ny = 0\ntheta = 0\n[solver]\nbackend = "osqp"\n')
        return sc

    assert load_scenario(scenario()).duration == 2.0  # the data's span
    res = solve_cli(["cosim", scenario("duration = 2.5\n", "hold_last = true\n"), "--no-figures",
                     "--out", tmp_path / "o", "--json"])
    assert res.code == 0, res.err
    one_error_line(solve_cli(["cosim", scenario("duration = 2.5\n"), "--no-figures", "--out", tmp_path / "o"]),
                   "duration 2.5 s", "trajectory.hold_last")
    res = solve_cli(["cosim", scenario("duration = 2.5\n"), "--no-figures", "--out", tmp_path / "o",
                     "--hold-last", "--json"])
    assert res.code == 0, res.err


def test_csv_trajectory_refuses_extrapolation():
    t = np.arange(0.0, 5.0, 1.0)
    tr = CsvTrajectory(t, t, 0 * t)
    with pytest.raises(ValueError, match="end at t = 4"):
        tr.reference(4.5)
    with pytest.raises(ValueError, match="start at t = 1"):
        CsvTrajectory(t + 1, t, 0 * t).reference(0.0)
    held = CsvTrajectory(t, t, 0 * t, hold_last=True).reference(9.0)
    assert (held.x, held.y, held.v, held.omega) == (4.0, 0.0, 0.0, 0.0)
    from pdnn_circuit.loop.cosim import run_closed_loop

    with pytest.raises(ValueError, match="duration"):
        run_closed_loop(tr, duration=10.0, solver="osqp")


# ------------------------------------------------------------- what a user sees
def test_summary_names_the_solver(solve_cli, tmp_path):
    res = solve_cli(COSIM + ["--out", tmp_path])
    assert res.code == 0, res.err
    md = (tmp_path / "summary.md").read_text()
    assert "OSQP" in md and "FMU" not in md  # today: "ideal circuit through the FMU"
    assert "solver       osqp" in res.out


def test_no_figures_lists_no_figures(solve_cli, tmp_path):
    res = solve_cli(COSIM + ["--out", tmp_path])
    md = (tmp_path / "summary.md").read_text()
    assert "![" not in md and ".png" not in md
    out_line = [ln for ln in res.out.splitlines() if ln.startswith("outputs")][0]
    listed = out_line.rsplit("(", 1)[1]
    assert "figures" not in listed and "log.csv" in listed and "summary.md" in listed


def test_report_markdown_is_only_markdown(solve_cli):
    res = solve_cli(["report", "--markdown"])
    assert res.code == 0
    assert "| integrators | 30 | 30 | 30 |" in res.out
    for line in res.out.splitlines():  # no fixed-width text table
        assert not line.startswith("integrators"), line
    res = solve_cli(["report", "--markdown", "--sweep", "3:4", "--list", "1"])
    assert res.code == 0 and "```" in res.out and "| 4 | 2 | 36 |" in res.out


def test_simulate_volts_csv_headers_carry_units(solve_cli, tmp_path):
    for flags, head in ((["--volts"], ["t_s", "d[1]_V", "e[2]_V"]), ([], ["t_s", "d[1]", "e[2]"])):
        p = tmp_path / "w.csv"
        res = solve_cli(["simulate", "--example", "paper-circle", "--nets", "d[1],e[2]", "--csv", p,
                         "--t-end", "2e-6"] + flags)
        assert res.code in (0, 3), res.err
        assert p.read_text().splitlines()[0].split(",") == head


def test_readme_fmi2_rebuild_names_its_output():
    from helpers import doc_text

    text = doc_text()  # README.md and docs/*.md
    cmds = [ln for ln in text.splitlines() if "sources/fmi2.c" in ln and ln.lstrip("`").startswith("cc ")]
    assert cmds and all("-o binaries/linux64/PDNNCircuit.so" in c for c in cmds), cmds

"""Outputs: atomic files (pdnn_circuit.core.atomic and every writer of the CLI), interrupted
runs, the ``-o``/``--out`` folder rule and scenario names that cannot leave the results
folder.

An interrupt is simulated by making one step of a writer (a CSV row, ``savefig``, a file
added to the FMU zip, the text of a deck) raise ``KeyboardInterrupt`` after the output
was opened; the previous complete output must be intact (or absent), and no temporary
file may be left.
"""

from __future__ import annotations

import csv
import os
import zipfile

import numpy as np
import pytest

from pdnn_circuit import QP
from pdnn_circuit.core.atomic import atomic_savefig, atomic_write
from pdnn_circuit.cli.main import main

OLD = b"previous complete output\n"


def _files(d):
    """All names below ``d`` (relative), temporary ones included."""
    out = []
    for root, _, names in os.walk(d):
        out += [os.path.relpath(os.path.join(root, n), d) for n in names]
    return sorted(out)


def _no_temp(d):
    return [f for f in _files(d) if f.endswith(".part") or os.path.basename(f).startswith(".")]


def _run(argv, capsys):
    capsys.readouterr()
    code = main([str(a) for a in argv])
    cap = capsys.readouterr()
    return code, cap.out, cap.err


# ------------------------------------------------------------------ the helper
def test_atomic_write_replaces_only_on_success(tmp_path):
    p = tmp_path / "a.txt"
    p.write_bytes(OLD)
    with pytest.raises(KeyboardInterrupt):
        with atomic_write(p) as fh:
            fh.write("half of the new ")
            raise KeyboardInterrupt
    assert p.read_bytes() == OLD and _files(tmp_path) == ["a.txt"]
    with atomic_write(p, "wb") as fh:
        fh.write(b"new")
    assert p.read_bytes() == b"new" and _files(tmp_path) == ["a.txt"]
    with pytest.raises(ValueError, match="mode"):
        with atomic_write(p, "a"):
            pass


@pytest.mark.skipif(os.name != "posix", reason="POSIX permissions")
def test_atomic_write_gives_the_permissions_of_open(tmp_path):
    with open(tmp_path / "plain", "w"):
        pass
    with atomic_write(tmp_path / "atomic") as fh:
        fh.write("x")
    assert os.stat(tmp_path / "atomic").st_mode == os.stat(tmp_path / "plain").st_mode
    os.chmod(tmp_path / "atomic", 0o640)
    with atomic_write(tmp_path / "atomic") as fh:  # a replaced file keeps its permissions
        fh.write("y")
    assert os.stat(tmp_path / "atomic").st_mode & 0o777 == 0o640
    with atomic_write(tmp_path / "private", private=True) as fh:
        fh.write("x")
    assert os.stat(tmp_path / "private").st_mode & 0o777 == 0o600


def _interrupting_savefig(monkeypatch):
    """``Figure.savefig`` writes part of a file, then the user presses Ctrl-C."""
    from matplotlib.figure import Figure

    def boom(self, fname, *args, **kwargs):
        if isinstance(fname, (str, os.PathLike)):
            with open(fname, "wb") as fh:
                fh.write(b"\x89PNG partial")
        else:
            fname.write(b"\x89PNG partial")
        raise KeyboardInterrupt

    monkeypatch.setattr(Figure, "savefig", boom)


def test_atomic_savefig_names_and_format(tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig = plt.figure()
    atomic_savefig(fig, tmp_path / "f.png", dpi=20)
    atomic_savefig(fig, tmp_path / "noext", dpi=20)  # PNG under exactly that name
    atomic_savefig(fig, tmp_path / "f.svg")
    plt.close(fig)
    assert (tmp_path / "f.png").read_bytes()[:4] == b"\x89PNG"
    assert (tmp_path / "noext").read_bytes()[:4] == b"\x89PNG"
    assert b"<svg" in (tmp_path / "f.svg").read_bytes()[:500]
    assert _files(tmp_path) == ["f.png", "f.svg", "noext"]


def _interrupting_csv(monkeypatch, module, after=3):
    """``csv.writer`` in ``module`` raises KeyboardInterrupt at row ``after``."""
    real = csv.writer

    class W:
        def __init__(self, fh):
            self.w, self.n = real(fh), 0

        def writerow(self, row):
            self.n += 1
            if self.n > after:
                raise KeyboardInterrupt
            return self.w.writerow(row)

    monkeypatch.setattr(module, "writer", W)


# ------------------------------------------------------------- single-file writers
def test_interrupted_report_plot_keeps_previous_png(tmp_path, monkeypatch, capsys):
    p = tmp_path / "counts.png"
    p.write_bytes(OLD)
    _interrupting_savefig(monkeypatch)
    code, _, err = _run(["report", "--sweep", "3:4", "--plot", p], capsys)
    assert code == 130 and "interrupted" in err
    assert p.read_bytes() == OLD and _files(tmp_path) == ["counts.png"]


def test_interrupted_simulate_csv_keeps_previous_csv(tmp_path, monkeypatch, capsys):
    p = tmp_path / "d.csv"
    p.write_bytes(OLD)
    _interrupting_csv(monkeypatch, csv)
    code, _, _ = _run(["simulate", "--example", "paper-circle", "--csv", p], capsys)
    assert code == 130
    assert p.read_bytes() == OLD and _files(tmp_path) == ["d.csv"]


def test_interrupted_export_spice_keeps_previous_deck(tmp_path, monkeypatch, capsys):
    from pdnn_circuit.export import spice

    real = spice.export_deck

    class Interrupted:  # the deck is computed; the interrupt comes while it is written out
        def __init__(self, deck):
            self._deck = deck

        def __getattr__(self, name):
            if name == "text":
                raise KeyboardInterrupt
            return getattr(self._deck, name)

    monkeypatch.setattr(spice, "export_deck", lambda *a, **k: Interrupted(real(*a, **k)))
    p = tmp_path / "deck.cir"
    p.write_bytes(OLD)
    code, _, _ = _run(["export-spice", "-o", p], capsys)
    assert code == 130
    assert p.read_bytes() == OLD and _files(tmp_path) == ["deck.cir"]


def test_interrupted_npz_keeps_previous_file(tmp_path, monkeypatch):
    p = tmp_path / "qp.npz"
    QP(W=np.eye(2), c=np.ones(2)).to_npz(p)
    old = p.read_bytes()

    def boom(file, **arrays):
        with (open(file, "wb") if isinstance(file, (str, os.PathLike)) else open(os.devnull, "wb")) as fh:
            fh.write(b"PK partial")
        if not isinstance(file, (str, os.PathLike)):
            file.write(b"PK partial")
        raise KeyboardInterrupt

    monkeypatch.setattr(np, "savez", boom)
    with pytest.raises(KeyboardInterrupt):
        QP(W=2 * np.eye(2), c=np.ones(2)).to_npz(p)
    assert p.read_bytes() == old and _files(tmp_path) == ["qp.npz"]


@pytest.fixture(scope="module")
def gcc():
    from helpers import require_tool

    return require_tool("gcc")


@pytest.mark.parametrize("point", ["compile", "zip"])
def test_interrupted_export_fmu_keeps_previous_fmu(point, gcc, tmp_path, monkeypatch, capsys):
    from pdnn_circuit.export.fmu import writer as export

    p = tmp_path / "pdnn.fmu"
    p.write_bytes(OLD)
    if point == "compile":
        def boom(*a, **k):
            raise KeyboardInterrupt
        monkeypatch.setattr(export, "compile_sources", boom)
        # an empty binary cache (outside tmp_path, whose files are checked), so that it compiles
        monkeypatch.setenv("PDNN_CACHE_DIR", str(tmp_path.parent / f"{tmp_path.name}_cache"))
    else:  # modelDescription.xml is in the zip, the binary is being added
        real = zipfile.ZipFile.write

        def boom(self, filename, arcname=None, *a, **k):
            if str(arcname).startswith("binaries/"):
                raise KeyboardInterrupt
            return real(self, filename, arcname, *a, **k)
        monkeypatch.setattr(zipfile.ZipFile, "write", boom)
    code, _, _ = _run(["export-fmu", "-o", p], capsys)
    assert code == 130
    assert p.read_bytes() == OLD and _files(tmp_path) == ["pdnn.fmu"]


def test_interrupted_export_modelica_keeps_previous_files(tmp_path, monkeypatch, capsys):
    from pdnn_circuit.export import modelica as modelica_export

    d = tmp_path / "out"
    code, out, _ = _run(["export-modelica", "-o", d, "--name", "M"], capsys)
    assert code == 0
    before = {f: (d / f).read_bytes() for f in _files(d)}
    assert "M.mo" in before and "simulate_M.mos" in before

    real_write = modelica_export.atomic_write

    def boom(path, *a, **k):  # the package is copied again; Ctrl-C before M.mo is replaced
        if os.path.basename(os.path.dirname(os.fspath(path))) != "PDNNCircuit":
            raise KeyboardInterrupt
        return real_write(path, *a, **k)

    monkeypatch.setattr(modelica_export, "atomic_write", boom)
    code, _, _ = _run(["export-modelica", "-o", d, "--name", "M", "--t-end", "1e-4"], capsys)
    assert code == 130
    assert {f: (d / f).read_bytes() for f in _files(d)} == before


# --------------------------------------------------------- folders of run outputs
@pytest.fixture(scope="module")
def short_run():
    """A short closed-loop run (OSQP, 4 samples) and its scenario."""
    from pdnn_circuit.core.baselines import available
    from pdnn_circuit.cli.loop import run_scenario
    from pdnn_circuit.loop.scenario import default_scenario_path, load_scenario

    solver = "osqp" if available("osqp") else "slsqp"
    sc = load_scenario(default_scenario_path("paper_circle")).with_(duration=0.4, solver=solver)
    return run_scenario(sc), sc


@pytest.mark.parametrize("point", ["log_row", "figure", "summary"])
def test_interrupted_run_leaves_no_summary_beside_new_files(point, short_run, tmp_path, monkeypatch):
    import pdnn_circuit.cli.loop as cl

    res, sc = short_run
    d = tmp_path / "run"
    cl.write_outputs(res, sc, d)
    old = {f: (d / f).read_bytes() for f in _files(d)}
    assert "summary.md" in old and "log.csv" in old
    if point == "log_row":
        _interrupting_csv(monkeypatch, csv)
    elif point == "figure":
        _interrupting_savefig(monkeypatch)
    else:  # the interrupt comes as summary.md is opened (through the helper, or plain open)
        import pdnn_circuit.core.atomic as at

        real = at.atomic_write

        def boom(path, *a, **k):
            if os.path.basename(path) == "summary.md":
                raise KeyboardInterrupt
            return real(path, *a, **k)
        monkeypatch.setattr(at, "atomic_write", boom)
        monkeypatch.setattr("builtins.open", _open_refusing_summary(open))
    with pytest.raises(KeyboardInterrupt):
        cl.write_outputs(res, sc, d)
    now = {f: (d / f).read_bytes() for f in _files(d)}
    assert not _no_temp(d), _no_temp(d)
    assert "summary.md" not in now  # a folder with a summary is a complete run
    if point == "log_row":
        assert now["log.csv"] == old["log.csv"]
    else:  # the new log is complete: a header and one row per sample
        assert now["log.csv"].count(b"\n") == res.steps + 1
    for f, b in now.items():  # every figure is the old one or a complete new one
        if f.endswith(".png"):
            assert b == old[f] or (b.startswith(b"\x89PNG\r\n") and b.endswith(b"IEND\xaeB`\x82"))


def _open_refusing_summary(real_open):
    def op(file, mode="r", *a, **k):
        if "w" in mode and os.path.basename(os.fspath(file)) == "summary.md":
            raise KeyboardInterrupt
        return real_open(file, mode, *a, **k)
    return op


def test_interrupted_reproduce_removes_its_old_summary(short_run, tmp_path, monkeypatch, capsys):
    import pdnn_circuit.cli.loop as cl

    res, _ = short_run
    d = tmp_path / "repro"
    d.mkdir()
    (d / "summary.md").write_bytes(OLD)  # a previous complete reproduction
    calls = []
    real = cl.write_outputs

    def write_then_interrupt(*a, **k):
        calls.append(1)
        if len(calls) == 2:
            raise KeyboardInterrupt
        return real(*a, **k)

    monkeypatch.setattr(cl, "run_scenario", lambda sc, **k: res)
    monkeypatch.setattr(cl, "write_outputs", write_then_interrupt)
    code, _, _ = _run(["reproduce", "--out", d, "--no-typical", "--json"], capsys)
    assert code == 130 and len(calls) == 2
    assert not (d / "summary.md").exists()
    assert not _no_temp(d)


# ---------------------------------------------------------------- -o / --out rule
@pytest.mark.parametrize("argv, flag", [
    (["export-spice", "-o", "{missing}/deck.cir"], "-o/--output"),
    (["export-fmu", "-o", "{missing}/pdnn.fmu"], "-o/--output"),
    (["export-modelica", "-o", "{missing}/out"], "-o/--output"),
    (["simulate", "--example", "paper-circle", "--csv", "{missing}/d.csv"], "--csv"),
    (["simulate", "--example", "paper-circle", "--plot", "{missing}/d.png"], "--plot"),
    (["report", "--sweep", "3:4", "--plot", "{missing}/c.png"], "--plot"),
    (["cosim", "--solver", "osqp", "--duration", "0.2", "--out", "{missing}/run"], "--out"),
])
def test_output_into_missing_folder_is_refused(argv, flag, tmp_path, capsys):
    missing = tmp_path / "no" / "such"
    code, out, err = _run([a.format(missing=missing) for a in argv], capsys)
    assert code == 2, err
    assert err.startswith(f"pdnn-circuit: error: {flag}: ") and str(tmp_path / "no") in err
    assert len(err.strip().splitlines()) == 1
    assert not (tmp_path / "no").exists()


def test_reproduce_out_into_missing_folder_is_refused(short_run, tmp_path, monkeypatch, capsys):
    import pdnn_circuit.cli.loop as cl

    monkeypatch.setattr(cl, "run_scenario", lambda sc, **k: short_run[0])
    code, _, err = _run(["reproduce", "--out", tmp_path / "no" / "such", "--no-typical", "--json"], capsys)
    assert code == 2 and "--out" in err
    assert not (tmp_path / "no").exists()


def test_output_folder_last_level_is_created(tmp_path, capsys):
    code, _, err = _run(["export-modelica", "-o", tmp_path / "new", "--name", "M"], capsys)
    assert code == 0, err
    assert (tmp_path / "new" / "M.mo").is_file()


def test_output_file_that_is_a_folder_is_refused(tmp_path, capsys):
    code, _, err = _run(["export-spice", "-o", tmp_path], capsys)
    assert code == 2 and "-o/--output" in err and "is a folder" in err


# --------------------------------------------------------------- scenario names
@pytest.mark.parametrize("name", ["../../x", "..", ".", "", "a/b", "a\\b", "x\0y", "line\nbreak"])
def test_scenario_name_must_be_a_plain_file_name(name):
    from pdnn_circuit.loop.scenario import Scenario, scenario_from_mapping

    with pytest.raises(ValueError, match=r"^name \(in s\.toml\): must be a plain file name"):
        scenario_from_mapping({"name": name}, source="s.toml")
    with pytest.raises(ValueError, match="^name: "):
        Scenario(name=name)


def test_scenario_name_cannot_leave_results_folder(tmp_path, monkeypatch, capsys):
    work = tmp_path / "a" / "b" / "c"
    work.mkdir(parents=True)
    toml = work / "escape.toml"
    toml.write_text('name = "../../x"\nduration = 0.2\n[solver]\nbackend = "osqp"\n')
    monkeypatch.chdir(work)
    code, out, err = _run(["cosim", toml], capsys)
    assert code == 2
    assert err.startswith("pdnn-circuit: error: name (in ") and str(toml) in err
    assert not (tmp_path / "a" / "x").exists() and not (work / "results").exists()

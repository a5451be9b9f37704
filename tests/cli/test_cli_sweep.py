"""``pdnn-circuit sweep``: input errors (exit 2 naming the key), outputs, exit 3 for a cell
that could not be judged, one JSON object, and a resume after the command was killed."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

pytest.importorskip("distributed")
pytest.importorskip("pyarrow")

from pdnn_circuit.cli.main import main  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]

# one sample of the circle on the emulator; multiplier.range 0.05 on a raw programming
# cannot hold the QP's unit weights, so its cell raises (an error cell)
SWEEP = """\
scenario = "paper_circle"
duration = 0.1
[solver]
backend = "emulator"
programming = "raw"
[axes]
"mpc.r" = [0.1, 0.2]
"circuit.multiplier.range" = [1.0, 0.05]
[yield]
target = 0.4
"""


def write(tmp_path, text=SWEEP, name="s.toml") -> str:
    path = tmp_path / name
    path.write_text(text)
    return str(path)


@pytest.mark.parametrize("edit, key", [
    (('"mpc.r"', '"mpc.rr"'), "mpc.rr"),
    (('"mpc.r" = [0.1, 0.2]', '"mpc.r" = [0.1, -2.0]'), "mpc.r"),
    (('"mpc.r" = [0.1, 0.2]', '"mpc.r" = 0.1'), 'axes."mpc.r"'),
    (("target = 0.4", "target = 0.4\nmetrics = 1"), "yield.metrics"),
    (('scenario = "paper_circle"', 'scenario = "nowhere.toml"'), "scenario"),
    (('duration = 0.1', 'duration = -1.0'), "duration"),
    (("[yield]", "[yield\n"), "not valid TOML"),
    (('[axes]\n"mpc.r" = [0.1, 0.2]\n"circuit.multiplier.range" = [1.0, 0.05]',  # valid alone, not together
      '[circuit.multiplier]\nrange = 1.0\n[axes]\n"mpc.r" = [0.1, 0.2]\n"circuit.multiplier.range" = [1.0, inf]\n'
      '"circuit.multiplier.bits" = [12]'), "cell 1 ("),
])
def test_bad_sweep_files_exit_2_naming_the_key(tmp_path, capsys, edit, key):
    path = write(tmp_path, SWEEP.replace(*edit))
    assert main(["sweep", path, "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and key in err[0], err


def test_usage_errors_exit_2(tmp_path, capsys):
    path = write(tmp_path)
    assert main(["sweep", path, "--workers", "2", "--scheduler", "tcp://127.0.0.1:1"]) == 2
    assert "--scheduler" in capsys.readouterr().err
    assert main(["sweep", str(tmp_path / "none.toml")]) == 2
    assert "none.toml" in capsys.readouterr().err
    assert main(["sweep", path, "--workers", "0"]) == 2
    assert "--workers" in capsys.readouterr().err


@pytest.mark.slow
def test_a_sweep_writes_its_table_and_figures_and_resumes_after_a_kill(tmp_path, capsys):
    import pyarrow.parquet as pq

    path = write(tmp_path)
    out = tmp_path / "out"
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(ROOT)] + sys.path))
    # killed once the first cell is stored: what it stored stays, the rest is computed by the rerun
    proc = subprocess.Popen([sys.executable, "-m", "pdnn_circuit", "sweep", path, "--workers", "1", "--chunk", "1",
                             "--out", str(out), "-q"], env=env, cwd=tmp_path, start_new_session=True,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 120
        while not list(out.glob("cells/*/*.json")) and proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.05)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
        proc.wait(timeout=30)
    kept = len(list(out.glob("cells/*/*.json")))
    assert kept >= 1
    capsys.readouterr()
    code = main(["sweep", path, "--workers", "1", "--out", str(out), "--json"])
    captured = capsys.readouterr()
    d = json.loads(captured.out)  # exactly one JSON object
    assert code == 3  # the range-0.05 cells could not be judged
    assert d["cells"] == 4 and d["computed"] + d["stored"] == 4 and d["stored"] >= 1
    assert [e["cell"] for e in d["errors"]] == [1, 3] and d["error_count"] == 2
    assert "2 of 4 cells could not be judged" in captured.err
    for name in ("sweep.parquet", "sweep.csv", "yield.png", "heatmap.png", "summary.md"):
        assert (out / name).is_file(), name
    t = pq.read_table(out / "sweep.parquet")
    assert t.column("cell").to_pylist() == [0, 1, 2, 3]
    assert t.column("status").to_pylist() == ["ok", "error", "ok", "error"]
    # everything stored: nothing computed, no cluster started, the same table
    assert main(["sweep", path, "--out", str(out), "--json"]) == 3
    again = json.loads(capsys.readouterr().out)
    assert (again["computed"], again["stored"], again["engine"]) == (0, 4, "none")
    strip = [{k: v for k, v in r.items() if k != "wall_time_s"} for r in d["rows"]]
    assert [{k: v for k, v in r.items() if k != "wall_time_s"} for r in again["rows"]] == strip

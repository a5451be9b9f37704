"""Golden outputs of the command line: generate them, or compare against them.

The files under ``tests/golden/data/`` were produced by this script's ``generate``
from the command line interface, which is the stable surface of the tool.  The test
``tests/test_golden.py`` regenerates them into a temporary folder and compares each
file byte for byte.

Normalisation (the only differences allowed, each for a stated reason):

- wall-clock fields (``wall_time_s``, ``pre_check_time_s``, ``wall_per_step_s``) are
  removed: they measure the machine, not the tool;
- the FMU GUID is replaced by ``{GUID}``: it is the content hash of the C sources
  shipped in the FMU, which change whenever the C core does.

Numbers are compared as printed (``repr`` of the double, via ``json``), i.e. to the
last digit.  Floating-point results can differ in the last bits between BLAS builds
or CPU families; ``fingerprint.json`` records the environment the files were made in,
and the test says so when it differs (see ``tests/test_golden.py``).

Run ``python tests/golden/regen.py`` to regenerate the files (only when a change of
the tool's output is intended, with the reason in the commit message).
"""
from __future__ import annotations

import json
import os
import pathlib
import platform
import re
import subprocess
import sys
import zipfile

import numpy as np

from pdnn_circuit.native.formats import BOARD_NAME, read_board

DATA = pathlib.Path(__file__).with_name("data")
VOLATILE = ("wall_time_s", "pre_check_time_s", "wall_per_step_s")
GUID = re.compile(r"\{[0-9a-f]{8}-[0-9a-f]{4}-[0-9a-f]{4}-[0-9a-f]{4}-[0-9a-f]{12}\}")

#: (golden name, command-line arguments); outputs are written relative to the cwd.
COMMANDS = (
    ("spice_ideal", ["export-spice", "-o", "ideal.cir", "--json"]),
    ("spice_typical", ["export-spice", "--circuit", "typical", "--seed", "2", "-o", "typical.cir", "--json"]),
    ("spice_sparse_qp", ["export-spice", "--qp", "qp.npz", "--sparse", "-o", "qp.cir", "--json"]),
    ("modelica_ideal", ["export-modelica", "-o", "mo_ideal", "--json"]),
    ("modelica_typical", ["export-modelica", "--circuit", "typical", "--seed", "2", "-o", "mo_typical", "--json"]),
    ("fmu_ideal", ["export-fmu", "-o", "ideal.fmu", "--json"]),
    ("fmu_typical", ["export-fmu", "--circuit", "typical", "--seed", "2", "--fmi", "3", "-o", "typical.fmu",
                     "--json"]),
    ("report", ["report", "--json"]),
    ("report_sweep", ["report", "--sweep", "3:5", "--json"]),
    ("solve_circle", ["solve", "--example", "paper-circle", "--json"]),
    ("solve_lane", ["solve", "--example", "paper-lane-change", "--json"]),
    ("solve_circle_typical", ["solve", "--example", "paper-circle", "--circuit", "typical", "--seed", "3",
                              "--json"]),
    ("solve_qp", ["solve", "qp.npz", "--json"]),
    ("solve_qp_dopri5", ["solve", "qp.npz", "--method", "dopri5", "--json"]),
    ("cosim_fmu", ["cosim", "--duration", "2", "--no-figures", "--out", "cosim_fmu", "--json"]),
    ("cosim_emulator_typical", ["cosim", "sim/paper_circle_typical.toml", "--solver", "emulator", "--duration",
                                "1", "--no-figures", "--out", "cosim_emu", "--json"]),
)


def _write_qp(path: pathlib.Path) -> None:
    """A small random strictly convex QP with inequalities and bounds (fixed seed)."""
    rng = np.random.default_rng(7)
    n, m = 4, 3
    A = rng.standard_normal((n, n))
    np.savez(path, W=A @ A.T + n * np.eye(n), c=rng.standard_normal(n),
             E=rng.standard_normal((m, n)), b=np.abs(rng.standard_normal(m)),
             lb=-np.ones(n), ub=np.ones(n))


def _clean(obj):
    if isinstance(obj, dict):
        return {k: _clean(v) for k, v in obj.items() if k not in VOLATILE}
    if isinstance(obj, list):
        return [_clean(v) for v in obj]
    if isinstance(obj, str):
        return GUID.sub("{GUID}", obj)
    return obj


def fingerprint() -> dict:
    """The floating-point environment the outputs depend on."""
    cfg = np.show_config(mode="dicts") if hasattr(np, "show_config") else {}
    blas = (cfg.get("Build Dependencies", {}) or {}).get("blas", {}) if isinstance(cfg, dict) else {}
    cpu = ""
    try:
        for line in pathlib.Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return {"machine": platform.machine(), "numpy": np.__version__, "blas": blas.get("name", ""),
            "blas_version": blas.get("version", ""), "cpu": cpu}


def generate(out: pathlib.Path, repo: pathlib.Path) -> list[str]:
    """Run every command of ``COMMANDS`` in ``out``; write the normalised goldens there.

    Returns the names of the golden files written (relative to ``out / 'golden'``).
    """
    out = pathlib.Path(out)
    work = out / "work"
    gold = out / "golden"
    work.mkdir(parents=True)
    gold.mkdir(parents=True)
    (work / "sim").mkdir()
    for f in (repo / "sim").glob("*.toml"):
        (work / "sim" / f.name).write_bytes(f.read_bytes())
    _write_qp(work / "qp.npz")
    env = dict(os.environ, MPLBACKEND="Agg", PYTHONPATH=str(repo))
    names = []

    def put(name: str, data: bytes) -> None:
        (gold / name).parent.mkdir(parents=True, exist_ok=True)
        (gold / name).write_bytes(data)
        names.append(name)

    for name, args in COMMANDS:
        r = subprocess.run([sys.executable, "-m", "pdnn_circuit", *args], cwd=work, env=env,
                           capture_output=True, timeout=600)
        if r.returncode not in (0, 3):
            raise RuntimeError(f"{name}: exit {r.returncode}: {r.stderr.decode()[-2000:]}")
        doc = _clean(json.loads(r.stdout))
        doc["exit"] = r.returncode
        put(f"{name}.json", (json.dumps(doc, indent=1, sort_keys=True) + "\n").encode())
    put("ideal.cir", (work / "ideal.cir").read_bytes())
    put("typical.cir", (work / "typical.cir").read_bytes())
    put("qp.cir", (work / "qp.cir").read_bytes())
    for folder in ("mo_ideal", "mo_typical"):
        for f in sorted((work / folder).rglob("*")):
            if f.is_file():
                put(f"{folder}/{f.relative_to(work / folder).as_posix()}", f.read_bytes())
    for fmu in ("ideal.fmu", "typical.fmu"):
        with zipfile.ZipFile(work / fmu) as z:
            md = GUID.sub("{GUID}", z.read("modelDescription.xml").decode())
            folder = fmu.replace(".", "_")  # not "*.fmu": that pattern is git-ignored
            put(f"{folder}/modelDescription.xml", md.encode())
            board = read_board(z.read(f"resources/{BOARD_NAME}"))  # the board's data, as text to compare
            board = {key: (val.tolist() if hasattr(val, "tolist") else val) for key, val in board.items()}
            put(f"{folder}/board.json", (json.dumps(board, indent=0, sort_keys=True) + "\n").encode())
    return names


if __name__ == "__main__":
    import shutil
    import tempfile

    repo = pathlib.Path(__file__).resolve().parents[2]
    with tempfile.TemporaryDirectory() as tmp:
        names = generate(pathlib.Path(tmp), repo)
        if DATA.exists():
            shutil.rmtree(DATA)
        shutil.copytree(pathlib.Path(tmp) / "golden", DATA)
    (DATA / "fingerprint.json").write_text(json.dumps(fingerprint(), indent=1, sort_keys=True) + "\n")
    print(f"wrote {len(names)} golden files to {DATA}")

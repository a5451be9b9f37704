"""The rebuild commands of docs/fmu.md build, from an exported FMU's ``sources/``, a library
whose every symbol resolves (loaded with RTLD_NOW: ``-shared`` alone accepts a missing source)."""

from __future__ import annotations

import ctypes
import os
import pathlib
import re
import shlex
import subprocess
import zipfile

import numpy as np
import pytest

from helpers import require_tool
from pdnn_circuit import QP

DOC = pathlib.Path(__file__).resolve().parents[2] / "docs" / "fmu.md"


def _commands():
    text = DOC.read_text(encoding="utf-8")
    cmds = re.findall(r"^\s*`?(cc -shared [^`\n]*)`?\s*$", text, re.M)
    assert len(cmds) == 2, cmds  # FMI 2 and FMI 3
    return {("fmi3.c" in c and 3) or 2: c for c in cmds}


@pytest.mark.slow  # two exports and two compiles (~10 s)
@pytest.mark.parametrize("fmi_version", [2, 3])
def test_documented_rebuild_gives_a_library_that_loads(tmp_path, fmi_version):
    gcc = require_tool("gcc")
    from pdnn_circuit.export.fmu import export_fmu

    qp = QP(W=np.eye(2), c=[1.0, -1.0], E=[[1.0, 1.0]], b=[0.5], lb=[-1.0, -1.0], ub=[1.0, 1.0])
    res = export_fmu(qp, tmp_path / "x.fmu", fmi_version=fmi_version)
    root = tmp_path / "unzipped"
    with zipfile.ZipFile(res.path) as zf:
        zf.extractall(root)
    argv = shlex.split(_commands()[fmi_version])
    argv[0] = gcc
    argv[argv.index("-o") + 1] = "rebuilt.so"
    for name in argv:
        if name.startswith("sources/") and name.endswith(".c"):
            assert (root / name).is_file(), f"{name}: the documented command names a source the FMU lacks"
    shipped = {p.name for p in (root / "sources").glob("*.c")}
    named = {os.path.basename(a) for a in argv if a.endswith(".c")}
    assert named == shipped, (named, shipped)
    run = subprocess.run(argv, cwd=root, capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    ctypes.CDLL(str(root / "rebuilt.so"), mode=os.RTLD_NOW)  # raises OSError on an undefined symbol

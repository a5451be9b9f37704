"""The size-independent source of the C core (``stiff.c``) is compiled once per compiler and
flags and linked into the kernel and FMU builds of every k (native.cache.cached_object)."""

from __future__ import annotations

import numpy as np
import pytest

from helpers import require_tool
from pdnn_circuit import QP
from pdnn_circuit.circuit.emulator import prepare
from pdnn_circuit.native import kernel
from pdnn_circuit.native.cache import cached_object
from pdnn_circuit.native.constants import SHARED_SOURCE, shared_source_inputs


def _qp(n):
    return QP(W=np.eye(n), c=-np.arange(1.0, n + 1), lb=-2 * np.ones(n), ub=2 * np.ones(n))


@pytest.mark.slow  # four builds and two objects in a fresh cache (~15 s)
def test_builds_of_two_sizes_link_one_shared_object(tmp_path, monkeypatch):
    require_tool("gcc")
    from pdnn_circuit.export.fmu.runner import FMUInstance
    from pdnn_circuit.export.fmu.writer import export_fmu

    monkeypatch.setenv("PDNN_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.setattr(kernel, "_LIBS", {})  # build here, not from this process's memory
    monkeypatch.setattr(kernel, "_KEYS", {})
    for n in (1, 2):
        qp = _qp(n)
        ker = kernel.CircuitKernel(qp, "ideal", seed=0, tol=1e-9)
        try:
            out = ker.solve(ker.lowered.lvi, 1e-3, cold=True)
            d = ker.lowered.unscale(out.d)[:n]
        finally:
            ker.close()
        assert out.settled and np.allclose(d, np.minimum(np.arange(1.0, n + 1), 2.0), atol=1e-6)
        path = tmp_path / f"k{n}.fmu"
        export_fmu(qp, path, seed=0)
        inst = FMUInstance(str(path))
        try:
            inst.step(1e-3)
            assert inst.outputs()[4]  # settled
        finally:
            inst.close()
    for sub in ("kernels", "fmu-binaries"):
        objs = sorted((tmp_path / "cache" / sub).glob("pdnn_stiff_*.o"))
        libs = sorted((tmp_path / "cache" / sub).glob("*.so"))
        assert len(objs) == 1 and len(libs) == 2, (sub, objs, libs)


def test_shared_object_refuses_a_size_define_and_a_missing_source(tmp_path):
    sources = {SHARED_SOURCE: "int x;\n", "stiff.h": "", "model.h": "", "pdnn_constants.h": ""}
    with pytest.raises(ValueError, match="flags"):
        cached_object("objs", "gcc", ("-O2", "-DPDNN_FIXED_K=3"), SHARED_SOURCE, sources)
    with pytest.raises(ValueError, match="c_file"):
        cached_object("objs", "gcc", ("-O2",), "other.c", sources)
    with pytest.raises(ValueError, match="model.h"):
        shared_source_inputs({SHARED_SOURCE: "", "stiff.h": "", "pdnn_constants.h": ""})
    assert set(shared_source_inputs({**sources, "build.h": "", "model.c": ""})) == set(sources)

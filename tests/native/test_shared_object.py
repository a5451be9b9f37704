"""The size-independent source of the C core (``stiff.c``) is compiled once per compiler and
flags and linked into the kernel and FMU builds of every k (native.cache.cached_object)."""

from __future__ import annotations

import os
import re
import subprocess
import sys

import pytest

from helpers import require_tool
from pdnn_circuit.native.cache import cached_object
from pdnn_circuit.native.constants import SHARED_SOURCE, shared_source_inputs


_CHILD = """
import numpy as np
from pdnn_circuit import QP
from pdnn_circuit.native.kernel import CircuitKernel
for n in (1, 2):
    qp = QP(W=np.eye(n), c=-np.arange(1.0, n + 1), lb=-2 * np.ones(n), ub=2 * np.ones(n))
    ker = CircuitKernel(qp, "ideal", seed=0, tol=1e-9)
    out = ker.solve(ker.lowered.lvi, 1e-3, cold=True)
    d = ker.lowered.unscale(out.d)[:n]
    ker.close()
    assert out.settled and np.allclose(d, np.arange(1.0, n + 1), atol=1e-6), (n, d)
"""


def test_shared_object_refuses_a_size_define_and_a_missing_source(tmp_path):
    sources = {SHARED_SOURCE: "int x;\n", "stiff.h": "", "model.h": "", "pdnn_constants.h": ""}
    with pytest.raises(ValueError, match="flags"):
        cached_object("objs", "gcc", ("-O2", "-DPDNN_FIXED_K=3"), SHARED_SOURCE, sources)
    with pytest.raises(ValueError, match="c_file"):
        cached_object("objs", "gcc", ("-O2",), "other.c", sources)
    with pytest.raises(ValueError, match="model.h"):
        shared_source_inputs({SHARED_SOURCE: "", "stiff.h": "", "pdnn_constants.h": ""})
    assert set(shared_source_inputs({**sources, "build.h": "", "model.c": ""})) == set(sources)


def test_the_objects_key_covers_what_else_it_depends_on(tmp_path, monkeypatch):
    gcc = require_tool("gcc")
    monkeypatch.setenv("PDNN_CACHE_DIR", str(tmp_path / "cache"))
    sources = {SHARED_SOURCE: "int pdnn_probe(void) { return 1; }\n", "stiff.h": "", "model.h": "",
               "pdnn_constants.h": ""}
    a = cached_object("objs", gcc, ("-O1", "-fPIC"), SHARED_SOURCE, sources, extra_key="cpu A")
    assert cached_object("objs", gcc, ("-O1", "-fPIC"), SHARED_SOURCE, sources, extra_key="cpu A") == a
    b = cached_object("objs", gcc, ("-O1", "-fPIC"), SHARED_SOURCE, sources, extra_key="cpu B")
    c = cached_object("objs", gcc, ("-O2", "-fPIC"), SHARED_SOURCE, sources, extra_key="cpu A")
    d = cached_object("objs", gcc, ("-O1", "-fPIC"), SHARED_SOURCE, {**sources, "model.h": "/* */"},
                      extra_key="cpu A")
    assert len({a, b, c, d}) == 4


def test_the_shared_sources_list_is_what_stiff_c_includes_and_has_no_size():
    from pdnn_circuit.native.constants import HEADER_NAME, SHARED_SOURCE_HEADERS
    from pdnn_circuit.native.header import source

    seen, todo = set(), [SHARED_SOURCE]
    while todo:
        name = todo.pop()
        if name in seen or name == HEADER_NAME:
            seen.add(name)
            continue
        seen.add(name)
        text = source(name)
        assert "PDNN_FIXED_K" not in text, f"{name} depends on the size: its object cannot serve every k"
        todo += re.findall(r'^#include "([^"]+)"', text, re.M)
    assert seen == {SHARED_SOURCE, *SHARED_SOURCE_HEADERS, HEADER_NAME}


_NO_NATIVE_CC = """#!/bin/sh
for a in "$@"; do
  if [ "$a" = "-march=native" ]; then echo "error: unrecognized command-line option '-march=native'" >&2; exit 1; fi
done
exec {gcc} "$@"
"""


@pytest.mark.slow  # two kernel builds and one object in a fresh cache (~10 s)
def test_kernels_of_two_sizes_link_one_shared_object_and_need_no_march_native(tmp_path):
    """Two sizes, two libraries, one stiff.c object; built by a compiler that refuses
    -march=native, so that the portable fallback is taken for the object and the libraries
    alike. (The default, native build links its object through the same cached_object: every
    kernel of the suite runs that path; the FMU binaries too.)"""
    gcc = require_tool("gcc")
    cc = tmp_path / "cc-nonative"
    cc.write_text(_NO_NATIVE_CC.format(gcc=gcc))
    cc.chmod(0o755)
    # a fresh process: nothing of this one's in-memory library cache
    env = {**os.environ, "PDNN_CACHE_DIR": str(tmp_path / "cache"), "CC": str(cc)}
    res = subprocess.run([sys.executable, "-c", _CHILD], capture_output=True, text=True, env=env, timeout=300)
    assert res.returncode == 0, res.stderr[-3000:]
    objs = sorted((tmp_path / "cache" / "kernels").glob("pdnn_stiff_*.o"))
    libs = sorted((tmp_path / "cache" / "kernels").glob("*.so"))
    assert len(objs) == 1 and len(libs) == 2, (objs, libs)  # the native object never compiled

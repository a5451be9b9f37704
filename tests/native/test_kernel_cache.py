"""The compiled-kernel cache: a per-user private folder, and no library loaded that this
process did not build (pdnn_circuit.native.kernel).

A planted library is a harmless C file whose constructor writes a marker file: if it is
ever mapped into a process, the marker exists. The loads that must refuse it run in a
child process, because the dynamic loader keeps a library loaded under its path name
for the life of a process (a second load in the test process would not read the file).
"""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from helpers import require_tool
from pdnn_circuit import QP
from pdnn_circuit.native import cache as native_cache
from pdnn_circuit.native import kernel
from pdnn_circuit.circuit.emulator import prepare

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(kernel.__file__)))

_PLANTED_C = r"""
#include <stdio.h>
#include <stdlib.h>
__attribute__((constructor)) static void planted(void) {
    const char *p = getenv("PDNN_PLANT_MARKER");
    if (p) { FILE *f = fopen(p, "w"); if (f) { fputs("planted library was loaded\n", f); fclose(f); } }
}
"""

_CHILD = """
import numpy as np
from pdnn_circuit import QP
from pdnn_circuit.native import kernel
from pdnn_circuit.circuit.emulator import prepare
board = prepare(QP(W=np.eye(1), c=-np.ones(1)), "ideal")
lib = kernel.load_kernel(board)
print(lib.path, lib.k)
"""


def _sha(path) -> str:
    with open(path, "rb") as fh:
        return hashlib.sha256(fh.read()).hexdigest()


@pytest.fixture(scope="module")
def planted(tmp_path_factory):
    """A shared library that announces its loading through ``$PDNN_PLANT_MARKER``."""
    gcc = require_tool("gcc")
    d = tmp_path_factory.mktemp("planted")
    (d / "planted.c").write_text(_PLANTED_C)
    so = d / "planted.so"
    subprocess.run([gcc, "-shared", "-fPIC", "-o", str(so), str(d / "planted.c")], check=True)
    return so


def _isolate(mp, tmp):
    root = tmp / "cache"
    mp.setenv("PDNN_CACHE_DIR", str(root))
    mp.setenv("XDG_CACHE_HOME", str(tmp / "xdg"))
    mp.setenv("PDNN_KERNEL_PORTABLE", "1")  # the quickest build
    mp.setattr(kernel, "_LIBS", {})
    mp.setattr(native_cache, "_FALLBACK", {})
    return root


@pytest.fixture(scope="module")
def tiny():
    """The lowered board of a one-variable QP (k = 1: the quickest kernel to build)."""
    return prepare(QP(W=np.eye(1), c=-np.ones(1)), "ideal")


@pytest.fixture(scope="module")
def built(tmp_path_factory, tiny):
    """A cache folder in which this code built the tiny kernel: ``(root, library path)``."""
    require_tool("gcc")
    tmp = tmp_path_factory.mktemp("built")
    with pytest.MonkeyPatch.context() as mp:
        _isolate(mp, tmp)
        lib = kernel.load_kernel(tiny)
    return os.path.dirname(os.path.dirname(lib.path)), lib.path


@pytest.fixture
def cache(tmp_path, monkeypatch, built):
    """A copy of the ``built`` cache in a fresh ``PDNN_CACHE_DIR``; returns ``(root, library path)``."""
    _isolate(monkeypatch, tmp_path)
    monkeypatch.setenv("PDNN_PLANT_MARKER", str(tmp_path / "MARKER"))
    root = os.path.dirname(kernel.kernel_cache_dir())
    shutil.copytree(built[0], root, symlinks=True)
    return Path(root), os.path.join(root, os.path.relpath(built[1], built[0]))


def _child():
    env = dict(os.environ, PYTHONPATH=ROOT + os.pathsep + os.environ.get("PYTHONPATH", ""))
    return subprocess.run([sys.executable, "-c", _CHILD], capture_output=True, text=True, env=env, timeout=120)


def test_cache_location_is_per_user(monkeypatch, tmp_path):
    monkeypatch.delenv("PDNN_CACHE_DIR", raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert kernel.kernel_cache_dir() == str(tmp_path / "xdg" / "pdnn-circuit" / "kernels")
    monkeypatch.delenv("XDG_CACHE_HOME")
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    assert kernel.kernel_cache_dir() == str(tmp_path / "home" / ".cache" / "pdnn-circuit" / "kernels")
    monkeypatch.setenv("XDG_CACHE_HOME", "relative/ignored")  # the XDG spec: relative paths are invalid
    assert kernel.kernel_cache_dir() == str(tmp_path / "home" / ".cache" / "pdnn-circuit" / "kernels")
    monkeypatch.setenv("PDNN_CACHE_DIR", str(tmp_path / "mine"))
    assert kernel.kernel_cache_dir() == str(tmp_path / "mine" / "kernels")


@pytest.mark.skipif(os.name != "posix", reason="POSIX permissions")
def test_cache_folders_are_created_private(built):
    root, path = built
    assert os.path.dirname(path) == os.path.join(root, "kernels")
    for d in (root, os.path.dirname(path)):
        assert os.stat(d).st_mode & 0o777 == 0o700
    assert os.stat(path).st_mode & 0o077 == 0
    assert open(path + ".sha256").read().split()[0] == _sha(path)  # the built library's hash, beside it


def _plant(case, so, planted):
    side = so + ".sha256"
    shutil.copyfile(planted, so)
    if case == "no_sidecar":
        os.remove(side)
    elif case in ("foreign_owner", "group_writable"):  # a sidecar that matches: only ownership/mode refuse it
        with open(side, "w") as fh:
            fh.write(f"{_sha(so)}  {os.path.basename(so)}\n")
        if case == "foreign_owner":
            os.chown(so, 65534, 65534)
        else:
            os.chmod(so, 0o664)
    elif case == "symlink":
        os.remove(so)
        os.symlink(planted, so)
        with open(side, "w") as fh:
            fh.write(f"{_sha(planted)}  {os.path.basename(so)}\n")


@pytest.mark.skipif(os.name != "posix", reason="POSIX permissions")
@pytest.mark.parametrize("case", ["modified", "no_sidecar", "foreign_owner", "group_writable", "symlink"])
def test_planted_library_is_never_loaded(case, cache, planted, tmp_path):
    if case == "foreign_owner" and os.geteuid() != 0:
        pytest.skip("chown to another user needs root")
    _, path = cache  # the genuine library and its sidecar
    genuine = _sha(path)
    _plant(case, path, planted)
    r = _child()
    assert not (tmp_path / "MARKER").exists(), "the planted library was loaded"
    assert r.returncode == 0, r.stderr
    assert r.stdout.split()[0] == path
    assert "compiled kernel not loaded" in r.stderr and "rebuilding" in r.stderr
    assert not os.path.islink(path) and _sha(path) == genuine  # rebuilt in place
    assert open(path + ".sha256").read().split()[0] == genuine


@pytest.mark.skipif(os.name != "posix", reason="POSIX permissions")
@pytest.mark.parametrize("case", ["world_writable", "group_writable_kernels", "open_parent", "foreign_owner"])
def test_unsafe_cache_folder_is_refused(case, tmp_path, monkeypatch):
    if case == "foreign_owner" and os.geteuid() != 0:
        pytest.skip("chown to another user needs root")
    cache = _isolate(monkeypatch, tmp_path)
    if case == "open_parent":
        cache = tmp_path / "open" / "cache"
        monkeypatch.setenv("PDNN_CACHE_DIR", str(cache))
    (cache / "kernels").mkdir(parents=True, mode=0o700)
    os.chmod(cache, 0o700)
    if case == "world_writable":
        os.chmod(cache, 0o777)
    elif case == "group_writable_kernels":
        os.chmod(cache / "kernels", 0o770)
    elif case == "open_parent":
        os.chmod(tmp_path / "open", 0o777)  # not sticky: others could swap "cache"
    else:
        os.chown(cache, 65534, 65534)
    with pytest.warns(RuntimeWarning, match="kernel cache refused"):
        d = native_cache.private_dir(kernel.KERNEL_CACHE)
    assert not d.startswith(str(cache))
    st = os.stat(d)
    assert st.st_uid == os.geteuid() and st.st_mode & 0o777 == 0o700
    assert native_cache.private_dir(kernel.KERNEL_CACHE) == d  # one private folder per process, one warning


@pytest.mark.skipif(os.name != "posix", reason="POSIX permissions")
def test_library_planted_in_world_writable_cache_is_not_loaded(cache, planted, tmp_path):
    cache, path = cache
    name = os.path.basename(path)
    genuine = _sha(path)
    os.chmod(cache, 0o777)  # another user could now have put a library, and a matching sidecar, here
    so = cache / "kernels" / name
    shutil.copyfile(planted, so)
    (cache / "kernels" / (name + ".sha256")).write_text(f"{_sha(so)}  {name}\n")
    os.chmod(so, 0o600)
    os.chmod(cache / "kernels" / (name + ".sha256"), 0o600)
    r = _child()
    assert not (tmp_path / "MARKER").exists(), "the planted library was loaded"
    assert r.returncode == 0, r.stderr
    assert "kernel cache refused" in r.stderr and "writable by group or others" in r.stderr
    used = r.stdout.split()[0]
    assert not used.startswith(str(cache))
    assert not os.path.exists(used)  # the private temporary folder is removed at exit
    assert _sha(so) != genuine  # the planted file was left alone (not ours to trust or to fix)

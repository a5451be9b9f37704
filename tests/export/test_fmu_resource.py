"""The FMU's board travels as a binary resource (resources/board.bin, pdnn_circuit.native.formats).

* The resource round-trips through the Python reader, and the FMU refuses (an error status
  and a logged message at instantiation) a missing, truncated, corrupted, foreign or
  wrong-version resource, FMI 2 and FMI 3.
* One compiled binary per size serves every board (it is cached, see
  :data:`pdnn_circuit.export.fmu.writer.FMU_CACHE`): another board's resource is still refused,
  through the CRC-32 in the FMU's token, and a token of another build or malformed is refused.
* A large board (k = 138, the paper's MPC at N = 12, N_u = 11) exports, validates in fmpy,
  steps there, and gives the compiled kernel's doubles (slow; k = 360: test_fmu_large.py).
"""

from __future__ import annotations

import dataclasses
import pathlib
import shutil
import struct
import zipfile
import zlib

import numpy as np
import pytest

from pdnn_circuit import QP
from helpers import require_tool

QP_SMALL = dict(W=[[1.0, 0.25], [0.25, 0.5]], c=[-0.5, 0.25], E=[[0.5, 0.5]], b=[0.25], lb=[-1.0, -1.0],
                ub=[1.0, 1.0])


@pytest.fixture(scope="module")
def small_fmus(tmp_path_factory):
    require_tool("gcc")
    from pdnn_circuit.export.fmu import export_fmu

    d = tmp_path_factory.mktemp("fmu_resource")
    qp = QP(**QP_SMALL)
    bigger = QP(W=np.eye(3), c=[0.1, -0.2, 0.3], lb=[-1.0] * 3, ub=[1.0] * 3)
    return {"dir": d, 2: export_fmu(qp, d / "r2.fmu", fmi_version=2), 3: export_fmu(qp, d / "r3.fmu", fmi_version=3),
            "other": export_fmu(bigger, d / "other.fmu", fmi_version=2),
            "same size": {v: export_fmu(qp, d / f"t{v}.fmu", fmi_version=v, circuit="typical", seed=3) for v in (2, 3)}}


def _instantiate(path, unzip, version):
    """Instantiate the FMU unpacked in ``unzip``; (instance or None, logged messages)."""
    from fmpy import read_model_description

    return _instantiate_with(read_model_description(path), unzip, version)


def _instantiate_with(md, unzip, version):
    """Instantiate with the GUID / token ``md.guid``; (instance or None, logged messages)."""
    msgs = []
    kw = dict(guid=md.guid, unzipDirectory=str(unzip), modelIdentifier=md.coSimulation.modelIdentifier,
              instanceName="r")
    if version == 3:
        from fmpy.fmi3 import FMU3Slave

        s = FMU3Slave(**kw)
        try:
            s.instantiate(logMessage=lambda env, st, cat, msg: msgs.append(msg.decode()))
        except Exception:
            s.freeLibrary()
            return None, msgs
    else:
        from fmpy.fmi2 import FMU2Slave
        from pdnn_circuit.export.fmu.runner import fmi2_callbacks

        cb = fmi2_callbacks(lambda env, inst, st, cat, msg: msgs.append(msg.decode()))
        s = FMU2Slave(**kw)
        try:
            s.instantiate(callbacks=cb)
        except Exception:
            s.freeLibrary()
            return None, msgs
        s._keep_cb = cb
    return s, msgs


def test_board_resource_round_trips(small_fmus):
    from pdnn_circuit.native.formats import BOARD_HEADER_BYTES, read_board

    res = small_fmus[2]
    with zipfile.ZipFile(res.path) as zf:
        data = zf.read("resources/board.bin")
    got = read_board(data)
    k = res.k
    assert got["k"] == k and got["n"] == res.n and got["seed"] == res.seed
    assert np.array_equal(got["M0"].reshape(k, k), res.board.lvi.M)
    assert np.array_equal(got["maskA"].reshape(k, k), res.board.real.maskA.astype(np.uint8))
    assert len(data) == got["total_bytes"] and len(data) % 8 == 0 and BOARD_HEADER_BYTES % 8 == 0
    with pytest.raises(ValueError, match="CRC-32"):
        read_board(data[:100] + bytes([data[100] ^ 1]) + data[101:])
    with pytest.raises(ValueError, match="bytes"):
        read_board(data[:-9])


@pytest.mark.parametrize("version", [2, 3])
def test_missing_truncated_corrupt_or_foreign_resource_is_refused(small_fmus, version, tmp_path):
    from fmpy import extract

    res = small_fmus[version]
    base = extract(res.path)
    with zipfile.ZipFile(small_fmus["other"].path) as zf:
        foreign = zf.read("resources/board.bin")
    with zipfile.ZipFile(small_fmus["same size"][version].path) as zf:
        sibling = zf.read("resources/board.bin")  # the same binary's size and structure, another board
    try:
        good = (pathlib.Path(base) / "resources" / "board.bin").read_bytes()
        s, msgs = _instantiate(res.path, base, version)
        assert s is not None, msgs  # the unpacked FMU works as it is
        s.freeInstance()
        s.freeLibrary()
        wrong_version = bytearray(good)
        struct.pack_into("<I", wrong_version, 4, 99)  # version 99, with a valid CRC-32
        body = bytes(wrong_version[:-8])
        struct.pack_into("<I", wrong_version, len(wrong_version) - 8, zlib.crc32(body) & 0xFFFFFFFF)
        flipped = bytearray(good)
        flipped[len(good) // 2] ^= 0x10
        cases = {"missing": None, "empty": b"", "truncated": good[:len(good) // 2], "header only": good[:48],
                 "corrupted": bytes(flipped), "extended": good + b"\0" * 8, "wrong version": bytes(wrong_version),
                 "foreign": foreign, "sibling": sibling}
        expect = {"missing": "cannot be opened", "empty": "truncated", "truncated": "truncated",
                  "header only": "truncated", "corrupted": "CRC-32 does not match", "extended": "wrong size",
                  "wrong version": "not a board resource of this version", "foreign": "not this FMU's", "sibling": "not this FMU's"}
        for name, blob in cases.items():
            d = tmp_path / name.replace(" ", "_")
            shutil.copytree(base, d)
            target = d / "resources" / "board.bin"
            if blob is None:
                target.unlink()
            else:
                target.write_bytes(blob)
            s, msgs = _instantiate(res.path, d, version)
            assert s is None, f"{name}: accepted"
            assert any(expect[name] in m for m in msgs), (name, msgs)
            assert any("Instantiate" in m for m in msgs), (name, msgs)
    finally:
        shutil.rmtree(base, ignore_errors=True)


@pytest.mark.parametrize("version", [2, 3])
def test_one_cached_binary_serves_every_board_of_a_size(small_fmus, version, tmp_path, monkeypatch):
    """Two boards of one size (ideal seed 0, typical seed 3) carry the same binary, and a
    further export takes it from the cache without compiling."""
    from pdnn_circuit.export.fmu import export_fmu, writer

    so = f"binaries/{writer.BINARY_DIRS[version]}/PDNNCircuit.so"
    with zipfile.ZipFile(small_fmus[version].path) as a, zipfile.ZipFile(small_fmus["same size"][version].path) as b:
        assert a.read(so) == b.read(so)
        assert a.read("resources/board.bin") != b.read("resources/board.bin")
        assert a.read("sources/build.h") == b.read("sources/build.h")

    def no_compiler(*args, **kw):
        raise AssertionError("compiled although the binary is cached")

    monkeypatch.setattr(writer, "compile_sources", no_compiler)
    res = export_fmu(QP(**QP_SMALL), tmp_path / "again.fmu", fmi_version=version, circuit="typical", seed=4)
    with zipfile.ZipFile(res.path) as zf:
        assert zf.read(so) == _member(small_fmus[version].path, so)
    guids = {small_fmus[version].guid, small_fmus["same size"][version].guid, res.guid}
    assert len(guids) == 3 and len({g[10:19] for g in guids}) == 1  # one build, three FMUs


def _member(path, name):
    with zipfile.ZipFile(path) as zf:
        return zf.read(name)


@pytest.mark.parametrize("version", [2, 3])
def test_token_of_another_build_or_malformed_is_refused(small_fmus, version):
    """The binary checks the token the importer passes: its build part must be this build's
    (``PDNN_BUILD_ID``), and its form that of :func:`~pdnn_circuit.export.fmu.writer.fmu_token`."""
    from fmpy import extract, read_model_description

    res = small_fmus[version]
    md = read_model_description(res.path)
    unzip = extract(res.path)
    good = res.guid
    other_build = good[:10] + ("0000" if good[10:14] != "0000" else "1111") + good[14:]
    try:
        for token, why in ((other_build, "does not match this binary"), (good.upper(), "is not one of"),
                           (good[:-1], "is not one of"), ("", "is not one of")):
            md.guid = token
            s, msgs = _instantiate_with(md, unzip, version)
            assert s is None, f"{token!r}: accepted"
            assert any(why in m for m in msgs), (token, msgs)
        md.guid = good
        s, msgs = _instantiate_with(md, unzip, version)
        assert s is not None, msgs
        s.freeInstance()
        s.freeLibrary()
    finally:
        shutil.rmtree(unzip, ignore_errors=True)


@pytest.mark.slow
@pytest.mark.parametrize("version", [2, 3])
def test_large_k_fmu_validates_steps_and_agrees_with_the_kernel(tmp_path, version):
    """k = 138 through fmpy: validated, stepped 2 λ from d = 0, the kernel's doubles.

    FMI 2 is validated as ``validate_fmu`` does but for its check of each name against the
    grammar of structured names, which costs fmpy some 3 ms a name (about a minute for these
    19 628): the names are those of :func:`~pdnn_circuit.export.fmu.variable_names`, whose
    form the paper FMU's test validates (tests/export/test_fmu.py)."""
    require_tool("gcc")
    from fmpy import extract, read_model_description
    from fmpy.validation import validate_fmu

    from pdnn_circuit.export.fmu import export_fmu, variable_names
    from pdnn_circuit.loop.examples import mpc_example
    from pdnn_circuit.loop.mpc import PAPER_CIRCLE
    from pdnn_circuit.native.kernel import CircuitKernel

    qp = mpc_example("paper-circle", dataclasses.replace(PAPER_CIRCLE, N=12, Nu=11)).qp
    res = export_fmu(qp, tmp_path / f"k138_{version}.fmu", fmi_version=version, circuit="ideal", seed=0)
    k, h = res.k, 2 * res.spec.lam
    assert k == 138
    if version == 3:
        assert validate_fmu(res.path) == []
        md = read_model_description(res.path)
    else:
        md = read_model_description(res.path, validate=True, validate_model_structure=True)  # raises on a problem
        assert {v.name: v.valueReference for v in md.modelVariables} == variable_names(k)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    unzip = extract(res.path)
    try:
        s, msgs = _instantiate(res.path, unzip, version)
        assert s is not None, msgs
        if version == 3:
            s.enterInitializationMode(startTime=0.0)
            s.exitInitializationMode()
            s.doStep(0.0, h)
            d = np.array(s.getFloat64([vr["d"]], nValues=k))
        else:
            s.setupExperiment(startTime=0.0)
            s.enterInitializationMode()
            s.exitInitializationMode()
            s.doStep(0.0, h)
            d = np.array(s.getReal([vr[f"d[{i + 1}]"] for i in range(k)]))
        s.terminate()
        s.freeInstance()
        s.freeLibrary()
    finally:
        shutil.rmtree(unzip, ignore_errors=True)
    ker = CircuitKernel(qp, "ideal", seed=0)
    ker.step(h)
    assert np.all(np.isfinite(d)) and np.max(np.abs(d)) > 0
    assert np.array_equal(d, ker.outputs().d)

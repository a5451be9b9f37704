"""FMUs at large k through fmpy, and FMI 3 on every path of ours that runs an FMU.

* A k = 360 FMU (the paper circle's MPC at N = N_u = 30), FMI 3: fmpy validates it, reads
  it, instantiates it (through :class:`~pdnn_circuit.export.fmu.runner.FMUInstance`), and one
  ``doStep`` gives the compiled kernel's doubles (slow). FMI 3 is the path for large k:
  its description has 38 variables whatever k (docs/fmu.md, "Large k").
* ``FMUInstance``, ``FMUSolver`` and the ``fmu`` loop backend give the same doubles on an
  FMI 2 and an FMI 3 FMU of the same board.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from helpers import require_tool


def _circle_qp(N, Nu):
    from pdnn_circuit.loop.examples import mpc_example
    from pdnn_circuit.loop.mpc import PAPER_CIRCLE

    return mpc_example("paper-circle", dataclasses.replace(PAPER_CIRCLE, N=N, Nu=Nu)).qp


@pytest.fixture(scope="module")
def paper_pair(tmp_path_factory):
    """The paper circle QP (k = 30) exported as FMI 2 and FMI 3, ideal and typical."""
    require_tool("gcc")
    from pdnn_circuit.export.fmu import export_fmu

    d = tmp_path_factory.mktemp("fmu_versions")
    qp = _circle_qp(3, 2)
    out = {"qp": qp}
    for circuit in ("ideal", "typical"):
        for v in (2, 3):
            out[circuit, v] = export_fmu(qp, d / f"{circuit}{v}.fmu", fmi_version=v, circuit=circuit, seed=1)
    return out


@pytest.mark.parametrize("circuit", ["ideal", "typical"])
def test_fmu_instance_and_solver_give_the_same_doubles_on_fmi2_and_fmi3(paper_pair, circuit):
    from pdnn_circuit.export.fmu import FMUSolver
    from pdnn_circuit.export.fmu.runner import FMUInstance

    qp = paper_pair["qp"]
    got = {}
    for v in (2, 3):
        res = paper_pair[circuit, v]
        inst = FMUInstance(res.path, params={"tol": 1e-9})
        try:
            assert inst.fmi_version == v and inst.k == res.k == 30
            inst.program(res.board.lvi)
            inst.step(3 * res.spec.lam)
            d, residual, settle, rate, settled = inst.outputs()
            assert inst.real("M[2,3]") == res.board.lvi.M[1, 2] and inst.real("d[4]") == d[3]
            assert inst.real("lo[1]") == max(res.board.lvi.lo[0], -1e30)
            assert inst.real("tol") == 1e-9 and inst.integer("k") == 30 and inst.integer("steps") > 0
            got[v] = (d, residual, settle, inst.integer("steps"), settled)
        finally:
            inst.close()
        with FMUSolver(res) as solver:
            sol = solver.solve(qp)
            again = solver.solve(qp)  # warm: from the settled state
        with FMUSolver(res.path) as solver:  # the .fmu alone, recording the transient
            rec = solver.solve(qp, record=True)
        got[v, "solve"] = (sol.status, sol.x, sol.settle_time, sol.steps, again.x, again.steps, rec.t, rec.trajectory,
                           rec.status)
    for a, b in zip(got[2], got[3]):
        assert np.array_equal(a, b)
    assert got[2, "solve"][0] == "solved" and len(got[2, "solve"][6]) > 3
    for a, b in zip(got[2, "solve"], got[3, "solve"]):
        assert np.array_equal(a, b)


def test_fmu_instance_refuses_unknown_names(paper_pair):
    from pdnn_circuit.export.fmu.runner import FMUInstance

    inst = FMUInstance(paper_pair["ideal", 3].path)
    try:
        for name in ("M[31,1]", "M[1]", "p[0]", "x[1]", "nope"):
            with pytest.raises(KeyError):
                inst.real(name)
    finally:
        inst.close()
    with pytest.raises(ValueError, match="params: the FMU has no variable 'nope'"):
        FMUInstance(paper_pair["ideal", 3].path, params={"nope": 1.0})


def test_fmu_backend_gives_the_same_samples_on_fmi2_and_fmi3():
    require_tool("gcc")
    from pdnn_circuit.loop.backends.fmu import FMUBackend, FMUCache
    from pdnn_circuit.loop.mpc import PAPER_CIRCLE, build_qp

    probs = [build_qp([0.3, -0.2, 0.1], [0.0, 0.0], 1.0, 0.0, PAPER_CIRCLE),
             build_qp([0.25, -0.15, 0.08], [0.05, 0.0], 1.0, 0.02, PAPER_CIRCLE)]
    cache = FMUCache()
    runs = {}
    try:
        for v in (2, 3):
            for cached in (None, cache):
                be = FMUBackend("ideal", record=False, fmi_version=v, cache=cached)
                try:
                    runs[v, cached is None] = [be.solve(p) for p in probs]
                    assert be.instance(probs[0].qp.to_lvi()).fmi_version == v
                finally:
                    be.close()
        assert cache.builds == 2  # one FMU per version
    finally:
        cache.close()
    ref = runs[2, True]
    for key, samples in runs.items():
        for a, b in zip(ref, samples):
            assert a.status == b.status == "solved", key
            assert np.array_equal(a.du, b.du) and a.settle_time == b.settle_time and a.rate == b.rate, key
    default = FMUBackend()
    assert default.fmi_version == 3
    default.close()
    for bad in (1, True, "3"):
        with pytest.raises(ValueError, match="fmi_version: must be 2 or 3"):
            FMUBackend(fmi_version=bad)


@pytest.mark.slow
def test_k360_fmi3_fmu_validates_instantiates_and_steps_as_the_kernel(tmp_path):
    """k = 360 through fmpy (FMI 3): validated, read, instantiated, stepped 0.1 λ from d = 0
    (some 140 steps of the stiff integrator): the ctypes kernel's doubles."""
    require_tool("gcc")
    from fmpy import read_model_description
    from fmpy.validation import validate_fmu

    from pdnn_circuit.export.fmu import FMUSolver, export_fmu
    from pdnn_circuit.export.fmu.runner import FMUInstance
    from pdnn_circuit.native.kernel import CircuitKernel

    qp = _circle_qp(30, 30)
    res = export_fmu(qp, tmp_path / "k360.fmu", fmi_version=3, circuit="ideal", seed=0)
    k, h = res.k, 0.1 * res.spec.lam
    assert k == 360
    assert validate_fmu(res.path) == []
    md = read_model_description(res.path)
    assert len(md.modelVariables) == 38
    assert [v.shape for v in md.modelVariables if v.name == "M"] == [(k, k)]
    solver = FMUSolver(res.path)  # reads the FMU as a solver would
    assert (solver.k, solver.n) == (360, 60)
    inst = FMUInstance(res.path, model_description=md)
    try:
        inst.program(res.board.lvi)
        inst.step(h)
        d, residual, settle, rate, settled = inst.outputs()
        steps = inst.integer("steps")
    finally:
        inst.close()
    ker = CircuitKernel(qp, "ideal", seed=0)
    ker.step(h)
    out = ker.outputs()
    assert np.all(np.isfinite(d)) and np.max(np.abs(d)) > 0 and steps > 0 and not settled
    assert np.array_equal(d, out.d)

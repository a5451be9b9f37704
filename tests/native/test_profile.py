"""The profiling build of the ctypes kernel (CircuitKernel(..., profile=True)).

(a) Its counters' names come from one Python definition (constants.PROFILE_COUNTERS) into
its own generated header, which the normal builds do not have; its copy of stiff.c differs
from stiff.c by one inserted line. (b) With gcc: it computes the same d and steps bit for
bit as the normal build on a stiff board, its counts are consistent, and a normal kernel
asked for a profile says how to get one.
"""

from __future__ import annotations

import re

import numpy as np
import pytest

from helpers import require_tool
from pdnn_circuit.native import kernel
from pdnn_circuit.native.constants import PROFILE_COUNTERS, PROFILE_FIELDS, constants_header, profile_header
from pdnn_circuit.native.header import source


def test_profile_header_follows_the_python_counters():
    text = profile_header()
    enum = re.search(r"enum \{([^}]*PDNN_PROF_STIFF[^}]*)\}", text).group(1)
    assert [e.split("=")[0].strip() for e in enum.split(",")] == [f"PDNN_PROF_{n.upper()}" for n, _ in PROFILE_COUNTERS]
    fields = re.search(r"enum \{([^}]*PDNN_PROF_FIELD_COUNT[^}]*)\}", text).group(1)
    assert [e.split("=")[0].strip() for e in fields.split(",")] == [f"PDNN_PROF_FIELD_{f.upper()}"
                                                                   for f in PROFILE_FIELDS]
    assert f"#define PDNN_PROF_COUNT {len(PROFILE_COUNTERS)}" in text
    assert "PDNN_PROF" not in constants_header()  # the normal builds' header (and so the FMUs) without it


def test_the_profiled_stiff_source_is_stiff_c_plus_one_line():
    stiff = source("stiff.c")
    prof = kernel._profiled_stiff(stiff)
    added = [ln for ln in prof.splitlines() if ln not in stiff.splitlines()]
    assert len(added) == 1 and added[0].startswith('#include "profile.h"')
    assert prof.replace(added[0] + "\n", "") == stiff
    assert prof.index(added[0]) < prof.index("\ndouble pdnn_stiff_step(")
    with pytest.raises(RuntimeError, match="pdnn_stiff_step"):
        kernel._profiled_stiff(stiff.replace("\ndouble pdnn_stiff_step(", "\ndouble renamed_step("))


def test_profile_argument_is_checked():
    from pdnn_circuit.loop.examples import example_problem

    with pytest.raises(ValueError, match="profile"):
        kernel.CircuitKernel(example_problem("paper-circle"), "ideal", profile="yes")


def _synthetic(k=100, **over):
    names = [n for n, _ in PROFILE_COUNTERS]
    counts = dict(zip(names, (200, 1, 50, 80, 120, 1200, 1600, 150)))
    cpu = dict(zip(names, (0.9, 0.05, 0.05, 0.0, 0.4, 0.2, 0.15, 0.06)))
    kw = dict(k=k, n_states=k, counts=counts, cpu=cpu, wall={n: 2 * v for n, v in cpu.items()}, calls=1,
              call_cpu=1.0, call_wall=2.0, steps=230)
    kw.update(over)
    return kernel.KernelProfile(**kw)


def test_profile_parts_are_exclusive_and_add_up():
    p = _synthetic()
    sec = p.seconds("cpu")
    assert sec["rhs"] == pytest.approx(0.15 - 0.06)  # outside the Jacobians and updates
    assert sec["stiff_other"] == pytest.approx(0.9 - 0.05 - 0.05 - 0.4 - 0.2 - 0.09)
    assert sec["outside"] == pytest.approx(0.1)
    assert sum(sec.values()) == pytest.approx(p.call_cpu)
    assert p.shares("wall") == pytest.approx(p.shares("cpu"))
    assert p.explicit_steps == 30
    assert p.text() == ("1 full Jacobian + 50 rank updates 10 %, 120 LUs (n = 100) 40 %, 1200 stage solves 20 %, "
                        "1450 other rhs 9 %, rest of 200 stiff steps 11 %, outside the stiff integrator "
                        "(30 explicit steps) 10 %")
    none = _synthetic(counts=dict(p.counts, stiff=0), steps=40)
    assert none.text() == "the explicit integrators only (40 steps; no stiff step)"


def _stiff_qp():
    from dataclasses import replace

    from pdnn_circuit.loop.examples import mpc_example
    from pdnn_circuit.loop.mpc import PAPER_CIRCLE

    return mpc_example("paper-circle", replace(PAPER_CIRCLE, N=10, Nu=5)).qp  # k = 90, stiffness ~ 680


@pytest.mark.slow
def test_profiling_build_gives_the_same_results_and_consistent_counts():
    require_tool("gcc")
    qp = _stiff_qp()
    outs, kers = {}, {}
    for prof in (False, True):
        ker = kernel.CircuitKernel(qp, "ideal", tol=1e-6, max_steps=20_000, integrator="stiff", profile=prof)
        outs[prof] = ker.solve(ker.lowered.lvi, h=1e5 * ker.spec.lam, cold=True)
        kers[prof] = ker
    assert outs[True].settled and outs[False].settled
    np.testing.assert_array_equal(outs[True].d, outs[False].d)  # bit for bit
    assert outs[True].steps == outs[False].steps and outs[True].settle_time == outs[False].settle_time
    assert kers[True]._lib.path != kers[False]._lib.path  # its own cache entry

    p = kers[True].profile()
    c = p.counts
    assert set(c) == {n for n, _ in PROFILE_COUNTERS}
    assert p.calls == 1 and p.n_states == kers[True].k
    assert c["stiff"] == p.steps and p.explicit_steps == 0  # integrator "stiff": every attempt is a stiff step
    assert c["jacobian"] >= 1 and c["jacobian"] + c["update"] > 0 and c["lu"] >= 1
    assert c["update_rank"] >= c["update"]
    assert c["solve"] == 6 * c["stiff"]  # RODAS4: one solve per stage
    assert c["rhs"] >= 5 * c["stiff"] + c["rhs_jacobian"] and c["rhs_jacobian"] >= c["jacobian"] * p.n_states
    for clock in ("cpu", "wall"):
        t = p.cpu if clock == "cpu" else p.wall
        assert all(v >= 0 for v in t.values())
        assert t["stiff"] >= t["jacobian"] + t["update"] + t["lu"] + t["solve"]
        assert t["rhs"] >= t["rhs_jacobian"]
        sh = p.shares(clock)
        assert all(0 <= v <= 1 for v in sh.values()) and sum(sh.values()) <= 1 + 1e-12
    assert p.call_cpu >= p.cpu["stiff"] * (1 - 1e-6) and p.call_cpu > 0
    text = p.text()
    assert f"{c['lu']} LUs (n = {p.n_states})" in text and "%" in text
    assert p.to_dict()["counts"] == c
    with pytest.raises(ValueError, match="clock"):
        p.shares("gpu")

    kers[True].reset_profile()  # sums afresh: a call from the settled state fast-forwards
    kers[True].step(1e-6)
    q = kers[True].profile()
    assert q.calls == 1 and q.counts["stiff"] == 0 and q.counts["lu"] == 0  # settled: fast-forwarded

    with pytest.raises(RuntimeError, match="profile=True"):
        kers[False].profile()
    with pytest.raises(RuntimeError, match="profile=True"):
        kers[False].reset_profile()

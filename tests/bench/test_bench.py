"""The benchmark suite runs (its --quick form; no speed is asserted: machines are shared)."""

import json
import math
import shutil

import pytest

from pdnn_circuit.bench.suite import TARGETS, interleaved_sequence_times, run_bench
from pdnn_circuit.crosscheck.common import tools_required


@pytest.mark.slow
def test_quick_benchmark_runs_and_reports_every_target(tmp_path):
    fmu = shutil.which("gcc") is not None
    if not fmu and tools_required():
        pytest.fail("gcc is required (PDNN_REQUIRE_TOOLS=1) for the compiled measurements")
    res = run_bench(quick=True, progress=False, fmu=fmu)
    d = json.loads(json.dumps(res.to_dict()))
    assert d["quick"] is True
    assert [t["target"] for t in d["targets"]] == [t.name for t in TARGETS]
    assert all(t["met"] is None for t in d["targets"])  # a quick run judges nothing
    for key in ("daqp", "osqp_cold", "osqp_warm", "slsqp", "emulator_ideal", "emulator_typical"):
        assert math.isfinite(d["paper"][key]) and d["paper"][key] > 0, key
    if fmu:
        assert d["paper"]["fmu_ideal"] > 0 and d["loop"]["wall_s"] > 0
    assert d["mc"]["settled_fraction"] == 1.0
    res.plot(tmp_path / "scaling.png")
    assert (tmp_path / "scaling.png").stat().st_size > 0
    assert "Targets" in res.table()


def test_interleaved_passes_take_turns_and_keep_each_functions_state():
    calls = []

    def make(name):
        state = {"last": None}

        def fn(q):
            calls.append(name)
            prev, state["last"] = state["last"], q
            return (q, prev)  # the previous QP this function saw: its own warm start
        return fn

    qs = [1, 2, 3]
    meds, outs = interleaved_sequence_times({"a": make("a"), "b": make("b")}, qs, rounds=3)
    assert set(meds) == {"a", "b"} and all(v >= 0 for v in meds.values())
    # one warm-up call each (the last QP), then passes in turns, the order rotated per round
    assert calls == ["a", "b"] + ["a"] * 3 + ["b"] * 3 + ["b"] * 3 + ["a"] * 3 + ["a"] * 3 + ["b"] * 3
    for name in ("a", "b"):  # every pass starts from the function's own result for the last QP
        assert outs[name] == [(1, 3), (2, 1), (3, 2)]
    with pytest.raises(ValueError, match="rounds"):
        interleaved_sequence_times({"a": make("a")}, qs, rounds=0)

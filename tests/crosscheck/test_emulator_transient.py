"""The emulator's half of a cross-check run alone (``emulator_transient``): the benchmark's
bound for a transient the tool did not finish must time the same simulation."""

from __future__ import annotations

import math

import pytest

from helpers import require, require_tool
from pdnn_circuit.crosscheck import ngspice, rumoca
from pdnn_circuit.loop.examples import example_problem


@pytest.fixture(scope="module")
def lane():
    return example_problem("paper-lane-change")


def test_ngspice_side_is_the_crosschecks_transient(lane):
    """Same stop time as the cross-check (the same probe), recorded on the stated grid."""
    require_tool("ngspice")
    cc = ngspice.crosscheck_ngspice(lane)
    et = ngspice.emulator_transient(lane)
    assert et.t_end == cc.t_end and et.k == cc.k == 30 and et.status == "t_end"
    if et.engine == "compiled":  # the numpy engine records its own steps
        assert et.points == ngspice.BOUND_POINTS_PER_MAX_STEP * math.ceil(cc.t_end / cc.extra["max_step_s"]) + 1
        assert et.points > cc.extra["ngspice_points"]  # denser than what ngspice wrote
    assert et.wall_time_s > 0 and et.steps > 0
    assert et.to_dict()["points"] == et.points


def test_ngspice_side_given_stop_time_and_points(lane):
    et = ngspice.emulator_transient(lane, t_end=20e-6, points=50, engine="compiled" if _gcc() else "numpy")
    assert et.t_end == 20e-6 and et.status == "t_end"
    if et.engine == "compiled":
        assert et.points == 51


@pytest.mark.parametrize("kw, name", [({"points": 0}, "points"), ({"points": 2.5}, "points"),
                                      ({"points": True}, "points"), ({"t_end": -1.0}, "t_end"),
                                      ({"t_end": math.inf}, "t_end"), ({"t_end": 1e-5, "max_step": 0.0}, "max_step")])
def test_ngspice_side_rejects_bad_input(lane, kw, name):
    with pytest.raises(ValueError, match=name):
        ngspice.emulator_transient(lane, **kw)


@pytest.mark.slow
def test_rumoca_side_is_the_crosschecks_recorded_run(lane):
    """The same run as the cross-check's emulator side: same stop time, grid and steps."""
    require("rumoca")
    cc = rumoca.crosscheck_rumoca(lane)
    et = rumoca.emulator_transient(lane)
    assert et.t_end == cc.t_end and et.steps == cc.extra["emulator_steps"] and et.status == cc.extra["emulator_status"]
    assert et.tool == "rumoca" and et.wall_time_s > 0


def _gcc():
    import shutil

    return shutil.which("gcc") is not None


def test_an_emulator_budget_names_the_emulator(lane):
    """A benchmark bounds a ratio only for a tool that spent its budget: the emulator's own
    budget says it was the emulator's."""
    from pdnn_circuit.crosscheck.common import Unfinished

    with pytest.raises(Unfinished) as exc:
        ngspice.emulator_transient(lane, max_wall=1e-9)
    assert exc.value.who == "emulator"

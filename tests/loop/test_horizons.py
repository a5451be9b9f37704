"""The closed loop at long horizons: the scenario files at N = 10, 20, 30 and the ideal
circuit through the FMU against OSQP, max over samples of ‖p_circuit − p_OSQP‖₂."""

import math
import os
import shutil

import numpy as np
import pytest

from pdnn_circuit.crosscheck.common import tools_required
from pdnn_circuit.loop.cosim import position_difference, run_closed_loop
from pdnn_circuit.loop.plant import tracking_error
from pdnn_circuit.loop.scenario import default_scenario_path, load_scenario

KINDS = {"circle": "circle", "lane_change": "lane_change", "figure_eight": "figure_eight", "sine_road": "csv"}
HORIZONS = {10: 5, 20: 10, 30: 30}
NAMES = [f"{kind}_N{N}" for kind in KINDS for N in HORIZONS]


def _gcc():
    if shutil.which("gcc") is None:
        if tools_required():
            raise RuntimeError("gcc is required (PDNN_REQUIRE_TOOLS=1) but not found")
        pytest.skip("gcc not found: FMUs cannot be built")


@pytest.mark.parametrize("name", NAMES)
def test_long_horizon_scenarios_load(name):
    sc = load_scenario(default_scenario_path(name))
    kind, N = name.rsplit("_N", 1)
    assert sc.name == name and sc.trajectory == KINDS[kind]
    assert (sc.mpc.N, sc.mpc.Nu) == (int(N), HORIZONS[int(N)])
    assert sc.solver == "fmu" and sc.circuit.name == "ideal" and sc.tol == 1e-8
    assert sc.duration == {"lane_change": 20.0, "figure_eight": 45.0}.get(kind, 40.0)
    ref = sc.make_trajectory().reference(0.0)
    e = tracking_error(np.asarray(sc.pose0), ref)
    assert math.hypot(e[0], e[1]) >= 0.2 and abs(e[2]) > 0.05  # an offset start


def _circuit_vs_osqp(name, duration=None):
    sc = load_scenario(default_scenario_path(name))
    kw = dict(duration=duration or sc.duration, config=sc.mpc, pose0=sc.pose0, tol=sc.tol, keep_transients=1)
    a = run_closed_loop(sc.make_trajectory(), solver="fmu", circuit=sc.circuit, seed=sc.seed, **kw)
    b = run_closed_loop(sc.make_trajectory(), solver="osqp", **kw)
    return a, b


@pytest.mark.slow
@pytest.mark.parametrize("kind", list(KINDS))
def test_fmu_n10_tracks_as_osqp_short(kind):
    """The first second of each reference at N = 10 (k = 90), the cold start included. Slow
    for its one FMU build (a gcc run), not for its 10 samples."""
    from helpers import require

    _gcc()
    require("osqp")
    a, b = _circuit_vs_osqp(f"{kind}_N10", duration=1.0)
    assert a.failed_steps == 0 and a.steps == 10
    assert position_difference(a, b) < 1e-6


@pytest.mark.slow
@pytest.mark.parametrize("name", NAMES)
def test_fmu_long_horizon_loops_track_as_osqp(name):
    """Every scenario, its whole duration: the ideal circuit at settling tolerance 1e-8
    drives the robot within 1e-6 m of OSQP's loop, and no sample fails. Minutes each
    (N = 30, k = 360 through the FMU: 2.5–5.5 min), so run on request: ``PDNN_LONG_LOOPS=1``."""
    from helpers import require

    if not os.environ.get("PDNN_LONG_LOOPS"):
        pytest.skip("the whole-duration long-horizon loops run with PDNN_LONG_LOOPS=1 (minutes each)")
    _gcc()
    require("osqp")
    a, b = _circuit_vs_osqp(name)
    assert a.failed_steps == 0, f"{a.failed_steps} failed samples"
    assert position_difference(a, b) < 1e-6


def test_position_difference():
    from pdnn_circuit.loop.trajectory import Circle

    a = run_closed_loop(Circle(), duration=0.3, pose0=(2.3, -0.2, 1.5), solver="osqp")
    assert position_difference(a, a) == 0.0
    b = run_closed_loop(Circle(), duration=0.4, pose0=(2.3, -0.2, 1.5), solver="osqp")
    with pytest.raises(ValueError, match="b: 4 samples"):
        position_difference(a, b)

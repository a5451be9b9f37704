"""The closed loop's circuit backends (pdnn_circuit.loop.backends)."""

import numpy as np
import pytest

from helpers import require_tool
from pdnn_circuit.loop.mpc import MPCConfig, build_qp


@pytest.fixture(scope="module")
def gcc():
    return require_tool("gcc")


def test_backend_one_dostep_per_sample_unless_recorded(gcc):
    """The fmu backend advances a sample in one doStep (the FMU reports the rate), and in
    sub-steps only when that sample's transient is asked for."""
    from pdnn_circuit.loop.backends.fmu import FMUBackend

    prob = build_qp([0.05, 0.05, 0.07], [0.0, 0.0], 0.5, 0.25, MPCConfig())
    be = FMUBackend("ideal", record=False)
    try:
        res = be.solve(prob)
        inst = next(iter(be._inst.values()))
        assert res.status == "solved" and res.t is None and np.isfinite(res.rate) and res.rate > 0
        assert inst.t == pytest.approx(prob.config.tau)
        rec = be.solve(build_qp([0.04, 0.05, 0.07], [0.01, 0.0], 0.5, 0.25, MPCConfig()), record=True)
        assert rec.t is not None and len(rec.t) > 2 and rec.d.shape == (len(rec.t), 30)
        assert np.max(np.abs(rec.d[-1, :prob.qp.n] - rec.du)) < 1e-5
    finally:
        be.close()

"""The closed loop's backend registry: names, and options refused rather than ignored."""

import pytest

from pdnn_circuit.loop.backends import BACKENDS, make_backend
from pdnn_circuit.loop.backends.digital import DigitalBackend
from pdnn_circuit.loop.backends.emulator import EmulatorBackend
from pdnn_circuit.loop.backends.fmu import FMUBackend


def test_make_backend_knows_every_name():
    assert set(BACKENDS) == {"fmu", "emulator", "slsqp", "osqp"}
    assert isinstance(make_backend("emulator", lam=2e-6, max_wall=5.0), EmulatorBackend)
    assert make_backend("osqp").name == "osqp"
    with pytest.raises(ValueError, match="solver: unknown backend 'nope'"):
        make_backend("nope")


@pytest.mark.parametrize("make, name", [
    (lambda: make_backend("emulator", sub_step=1.0), "sub_step"),
    (lambda: make_backend("osqp", lam=1e-6), "lam"),
    (lambda: make_backend("fmu", warm_start=False), "warm_start"),
    (lambda: FMUBackend("ideal", max_wall=3.0), "max_wall"),
    (lambda: EmulatorBackend("ideal", bogus=1), "bogus"),
    (lambda: DigitalBackend("slsqp", tol=1e-6), "tol"),
])
def test_unknown_options_are_refused_by_name(make, name):
    with pytest.raises(ValueError, match=f"^{name}: not an option of"):
        make()

"""A test file for your own repository: does the board still converge, in real time, and track?

    python -m pytest examples/user_tests                                  # the scenario's own circuit
    python -m pytest examples/user_tests --pdnn-circuit typical           # another board
    python -m pytest examples/user_tests --pdnn-circuit ideal --pdnn-circuit my_board.toml   # each

The plugin comes with the package (`pip install pdnn-circuit`); without the install, add
`-p pdnn_circuit.testing.plugin`.
"""

from pdnn_circuit.testing import assert_converges, assert_realtime, assert_tracks, run_scenario


def test_first_sample_converges_exponentially(pdnn_scenario):
    scenario = pdnn_scenario("circle.toml")               # next to this file; --pdnn-circuit swaps the board
    assert_converges(scenario, rate_min=0.05, within=200e-6)   # α ≥ 0.05/λ, settled within 200 µs


def test_closed_loop_in_real_time_and_tracking(pdnn_scenario):
    result = run_scenario(pdnn_scenario("circle.toml", duration=0.5))
    assert_realtime(result, margin=100)                   # each sample settles in under τ/100
    assert_tracks(result, final_max=0.1)                  # metres

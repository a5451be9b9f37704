"""benchmarks/engine_vs_spice.py: a tool that does not finish gives a bound, never a ratio."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import pytest

from helpers import require_tool

SCRIPT = Path(__file__).resolve().parents[2] / "benchmarks" / "engine_vs_spice.py"


def _script():
    spec = importlib.util.spec_from_file_location("engine_vs_spice", SCRIPT)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.mark.slow
def test_unfinished_tool_gives_a_bound(tmp_path, capsys):
    """ngspice needs tens of seconds for the random k = 30 transient: with an 8 s budget it does not
    finish, the row is not compared and its ratio is bounded by emulator / budget."""
    require_tool("ngspice")
    out = tmp_path / "evs.json"
    assert _script().main(["--presets", "ideal", "--problems", "random30", "--tools", "ngspice",
                           "--max-wall", "8", "--no-solve", "--json", str(out)]) == 0
    (row,) = json.loads(out.read_text())["rows"]
    assert row["tool_at_least_s"] == 8 and "ratio" not in row and "agrees" not in row
    assert row["ratio_below"] == row["emulator_alone_s"] / 8 and row["k"] == 30
    assert row["emulator_points"] > 1000  # the uniform grid, denser than ngspice's max step
    out = capsys.readouterr().out
    assert "not compared" in out and "assumed: at most 4 points per maximum step" in out


def _start(t):
    return json.dumps({"tool_start": t})


def _end(t):
    return json.dumps({"tool_end": t})


ROW = json.dumps({"k": 30, "tool_s": 10.0, "emulator_s": 0.1, "ratio": 0.01, "agrees": True})


@pytest.mark.parametrize("lines, rc, killed_at, expect", [
    # measured: the row as the child wrote it
    ([_start(1.0), _end(11.0), ROW], 0, None, {"ratio": 0.01}),
    # the tool spent its own budget: it ran at least max_wall
    ([_start(1.0), _end(61.0), json.dumps({"error": "Unfinished: ngspice: ...", "tool_budget_spent": True})],
     0, None, {"tool_at_least_s": 60.0}),
    # the emulator's probe did not finish: no bound
    ([json.dumps({"error": "Unfinished: t_end: ...", "tool_budget_spent": False})], 0, None, {}),
    # killed while the tool ran (twice announced: run_ngspice calls itself once): from its start
    ([_start(5.0), _start(5.1), _end(9.0)], -9, 400.0, {"tool_at_least_s": 395.0, "killed": True}),
    # killed after the tool ended, or before it started: no bound
    ([_start(5.0), _end(9.0)], -9, 400.0, {"killed": True}),
    ([], -9, 400.0, {"killed": True}),
    # the child failed
    ([_start(1.0)], 1, None, {}),
])
def test_row_outcome(lines, rc, killed_at, expect):
    got = _script().row_outcome("ngspice", lines, rc, killed_at, 60.0)
    for key, value in expect.items():
        assert got[key] == pytest.approx(value)
    if "tool_at_least_s" not in expect:
        assert "tool_at_least_s" not in got
    if "ratio" not in expect:
        assert "ratio" not in got and "error" in got
    assert "tool_budget_spent" not in got


def test_bad_budget_is_a_usage_error(capsys):
    with pytest.raises(SystemExit) as exc:
        _script().main(["--max-wall", "0"])
    assert exc.value.code == 2 and "--max-wall" in capsys.readouterr().err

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
    assert row["unfinished"] and "ratio" not in row and "agrees" not in row
    assert row["ratio_below"] == row["emulator_s"] / 8 and row["k"] == 30
    assert row["emulator_points"] > 1000  # the uniform grid, denser than ngspice's max step
    assert "not compared" in capsys.readouterr().out


def test_bad_budget_is_a_usage_error(capsys):
    with pytest.raises(SystemExit) as exc:
        _script().main(["--max-wall", "0"])
    assert exc.value.code == 2 and "--max-wall" in capsys.readouterr().err

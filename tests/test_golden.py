"""The command line reproduces its golden outputs byte for byte.

The goldens (``tests/golden/data``) are SPICE decks, Modelica models, FMU model
descriptions and generated data headers for ideal and typical boards, and the JSON of
``report``, ``solve`` and ``cosim``; ``tests/golden/regen.py`` says how they are made
and what is normalised (wall-clock fields, the FMU's source-hash GUID).

On the floating-point environment the goldens were made in (``fingerprint.json``) the
comparison is exact.  Elsewhere a different BLAS kernel may round the last bits of a
sum differently, so there the text around the numbers must still match exactly and the
numbers to 1e-12 relative (1e-300 absolute): far below any tolerance the tool reports.
"""
from __future__ import annotations

import importlib.util
import json
import pathlib
import re

import numpy as np
import pytest

from helpers import require_tool

HERE = pathlib.Path(__file__).parent
spec = importlib.util.spec_from_file_location("golden_regen", HERE / "golden" / "regen.py")
regen = importlib.util.module_from_spec(spec)
spec.loader.exec_module(regen)

NUMBER = re.compile(rb"[-+]?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?")


def _close(a: bytes, b: bytes) -> str | None:
    """None when a and b agree up to the last bits of their numbers, else a reason."""
    if NUMBER.sub(b"#", a) != NUMBER.sub(b"#", b):
        return "text differs"
    x = np.array([float(v) for v in NUMBER.findall(a)])
    y = np.array([float(v) for v in NUMBER.findall(b)])
    bad = ~np.isclose(x, y, rtol=1e-12, atol=1e-300)
    if bad.any():
        i = int(np.argmax(bad))
        return f"number {x[i]!r} != {y[i]!r}"
    return None


@pytest.fixture(scope="module")
def regenerated(tmp_path_factory):
    require_tool("gcc")
    out = tmp_path_factory.mktemp("golden")
    names = regen.generate(out, HERE.parent)
    return out / "golden", names


@pytest.mark.slow
def test_golden_outputs_reproduced(regenerated):
    gold_dir, names = regenerated
    stored = sorted(p.relative_to(regen.DATA).as_posix() for p in regen.DATA.rglob("*")
                    if p.is_file() and p.name != "fingerprint.json")
    assert sorted(names) == stored, "the set of golden files changed"
    same_env = json.loads((regen.DATA / "fingerprint.json").read_text()) == regen.fingerprint()
    problems = []
    for name in names:
        new, old = (gold_dir / name).read_bytes(), (regen.DATA / name).read_bytes()
        if new == old:
            continue
        why = "bytes differ" if same_env else _close(new, old)
        if why:
            problems.append(f"{name}: {why}")
    assert not problems, "golden outputs changed:\n" + "\n".join(problems)


def test_close_compares_text_and_numbers():
    assert _close(b"a 1.0 b", b"a 1.0000000000000002 b") is None
    assert _close(b"a 1.0 b", b"a 1.001 b").startswith("number")
    assert _close(b"a 1.0 b", b"c 1.0 b") == "text differs"

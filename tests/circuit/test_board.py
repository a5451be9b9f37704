"""The lowered board: one object that the numpy model and every renderer read.

* the board of the paper QP carries each component's role, bank and index as fields, and
  they agree with the netlist's masks and net names;
* every renderer (numpy model, C header, Modelica, SPICE) takes a Board and reads its
  values from it: changing a value of the board changes the rendered text accordingly;
* no module of ``circuit/``, ``native/`` or ``export/`` parses a component name, and the
  role vocabulary and the infinity literals are defined once.
"""

from __future__ import annotations

import ast
import dataclasses
import pathlib
import re

import numpy as np
import pytest

from pdnn_circuit.circuit import roles
from pdnn_circuit.circuit.board import Board, lower
from pdnn_circuit.circuit.emulator import prepare, program
from pdnn_circuit.core.infinity import BIG, MODELICA_BIG, is_infinite, render_number
from pdnn_circuit.core.lvi import LVI
from pdnn_circuit.loop.examples import example_problem

PKG = pathlib.Path(__file__).resolve().parents[2] / "pdnn_circuit"


@pytest.fixture(scope="module")
def paper_board():
    return lower(example_problem("paper-circle"), "typical", seed=0)


def _patched(board, **values):
    """A copy of ``board`` whose derived (cached) arrays are replaced by ``values``."""
    new = dataclasses.replace(board)
    for key, val in values.items():
        new.__dict__[key] = val
    return new


# ------------------------------------------------------------------ structure
def test_prepare_returns_the_lowered_board(paper_board):
    b = prepare(example_problem("paper-circle"), "typical", seed=0)
    assert isinstance(b, Board)
    assert b.kappa == paper_board.kappa and b.seed == 0 and not b.sparse
    assert b.netlist.lvi is b.lvi and b.spec.name == "typical"
    assert np.array_equal(b.real.draws(), paper_board.real.draws())


def test_roles_banks_and_indices_are_fields_matching_the_netlist(paper_board):
    net = paper_board.netlist
    k = net.k
    assert k == 30
    seen = {bank: np.zeros((k, k), dtype=bool) for bank in roles.BANKS}
    summers = {role: np.zeros(k, dtype=bool) for role in roles.SUMMER_ROLES}
    for comp in net.components:
        one_based = ",".join(str(i + 1) for i in comp.index)
        assert comp.output == f"{comp.role}[{one_based}]"  # the field names the output net
        assert len(comp.input_roles) == len(comp.inputs)
        for net_name, role in zip(comp.inputs, comp.input_roles):
            assert net_name.startswith(role + "[")
        if comp.kind == "multiplier":
            assert comp.bank in roles.BANKS and comp.role == roles.BANK_NET[comp.bank]
            assert comp.input_roles == (roles.BANK_INPUT[comp.bank],)
            seen[comp.bank][comp.index] = True
        else:
            assert comp.bank == ""
        if comp.kind == "summer":
            assert comp.role in roles.SUMMER_ROLES
            summers[comp.role][comp.index] = True
        elif comp.kind == "limiter":
            assert comp.role == roles.LIMITER
        elif comp.kind == "integrator":
            assert comp.role == roles.INTEGRATOR
    assert np.array_equal(seen["A"], net.maskA) and np.array_equal(seen["B"], net.maskB)
    assert np.array_equal(paper_board.real.maskA, net.maskA)
    assert np.array_equal(paper_board.real.hasMd, summers["Md"])
    assert np.array_equal(paper_board.real.hasMTe, summers["MTe"])


def test_sparse_board_structure():
    b = lower(example_problem("paper-circle"), "typical", seed=0, sparse=True)
    mults = [c for c in b.netlist.components if c.kind == "multiplier"]
    assert len(mults) == int(b.netlist.maskA.sum() + b.netlist.maskB.sum()) < 2 * 30 * 30
    assert b.sparse and np.array_equal(b.real.maskB, b.netlist.maskB)


def test_board_values_and_variations(paper_board):
    b = paper_board
    R, M = b.real, b.lvi.M
    # the realised weights are the programmed ones on the 14-bit grid of the MDACs
    q = b.spec.mul_range / 2 ** (b.spec.mul_bits - 1)
    assert np.max(np.abs(b.W - M)) <= q / 2 and np.allclose(b.W / q, np.round(b.W / q), rtol=0, atol=1e-9)
    M = b.W
    np.testing.assert_array_equal(b.MA, R.gmA * (M * R.maskA)[None])
    np.testing.assert_array_equal(b.GB, R.gsB * (R.gmB * (M.T * R.maskB)[None]))
    assert b.p_v.shape == (30,) and b.lo_v.shape == (1, 30)
    other = b.programmed(dataclasses.replace(b.lvi, p=2 * b.lvi.p), kappa=0.5)
    np.testing.assert_array_equal(other.p_v, 0.5 * 2 * b.lvi.p)
    assert other.real is b.real and other.netlist is b.netlist
    with pytest.raises(ValueError, match="lvi"):
        b.programmed(LVI(M=np.eye(2), p=np.zeros(2), lo=-np.ones(2), hi=np.ones(2), n=2))
    with pytest.raises(ValueError, match="bank"):
        b.bank("C")
    with pytest.raises(TypeError, match="qp_or_lvi"):
        lower("not a problem", "ideal")


# ------------------------------------------------------------- renderers read it
def test_numpy_model_reads_the_board(paper_board):
    p_v = paper_board.p_v + 0.25
    model = program(_patched(paper_board, p_v=p_v))
    assert np.array_equal(model.p_v, p_v)
    v = np.zeros((1, 30))
    s0 = program(paper_board).nets_algebraic(v)["s"]
    s1 = model.nets_algebraic(v)["s"]
    np.testing.assert_allclose(s0 - s1, paper_board.real.g2[..., 2] * 0.25, rtol=1e-12, atol=1e-15)


def test_spice_deck_reads_the_board(paper_board):
    from pdnn_circuit.export.spice import build_deck

    base = build_deck(paper_board, t_end=1e-5).text
    assert f"Vp_1 p_1 0 DC {render_number(paper_board.p_v[0], 'spice')}" in base
    p_v = paper_board.p_v.copy()
    p_v[0] = 0.125
    MA = paper_board.MA.copy()
    MA[0, 0, 0] = 0.375
    text = build_deck(_patched(paper_board, p_v=p_v, MA=MA), t_end=1e-5).text
    assert "Vp_1 p_1 0 DC 0.125" in text and "Vp_1 p_1 0 DC 0.125" not in base
    line = next(ln for ln in text.splitlines() if ln.startswith("Bma_1_1 "))
    assert "0.375*v(d_1)" in line
    with pytest.raises(TypeError, match="board"):
        build_deck(program(paper_board), t_end=1e-5)


def test_modelica_reads_the_board(paper_board):
    from pdnn_circuit.export.modelica import render_model

    hi_v = paper_board.hi_v.copy()
    hi_v[0, 0] = 0.0625
    text = render_model(_patched(paper_board, hi_v=hi_v), name="Patched")
    line = next(ln for ln in text.splitlines() if "parameter Real hiV[k]" in ln)
    assert line.split("= {", 1)[1].startswith("0.0625,")
    assert text.startswith("model Patched")
    assert render_model(paper_board) != text


def test_board_resource_reads_the_board(paper_board):
    from pdnn_circuit.native.formats import read_board
    from pdnn_circuit.native.header import board_resource

    lvi = paper_board.lvi
    base = board_resource(paper_board, 1e-6)
    other = dataclasses.replace(paper_board, lvi=dataclasses.replace(lvi, p=lvi.p + 1.5), kappa=0.75)
    data = board_resource(other, 1e-6)
    got = read_board(data)
    assert got["p0"][0] == lvi.p[0] + 1.5
    assert 0.75 in got["par0"].tolist()
    assert got["k"] == paper_board.k and np.array_equal(got["maskA"].reshape(got["k"], -1),
                                                        paper_board.real.maskA.astype(np.uint8))
    assert data != base


# ----------------------------------------------------- one vocabulary, no parsing
def _modules(*subpackages):
    for sub in subpackages:
        yield from sorted((PKG / sub).rglob("*.py"))


_NAME_ATTRS = {"name", "output", "inputs"}
_NAME_PREFIXES = ("mul", "sum", "lim", "int[", "[")


def _parses_a_name(node: ast.Call) -> bool:
    f = node.func
    if not isinstance(f, ast.Attribute) or f.attr not in ("startswith", "endswith", "split", "partition",
                                                           "index", "find"):
        return False
    recv = f.value
    if isinstance(recv, ast.Attribute) and recv.attr in _NAME_ATTRS:
        return True
    args = [a for a in node.args if isinstance(a, ast.Constant) and isinstance(a.value, str)]
    return any(a.value.startswith(_NAME_PREFIXES) for a in args)


@pytest.mark.parametrize("path", list(_modules("circuit", "native", "export")), ids=lambda p: p.name)
def test_no_module_parses_component_names(path):
    tree = ast.parse(path.read_text(), filename=str(path))
    bad = [n.lineno for n in ast.walk(tree) if isinstance(n, ast.Call) and _parses_a_name(n)]
    assert not bad, f"{path.relative_to(PKG)}: parses a component or net name at lines {bad}"


def _constant_tuples(tree):
    for n in ast.walk(tree):
        if isinstance(n, ast.Tuple) and n.elts and all(isinstance(e, ast.Constant) for e in n.elts):
            yield n.lineno, tuple(e.value for e in n.elts)


def test_role_vocabulary_defined_once():
    vocab = {roles.SUMMER_ROLES, roles.NET_ROLES, roles.STATE_ROLES}
    for path in _modules("."):
        rel = path.relative_to(PKG).as_posix()
        if rel == "circuit/roles.py":
            continue
        tree = ast.parse(path.read_text(), filename=str(path))
        dup = [ln for ln, t in _constant_tuples(tree) if t in vocab]
        assert not dup, f"{rel}: redefines the role vocabulary at lines {dup} (import circuit.roles)"


def test_renderers_take_infinity_from_one_module():
    """The board's layers and the renderers write no infinity literal of their own (the
    baseline solvers' ``1e30`` in core/ and bench/ is OSQP's convention, not ours)."""
    for path in _modules("circuit", "native", "export"):
        tree = ast.parse(path.read_text(), filename=str(path))
        big = [n.lineno for n in ast.walk(tree)
               if isinstance(n, ast.Constant) and type(n.value) is float and abs(n.value) in (BIG, MODELICA_BIG)]
        assert not big, f"{path.relative_to(PKG)}: an infinity literal at lines {big} (use core.infinity)"


def test_one_infinity_rule():
    assert is_infinite(np.inf) and is_infinite(-BIG) and not is_infinite(0.999 * BIG)
    assert render_number(np.inf, "c") == "1e+30" and render_number(-2 * BIG, "c") == "-1e+30"
    assert render_number(np.inf, "modelica") == "1e+300" and render_number(-BIG, "modelica") == "-1e+300"
    assert render_number(0.1, "c") == "0.1" and render_number(0.1, "modelica") == "0.10000000000000001"
    assert render_number(-0.0, "spice") == "0"
    with pytest.raises(ValueError, match="spice"):
        render_number(BIG, "spice")
    with pytest.raises(ValueError, match="NaN"):
        render_number(np.nan, "c")
    with pytest.raises(ValueError, match="target"):
        render_number(1.0, "verilog")

"""Component and operation counts: paper formulas, built netlists, JSON contract."""

import pytest

from pdnn_circuit.studies.report import (complexity_report, complexity_sweep, paper_counts, parse_range,
                                 traditional_qp_operations)

KEYS = ("integrators", "limiters", "multipliers", "summers", "operations")


def test_paper_counts_for_the_paper_sizes():
    r = complexity_report(3, 2)
    assert r.k == 30
    assert [r.paper[key] for key in KEYS[:4]] == [30, 30, 1800, 150]
    assert r.paper["operations"] == 7 * 30 + 2 * 30 ** 2
    # SPEC §5: N⁴ + N + (6Nu+6N)Nu² + (7Nu+6N)³ = 81 + 3 + 120 + 32³
    assert r.traditional_qp_operations == 81 + 3 + 120 + 32 ** 3


@pytest.mark.parametrize("N, Nu", [(1, 1), (2, 1), (3, 2), (5, 3), (8, 2)])
def test_dense_netlist_equals_formulas(N, Nu):
    r = complexity_report(N, Nu)
    k = 6 * Nu + 6 * N
    assert r.k == r.k_netlist == k
    assert {key: r.netlist[key] for key in KEYS[:4]} == {key: paper_counts(k)[key] for key in KEYS[:4]}
    assert r.netlist["summers_by_role"] == {"Md": k, "s": k, "e": k, "MTe": k, "r": k}
    # additions counted per summer input: 2k² multipliers + k(2k + 2) additions + 2k
    assert r.netlist["operations"] == 4 * k * k + 4 * k
    # one operation per component is the paper's 7k + 2k²
    assert r.netlist["component_operations"] == r.paper["operations"]
    assert r.dense_matches_paper


@pytest.mark.parametrize("N, Nu", [(1, 1), (3, 2), (6, 4), (10, 2)])
def test_sparse_not_larger_than_dense(N, Nu):
    r = complexity_report(N, Nu)
    for key in KEYS:
        assert r.sparse[key] <= r.netlist[key], key
    assert r.sparse["integrators"] == r.sparse["limiters"] == r.k
    assert r.sparse["multipliers"] < r.netlist["multipliers"]  # the zero block of M is pruned


def test_json_keys():
    d = complexity_report(3, 2).to_dict()
    for key in ("N", "Nu", "k", "traditional_qp_operations", "paper", "netlist", "sparse"):
        assert key in d
    for part in ("paper", "netlist", "sparse"):
        assert set(KEYS) <= set(d[part])
        assert all(isinstance(d[part][key], int) for key in KEYS)


def test_traditional_count_formula():
    assert traditional_qp_operations(1, 1) == 1 + 1 + 12 + 13 ** 3


def test_sweep_table_and_plot(tmp_path):
    sw = complexity_sweep(2, 5, Nu=3)
    rows = sw.rows()
    assert [r["N"] for r in rows] == [2, 3, 4, 5]
    assert [r["Nu"] for r in rows] == [2, 3, 3, 3]  # Nu clipped to ≤ N
    assert all(r["sparse_multipliers"] <= r["dense_multipliers"] == r["paper_multipliers"] for r in rows)
    assert "| N |" in sw.to_markdown()
    out = tmp_path / "sweep.png"
    sw.plot(out)
    assert out.stat().st_size > 1000


@pytest.mark.parametrize("bad", [(0, 1), (2, 3)])
def test_bad_horizons(bad):
    with pytest.raises(ValueError, match="N"):
        complexity_report(*bad)


@pytest.mark.parametrize("text", ["3", "a:b", "5:3", "0:3"])
def test_parse_range_rejects(text):
    with pytest.raises(ValueError, match="--sweep"):
        parse_range(text)

"""The benchmark table: its targets' verdicts and the document writer (no timing is measured)."""

import math

import pytest

from pdnn_circuit.bench.doc import check_doc, replace_blocks, update_doc
from pdnn_circuit.bench.suite import SECTIONS, TARGETS, BenchResult, limit_text, measured_text
from pdnn_circuit.cli.main import main

DOC = """# Performance

intro text kept
<!-- bench-run-start -->
old run
<!-- bench-run-end -->
between
<!-- bench-targets-start -->
| old | table |
<!-- bench-targets-end -->
tail kept
"""


def _result(quick=False, sections=SECTIONS):
    """A made-up run: every target measurable, some met and some missed."""
    res = BenchResult(quick=quick, sections=sections)
    res.paper.update(compiled_ideal=0.3e-3, osqp_warm_seq=0.15e-3, compiled_typical=1e-3, slsqp=2e-3,
                     slsqp_seq=2e-3, emulator_ideal=1.5e-3)
    res.scaling.update(kernel_ideal={30: 1e-4, 360: 8e-3}, osqp_cold={30: 1e-3, 360: 9e-3},
                       exponents_full={"kernel_ideal": 1.9})
    res.loop["n20_wall_40s"] = float("nan")
    res.mc["wall_1000"] = 0.7
    res.bounds.update(compiled_ideal_vs_osqp_warm="130 steps", loop_n20_40s="not run: does not settle",
                      mc_1000_wall="C integration | threads")
    return res.evaluate()


def test_targets_are_the_table_rows_in_order():
    assert [t.name for t in TARGETS] == ["compiled_ideal_vs_osqp_warm", "compiled_typical_vs_slsqp",
                                         "k360_compiled", "k_exponent", "loop_n20_40s", "mc_1000_wall",
                                         "emulator_ideal_vs_slsqp"]
    assert {t.section for t in TARGETS} <= set(SECTIONS)


def test_verdicts_ratios_and_the_second_condition():
    t = {d["target"]: d for d in _result().targets}
    assert t["compiled_ideal_vs_osqp_warm"]["value"] == pytest.approx(2.0) and not t["compiled_ideal_vs_osqp_warm"]["met"]
    assert t["compiled_typical_vs_slsqp"]["met"] and t["compiled_typical_vs_slsqp"]["value"] == pytest.approx(0.5)
    # k = 360: 8 ms ≤ 10 ms and 8/9 ≤ 1 × OSQP cold
    assert t["k360_compiled"]["met"] and t["k360_compiled"]["also"][0]["value"] == pytest.approx(8 / 9)
    assert t["k_exponent"]["met"]
    assert t["loop_n20_40s"]["met"] is False and math.isnan(t["loop_n20_40s"]["value"])
    assert not t["mc_1000_wall"]["met"] and t["emulator_ideal_vs_slsqp"]["met"]
    assert measured_text(t["compiled_ideal_vs_osqp_warm"]) == "2 × (0.3 ms)"
    assert measured_text(t["k360_compiled"]) == "8 ms, 0.889 × osqp_cold"
    assert limit_text(t["k360_compiled"]) == "10 ms, 1 ×"
    assert measured_text(t["loop_n20_40s"]) == "—"


def test_second_condition_fails_the_target():
    res = _result()
    res.scaling["osqp_cold"][360] = 4e-3  # 8 ms is within 10 ms but 2 × OSQP cold
    t = {d["target"]: d for d in res.evaluate().targets}
    assert t["k360_compiled"]["met"] is False


def test_quick_and_partial_runs_judge_nothing_they_did_not_run():
    assert all(t["met"] is None for t in _result(quick=True).targets)
    t = {d["target"]: d for d in _result(sections=("paper",)).targets}
    assert t["compiled_ideal_vs_osqp_warm"]["met"] is False
    assert t["mc_1000_wall"]["met"] is None and t["mc_1000_wall"]["bound"] == "section not run"


def test_markdown_rows_give_the_bound_of_a_miss_only():
    md = _result().markdown_targets().splitlines()
    assert len(md) == 2 + len(TARGETS)
    row = {line.split(" | ")[0].lstrip("| "): line for line in md[2:]}
    assert row["compiled, paper QP ideal, along the closed loop's sequence ≤ 1.0 × OSQP warm on the same "
               "sequence"].endswith("| missed | 130 steps |")
    assert "C integration \\| threads" in md[2 + 5]  # a pipe in a bound is escaped
    assert md[2 + 6].endswith("| **met** |  |")
    text = _result().table()
    assert "bound: 130 steps" in text and "MISSED" in text


def test_replace_blocks_keeps_everything_outside_the_markers():
    out = replace_blocks(DOC, {"bench-run": "new run\n", "bench-targets": "| a | b |"})
    assert out == DOC.replace("old run", "new run").replace("| old | table |", "| a | b |")
    assert replace_blocks(out, {"bench-run": "new run"}) == out  # idempotent


@pytest.mark.parametrize("doc, why", [
    (DOC.replace("<!-- bench-run-end -->\n", ""), "bench-run-end --> once, found it 0"),
    (DOC + "<!-- bench-targets-start -->\n", "bench-targets-start --> once, found it 2"),
    (DOC.replace("<!-- bench-run-start -->", "X").replace("<!-- bench-run-end -->", "<!-- bench-run-start -->")
     .replace("X", "<!-- bench-run-end -->"), "comes before"),
])
def test_replace_blocks_refuses_bad_markers(doc, why):
    with pytest.raises(ValueError, match=why):
        replace_blocks(doc, {"bench-run": "x", "bench-targets": "y"}, where="doc.md")


def test_update_doc_writes_a_full_run_and_refuses_others(tmp_path):
    path = tmp_path / "perf.md"
    path.write_text(DOC, encoding="utf-8")
    check_doc(path)
    res = _result()
    update_doc(path, res)
    text = path.read_text(encoding="utf-8")
    assert text.startswith("# Performance\n\nintro text kept\n<!-- bench-run-start -->\n```\n")
    assert res.markdown_targets() in text and text.endswith("<!-- bench-targets-end -->\ntail kept\n")
    for bad, why in ((_result(quick=True), "quick"), (_result(sections=("paper", "mc")), "scaling, loop")):
        with pytest.raises(ValueError, match=why):
            update_doc(path, bad)
    assert path.read_text(encoding="utf-8") == text
    with pytest.raises(ValueError, match="cannot read"):
        check_doc(tmp_path / "missing.md")


def test_cli_refuses_bad_sections_and_a_doc_of_a_partial_run(tmp_path, capsys):
    assert main(["bench", "--sections", "paper,nope"]) == 2
    assert "--sections" in capsys.readouterr().err
    path = tmp_path / "perf.md"
    path.write_text("no markers\n", encoding="utf-8")
    assert main(["bench", "--doc", str(path), "--sections", "mc"]) == 2
    assert "--doc" in capsys.readouterr().err
    assert main(["bench", "--doc", str(path)]) == 2  # refused before the run starts
    assert "bench-run-start" in capsys.readouterr().err


def test_the_performance_document_carries_the_markers():
    import pathlib

    check_doc(pathlib.Path(__file__).parents[2] / "docs" / "performance.md")

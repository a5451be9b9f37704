"""What the figures draw: the closed loop's convergence figure and ``peer --plot``."""

from __future__ import annotations

import os
import shutil

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from pdnn_circuit.loop.cosim import run_closed_loop  # noqa: E402
from pdnn_circuit.loop.trajectory import Circle  # noqa: E402

POSE0 = (2.3, -0.2, 1.5)
TOL = 1e-6


@pytest.fixture
def saved(monkeypatch):
    """Every figure saved while the test runs, by file name (spies on the one writer of
    figures, :func:`pdnn_circuit.core.atomic.atomic_savefig`, and on ``Figure.savefig``)."""
    import pdnn_circuit.core.atomic as atomic

    figs = {}
    real = Figure.savefig
    real_atomic = atomic.atomic_savefig

    def spy(self, fname, *args, **kw):
        if isinstance(fname, (str, os.PathLike)):
            figs[os.path.basename(str(fname))] = self
        return real(self, fname, *args, **kw)

    def spy_atomic(fig, path, **kw):
        figs[os.path.basename(str(path))] = fig
        return real_atomic(fig, path, **kw)

    monkeypatch.setattr(Figure, "savefig", spy)
    monkeypatch.setattr(atomic, "atomic_savefig", spy_atomic)
    return figs


@pytest.fixture(scope="module")
def loop():
    """Two samples of the paper's circle on the ideal circuit (emulator), both recorded."""
    return run_closed_loop(Circle(), duration=0.2, pose0=POSE0, solver="emulator", tol=TOL, keep_transients=2)


def _legend_texts(fig):
    out = [t.get_text() for leg in fig.legends for t in leg.get_texts()]
    for ax in fig.axes:
        if ax.get_legend() is not None:
            out += [t.get_text() for t in ax.get_legend().get_texts()]
    return out


# ----------------------------------------------------------------- convergence figure
def test_convergence_figure_draws_dense_output_log_panel_and_legend(loop, saved, tmp_path):
    """Per shown sample: Δu(t) on a fine grid (many more points than the backend's own
    record), a log-scale panel of ‖d(t) − d*‖ with a fitted line, a legend that explains
    the settle marker."""
    from pdnn_circuit.loop.figures import closed_loop_figures

    paths = closed_loop_figures(loop, tmp_path)
    assert os.path.getsize(paths["convergence"]) > 0
    fig = saved["convergence.png"]
    recs = loop.transients
    assert len(recs) == 2
    nu = 2 * loop.config.Nu
    log_axes = [ax for ax in fig.axes if ax.get_yscale() == "log"]
    lin_axes = [ax for ax in fig.axes if ax.get_yscale() == "linear"]
    assert len(log_axes) == len(recs) and len(lin_axes) == len(recs)
    for ax, rs in zip(lin_axes, recs):
        curves = [ln for ln in ax.get_lines() if len(ln.get_xdata()) > 2]
        assert len(curves) >= nu
        # the dense output, not the backend's step points (about 100 per sample here)
        assert min(len(ln.get_xdata()) for ln in curves[:nu]) >= 5 * len(rs.t)
    for ax in log_axes:
        ys = [np.asarray(ln.get_ydata(), float) for ln in ax.get_lines() if len(ln.get_xdata()) > 2]
        assert len(ys) >= 2  # ‖d − d*‖ and the fitted exponential
        assert all(np.all(y[np.isfinite(y)] > 0) for y in ys)
        assert np.nanmax(ys[0]) / np.nanmin(ys[0]) > 1e3  # the decay spans decades
    texts = _legend_texts(fig)
    assert any("settling time" in t for t in texts), texts
    assert sum("fit" in t and r"\alpha" in t for t in texts) == len(recs), texts
    assert any(r"\Delta u_1(k)" in t for t in texts), texts


def test_convergence_rate_is_fitted_and_consistent(loop):
    """The re-run reproduces the backend's transient (same settling time and quiescence
    rate, to rounding), the fitted rate is positive, follows the tail, and agrees with the
    emulator's ModelRun.convergence_rate (that one fits ‖λḋ‖, which weights the faster
    modes more, so it reads somewhat higher on short transients); d* matches OSQP."""
    from pdnn_circuit.loop.figures import convergence_figure

    fig, data = convergence_figure(loop)
    try:
        for rs, conv in zip(loop.transients, data):
            assert conv is not None
            assert conv.settle_time == pytest.approx(rs.settle_time, rel=1e-9)
            # the backend's rate is fitted where its engine ran (the compiled core's points, in C), the
            # re-run's by numpy's polyfit over the same decay: least squares in another order and
            # conditioning (t ~ 1e-5 s): measured 3e-8 apart
            assert conv.quiescence_rate == pytest.approx(rs.rate, rel=1e-6)
            assert conv.rate > 0
            assert 0.5 <= conv.rate / rs.rate <= 1.25, (conv.rate, rs.rate)
            t0, t1 = conv.fit_window
            sel = (conv.t >= t0) & (conv.t <= t1)
            assert np.count_nonzero(sel) >= 50
            assert np.max(np.abs(np.log(conv.err[sel]) - np.log(conv.fitted(conv.t[sel])))) < 0.5
            assert conv.d_star_settled
            assert conv.digital_gap <= TOL  # ideal board: the circuit's equilibrium is the QP optimum
    finally:
        import matplotlib.pyplot as plt

        plt.close(fig)


def test_dense_output_is_the_circuit_trajectory(loop):
    """Between the ODE's steps the dense output matches runs that stop exactly there."""
    from pdnn_circuit.circuit.convergence import sample_convergence
    from pdnn_circuit.circuit.emulator import program, run_model

    rs = loop.transients[0]
    p = rs.programmed
    conv = sample_convergence(p, settle_hint=rs.settle_time)
    model = program(p.real, p.lvi, p.kappa)
    for j in (7, 33, 150, 400):
        run = run_model(model, tol=p.tol, t_max=float(conv.t[j]), d0=p.d0, stop_on_settle=False)
        assert run.t_reached == pytest.approx(conv.t[j], rel=1e-12)
        scale = np.max(np.abs(conv.d))
        assert np.max(np.abs(conv.d[j] - run.d[0])) <= 1e-5 * scale, j


def test_typical_board_d_star_is_the_circuit_equilibrium():
    """On the non-ideal board d* is the circuit's own equilibrium, off the QP optimum by the
    offsets, and ‖d(t) − d*‖ still decays exponentially to it."""
    from pdnn_circuit.circuit.convergence import sample_convergence

    res = run_closed_loop(Circle(), duration=0.1, pose0=POSE0, solver="emulator", circuit="typical", tol=TOL,
                          keep_transients=1)
    rs = res.transients[0]
    conv = sample_convergence(rs.programmed, qp=rs.qp, settle_hint=rs.settle_time)
    assert conv.digital_gap > 100 * TOL  # biased by the offsets: not a reference for the tail
    assert conv.rate > 0 and conv.err[-1] < 1e-3 * conv.err.max()


@pytest.mark.slow
@pytest.mark.parametrize("circuit", ["ideal", "typical"])
def test_fmu_convergence_figure_matches_its_communication_points(circuit):
    """With the FMU backend the dense curves pass through the FMU's own 2-λ points (on the
    typical board only when the re-run starts from the summer outputs the FMU carried
    over from the previous sample)."""
    if shutil.which("gcc") is None:
        from pdnn_circuit.crosscheck.common import tools_required

        if tools_required():
            pytest.fail("gcc is required (PDNN_REQUIRE_TOOLS=1) but not found")
        pytest.skip("gcc not found: FMUs cannot be built")
    from pdnn_circuit.loop.figures import convergence_figure

    res = run_closed_loop(Circle(), duration=0.3, pose0=POSE0, solver="fmu", circuit=circuit, tol=TOL,
                          keep_transients=3)
    fig, data = convergence_figure(res)
    try:
        assert len(data) == 3
        for rs, conv in zip(res.transients, data):
            assert len(conv.t) >= 20 * len(rs.t)  # the old figure drew only these chords
            dev = np.max(np.abs(conv.at(rs.t) - rs.d))
            assert dev <= 1e-5 * np.max(np.abs(rs.d)), (rs.k, dev)
            assert conv.settle_time == pytest.approx(rs.settle_time, rel=0.03)
        texts = _legend_texts(fig)
        assert any("points the fmu backend recorded" in t for t in texts)
    finally:
        import matplotlib.pyplot as plt

        plt.close(fig)


# ------------------------------------------------------------------------- peer --plot
def _write_qps(folder):
    """Two one-variable QPs: one settles within the budget, one (tiny curvature) does not."""
    from pdnn_circuit import QP

    QP([[1.0]], [-1.0], lb=[-5.0], ub=[5.0]).to_npz(folder / "AFAST.npz")
    QP([[1e-3]], [-1e-3], lb=[-5.0], ub=[5.0]).to_npz(folder / "BSLOW.npz")


def test_peer_plot_draws_lower_bounds_apart_from_measurements(tmp_path, solve_cli, saved):
    _write_qps(tmp_path)
    res = solve_cli(["peer", str(tmp_path), "--t-max", "200", "--no-precondition", "--no-compare",
                     "--plot", str(tmp_path / "p.png")])
    assert res.code == 3, res.err  # BSLOW did not settle
    assert ">2" in res.out  # the table says it is a lower bound ...
    fig = saved["p.png"]
    ax = fig.axes[0]  # settling time / λ
    bars = {c.get_label(): c for c in ax.containers}
    measured = [c for lab, c in bars.items() if "lower bound" not in lab]
    bound = [c for lab, c in bars.items() if "not settled (lower bound)" in lab]
    assert measured and bound  # ... and so does the chart: a series of its own
    heights = lambda c: [p.get_height() for p in c.patches]  # noqa: E731
    # AFAST (x = 0) is a measurement, BSLOW (x = 1) only a lower bound at the budget
    assert any(np.isfinite(heights(c)[0]) and not np.isfinite(heights(c)[1]) for c in measured)
    b = next(c for c in bound if np.isfinite(heights(c)[1]))
    assert not np.isfinite(heights(b)[0]) and heights(b)[1] >= 200  # the circuit time it reached
    assert not b.patches[1].get_fill()  # hollow
    assert all(p.get_fill() for c in measured for p in c.patches)
    texts = _legend_texts(fig)
    assert any("not settled (lower bound)" in t for t in texts), texts

"""Figures of a closed-loop run, after the paper's Figs. 4-15 (matplotlib, Agg)."""

from __future__ import annotations

import os

import numpy as np

__all__ = ["closed_loop_figures", "convergence_figure", "horizon_figure"]


def _plt():
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    return plt


def _path_axes(ax, title: str) -> None:
    """The axes of a path plot: x and y in metres at equal scale, grid, legend, title."""
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(alpha=0.3)
    ax.legend(loc="best")
    ax.set_title(title)


def closed_loop_figures(result, out_dir, prefix="", title="") -> dict:
    """Write path, errors, inputs and (for circuit backends) PDNN-convergence PNGs.

    Returns ``{figure name: path}``. The convergence figure is :func:`convergence_figure`.
    """
    plt = _plt()
    os.makedirs(out_dir, exist_ok=True)
    L = result.log
    t = L["t"]
    paths = {}
    label = title or result.solver

    def save(fig, name, layout=True):
        path = os.path.join(out_dir, f"{prefix}{name}.png")
        if layout:
            fig.tight_layout()
        from pdnn_circuit.core.atomic import atomic_savefig

        atomic_savefig(fig, path, dpi=110)  # a complete PNG or none
        plt.close(fig)
        paths[name] = path

    # path vs reference (paper Figs. 4, 7, 10, 13)
    fig, ax = plt.subplots(figsize=(5.5, 5))
    ax.plot(L["x_r"], L["y_r"], "k--", lw=1.2, label="reference")
    ax.plot(L["x"], L["y"], "C0", lw=1.5, label=f"robot ({label})")
    ax.plot(L["x"][0], L["y"][0], "C0o", ms=5)
    _path_axes(ax, "Tracking path")
    save(fig, "path")

    # tracking errors (Figs. 5, 8, 11, 14)
    fig, ax = plt.subplots(figsize=(6.5, 3.8))
    ax.plot(t, L["x_e"], label="$x_e$ (m)")
    ax.plot(t, L["y_e"], label="$y_e$ (m)")
    ax.plot(t, L["theta_e"], label=r"$\theta_e$ (rad)")
    ax.plot(t, result.position_error(), "k:", label="position error (m)")
    ax.set_xlabel("t (s)")
    ax.grid(alpha=0.3)
    ax.legend(loc="best")
    ax.set_title(f"Tracking errors ({label})")
    save(fig, "errors")

    # control inputs (Figs. 12, 15) and increments (the PDNN outputs of Figs. 6, 9)
    fig, axs = plt.subplots(2, 1, figsize=(6.5, 5), sharex=True)
    axs[0].plot(t, L["v"], label="v (m/s)")
    axs[0].plot(t, L["omega"], label=r"$\omega$ (rad/s)")
    axs[0].legend(loc="best")
    axs[0].grid(alpha=0.3)
    axs[0].set_title(f"Control inputs ({label})")
    axs[1].step(t, L["du1"], where="post", label=r"$\Delta u_1$")
    axs[1].step(t, L["du2"], where="post", label=r"$\Delta u_2$")
    axs[1].set_xlabel("t (s)")
    axs[1].legend(loc="best")
    axs[1].grid(alpha=0.3)
    save(fig, "inputs")

    # convergence of the PDNN during samples (Figs. 6, 9)
    if result.transients:
        fig, _ = convergence_figure(result)
        save(fig, "convergence", layout=False)  # laid out around its legend and caption
    return paths


def horizon_figure(runs: dict, path) -> str:
    """One scenario at several horizons: the robot's paths on the reference (left) and
    the position errors on a log scale (right). ``runs`` maps a label (e.g. ``"N = 10"``)
    to a :class:`~pdnn_circuit.loop.cosim.CosimResult`; returns ``path`` (a PNG)."""
    from pdnn_circuit.core.atomic import atomic_savefig

    plt = _plt()
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.6))
    first = next(iter(runs.values())).log
    ax.plot(first["x_r"], first["y_r"], "k--", lw=1.2, label="reference")
    for i, (label, res) in enumerate(runs.items()):
        L = res.log
        ax.plot(L["x"], L["y"], f"C{i}", lw=1.3, label=label)
        ax.plot(L["x"][0], L["y"][0], f"C{i}o", ms=4)
        # an error below 1e-12 m is drawn there (the log scale has no zero)
        bx.semilogy(L["t"], np.maximum(res.position_error(), 1e-12), f"C{i}", lw=1.3, label=label)
    _path_axes(ax, "Tracking path per horizon")
    bx.set_xlabel("t (s)")
    bx.set_ylabel("position error (m)")
    bx.grid(alpha=0.3, which="both")
    bx.legend(loc="best")
    bx.set_title("Position error per horizon")
    fig.tight_layout()
    path = os.fspath(path)
    atomic_savefig(fig, path, dpi=110)
    plt.close(fig)
    return path


def _du_labels(n):
    """``Δu_1(k), Δu_2(k), Δu_1(k+1), …`` for the ``n`` increments of the QP."""
    out = []
    for i in range(n):
        j, step = i % 2 + 1, i // 2
        out.append(rf"$\Delta u_{j}(k{'+' + str(step) if step else ''})$")
    return out


def convergence_figure(result, *, points: int = 1000):
    """The PDNN's convergence during the recorded samples (paper Figs. 6, 9; Theorem 1).

    One column per recorded sample. Top: the input increments Δu(t) from the circuit's
    dense output (the sample run again on the emulator — same board, programmed QP,
    scale and start as the backend ran — interpolated between the ODE's steps on a grid of
    ``points``), the settling time the backend reported (dotted) and, when the backend is
    not the emulator, the points it recorded itself. Bottom, log scale: ‖d(t) − d*‖₂ with
    d* the same board settled 10⁴ times tighter, and the fitted tail ``c·e^{−αt}``.

    Returns
    -------
    (matplotlib.figure.Figure, list of SampleConvergence or None) — the figure (not saved)
    and, per column, what its panels show (``None`` for a sample the backend gave no
    :class:`~pdnn_circuit.loop.backends.base.Programmed` for: only its recorded points are drawn).
    """
    from matplotlib.lines import Line2D

    from pdnn_circuit.circuit.convergence import RESOLUTION, sample_convergence

    plt = _plt()
    recs = list(result.transients)
    n = len(recs)
    if n == 0:
        raise ValueError("result: no recorded transients (a digital backend, or keep_transients=0)")
    fig, axs = plt.subplots(2, n, figsize=(max(3.3 * n + 0.4, 9.0), 6.6), squeeze=False, sharex="col")
    L = result.log
    nu = 2 * result.config.Nu
    labels = _du_labels(nu)
    colors = [f"C{i % 10}" for i in range(nu)]
    own = result.solver != "emulator"
    data = []
    lam = tol = None
    for j, rs in enumerate(recs):
        top, bot = axs[0][j], axs[1][j]
        conv = None
        if rs.programmed is not None:
            conv = sample_convergence(rs.programmed, qp=rs.qp, settle_hint=rs.settle_time, points=points)
        data.append(conv)
        if conv is not None:
            lam, tol = conv.lam, conv.tol
        scale = conv.lam if conv is not None else (lam or 1e-6)
        if conv is not None:
            x = conv.t / scale
            for i in range(nu):
                top.plot(x, conv.d[:, i], color=colors[i], lw=1.4, label=labels[i])
            shown = np.where(conv.err >= RESOLUTION * conv.tol, conv.err, np.nan)  # the re-run's accuracy
            bot.semilogy(x, shown, color="k", lw=1.4, label=r"$\|d(t) - d^*\|_2$")
            if np.isfinite(conv.rate):
                t0, t1 = conv.fit_window
                tf = np.linspace(0.0, min(conv.t[-1], t1 + 0.25 * (t1 - t0)), 50)
                bot.semilogy(tf / scale, conv.fitted(tf), "--", color="C3", lw=1.2,
                             label=rf"fit $c\,e^{{-\alpha t}}$, $\alpha$ = {conv.rate * scale:.3g}/$\lambda$")
            else:
                bot.plot([], [], " ", label="too few tail points to fit")
            if not conv.d_star_settled:
                bot.plot([], [], " ", label=f"d* not settled to {conv.d_star_tol:g}: approximate")
            if np.isfinite(conv.digital_gap):
                bot.plot([], [], " ", label=rf"$\|u^* - u_{{\mathrm{{{conv.digital_solver}}}}}\|_\infty$ = "
                                            f"{conv.digital_gap:.1e}")
            bot.legend(loc="upper right", fontsize=7.5)
        else:
            bot.text(0.5, 0.5, "no dense output\n(backend did not\nreport its board)", transform=bot.transAxes,
                     ha="center", va="center", fontsize=8)
        if (own or conv is None) and rs.t is not None:
            for i in range(nu):
                top.plot(np.asarray(rs.t) / scale, np.asarray(rs.d)[:, i], "o", ms=2.2, color=colors[i],
                         alpha=0.7, label="_nolegend_")
        st = rs.settle_time
        if np.isfinite(st):
            for ax in (top, bot):
                ax.axvline(st / scale, color="k", ls=":", lw=1)
        verdict = "" if np.isfinite(st) else " — not settled"
        top.set_title(f"sample {rs.k} (t = {L['t'][rs.k]:.1f} s){verdict}", fontsize=9)
        top.grid(alpha=0.3)
        bot.grid(alpha=0.3)
        bot.set_xlabel(r"circuit time $t/\lambda$")
    axs[0][0].set_ylabel(r"PDNN outputs $\Delta u$")
    axs[1][0].set_ylabel(r"$\|d(t) - d^*\|_2$ (problem units)")
    handles = [Line2D([], [], color=colors[i], lw=1.4, label=labels[i]) for i in range(nu)]
    handles.append(Line2D([], [], color="k", ls=":", lw=1,
                          label=f"settling time the {result.solver} backend reported"
                          + (rf" ($\|\lambda\dot d\|_2 \leq$ {tol:g})" if tol is not None else "")))
    if own:
        handles.append(Line2D([], [], color="0.3", marker="o", ls="", ms=3,
                              label=f"points the {result.solver} backend recorded"))
    fig.legend(handles=handles, loc="upper center", ncol=len(handles), fontsize=8.5, frameon=False,
               bbox_to_anchor=(0.5, 1.0))
    lam_txt = f"λ = {lam * 1e6:.3g} µs" if lam is not None else ""
    fig.text(0.5, 0.01,
             f"Solid: dense output of each sample run again on the emulator (same board, QP and start; {lam_txt}).  "
             f"Bottom: distance to d*, the same board settled to 1e-4 × tol (drawn down to {RESOLUTION:g} × tol);\n"
             "dashed: least-squares fit of the tail, Theorem 1's ‖d(t) − d*‖ ≤ c·exp(−αt); "
             "last legend line: gap between the circuit's u* and a digital QP solution.",
             ha="center", va="bottom", fontsize=8)
    w, h = fig.get_size_inches()  # fixed margins in inches (tight_layout is slow on log axes)
    fig.subplots_adjust(left=0.85 / w, right=1 - 0.15 / w, bottom=0.85 / h, top=1 - 0.65 / h,
                        wspace=0.32, hspace=0.12)
    return fig, data

"""Figures of a closed-loop run, after the paper's Figs. 4-15 (matplotlib, Agg)."""

from __future__ import annotations

import os

import numpy as np

__all__ = ["closed_loop_figures"]


def _plt():
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    return plt


def closed_loop_figures(result, out_dir, prefix="", title="") -> dict:
    """Write path, errors, inputs and (for circuit backends) PDNN-convergence PNGs.

    Returns ``{figure name: path}``.
    """
    plt = _plt()
    os.makedirs(out_dir, exist_ok=True)
    L = result.log
    t = L["t"]
    paths = {}
    label = title or result.solver

    def save(fig, name):
        path = os.path.join(out_dir, f"{prefix}{name}.png")
        fig.tight_layout()
        from .atomic import atomic_savefig

        atomic_savefig(fig, path, dpi=110)  # a complete PNG or none
        plt.close(fig)
        paths[name] = path

    # path vs reference (paper Figs. 4, 7, 10, 13)
    fig, ax = plt.subplots(figsize=(5.5, 5))
    ax.plot(L["x_r"], L["y_r"], "k--", lw=1.2, label="reference")
    ax.plot(L["x"], L["y"], "C0", lw=1.5, label=f"robot ({label})")
    ax.plot(L["x"][0], L["y"][0], "C0o", ms=5)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(alpha=0.3)
    ax.legend(loc="best")
    ax.set_title("Tracking path")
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
        n = len(result.transients)
        fig, axs = plt.subplots(1, n, figsize=(3.2 * n, 3.2), squeeze=False)
        for ax, (k, tc, dc) in zip(axs[0], result.transients):
            nu = 2 * result.config.Nu
            ax.plot(tc * 1e6, dc[:, :nu])
            st = L["settle_time_s"][k]
            if np.isfinite(st):
                ax.axvline(st * 1e6, color="k", ls=":", lw=1)
            ax.set_xlabel("circuit time (µs)")
            ax.set_title(f"sample {k} (t = {L['t'][k]:.1f} s)", fontsize=9)
            ax.grid(alpha=0.3)
        axs[0][0].set_ylabel(r"PDNN outputs $\Delta u$")
        save(fig, "convergence")
    return paths

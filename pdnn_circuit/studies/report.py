"""Component counts and operation counts of the PDNN circuit (SPEC §5), paper vs netlist.

For the paper's MPC QP with horizons ``(N, N_u)`` the LVI has ``k = 6N_u + 6N``
neurons and the paper counts (Li et al. 2016, §IV)

* k integrators, k limiters, 2k² multipliers and 5k summers;
* ``7k + 2k²`` operations per evaluation (each multiplier, summer, limiter and
  integrator counted as one operation: 2k² + 5k + k + k);
* against ``N⁴ + N + (6N_u + 6N)N_u² + (7N_u + 6N)³`` for a traditional QP method.

:func:`complexity_report` puts these next to the counts taken from the *built*
netlists (:func:`pdnn_circuit.circuit.netlist.build_netlist`), dense and sparse, for the
paper's circle MPC QP of that size. The netlists' ``operations`` are
:meth:`~pdnn_circuit.circuit.netlist.Netlist.operations`: one per multiplier, limiter and
integrator and ``inputs − 1`` additions per summer, so a dense netlist has
``2k² + 2k(k + 1) + 2k = 4k² + 4k`` of them — more than the paper's ``7k + 2k²``,
which counts a k-input summer as a single operation. ``component_operations`` (one
per component, the paper's convention) is reported too and equals ``7k + 2k²`` for
the dense netlist.
"""

from __future__ import annotations

from dataclasses import dataclass, field

__all__ = ["ComplexityReport", "ComplexitySweep", "complexity_report", "complexity_sweep",
           "paper_counts", "traditional_qp_operations", "parse_range"]

COUNT_KEYS = ("integrators", "limiters", "multipliers", "summers", "operations")


def paper_counts(k: int) -> dict:
    """The paper's counts for k neurons: k, k, 2k², 5k and ``7k + 2k²`` operations."""
    k = int(k)
    return {"integrators": k, "limiters": k, "multipliers": 2 * k * k, "summers": 5 * k,
            "operations": 7 * k + 2 * k * k}


def traditional_qp_operations(N: int, Nu: int) -> int:
    """SPEC §5: ``N⁴ + N + (6N_u + 6N)N_u² + (7N_u + 6N)³``."""
    return N ** 4 + N + (6 * Nu + 6 * N) * Nu ** 2 + (7 * Nu + 6 * N) ** 3


def _netlist_counts(net) -> dict:
    c = dict(net.counts())
    c["operations"] = int(net.operations())
    c["component_operations"] = int(sum(net.counts().values()))
    c["summers_by_role"] = net.summers_by_role()
    return c


def _check_horizons(N, Nu):
    for name, v in (("N", N), ("Nu", Nu)):
        if isinstance(v, bool) or not isinstance(v, int) or v < 1:
            raise ValueError(f"{name}: must be an integer ≥ 1, got {v!r}")
    if Nu > N:
        raise ValueError(f"Nu: control horizon {Nu} exceeds prediction horizon N = {N}")


@dataclass
class ComplexityReport:
    """Counts for one ``(N, N_u)``.

    Attributes
    ----------
    N, Nu : int — prediction and control horizons
    k : int — neurons, ``6N_u + 6N``
    k_netlist : int — neurons of the built LVI (equals ``k`` unless rows were dropped)
    traditional_qp_operations : int — SPEC §5's count for a traditional QP method
    paper, netlist, sparse : dict — ``integrators, limiters, multipliers, summers,
        operations`` (the netlist dicts also carry ``component_operations`` and
        ``summers_by_role``)
    example : str — the MPC example whose QP was built
    """

    N: int
    Nu: int
    k: int
    k_netlist: int
    traditional_qp_operations: int
    paper: dict
    netlist: dict
    sparse: dict
    example: str = "paper-circle"

    @property
    def dense_matches_paper(self) -> bool:
        """True when the dense netlist has exactly the paper's component counts."""
        return all(self.netlist[key] == self.paper[key] for key in COUNT_KEYS[:4])

    def to_dict(self) -> dict:
        return {"N": self.N, "Nu": self.Nu, "k": self.k, "k_netlist": self.k_netlist,
                "traditional_qp_operations": self.traditional_qp_operations,
                "paper": dict(self.paper), "netlist": dict(self.netlist), "sparse": dict(self.sparse),
                "dense_matches_paper": self.dense_matches_paper, "example": self.example}

    def to_markdown(self) -> str:
        """The counts as a Markdown table (the same numbers as :meth:`to_text`)."""
        kn = "" if self.k_netlist == self.k else f" (built LVI: k = {self.k_netlist})"
        lines = [f"PDNN circuit for the MPC QP of {self.example}, N = {self.N}, Nu = {self.Nu}: "
                 f"k = 6Nu + 6N = {self.k}{kn}", "",
                 "| | paper | dense | sparse |", "|---|---:|---:|---:|"]
        for key in COUNT_KEYS:
            lines.append(f"| {key} | {self.paper[key]} | {self.netlist[key]} | {self.sparse[key]} |")
        lines.append(f"| operations (1 per component) | {self.paper['operations']} | "
                     f"{self.netlist['component_operations']} | {self.sparse['component_operations']} |")
        lines += ["", f"Traditional QP operations (SPEC §5): {self.traditional_qp_operations}.", "",
                  "Netlist operations: 1 per multiplier, limiter and integrator, inputs − 1 per summer; "
                  "'1 per component' is the paper's convention."]
        return "\n".join(lines)

    def to_text(self) -> str:
        lines = [f"PDNN circuit for the MPC QP of {self.example}, N = {self.N}, Nu = {self.Nu}: "
                 f"k = 6Nu + 6N = {self.k}" + ("" if self.k_netlist == self.k else
                                               f" (built LVI: k = {self.k_netlist})"),
                 f"{'':<14}{'paper':>12}{'dense':>12}{'sparse':>12}"]
        for key in COUNT_KEYS:
            lines.append(f"{key:<14}{self.paper[key]:>12}{self.netlist[key]:>12}{self.sparse[key]:>12}")
        lines.append(f"{'(1 op/comp.)':<14}{self.paper['operations']:>12}"
                     f"{self.netlist['component_operations']:>12}{self.sparse['component_operations']:>12}")
        lines.append(f"traditional QP operations (SPEC §5): {self.traditional_qp_operations}")
        lines.append("netlist operations: 1 per multiplier/limiter/integrator, inputs−1 per summer; "
                     "'1 op/comp.' is the paper's convention")
        return "\n".join(lines)


def complexity_report(N: int = 3, Nu: int = 2, *, example: str = "paper-circle") -> ComplexityReport:
    """Paper counts, traditional-QP count and built-netlist counts for ``(N, N_u)``.

    Parameters
    ----------
    N, Nu : int — horizons, ``N ≥ N_u ≥ 1``
    example : str — MPC example (:func:`pdnn_circuit.loop.examples.mpc_example`) whose QP,
        rebuilt with these horizons (other MPC parameters as in the example), gives the
        LVI and hence the sparsity pattern of the sparse netlist

    Examples
    --------
    >>> r = complexity_report(3, 2)
    >>> r.k, r.paper["multipliers"], r.netlist["summers"]
    (30, 1800, 150)
    """
    from dataclasses import replace

    from pdnn_circuit.loop.examples import mpc_example
    from pdnn_circuit.loop.mpc import PAPER_CIRCLE, PAPER_LANE_CHANGE, structural_pattern
    from pdnn_circuit.circuit.netlist import build_netlist

    _check_horizons(N, Nu)
    base = PAPER_LANE_CHANGE if example == "paper-lane-change" else PAPER_CIRCLE
    prob = mpc_example(example, replace(base, N=N, Nu=Nu))
    lvi = prob.qp.to_lvi()
    k = 6 * Nu + 6 * N
    dense = build_netlist(lvi, sparse=False)
    sparse = build_netlist(lvi, sparse=True, pattern=structural_pattern(prob.config))
    return ComplexityReport(N=N, Nu=Nu, k=k, k_netlist=lvi.k,
                            traditional_qp_operations=traditional_qp_operations(N, Nu),
                            paper=paper_counts(k), netlist=_netlist_counts(dense),
                            sparse=_netlist_counts(sparse), example=example)


def parse_range(text: str) -> tuple:
    """``"3:30"`` → ``(3, 30)`` (inclusive); raises ``ValueError`` naming ``--sweep``."""
    try:
        a, b = (int(x) for x in str(text).split(":"))
    except ValueError:
        raise ValueError(f"--sweep: expected N_MIN:N_MAX (integers), got {text!r}") from None
    if not 1 <= a <= b:
        raise ValueError(f"--sweep: need 1 ≤ N_MIN ≤ N_MAX, got {text!r}")
    return a, b


@dataclass
class ComplexitySweep:
    """Reports over a range of prediction horizons (``N_u`` fixed, clipped to ≤ N)."""

    reports: list = field(default_factory=list)

    def rows(self) -> list:
        out = []
        for r in self.reports:
            out.append({"N": r.N, "Nu": r.Nu, "k": r.k,
                        "paper_multipliers": r.paper["multipliers"], "dense_multipliers": r.netlist["multipliers"],
                        "sparse_multipliers": r.sparse["multipliers"],
                        "paper_summers": r.paper["summers"], "dense_summers": r.netlist["summers"],
                        "sparse_summers": r.sparse["summers"],
                        "paper_operations": r.paper["operations"], "dense_operations": r.netlist["operations"],
                        "sparse_operations": r.sparse["operations"],
                        "traditional_qp_operations": r.traditional_qp_operations})
        return out

    def to_dict(self) -> dict:
        return {"sweep": [r.to_dict() for r in self.reports], "table": self.rows()}

    def to_markdown(self) -> str:
        head = ("| N | Nu | k | multipliers paper = dense | sparse | summers dense | sparse | "
                "operations paper | dense | sparse | traditional QP |")
        lines = [head, "|" + "---:|" * 11]
        for row in self.rows():
            lines.append(f"| {row['N']} | {row['Nu']} | {row['k']} | {row['dense_multipliers']} | "
                         f"{row['sparse_multipliers']} | {row['dense_summers']} | {row['sparse_summers']} | "
                         f"{row['paper_operations']} | {row['dense_operations']} | {row['sparse_operations']} | "
                         f"{row['traditional_qp_operations']} |")
        return "\n".join(lines)

    def to_text(self) -> str:
        cols = ("N", "Nu", "k", "dense_multipliers", "sparse_multipliers", "dense_summers", "sparse_summers",
                "paper_operations", "dense_operations", "sparse_operations", "traditional_qp_operations")
        short = ("N", "Nu", "k", "mul dense", "mul sparse", "sum dense", "sum sparse", "ops paper",
                 "ops dense", "ops sparse", "ops trad. QP")
        w = [max(len(s), 6) + 1 for s in short]
        lines = ["".join(f"{s:>{wi}}" for s, wi in zip(short, w))]
        for row in self.rows():
            lines.append("".join(f"{row[c]:>{wi}}" for c, wi in zip(cols, w)))
        return "\n".join(lines)

    def plot(self, path) -> None:
        """Log-log plot of multipliers and operations vs k (paper, dense, sparse, traditional QP)."""
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        rows = self.rows()
        k = [r["k"] for r in rows]
        fig, axes = plt.subplots(1, 2, figsize=(10, 4))
        ax = axes[0]
        ax.loglog(k, [r["paper_multipliers"] for r in rows], "k-", label="paper 2k²")
        ax.loglog(k, [r["dense_multipliers"] for r in rows], "o", mfc="none", label="dense netlist")
        ax.loglog(k, [r["sparse_multipliers"] for r in rows], "s-", ms=4, label="sparse netlist")
        ax.set_xlabel("neurons k = 6Nu + 6N")
        ax.set_ylabel("multipliers")
        ax.set_title("multipliers")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
        ax = axes[1]
        ax.loglog(k, [r["paper_operations"] for r in rows], "k-", label="paper 7k + 2k²")
        ax.loglog(k, [r["dense_operations"] for r in rows], "o", mfc="none", label="dense netlist")
        ax.loglog(k, [r["sparse_operations"] for r in rows], "s-", ms=4, label="sparse netlist")
        ax.loglog(k, [r["traditional_qp_operations"] for r in rows], "r--", label="traditional QP (SPEC §5)")
        ax.set_xlabel("neurons k = 6Nu + 6N")
        ax.set_ylabel("operations per evaluation")
        ax.set_title("operations")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
        Nu = sorted({r["Nu"] for r in rows})
        fig.suptitle(f"PDNN circuit size, N = {rows[0]['N']}…{rows[-1]['N']}, Nu = "
                     f"{', '.join(map(str, Nu))} (clipped to ≤ N)")
        fig.tight_layout()
        from pdnn_circuit.core.atomic import atomic_savefig

        atomic_savefig(fig, path, dpi=120)  # a complete PNG or none
        plt.close(fig)


def complexity_sweep(N_min: int, N_max: int, Nu: int = 2, *, example: str = "paper-circle") -> ComplexitySweep:
    """:func:`complexity_report` for ``N = N_min … N_max`` with ``N_u = min(Nu, N)``."""
    if not 1 <= N_min <= N_max:
        raise ValueError(f"sweep: need 1 ≤ N_min ≤ N_max, got {N_min}:{N_max}")
    return ComplexitySweep([complexity_report(N, min(Nu, N), example=example) for N in range(N_min, N_max + 1)])

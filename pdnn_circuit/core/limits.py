"""Work limits: inputs that would exhaust memory or run without end are refused up front.

Every limit is a named constant below. The environment variable ``PDNN_LIMIT_<NAME>``
overrides it for one run, e.g. ``PDNN_LIMIT_MAX_K=5000 pdnn-circuit solve big.npz``.
An input above a limit raises :class:`LimitError` (a ``ValueError``; exit code 2 on the
command line) whose message names the input, the limit and the variable that raises it.

======================  =========  ==========================================================
name                    default    what it bounds
======================  =========  ==========================================================
``MAX_K``               2000       neurons k = n + m + meq of a QP (the circuit's k×k weights)
``MAX_REPORT_K``        800        k of a netlist that ``report`` builds component by component
``MAX_SWEEP``           100        horizons N in one ``report --sweep``
``MAX_SAMPLES``         100000     Monte Carlo instances (``montecarlo --samples``)
``MAX_CHUNK``           10000      instances in one batched transient (``--chunk``)
``MAX_BOARDS``          10000      closed-loop Monte Carlo boards (``montecarlo --boards``)
``MAX_COSIM_SAMPLES``   100000     closed-loop samples, duration / τ (``cosim --duration``)
``MAX_T_LAMBDA``        1e7        circuit time of one run in units of λ (``--t-end``, ``--t-max``)
======================  =========  ==========================================================

``MAX_K`` also bounds the QPs of MPC horizons: the paper's MPC QP with horizons
(N, N_u) has at most k = 6N + 6N_u neurons.
"""

from __future__ import annotations

import math
import os

__all__ = ["LimitError", "LIMITS", "MAX_K", "MAX_REPORT_K", "MAX_SWEEP", "MAX_SAMPLES", "MAX_CHUNK",
           "MAX_BOARDS", "MAX_COSIM_SAMPLES", "MAX_T_LAMBDA", "get", "check", "mpc_k", "env_name", "help_text"]

MAX_K = 2000
MAX_REPORT_K = 800
MAX_SWEEP = 100
MAX_SAMPLES = 100_000
MAX_CHUNK = 10_000
MAX_BOARDS = 10_000
MAX_COSIM_SAMPLES = 100_000
MAX_T_LAMBDA = 1e7

LIMITS = {
    "MAX_K": (MAX_K, "neurons k = n + m + meq of a QP"),
    "MAX_REPORT_K": (MAX_REPORT_K, "neurons of a netlist built by report"),
    "MAX_SWEEP": (MAX_SWEEP, "horizons in one report --sweep"),
    "MAX_SAMPLES": (MAX_SAMPLES, "Monte Carlo instances"),
    "MAX_CHUNK": (MAX_CHUNK, "instances per batched transient"),
    "MAX_BOARDS": (MAX_BOARDS, "closed-loop Monte Carlo boards"),
    "MAX_COSIM_SAMPLES": (MAX_COSIM_SAMPLES, "closed-loop samples (duration / tau)"),
    "MAX_T_LAMBDA": (MAX_T_LAMBDA, "circuit time of one run, in units of lambda"),
}
"""Name → (default, what it bounds)."""

_PREFIX = "PDNN_LIMIT_"


class LimitError(ValueError):
    """An input exceeds one of the work limits (a ``ValueError``: exit 2 on the command line)."""


def env_name(name: str) -> str:
    """The environment variable that overrides limit ``name`` (``PDNN_LIMIT_MAX_K``)."""
    return _PREFIX + name


def get(name: str):
    """The value of limit ``name``: ``PDNN_LIMIT_<name>`` if set, else the default.

    Raises ``ValueError`` naming the variable when it is set to something that is not a
    positive number (an integer for the integer limits).
    """
    if name not in LIMITS:
        raise KeyError(f"unknown limit {name!r} (limits: {', '.join(LIMITS)})")
    default = LIMITS[name][0]
    text = os.environ.get(env_name(name))
    if text is None or not text.strip():
        return default
    try:
        v = float(text)
    except ValueError:
        v = float("nan")
    if not (v > 0) or math.isinf(v) or (isinstance(default, int) and v != int(v)):
        kind = "an integer ≥ 1" if isinstance(default, int) else "a finite number > 0"
        raise ValueError(f"{env_name(name)}: must be {kind}, got {text!r}")
    return int(v) if isinstance(default, int) else v


def check(name: str, value, what: str, *, unit: str = "") -> None:
    """Raise :class:`LimitError` when ``value`` exceeds limit ``name``.

    Parameters
    ----------
    name : str — a key of :data:`LIMITS`
    value : int or float — the amount the input asks for (NaN counts as too large)
    what : str — the input as the user gave it, e.g. ``"--samples 10000000"`` or
        ``"report --N 100000: k = 600012"``; it starts the message
    unit : str — appended to the numbers in the message (e.g. ``" λ"``)
    """
    limit = get(name)
    if not (value <= limit):
        raise LimitError(f"{what} exceeds the limit {name} = {limit:g}{unit} ({LIMITS[name][1]}); "
                         f"raise it with the environment variable {env_name(name)}=<value>")


def mpc_k(N: int, Nu: int) -> int:
    """Upper bound of the neurons of the paper's MPC QP with horizons (N, N_u): 6N + 6N_u."""
    return 6 * int(N) + 6 * int(Nu)


def help_text() -> str:
    """One line per limit, for ``--help``."""
    lines = [f"  {name:<18} {get(name):>9g}  {desc}" for name, (_, desc) in LIMITS.items()]
    return "\n".join(lines)

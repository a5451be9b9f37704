"""How infinity is written outside Python: one threshold, one rule, one renderer per target.

Thresholds of the dual bounds, and the ideal values of a circuit specification (DC gain,
slew rate, GBW, rails), are ``±inf`` in Python. The exported artefacts have no infinity,
so every renderer follows one rule:

    **a value with** ``|x| ≥ BIG`` **is infinite** (``BIG = 1e30``),

and :func:`render_number` writes a number for a target:

=============  ===========================================================================
target         finite ``x``                    infinite (``|x| ≥ BIG``)
=============  ===========================================================================
``"c"``        ``repr(x)``                     ``1e+30`` / ``-1e+30`` (C sources, FMU XML)
``"modelica"`` ``%.17g``                       ``1e+300`` / ``-1e+300`` (:data:`MODELICA_BIG`)
``"spice"``    ``%.17g`` (``0`` for ±0)        refused (``ValueError``): a deck leaves an
                                               infinite element out instead
=============  ===========================================================================

Modelica writes ±∞ as ±1e300, the value the hand-written package
``pdnn_circuit/modelica/PDNNCircuit`` uses for its ideal defaults and tests against
(``uMin > -1e299``): it leaves every result of those models unchanged in floating
point. It is still infinite by the rule above. NaN is refused by every target.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["BIG", "MODELICA_BIG", "TARGETS", "is_infinite", "clip_big", "render_number",
           "render_numbers_c"]

BIG = 1e30
"""``|x| ≥ BIG`` means infinite — in the C core, the FMU's inputs and parameters, and
every renderer."""

MODELICA_BIG = 1e300
"""The number a Modelica model writes for ∞ (the ``PDNNCircuit`` package's literal)."""

TARGETS = ("c", "modelica", "spice")
"""The targets of :func:`render_number`."""

_C_INF = ("1e+30", "-1e+30")
_MODELICA_INF = (repr(MODELICA_BIG), repr(-MODELICA_BIG))


def is_infinite(x) -> bool:
    """Whether ``x`` counts as infinite: ``|x| ≥ BIG`` (``inf`` included)."""
    return abs(float(x)) >= BIG


def clip_big(x):
    """``x`` with infinite values (``±inf``, ``|x| ≥ BIG``) replaced by ``±BIG``
    (the C core's and the FMU's stand-in); NaN stays NaN. Scalars give a float."""
    if np.ndim(x) == 0:
        return min(max(float(x), -BIG), BIG)
    return np.clip(np.asarray(x, dtype=float), -BIG, BIG)


def render_number(x, target: str) -> str:
    """The text of the number ``x`` in a generated file for ``target`` (see the module table).

    Parameters
    ----------
    x : float
    target : str — ``"c"``, ``"modelica"`` or ``"spice"``

    Returns
    -------
    str

    Raises
    ------
    ValueError — ``x`` is NaN, or infinite for ``"spice"``, or ``target`` is unknown.
    """
    x = float(x)
    if target not in TARGETS:
        raise ValueError(f"target: expected one of {', '.join(TARGETS)}, got {target!r}")
    if math.isnan(x):
        raise ValueError(f"{target}: cannot export NaN")
    big = abs(x) >= BIG
    if target == "c":
        return (_C_INF[0] if x > 0 else _C_INF[1]) if big else repr(x)
    if target == "modelica":
        return (_MODELICA_INF[0] if x > 0 else _MODELICA_INF[1]) if big else "%.17g" % x
    if big:
        raise ValueError(f"spice: cannot write the infinite value {x!r} (|x| >= {BIG:g})")
    return "0" if x == 0.0 else "%.17g" % x


def render_numbers_c(values) -> list:
    """:func:`render_number` ``(x, "c")`` of every element of ``values``, on Python floats
    (fast for the k × k tables of a large board)."""
    vals = np.asarray(values, dtype=float).reshape(-1)
    if np.isnan(vals).any():
        raise ValueError("c: cannot export NaN")
    hi, lo = _C_INF
    return [hi if x >= BIG else lo if x <= -BIG else repr(x) for x in vals.tolist()]


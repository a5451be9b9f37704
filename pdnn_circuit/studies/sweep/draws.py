"""The ``[random]`` draws of a sweep: the distributions and one draw of a key.

Distributions: ``{uniform = [lo, hi]}``, ``{loguniform = [lo, hi]}``,
``{normal = [mean, std]}``, ``{integers = [lo, hi]}`` (``lo ≤ x < hi``),
``{choice = [a, b, …]}`` and ``{draw = start}`` (``start + draw``: e.g. one board per
draw). Draw ``i`` of key ``K`` comes from its own generator
``default_rng([seed, crc32(K), i])``, so it does not depend on ``n``, on the other keys
or on the grid: every grid point sees the same draws (common random numbers), and a
study extended from 100 to 1000 draws keeps its first 100 cells.
"""

from __future__ import annotations

import copy
import math
import zlib

import numpy as np

__all__ = ["DISTRIBUTIONS", "parse_distribution", "draw_value", "number"]

DISTRIBUTIONS = ("uniform", "loguniform", "normal", "integers", "choice", "draw")
"""The ``[random]`` distributions (see the module docstring)."""


def number(where, v, *, integer=False, positive=False):
    """``v`` if it is a finite number (an integer with ``integer``, > 0 with ``positive``);
    else ``ValueError`` naming ``where``."""
    if isinstance(v, bool) or not isinstance(v, (int, float)) or (integer and not isinstance(v, int)):
        raise ValueError(f"{where}: must be {'an integer' if integer else 'a number'}, got {v!r}")
    if not math.isfinite(v):
        raise ValueError(f"{where}: must be finite, got {v!r}")
    if positive and not v > 0:
        raise ValueError(f"{where}: must be > 0, got {v!r}")
    return v


def parse_distribution(where: str, spec):
    """``(name, arguments)`` of a ``[random]`` entry such as ``{uniform = [0.0, 0.02]}``,
    validated (``ValueError`` names ``where``)."""
    if not isinstance(spec, dict) or len(spec) != 1:
        raise ValueError(f"{where}: expected one distribution as an inline table, e.g. {{uniform = [0.0, 0.02]}} "
                         f"(one of {', '.join(DISTRIBUTIONS)}), got {spec!r}")
    (name, args), = spec.items()
    if name not in DISTRIBUTIONS:
        raise ValueError(f"{where}: unknown distribution {name!r} (choose from {', '.join(DISTRIBUTIONS)})")
    if name == "draw":
        number(f"{where}.draw", args, integer=True)
        if args < 0:
            raise ValueError(f"{where}.draw: the first value must be ≥ 0, got {args!r}")
        return name, args
    if name == "choice":
        if not isinstance(args, list) or not args:
            raise ValueError(f"{where}.choice: must be a non-empty list of values, got {args!r}")
        return name, list(args)
    if not isinstance(args, list) or len(args) != 2:
        raise ValueError(f"{where}.{name}: must be a list of two numbers, got {args!r}")
    a, b = (number(f"{where}.{name}", x, integer=name == "integers") for x in args)
    if name == "normal":
        if not b > 0:
            raise ValueError(f"{where}.normal: the standard deviation must be > 0, got {b!r}")
    elif not a < b:
        raise ValueError(f"{where}.{name}: need low < high, got [{a!r}, {b!r}]")
    if name == "loguniform" and not a > 0:
        raise ValueError(f"{where}.loguniform: the bounds must be > 0, got [{a!r}, {b!r}]")
    return name, [a, b]


def draw_value(seed: int, key: str, i: int, dist):
    """Draw ``i`` of ``key`` from ``dist`` (a :func:`parse_distribution` result) under
    ``seed`` (see the module docstring)."""
    name, args = dist
    if name == "draw":
        return int(args) + i
    rng = np.random.default_rng([int(seed), zlib.crc32(key.encode()), int(i)])
    if name == "uniform":
        return float(rng.uniform(args[0], args[1]))
    if name == "loguniform":
        return float(math.exp(rng.uniform(math.log(args[0]), math.log(args[1]))))
    if name == "normal":
        return float(rng.normal(args[0], args[1]))
    if name == "integers":
        return int(rng.integers(args[0], args[1]))
    return copy.deepcopy(args[int(rng.integers(len(args)))])  # choice

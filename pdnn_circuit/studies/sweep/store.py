"""The cell store of a sweep: one JSON file per cell under ``OUT/cells/``, keyed by its hash.

A cell's file ``OUT/cells/ab/<hash>.json`` holds the hash of its specification
(:func:`~pdnn_circuit.studies.sweep.plan.cell_hash`), the format, its whole scenario and
its row of figures. A file that cannot be read or does not hold its hash is not a stored
cell (it is computed again).
"""

from __future__ import annotations

import json
import os

from pdnn_circuit.studies.sweep.plan import FORMAT

__all__ = ["cell_path", "load_cell", "store_cell"]


def cell_path(out, h) -> str:
    """The file of the cell of hash ``h`` in the folder ``out``."""
    return os.path.join(out, "cells", h[:2], f"{h}.json")


def load_cell(out, h):
    """The stored figures (a dict) of the cell of hash ``h`` in ``out``, or None."""
    path = cell_path(out, h)
    try:
        with open(path, encoding="utf-8") as fh:
            data = json.load(fh)
    except (OSError, ValueError):
        return None
    if not isinstance(data, dict) or data.get("hash") != h or not isinstance(data.get("row"), dict):
        return None
    return data["row"]


def store_cell(out, cell, row) -> None:
    """Store ``row``, the figures of ``cell``, in ``out`` (atomic write)."""
    from pdnn_circuit.core.atomic import atomic_write

    path = cell_path(out, cell.hash)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with atomic_write(path) as fh:
        json.dump({"hash": cell.hash, "format": FORMAT, "scenario": cell.scenario, "row": row}, fh,
                  allow_nan=True, sort_keys=True)

"""The binary formats the C core reads: the FMU's board resource and the FMU state's header.

One definition each; :mod:`pdnn_circuit.native.constants` renders the numbers and the field
order into ``pdnn_constants.h`` for the C reader (``board.c``, ``model.c``).

The board resource (``resources/board.bin`` of an FMU) carries what the compiled core needs
to know of one board: its sizes, structure (multiplier masks, which neurons have Σ1 / Σ4,
summer input counts), the unit draws ξ of board 0 and the start values of the inputs and
parameters. Little-endian throughout:

* a header of :data:`BOARD_HEADER` fields (``uint32`` / ``int32`` / ``uint64``, in this order,
  :data:`BOARD_HEADER_BYTES` bytes): magic, version, header size, k, n, seed, number of
  parameters, of summer roles, 1 (the start values are the board's), 0, number of draws per
  board, total file size;
* the arrays of :data:`BOARD_FIELDS` in this order, float64 (``"f8"``) or uint8 (``"u1"``),
  sized by k (and the counts of the header);
* the CRC-32 (zlib's, polynomial :data:`CRC32_POLY` reflected) of everything before it,
  ``uint32``, padded to 8 bytes with zeros.

The C reader refuses a file whose magic, version, sizes, length or checksum do not match.
"""

from __future__ import annotations

import struct
import zlib

import numpy as np

__all__ = ["BOARD_NAME", "BOARD_MAGIC", "BOARD_VERSION", "BOARD_HEADER", "BOARD_HEADER_BYTES", "BOARD_FIELDS",
           "CRC32_POLY", "TOKEN_GROUPS", "TOKEN_CRC_GROUP", "TOKEN_BUILD_GROUPS", "STATE_MAGIC", "STATE_VERSION", "board_bytes", "board_crc", "read_board",
           "field_count"]

BOARD_NAME = "board.bin"
"""File name of the board resource in the FMU's ``resources/``."""
BOARD_MAGIC = 0x424E4450
"""``b"PDNB"`` read as a little-endian uint32."""
BOARD_VERSION = 1
"""Version of the board resource's layout."""
BOARD_HEADER = (("magic", "I"), ("version", "I"), ("header_bytes", "I"), ("k", "I"), ("n", "I"), ("seed", "i"),
                ("npar", "I"), ("nroles", "I"), ("has_start", "I"), ("reserved", "I"), ("nxi", "Q"),
                ("total_bytes", "Q"))
"""The header's fields and their ``struct`` codes, in file order."""
BOARD_HEADER_BYTES = struct.calcsize("<" + "".join(c for _, c in BOARD_HEADER))
BOARD_FIELDS = (("n_inputs", "f8", "nroles*k"), ("xi", "f8", "nxi"), ("M0", "f8", "k*k"), ("p0", "f8", "k"),
                ("lo0", "f8", "k"), ("hi0", "f8", "k"), ("par0", "f8", "npar"), ("maskA", "u1", "k*k"),
                ("maskB", "u1", "k*k"), ("hasMd", "u1", "k"), ("hasMTe", "u1", "k"))
"""The arrays after the header: name (``PdnnBoard``'s field), element type, count."""
CRC32_POLY = 0xEDB88320
"""The reflected CRC-32 polynomial of the board resource's checksum (``zlib.crc32``)."""
TOKEN_GROUPS = (8, 4, 4, 4, 12)
"""An FMU's token (FMI 2 GUID, FMI 3 instantiationToken): groups of lowercase hexadecimal
digits, between braces and separated by dashes (the form of a UUID)."""
TOKEN_CRC_GROUP = 0
"""The group holding the CRC-32 of the FMU's board resource."""
TOKEN_BUILD_GROUPS = (1, 2)
"""The consecutive groups holding the build id (``PDNN_BUILD_ID``, their digits joined)."""
STATE_MAGIC = 0x534E4450
"""``b"PDNS"``: the first word of an FMU state (``PdnnStateHeader.magic``)."""
STATE_VERSION = 4
"""Version of the FMU state's layout (4: heap arrays saved one part after the other)."""


def field_count(expr: str, sizes: dict) -> int:
    """The number of elements of a :data:`BOARD_FIELDS` count expression (``"k*k"``, ``"nroles*k"``, …)."""
    out = 1
    for factor in expr.split("*"):
        out *= int(sizes[factor])
    return out


def _layout(sizes: dict):
    at = BOARD_HEADER_BYTES
    out = []
    for name, dtype, expr in BOARD_FIELDS:
        n = field_count(expr, sizes)
        out.append((name, dtype, at, n))
        at += n * np.dtype(dtype).itemsize
    return out, at


def board_bytes(*, k, n, seed, xi, M0, p0, lo0, hi0, par0, maskA, maskB, hasMd, hasMTe, n_inputs) -> bytes:
    """The board resource of these arrays (see the module's description).

    Parameters
    ----------
    k, n : int — neurons, primal variables; seed : int — the board's seed (-1: none)
    xi : array — board 0's unit draws, flat in ``PdnnXi`` order; M0 (k × k), p0, lo0, hi0 (k):
        start values of the inputs (infinite thresholds as ±1e30); par0 : parameters' start
        values; maskA, maskB (k × k), hasMd, hasMTe (k): 0/1; n_inputs (roles × k)
    """
    arrays = {"xi": xi, "M0": M0, "p0": p0, "lo0": lo0, "hi0": hi0, "par0": par0, "maskA": maskA, "maskB": maskB,
              "hasMd": hasMd, "hasMTe": hasMTe, "n_inputs": n_inputs}
    n_inputs = np.asarray(n_inputs)
    sizes = {"k": int(k), "n": int(n), "npar": int(np.size(par0)), "nroles": int(n_inputs.size // k),
             "nxi": int(np.size(xi))}
    layout, end = _layout(sizes)
    total = end + 8
    head = {"magic": BOARD_MAGIC, "version": BOARD_VERSION, "header_bytes": BOARD_HEADER_BYTES, "seed": int(seed),
            "has_start": 1, "reserved": 0, "total_bytes": total, **sizes}
    parts = [struct.pack("<" + "".join(c for _, c in BOARD_HEADER), *(head[name] for name, _ in BOARD_HEADER))]
    for name, dtype, _, count in layout:
        a = np.ascontiguousarray(np.asarray(arrays[name]).reshape(-1), dtype="<" + dtype if dtype != "u1" else "u1")
        if a.size != count:
            raise ValueError(f"{name}: {a.size} values, the board of k = {k} needs {count}")
        parts.append(a.tobytes())
    body = b"".join(parts)
    return body + struct.pack("<II", zlib.crc32(body) & 0xFFFFFFFF, 0)


def board_crc(data: bytes) -> int:
    """The CRC-32 a board resource carries (that of its bytes before it)."""
    return struct.unpack_from("<I", data, len(data) - 8)[0]


def read_board(data: bytes) -> dict:
    """The header values and arrays of a board resource (the C reader's checks, in Python).

    Raises
    ------
    ValueError — a file that is not a board resource of this version, truncated or corrupted
    """
    fmt = "<" + "".join(c for _, c in BOARD_HEADER)
    if len(data) < BOARD_HEADER_BYTES + 8:
        raise ValueError(f"board resource: {len(data)} bytes, shorter than its header")
    head = dict(zip((name for name, _ in BOARD_HEADER), struct.unpack_from(fmt, data)))
    if head["magic"] != BOARD_MAGIC or head["version"] != BOARD_VERSION:
        raise ValueError(f"board resource: magic {head['magic']:#x} version {head['version']}, expected "
                         f"{BOARD_MAGIC:#x} version {BOARD_VERSION}")
    layout, end = _layout(head)
    if head["total_bytes"] != end + 8 or len(data) != end + 8:
        raise ValueError(f"board resource: {len(data)} bytes, its header says {head['total_bytes']} and its sizes "
                         f"{end + 8}")
    if struct.unpack_from("<I", data, end)[0] != zlib.crc32(data[:end]) & 0xFFFFFFFF:
        raise ValueError("board resource: its CRC-32 does not match (corrupted)")
    out = dict(head)
    for name, dtype, at, count in layout:
        out[name] = np.frombuffer(data, dtype="<" + dtype if dtype != "u1" else "u1", count=count, offset=at)
    return out

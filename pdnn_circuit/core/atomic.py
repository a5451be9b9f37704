"""Atomic file outputs: write to a temporary name in the same folder, then rename.

Every file the command line writes goes through this module, so an interrupted run
(Ctrl-C, an error half-way) leaves the previous complete file, or nothing, at the
target path, never a partial one, and no temporary file behind. The temporary name is
hidden and marked (``.<name>.<random>.part``) and lives in the target's folder, so the
final :func:`os.replace` is a rename within one file system (atomic on POSIX and on
Windows). A process killed outright (SIGKILL, power loss) can still leave a ``.part``
file, never a partial target.

* :func:`atomic_write` — a context manager yielding an open file object;
* :func:`atomic_savefig` — ``fig.savefig`` through :func:`atomic_write`;
* :func:`out_file` / :func:`out_dir` — the one rule for ``-o`` / ``--out`` / ``--plot``
  paths: the folder that holds an output must exist, except that the last level of an
  output folder is created (see the functions).

Example
-------
>>> import os, tempfile
>>> from pdnn_circuit.atomic import atomic_write
>>> path = os.path.join(tempfile.mkdtemp(), "out.txt")
>>> with atomic_write(path) as fh:
...     _ = fh.write("complete\\n")
>>> open(path).read()
'complete\\n'
"""

from __future__ import annotations

import contextlib
import os
import tempfile

__all__ = ["atomic_write", "atomic_savefig", "discard", "out_file", "out_dir"]

_MODES = ("w", "wt", "wb")


def _umask() -> int:
    """The process umask, read without changing it where the system allows."""
    try:
        with open("/proc/self/status") as fh:
            for line in fh:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    except (OSError, ValueError, IndexError):
        pass
    mask = os.umask(0o022)  # no thread-safe reader elsewhere: set and restore at once
    os.umask(mask)
    return mask


@contextlib.contextmanager
def atomic_write(path, mode: str = "w", *, encoding: str | None = "utf-8", newline: str | None = None,
                 private: bool = False):
    """Open a temporary file beside ``path``; on a clean exit, rename it to ``path``.

    Parameters
    ----------
    path : str or PathLike — the file to write (its folder must exist)
    mode : ``"w"`` (text, the default) or ``"wb"`` (binary)
    encoding : str — text encoding (text mode only; default UTF-8)
    newline : str, optional — as for :func:`open` (``""`` for the csv module)
    private : bool — keep the file readable and writable by its owner only (0600)

    Yields
    ------
    file object — write the complete content to it

    Notes
    -----
    The content is flushed and ``fsync``-ed before the rename, so the target is always
    either its previous content or the complete new one. If the body raises anything,
    ``KeyboardInterrupt`` included, the temporary file is removed and the target is left
    as it was. A replaced file keeps its permissions; a new one gets those a plain
    :func:`open` would give it (``0o666`` less the umask), or 0600 with ``private``. A
    symbolic link at ``path`` is replaced by the file, not written through.
    """
    if mode not in _MODES:
        raise ValueError(f"mode: must be one of {', '.join(_MODES)}, got {mode!r}")
    path = os.fspath(path)
    folder, name = os.path.split(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix=f".{name}.", suffix=".part", dir=folder)
    try:
        if not private and hasattr(os, "fchmod"):
            try:  # a replaced file keeps its permissions; a new one gets those of open()
                perms = os.stat(path).st_mode & 0o7777
            except OSError:
                perms = 0o666 & ~_umask()
            os.fchmod(fd, perms)
        if "b" in mode:
            fh = os.fdopen(fd, "wb")
        else:
            fh = os.fdopen(fd, "w", encoding=encoding, newline=newline)
    except BaseException:
        os.close(fd)
        os.unlink(tmp)
        raise
    try:
        with fh:
            yield fh
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


def atomic_savefig(fig, path, **kwargs) -> None:
    """``fig.savefig(path, **kwargs)``, written atomically (see :func:`atomic_write`).

    The format is the file name's extension (``.png``, ``.pdf``, ``.svg`` ...) unless
    ``format=`` is given; a name without an extension is written as PNG under exactly that
    name.
    """
    fmt = kwargs.pop("format", None) or os.path.splitext(os.fspath(path))[1][1:].lower() or "png"
    with atomic_write(path, "wb") as fh:
        fig.savefig(fh, format=fmt, **kwargs)


def discard(path) -> None:
    """Remove ``path`` if it exists (e.g. a folder's old ``summary.md`` before a new run)."""
    with contextlib.suppress(FileNotFoundError):
        os.remove(path)


def out_file(path, flag: str) -> str:
    """Check an output file path given by the user as ``flag``; returns it.

    The folder that holds it must exist (no folder is created for an output file), and
    the path must not name an existing folder.

    Raises
    ------
    ValueError — naming ``flag`` and the path
    """
    path = os.fspath(path)
    if not path or "\0" in path:
        raise ValueError(f"{flag}: not a valid file name: {path!r}")
    if os.path.isdir(path):
        raise ValueError(f"{flag}: {path} is a folder; give a file name")
    parent = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(parent):
        raise ValueError(f"{flag}: folder {os.path.dirname(path) or parent} does not exist (create it first)")
    return path


def out_dir(path, flag: str) -> str:
    """Check and create an output folder given by the user as ``flag``; returns it.

    Only the last level is created (``--out results/run1`` needs ``results/``): a
    mistyped parent is reported instead of silently creating a tree.

    Raises
    ------
    ValueError — naming ``flag`` and the path
    """
    path = os.fspath(path)
    if not path or "\0" in path:
        raise ValueError(f"{flag}: not a valid folder name: {path!r}")
    if os.path.isdir(path):
        return path
    if os.path.exists(path):
        raise ValueError(f"{flag}: {path} exists and is not a folder")
    parent = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(parent):
        raise ValueError(f"{flag}: folder {os.path.dirname(os.path.normpath(path)) or parent} does not exist "
                         "(only the last folder level is created)")
    try:
        os.mkdir(path)
    except FileExistsError:
        pass
    return path

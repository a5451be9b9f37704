"""Private on-disk caches of compiled code: the ctypes kernels and the FMU binaries.

A compiled library is kept in a folder of :func:`user_cache_dir` under the content hash of
everything it was built from, so that it is compiled once per machine and reused. A library
another user could have written is never loaded: :func:`private_dir` uses a folder only when
it and the folders it creates (mode 0700) are owned by the user and not writable by group or
others, and no folder above them is writable by others (unless sticky, as ``/tmp``) or owned
by another user than root; otherwise it warns and uses a private temporary folder for the
process. :func:`cached_build` returns a cached file only when it is a regular file of this
user, not writable by group or others, not a symbolic link, and its SHA-256 equals the one
written beside it (``.sha256``) when it was built; otherwise it rebuilds it, with a warning.
"""

from __future__ import annotations

import functools
import hashlib
import os
import stat
import sys
import tempfile
import threading
import warnings

__all__ = ["CACHE_ENV", "UnsafeCache", "user_cache_dir", "cache_dir", "private_dir", "read_private_file",
           "cached_build", "cached_object", "compiler_identity", "find_compiler"]

CACHE_ENV = "PDNN_CACHE_DIR"
_POSIX = os.name == "posix"
_FALLBACK: dict = {}  # sub-folder → this process's private temporary folder, once one was needed
_LOCK = threading.Lock()


class UnsafeCache(RuntimeError):
    """A cache folder or file that another user could have written (see :func:`private_dir`)."""


def user_cache_dir() -> str:
    """pdnn-circuit's per-user cache folder.

    ``$PDNN_CACHE_DIR`` if set; else the platform's user cache folder:
    ``$XDG_CACHE_HOME/pdnn-circuit`` (an absolute ``XDG_CACHE_HOME``) or
    ``~/.cache/pdnn-circuit`` on Linux and other POSIX systems,
    ``~/Library/Caches/pdnn-circuit`` on macOS, ``%LOCALAPPDATA%\\pdnn-circuit\\Cache`` on
    Windows.
    """
    env = os.environ.get(CACHE_ENV)
    if env:
        return os.path.abspath(os.path.expanduser(env))
    if sys.platform == "win32":
        base = os.environ.get("LOCALAPPDATA") or os.path.join(os.path.expanduser("~"), "AppData", "Local")
        return os.path.join(base, "pdnn-circuit", "Cache")
    if sys.platform == "darwin":
        return os.path.join(os.path.expanduser("~"), "Library", "Caches", "pdnn-circuit")
    xdg = os.environ.get("XDG_CACHE_HOME")
    base = xdg if xdg and os.path.isabs(xdg) else os.path.join(os.path.expanduser("~"), ".cache")
    return os.path.join(base, "pdnn-circuit")


def cache_dir(sub: str) -> str:
    """The cache folder ``sub`` (e.g. ``"kernels"``) in :func:`user_cache_dir` (not created)."""
    return os.path.join(user_cache_dir(), sub)


def _owner_ok(st) -> bool:
    return not _POSIX or st.st_uid == os.geteuid()


def _check_private_dir(path: str) -> None:
    """``path`` is a folder of ours that nobody else can write, under folders that nobody
    else can rearrange; raises :class:`UnsafeCache` naming what is wrong."""
    st = os.stat(path)
    if not stat.S_ISDIR(st.st_mode):
        raise UnsafeCache(f"{path}: not a folder")
    if not _POSIX:
        return
    if st.st_uid != os.geteuid():
        raise UnsafeCache(f"{path}: owned by uid {st.st_uid}, not by this user (uid {os.geteuid()})")
    if st.st_mode & 0o022:
        raise UnsafeCache(f"{path}: writable by group or others (mode {stat.S_IMODE(st.st_mode):04o}; "
                          f"chmod 700 {path})")


def _check_ancestors(path: str) -> None:
    """No folder above ``path`` lets another user swap what is below it."""
    if not _POSIX:
        return
    a = os.path.dirname(path)
    while True:
        st = os.stat(a)
        if st.st_uid not in (0, os.geteuid()):
            raise UnsafeCache(f"{a}: owned by uid {st.st_uid}, another user (the cache below it is not private)")
        if st.st_mode & 0o022 and not st.st_mode & stat.S_ISVTX:
            raise UnsafeCache(f"{a}: writable by group or others and not sticky (mode "
                              f"{stat.S_IMODE(st.st_mode):04o}; the cache below it is not private)")
        up = os.path.dirname(a)
        if up == a:
            return
        a = up


def private_dir(sub: str, what: str = "kernel") -> str:
    """:func:`cache_dir` ``(sub)``, created (0700) and checked; else, with a warning
    (``"<what> cache refused: …"``), one fresh private temporary folder per ``sub`` for this
    process."""
    root = user_cache_dir()
    d = os.path.join(root, sub)
    try:
        os.makedirs(os.path.dirname(root), exist_ok=True)
        for p in (root, d):
            try:
                os.mkdir(p, 0o700)
            except FileExistsError:
                pass
            _check_private_dir(p)
        _check_ancestors(root)
        return d
    except (UnsafeCache, OSError) as exc:
        with _LOCK:
            if sub not in _FALLBACK:
                import atexit
                import shutil

                tmp = tempfile.mkdtemp(prefix=f"pdnn-circuit-{sub}-")
                atexit.register(shutil.rmtree, tmp, True)
                _FALLBACK[sub] = tmp
                warnings.warn(f"{what} cache refused: {exc}; compiling into the private temporary folder {tmp} "
                              f"for this process instead (fix the folder or set {CACHE_ENV})",
                              RuntimeWarning, stacklevel=3)
            return _FALLBACK[sub]


def read_private_file(path: str):
    """The bytes of ``path``, a regular file of this user not writable by group or others
    and not a symbolic link; None when it does not exist. Raises :class:`UnsafeCache`."""
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NOFOLLOW", 0) | getattr(os, "O_CLOEXEC", 0))
    except FileNotFoundError:
        return None
    except OSError as exc:  # ELOOP: a symbolic link
        raise UnsafeCache(f"{path}: cannot be opened safely ({exc.strerror})") from None
    with os.fdopen(fd, "rb") as fh:
        st = os.fstat(fh.fileno())
        if not stat.S_ISREG(st.st_mode):
            raise UnsafeCache(f"{path}: not a regular file")
        if not _owner_ok(st):
            raise UnsafeCache(f"{path}: owned by uid {st.st_uid}, not by this user")
        if _POSIX and st.st_mode & 0o022:
            raise UnsafeCache(f"{path}: writable by group or others (mode {stat.S_IMODE(st.st_mode):04o})")
        return fh.read()


def _verified(path: str, what: str) -> bool:
    """Is the cached file ours and exactly the one we built (the SHA-256 in its ``.sha256``
    sidecar)? False, with a warning when something was there but failed a check."""
    try:
        side = read_private_file(path + ".sha256")
        data = read_private_file(path)
        if data is None:
            return False
        if side is None:
            raise UnsafeCache(f"{path}: no {os.path.basename(path)}.sha256 beside it")
        expected = side.decode("ascii", "replace").split()[:1]
        if expected != [hashlib.sha256(data).hexdigest()]:
            raise UnsafeCache(f"{path}: its SHA-256 does not match {os.path.basename(path)}.sha256")
        return True
    except UnsafeCache as exc:
        warnings.warn(f"compiled {what} not loaded: {exc}; rebuilding it", RuntimeWarning, stacklevel=4)
        return False


def _install(out: str, path: str) -> None:
    """Write the SHA-256 of the built file ``out`` to ``path + ".sha256"`` (atomically) and
    rename ``out`` to ``path``."""
    from pdnn_circuit.core.atomic import atomic_write

    os.chmod(out, 0o700)
    with open(out, "rb") as fh:
        digest = hashlib.sha256(fh.read()).hexdigest()
    with atomic_write(path + ".sha256", private=True) as fh:
        fh.write(f"{digest}  {os.path.basename(path)}\n")
    os.replace(out, path)  # atomic: concurrent builders leave one complete file


def find_compiler(cc=None, purpose: str = "build the compiled core") -> str:
    """The C compiler's path: ``cc``, else ``$CC``, else ``gcc``.

    Raises
    ------
    RuntimeError — not found (the message names ``purpose``)
    """
    import shutil

    cc = cc or os.environ.get("CC", "gcc")
    exe = shutil.which(cc)
    if exe is None:
        raise RuntimeError(f"{cc}: C compiler not found (install gcc to {purpose})")
    return exe


@functools.lru_cache(maxsize=8)
def compiler_identity(exe: str) -> str:
    """What a cached build depends on of the compiler: its path and ``--version`` banner.

    Raises
    ------
    RuntimeError — the compiler does not run
    """
    import subprocess

    try:
        res = subprocess.run([exe, "--version"], capture_output=True, text=True, timeout=30)
        return exe + "\n" + res.stdout
    except (OSError, subprocess.SubprocessError) as exc:
        raise RuntimeError(f"{exe}: the C compiler does not run ({exc})") from None


def cached_object(sub: str, exe: str, flags, c_file: str, sources: dict, extra_key: str = "") -> str:
    """The object file of one C source of the core that does not depend on the board's size
    (e.g. ``stiff.c``), compiled once per compiler, flags and sources and cached in ``sub``
    (:func:`cached_build`), so that the builds of the sizes link it instead of compiling it again.

    Parameters
    ----------
    sub : str — the cache's sub-folder
    exe : str — the C compiler's path
    flags : sequence of str — the compile flags (no size define: the object serves every k)
    c_file : str — the source's name, a key of ``sources``
    sources : dict — name → text of ``c_file`` and every header it may include
    extra_key : str — whatever else the object depends on (e.g. the CPU, for ``-march=native``)

    Raises
    ------
    ValueError — ``c_file`` not in ``sources``, or a flag that defines the size
    RuntimeError — the compiler failed (its message)
    """
    import subprocess

    if c_file not in sources:
        raise ValueError(f"c_file: {c_file!r} is not among the sources")
    flags = tuple(flags)
    if any(f.startswith("-DPDNN_FIXED_K") for f in flags):
        raise ValueError(f"flags: an object shared by every size cannot be built with {flags}")
    digest = hashlib.sha256((compiler_identity(exe) + "\0" + " ".join(flags) + "\0" + extra_key).encode())
    for name in sorted(sources):
        digest.update(name.encode() + b"\0" + sources[name].encode() + b"\0")
    stem = os.path.splitext(c_file)[0]

    def build(tmp):
        for name, text in sources.items():
            with open(os.path.join(tmp, name), "w") as fh:
                fh.write(text)
        out = os.path.join(tmp, stem + ".o")
        cmd = [exe, *flags, "-c", "-I", tmp, "-o", out, os.path.join(tmp, c_file)]
        res = subprocess.run(cmd, capture_output=True, text=True)
        if res.returncode != 0:
            raise RuntimeError(f"compiling {c_file} failed:\n{' '.join(cmd)}\n{res.stderr}")
        return out

    return cached_build(sub, f"pdnn_{stem}_{digest.hexdigest()[:24]}.o", build, f"{c_file} object")


def cached_build(sub: str, name: str, build, what: str = "kernel") -> str:
    """The path of the cached file ``name`` in the private folder ``sub``, built first if needed.

    Parameters
    ----------
    sub : str — the cache's sub-folder (:func:`private_dir`)
    name : str — the file's name; it must contain the content hash of everything it is built from
    build : callable — ``build(tmp) -> path``: compiles into the private temporary folder ``tmp``
        (inside the cache folder) and returns the built file's path there
    what : str — what is cached, for the warnings (``"kernel"``, ``"FMU binary"``)

    Returns
    -------
    str — the path of a file that passed the checks of :func:`read_private_file` and matches
    its ``.sha256`` sidecar. The folder is private (checked), so the checked file is the one a
    later ``dlopen`` or copy reads.

    Raises
    ------
    RuntimeError — the file failed its content check three times after rebuilding
    """
    d = private_dir(sub, what)
    path = os.path.join(d, name)
    for _ in range(3):  # a concurrent builder may replace the pair between our write and our check
        if _verified(path, what):
            return path
        with tempfile.TemporaryDirectory(prefix="pdnn_build_", dir=d) as tmp:
            _install(build(tmp), path)
        if _verified(path, what):
            return path
    raise RuntimeError(f"{path}: the compiled {what} failed its content check after rebuilding")

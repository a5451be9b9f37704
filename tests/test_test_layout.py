"""The test suite's own layout, checked on its source (an AST walk; nothing is imported).

* Test modules sit in folders named after the package's layers (``tests/core/`` ...
  ``tests/cli/``), each a package so that two folders may hold same-named files; the
  top level keeps ``conftest.py``, ``helpers.py`` and suite-wide tests (golden outputs,
  architecture, documentation).
* No test module imports another (``from test_x import ...``): what two of them share
  lives in ``helpers.py`` (functions, classes) or ``conftest.py`` (fixtures, hooks).
* A test reaches a private name (``_name``) of ``pdnn_circuit`` only in the unit tests of
  the module that defines it. ``tests/<layer>/test_<name>.py`` unit-tests
  ``pdnn_circuit.<layer>.<name>`` (a module, or a package with everything in it);
  :data:`UNIT_TESTS` names the modules of the test files whose name says something else.
  Every other test (of a higher layer, of the command line, of several modules) goes
  through public names.

A private name is "reached" by ``from pdnn_circuit.x import _name``, by ``obj._name`` (on
an imported module or class, or on any object when a module of the package defines an
attribute of that name and the test file does not) and by the string forms of
``setattr``/``getattr``/``monkeypatch.setattr`` (``(obj, "_name")`` or ``"pkg.mod._name"``).
"""

from __future__ import annotations

import ast
import functools
from pathlib import Path

from helpers import package_modules

TESTS = Path(__file__).resolve().parent
ROOT = TESTS.parent
PKG = ROOT / "pdnn_circuit"
LAYERS = ("core", "circuit", "native", "export", "crosscheck", "loop", "studies", "testing", "bench", "cli")
DATA_FOLDERS = ("golden",)  # tests/golden/: the golden outputs and their generator, no test module

# Test files whose name does not say which module they unit-test (path below tests/ ->
# modules, each covering its submodules). Test files not named here and not called after a
# module of their layer are not the unit tests of any module.
UNIT_TESTS = {
    "core/test_qp.py": ("pdnn_circuit.core.qp", "pdnn_circuit.core.lvi"),
    "core/test_pdnn.py": ("pdnn_circuit.core.ideal",),
    "core/test_ark.py": ("pdnn_circuit.core.ode",),
    "circuit/test_circuit.py": ("pdnn_circuit.circuit.emulator", "pdnn_circuit.circuit.effective"),
    "native/test_kernel_cache.py": ("pdnn_circuit.native.kernel", "pdnn_circuit.native.cache"),
    "native/test_profile.py": ("pdnn_circuit.native.kernel", "pdnn_circuit.native.constants"),
    "export/test_fmu3.py": ("pdnn_circuit.export.fmu",),
    "export/test_fmu_hardening.py": ("pdnn_circuit.export.fmu",),
}

# Private reads that other work in progress removes (the command line's circuit flags become
# public, the lowered board replaces the emulator's matrices): (test file, name) -> why it is
# still here. The test fails once an entry is no longer needed: then delete it.
PENDING = {
}


def _private(name: str) -> bool:
    return len(name) > 1 and name.startswith("_") and not (name.startswith("__") and name.endswith("__"))


MODS = package_modules(ROOT)


def _definitions() -> dict[str, set[str]]:
    """Private name -> the package modules that define it (at module or class level, or as an
    attribute assigned anywhere, ``self._x = ...``)."""
    out: dict[str, set[str]] = {}

    def add(name, mod):
        if _private(name):
            out.setdefault(name, set()).add(mod)

    for mod, path in MODS.items():
        tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
        bodies = [tree.body] + [n.body for n in ast.walk(tree) if isinstance(n, ast.ClassDef)]
        for body in bodies:
            for node in body:
                if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
                    add(node.name, mod)
                elif isinstance(node, (ast.Assign, ast.AnnAssign)):
                    targets = node.targets if isinstance(node, ast.Assign) else [node.target]
                    for t in targets:
                        for n in ast.walk(t):
                            if isinstance(n, ast.Name):
                                add(n.id, mod)
        for node in ast.walk(tree):
            if isinstance(node, ast.Attribute) and isinstance(node.ctx, ast.Store):
                add(node.attr, mod)
        if mod.rsplit(".", 1)[-1].startswith("_"):
            add(mod.rsplit(".", 1)[-1], mod)
    return out


DEFS = _definitions()


def _test_files() -> list[Path]:
    """Every Python file below tests/ (test modules, helpers, conftest, the golden generator)."""
    return sorted(p for p in TESTS.rglob("*.py") if "data" not in p.relative_to(TESTS).parts[:-1])


def _rel(path: Path) -> str:
    return path.relative_to(TESTS).as_posix()


def covered(rel: str) -> tuple[str, ...]:
    """The package modules whose unit tests the test file ``rel`` (path below tests/) holds."""
    if rel in UNIT_TESTS:
        return UNIT_TESTS[rel]
    parts = rel.split("/")
    if len(parts) == 2 and parts[0] in LAYERS and parts[1].startswith("test_"):
        mod = f"pdnn_circuit.{parts[0]}.{parts[1][len('test_'):-len('.py')]}"
        if mod in MODS:
            return (mod,)
    return ()


def _owner(dotted: str) -> str | None:
    """The longest package module that ``dotted`` starts with."""
    while dotted:
        if dotted in MODS:
            return dotted
        if "." not in dotted:
            return None
        dotted = dotted.rsplit(".", 1)[0]
    return None


def _dotted(node) -> str | None:
    parts = []
    while isinstance(node, ast.Attribute):
        parts.append(node.attr)
        node = node.value
    if isinstance(node, ast.Name):
        return ".".join([node.id] + parts[::-1])
    return None


def imported_test_modules(tree) -> list[tuple[int, str]]:
    """``(line, module)`` of every import of a test module (``test_*`` anywhere in the path)."""
    out = []
    for node in ast.walk(tree):
        names = []
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            names = [base] if base else []
            names += [f"{base}.{a.name}" if base else a.name for a in node.names]
        for name in names:
            if any(part.startswith("test_") for part in name.split(".")):
                out.append((node.lineno, name))
                break
    return out


def private_uses(tree) -> list[tuple[int, str, frozenset[str]]]:
    """``(line, name, defining modules)`` of every private name of the package reached in ``tree``."""
    bound: dict[str, str] = {}   # local name -> dotted pdnn_circuit path it stands for
    foreign: set[str] = set()    # local names bound by imports of other packages
    own: set[str] = set()        # names the file itself defines or assigns
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for a in node.names:
                local = a.asname or a.name.split(".")[0]
                if a.name.split(".")[0] == "pdnn_circuit":
                    bound[local] = a.name if a.asname else "pdnn_circuit"
                else:
                    foreign.add(local)
        elif isinstance(node, ast.ImportFrom):
            for a in node.names:
                local = a.asname or a.name
                if (node.module or "").split(".")[0] == "pdnn_circuit" and not node.level:
                    bound[local] = f"{node.module}.{a.name}"
                else:
                    foreign.add(local)
        elif isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            own.add(node.name)
        elif isinstance(node, ast.Name) and isinstance(node.ctx, ast.Store):
            own.add(node.id)
        elif isinstance(node, ast.Attribute) and isinstance(node.ctx, ast.Store):
            own.add(node.attr)

    def on_object(base, name):
        """``base.name`` (base an AST node or None when unknown) -> defining modules or None."""
        dotted = _dotted(base) if base is not None else None
        head = dotted.split(".")[0] if dotted else None
        if head in bound:
            path = bound[head] + dotted[len(head):]
            mod = _owner(path)
            if mod is not None and mod in DEFS.get(name, ()):
                return {mod}
            return DEFS.get(name) or ({mod} if mod else None)
        if head in foreign or name in own:
            return None
        return DEFS.get(name)

    found = []
    for node in ast.walk(tree):
        mods = None
        if isinstance(node, ast.ImportFrom) and (node.module or "").split(".")[0] == "pdnn_circuit":
            for a in node.names:
                privs = [p for p in node.module.split(".") + [a.name] if _private(p)]
                if privs:
                    name, mod = privs[0], _owner(f"{node.module}.{a.name}")
                    defs = DEFS.get(name, set())
                    found.append((node.lineno, name, frozenset({mod} if mod in defs else (defs or {mod}))))
            continue
        if isinstance(node, ast.Import):
            for a in node.names:
                privs = [p for p in a.name.split(".") if _private(p)]
                if a.name.split(".")[0] == "pdnn_circuit" and privs:
                    found.append((node.lineno, privs[0], frozenset({_owner(a.name)})))
            continue
        if isinstance(node, ast.Attribute) and _private(node.attr):
            mods = on_object(node.value, node.attr)
            name = node.attr
        elif (isinstance(node, ast.Call) and node.args
              and (node.func.id if isinstance(node.func, ast.Name) else getattr(node.func, "attr", None))
              in ("setattr", "getattr", "delattr", "hasattr")):
            first = node.args[0]
            second = node.args[1] if len(node.args) > 1 else None
            if isinstance(second, ast.Constant) and isinstance(second.value, str) and _private(second.value):
                name, mods = second.value, on_object(first, second.value)
            elif isinstance(first, ast.Constant) and isinstance(first.value, str) and "." in first.value:
                parts = first.value.split(".")
                privs = [p for p in parts if _private(p)]
                if parts[0] == "pdnn_circuit" and privs:
                    name = privs[0]
                    mod = _owner(first.value)
                    mods = {mod} if mod in DEFS.get(name, ()) else (DEFS.get(name) or {mod})
        if mods:
            found.append((node.lineno, name, frozenset(mods)))
    return found


@functools.lru_cache(maxsize=None)
def _parse(path: Path):
    return ast.parse(path.read_text(encoding="utf-8"), filename=str(path))


def test_test_modules_sit_in_layer_folders_that_are_packages():
    bad = []
    for path in _test_files():
        parts = path.relative_to(TESTS).parts
        if len(parts) == 1:
            continue
        folder = parts[0]
        if folder in DATA_FOLDERS:
            if path.name.startswith("test_"):
                bad.append(f"{_rel(path)}: a test module in the data folder {folder}/")
            continue
        if folder not in LAYERS or len(parts) != 2:
            bad.append(f"{_rel(path)}: not in a layer folder tests/<layer>/ ({', '.join(LAYERS)})")
        elif not (TESTS / folder / "__init__.py").is_file():
            bad.append(f"tests/{folder}/__init__.py is missing (same-named files in two folders would clash)")
    assert not bad, "test layout:\n" + "\n".join(sorted(set(bad)))


def test_no_test_module_imports_another():
    bad = [f"{_rel(p)}:{line}: imports {name}" for p in _test_files()
           for line, name in imported_test_modules(_parse(p))]
    assert not bad, ("test modules import other test modules (move what they share to "
                     "tests/helpers.py or a conftest.py fixture):\n" + "\n".join(bad))


def test_private_names_only_in_their_modules_unit_tests():
    bad, pending_seen = [], set()
    for path in _test_files():
        rel = _rel(path)
        mine = covered(rel)
        for line, name, mods in private_uses(_parse(path)):
            if any(m == c or m.startswith(c + ".") for m in mods for c in mine):
                continue
            if (rel, name) in PENDING:
                pending_seen.add((rel, name))
                continue
            bad.append(f"{rel}:{line}: {name} (defined in {', '.join(sorted(mods))}; "
                       f"this file unit-tests {', '.join(mine) or 'no module'})")
    assert not bad, ("private names of pdnn_circuit used outside their module's unit tests (use a "
                     "public name, or move the test to tests/<layer>/test_<module>.py):\n" + "\n".join(bad))
    stale = sorted(set(PENDING) - pending_seen)
    assert not stale, f"PENDING entries no longer needed (delete them in {_rel(Path(__file__))}): {stale}"


def test_unit_test_table_names_existing_files_and_modules():
    bad = [f"{rel}: no such test file" for rel in UNIT_TESTS if not (TESTS / rel).is_file()]
    bad += [f"{rel}: no module {m}" for rel, mods in UNIT_TESTS.items() for m in mods if m not in MODS]
    assert not bad, "UNIT_TESTS:\n" + "\n".join(bad)


def test_checker_sees_what_it_is_meant_to_see():
    """The checks above notice a test-module import and each form of private access."""
    src = ("from test_fmu import Slave\nimport numpy as np\nfrom pdnn_circuit.native import kernel\n"
           "from pdnn_circuit.core.ode import _ark_step, integrate\n"
           "def test_x(monkeypatch, be):\n"
           "    monkeypatch.setattr(kernel, '_LIBS', {})\n"
           "    monkeypatch.setattr('pdnn_circuit.native.kernel._LIBS', {})\n"
           "    kernel._private_cache_dir()\n"
           "    be._inst\n"
           "    np._NoValue\n")
    tree = ast.parse(src)
    assert imported_test_modules(tree) == [(1, "test_fmu")]
    uses = {(line, name) for line, name, _ in private_uses(tree)}
    assert uses == {(4, "_ark_step"), (6, "_LIBS"), (7, "_LIBS"), (8, "_private_cache_dir"), (9, "_inst")}, uses
    mods = {name: m for _, name, m in private_uses(tree)}
    assert mods["_ark_step"] == {"pdnn_circuit.core.ode"} and mods["_LIBS"] == {"pdnn_circuit.native.kernel"}
    assert covered("native/test_kernel.py") == ("pdnn_circuit.native.kernel",)
    assert covered("cli/test_kernel.py") == () and covered("test_golden.py") == ()
    assert covered("core/test_ark.py") == ("pdnn_circuit.core.ode",)

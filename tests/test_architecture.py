"""The package's architecture, checked on its source (an AST walk, nothing is imported).

* The import graph of ``pdnn_circuit`` — counting imports inside functions — has no cycle.
* Layers import only downward: core < circuit < native < export < crosscheck < loop <
  studies < testing < bench < cli (a module may import its own layer or a lower one;
  ``pdnn_circuit/__init__.py`` and ``__main__.py`` are outside the layers, ``_version.py`` is
  in core).
* No module reaches a private name (``_name``) of another module: neither
  ``from X import _name`` nor ``X._name`` on an imported module, class or on an object
  made by calling an imported class; and no ``obj._name`` (``obj`` other than ``self`` or
  ``cls``) of a private attribute the module does not itself define.
"""

from __future__ import annotations

import ast
import collections
import functools
from pathlib import Path

from helpers import package_modules

ROOT = next(p for p in Path(__file__).resolve().parents if (p / "pdnn_circuit" / "__init__.py").is_file())
PKG = ROOT / "pdnn_circuit"
LAYERS = ("core", "circuit", "native", "export", "crosscheck", "loop", "studies", "testing", "bench", "cli")
OUTSIDE_LAYERS = {"pdnn_circuit", "pdnn_circuit.__main__"}  # the package's face: they may import any layer
TOP_LEVEL = {"pdnn_circuit._version": "core"}  # top-level modules that sit in a layer

# (module, "obj._name") reads that are allowed although private: none.
ALLOWED_PRIVATE: set = set()

# (module, imported module) upward imports that are allowed: none.
ALLOWED_UPWARD: set = set()


MODS = package_modules(ROOT)
TREES = {name: ast.parse(f.read_text(encoding="utf-8"), filename=str(f)) for name, f in MODS.items()}
NODES = {name: list(ast.walk(tree)) for name, tree in TREES.items()}


def _private(name: str) -> bool:
    return name.startswith("_") and not (name.startswith("__") and name.endswith("__"))


def _base(cur: str, node: ast.ImportFrom) -> str:
    """The absolute module name a ``from ... import`` reads from."""
    if not node.level:
        return node.module or ""
    parts = cur.split(".")
    if MODS[cur].name != "__init__.py":
        parts = parts[:-1]
    parts = parts[:len(parts) - (node.level - 1)]
    return ".".join(parts + ([node.module] if node.module else []))


def _owner(name: str) -> str | None:
    """The package module that defines ``name`` (a module, or the longest module prefix)."""
    while name and name not in MODS:
        if "." not in name:
            return None
        name = name.rsplit(".", 1)[0]
    return name or None


def _imports(cur: str, nodes=None):
    """``(target module, imported name or None, bound local name, node)`` of every import of the
    package in module ``cur`` (its AST ``nodes``), at any depth (inside functions too)."""
    for node in NODES[cur] if nodes is None else nodes:
        if isinstance(node, ast.Import):
            for a in node.names:
                if a.name.split(".")[0] == "pdnn_circuit":
                    local = a.asname or a.name.split(".")[0]
                    yield _owner(a.name), None, (local if a.asname else None), node
        elif isinstance(node, ast.ImportFrom):
            base = _base(cur, node)
            if base.split(".")[0] != "pdnn_circuit":
                continue
            for a in node.names:
                sub = f"{base}.{a.name}"
                if sub in MODS:  # a submodule
                    yield sub, None, a.asname or a.name, node
                else:
                    yield _owner(base), a.name, a.asname or a.name, node


@functools.cache
def _graph() -> dict[str, set[str]]:
    g = collections.defaultdict(set)
    for cur in MODS:
        for target, _, _, _ in _imports(cur):
            if target is not None and target != cur:
                g[cur].add(target)
    return g


def _cycles(g) -> list[list[str]]:
    """Strongly connected components with more than one module (Tarjan, iterative)."""
    index, low, on, stack, out, counter = {}, {}, set(), [], [], [0]
    for root in sorted(MODS):
        if root in index:
            continue
        work = [(root, iter(sorted(g[root])))]
        index[root] = low[root] = counter[0]
        counter[0] += 1
        stack.append(root)
        on.add(root)
        while work:
            v, it = work[-1]
            for w in it:
                if w not in index:
                    index[w] = low[w] = counter[0]
                    counter[0] += 1
                    stack.append(w)
                    on.add(w)
                    work.append((w, iter(sorted(g[w]))))
                    break
                if w in on:
                    low[v] = min(low[v], index[w])
            else:
                work.pop()
                if work:
                    low[work[-1][0]] = min(low[work[-1][0]], low[v])
                if low[v] == index[v]:
                    comp = []
                    while True:
                        w = stack.pop()
                        on.discard(w)
                        comp.append(w)
                        if w == v:
                            break
                    if len(comp) > 1:
                        out.append(sorted(comp))
    return out


def _layer(mod: str) -> int | None:
    if mod in OUTSIDE_LAYERS:
        return None
    return LAYERS.index(TOP_LEVEL.get(mod) or mod.split(".")[1])


def test_every_module_is_in_a_layer():
    stray = [m for m in MODS if m not in OUTSIDE_LAYERS and m not in TOP_LEVEL and m.split(".")[1] not in LAYERS]
    assert not stray, f"modules outside the layers {LAYERS}: {stray}"


def test_import_graph_has_no_cycle():
    cycles = _cycles(_graph())
    assert not cycles, "import cycles (imports inside functions counted): " + "; ".join(
        " <-> ".join(c) for c in cycles)


def test_layers_import_only_downward():
    bad = []
    for cur, targets in _graph().items():
        lc = _layer(cur)
        if lc is None:
            continue
        for t in sorted(targets):
            lt = _layer(t)
            if lt is not None and lt > lc and (cur, t) not in ALLOWED_UPWARD:
                bad.append(f"{cur} ({LAYERS[lc]}) imports {t} ({LAYERS[lt]})")
    assert not bad, "upward imports:\n" + "\n".join(bad)


def _private_uses(cur: str, tree=None) -> list[str]:
    """Private names of other modules that module ``cur`` (or ``tree`` in its place) reaches."""
    nodes = NODES[cur] if tree is None else list(ast.walk(tree))
    found = []
    imported = {}  # local name -> what it is (another module, or a name imported from one)
    for target, name, local, node in _imports(cur, nodes):
        if target is None:
            continue
        if name is not None and _private(name) and target != cur:
            found.append(f"line {node.lineno}: from {target} import {name}")
        if local is not None and target != cur:
            imported[local] = f"{target}.{name}" if name else target
    made = {}  # local name -> the imported class whose call made it
    for node in nodes:
        if (isinstance(node, ast.Assign) and isinstance(node.value, ast.Call)
                and isinstance(node.value.func, ast.Name) and node.value.func.id in imported):
            for t in node.targets:
                if isinstance(t, ast.Name):
                    made[t.id] = imported[node.value.func.id]
    own = set()  # private names this module defines (functions, classes, variables, attributes)
    for node in nodes:
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            own.add(node.name)
        elif isinstance(node, (ast.Name, ast.Attribute)) and isinstance(node.ctx, ast.Store):
            own.add(node.id if isinstance(node, ast.Name) else node.attr)
        elif isinstance(node, ast.arg):
            own.add(node.arg)
    for node in nodes:
        if not (isinstance(node, ast.Attribute) and _private(node.attr)):
            continue
        base = node.value.id if isinstance(node.value, ast.Name) else None
        who = (imported.get(base) or made.get(base)) if base else None
        if who is None and (base in ("self", "cls") or node.attr in own):
            continue
        text = ast.unparse(node)
        if (cur, text) not in ALLOWED_PRIVATE:
            found.append(f"line {node.lineno}: {text}" + (f" ({who})" if who else " (not defined here)"))
    return found


def test_no_module_reaches_a_private_name_of_another():
    bad = [f"{cur}: {use}" for cur in sorted(MODS) for use in _private_uses(cur)]
    assert not bad, "private names used across modules:\n" + "\n".join(bad)


def test_scripts_import_no_private_names():
    """The benchmark scripts use the package's public names only."""
    bad = []
    for f in sorted((ROOT / "benchmarks").glob("*.py")):
        for node in ast.walk(ast.parse(f.read_text(encoding="utf-8"))):
            if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("pdnn_circuit"):
                bad += [f"{f.name}: line {node.lineno}: from {node.module} import {a.name}"
                        for a in node.names if _private(a.name)]
    assert not bad, "\n".join(bad)


def test_checker_sees_private_reads_and_cycles():
    """The checks above would notice what they are meant to notice."""
    tree = ast.parse("from pdnn_circuit.core import solution as s\nfrom pdnn_circuit.core.qp import _x\n"
                     "def f():\n    return s._jsonable(1)\n")
    uses = _private_uses("pdnn_circuit.core.atomic", tree)
    assert any("import _x" in u for u in uses) and any("s._jsonable" in u for u in uses), uses
    tree = ast.parse("def f(model):\n    model._own = 1\n    return model._own, model._MA\n")
    uses = _private_uses("pdnn_circuit.core.atomic", tree)
    assert len(uses) == 1 and "model._MA" in uses[0], uses
    g = collections.defaultdict(set, {"pdnn_circuit.core.qp": {"pdnn_circuit.core.lvi"},
                                      "pdnn_circuit.core.lvi": {"pdnn_circuit.core.qp"}})
    assert _cycles(g) == [["pdnn_circuit.core.lvi", "pdnn_circuit.core.qp"]]

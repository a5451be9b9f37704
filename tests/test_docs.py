"""The user documentation (README.md and docs/*.md) is short, self-contained and linked.

* README.md stays an overview of at most 300 lines and keeps the two command blocks
  ``.ci/run`` reads;
* every relative link resolves to a file of the repository (anchors are not checked);
* no page refers to files outside the repository or speaks of development history;
* every docs page is reachable from docs/index.md;
* the README's Python example runs.
"""

from __future__ import annotations

import os
import re

import pytest

from helpers import REPO, doc_files

README = os.path.join(REPO, "README.md")
INDEX = os.path.join(REPO, "docs", "index.md")
LINK = re.compile(r"\[[^\]]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")
FORBIDDEN = ("../shared", "SPEC.md", "DESIGN.md", "Stage ")


def _read(path: str) -> str:
    with open(path, encoding="utf-8") as fh:
        return fh.read()


def _prose(text: str) -> str:
    """The text without fenced code blocks and inline code spans (where a link is not a link)."""
    text = re.sub(r"^```.*?^```[^\n]*$", "", text, flags=re.S | re.M)
    return re.sub(r"`[^`\n]*`", "", text)


def _links(path: str) -> list[str]:
    return LINK.findall(_prose(_read(path)))


def _relative(target: str) -> bool:
    return not re.match(r"^[a-z][a-z0-9+.-]*:", target, flags=re.I) and not target.startswith("#")


def test_readme_is_short_and_keeps_the_command_blocks():
    text = _read(README)
    assert len(text.splitlines()) <= 300, len(text.splitlines())
    for marker in ("main-command", "test-command"):
        block = re.search(rf"<!-- {marker} -->\n```\n(.+?)\n```\n<!-- /{marker} -->", text, flags=re.S)
        assert block and block.group(1).strip(), marker


@pytest.mark.parametrize("path", doc_files(), ids=lambda p: os.path.relpath(p, REPO))
def test_relative_links_resolve_inside_the_repository(path):
    here = os.path.dirname(path)
    for target in filter(_relative, _links(path)):
        file = os.path.normpath(os.path.join(here, target.split("#", 1)[0]))
        assert os.path.commonpath([file, REPO]) == REPO, f"{target}: outside the repository"
        assert os.path.exists(file), f"{os.path.relpath(path, REPO)}: {target} does not exist"


@pytest.mark.parametrize("path", doc_files(), ids=lambda p: os.path.relpath(p, REPO))
def test_no_outside_references_and_no_history(path):
    text = _read(path)
    for word in FORBIDDEN:
        assert word not in text, f"{os.path.relpath(path, REPO)} mentions {word!r}"
    # rumoca's API class is the one legitimate use of the word
    assert "session" not in text.replace("rumoca.Session", "").lower(), os.path.relpath(path, REPO)
    assert not re.search(r"\bissue\s*#?\d", text, flags=re.I), os.path.relpath(path, REPO)


def test_every_docs_page_is_linked_from_the_index():
    linked = {os.path.normpath(os.path.join(os.path.dirname(INDEX), t.split("#", 1)[0]))
              for t in filter(_relative, _links(INDEX))}
    pages = [p for p in doc_files() if os.path.dirname(p) == os.path.dirname(INDEX) and p != INDEX]
    assert pages
    missing = [os.path.basename(p) for p in pages if p not in linked]
    assert not missing, f"docs/index.md does not link {missing}"


@pytest.mark.slow
def test_readme_python_example_runs(tmp_path, monkeypatch, capsys):
    code = re.search(r"^```python\n(.*?)^```", _read(README), flags=re.S | re.M)
    assert code, "README.md has no Python example"
    monkeypatch.chdir(tmp_path)  # the example writes problem.npz
    exec(compile(code.group(1), "README.md", "exec"), {"__name__": "readme_example"})
    out = capsys.readouterr().out
    assert out.startswith("solved "), out


IMPORT_LINE = re.compile(r"^\s*from (pdnn_circuit[\w.]*) import ([\w, ]+)$", re.M)


def test_every_documented_import_exists():
    """Each ``from pdnn_circuit... import ...`` line shown in the docs names a real module and names."""
    import importlib

    seen = 0
    for path in doc_files():
        with open(path, encoding="utf-8") as fh:
            text = fh.read()
        for mod, names in IMPORT_LINE.findall(text):
            module = importlib.import_module(mod)
            for name in (n.strip() for n in names.split(",") if n.strip()):
                assert hasattr(module, name), f"{os.path.basename(path)}: {mod} has no {name}"
                seen += 1
    assert seen > 5  # the pages do show imports

"""Write a benchmark run into a Markdown document, between markers.

A document names the places a run fills with HTML comments::

    <!-- bench-run-start -->
    … replaced by the run's text table (a fenced block) …
    <!-- bench-run-end -->
    <!-- bench-targets-start -->
    … replaced by the targets as a Markdown table …
    <!-- bench-targets-end -->

Everything outside the markers is kept byte for byte; the file is replaced atomically.
Only a full run (every section, not ``--quick``) may be written, so that the document's
figures come from one run.
"""

from __future__ import annotations

__all__ = ["BLOCKS", "replace_blocks", "doc_blocks", "check_doc", "update_doc"]

BLOCKS = ("bench-run", "bench-targets")
"""The marker names a benchmark document carries."""


def replace_blocks(text: str, blocks: dict, where: str = "document") -> str:
    """``text`` with the content between ``<!-- NAME-start -->`` and ``<!-- NAME-end -->``
    replaced by ``blocks[NAME]`` for every name (each marker exactly once, start before end).

    Raises
    ------
    ValueError — a marker missing, repeated or out of order (naming it and ``where``)
    """
    for name, content in blocks.items():
        start, end = f"<!-- {name}-start -->", f"<!-- {name}-end -->"
        for marker in (start, end):
            n = text.count(marker)
            if n != 1:
                raise ValueError(f"{where}: expected the marker {marker} once, found it {n} times")
        i, j = text.index(start) + len(start), text.index(end)
        if j < i:
            raise ValueError(f"{where}: the marker {end} comes before {start}")
        text = text[:i] + "\n" + content.strip("\n") + "\n" + text[j:]
    return text


def doc_blocks(res) -> dict:
    """The blocks of a :class:`~pdnn_circuit.bench.suite.BenchResult`: the text table and the targets."""
    return {"bench-run": "```\n" + res.table() + "\n```", "bench-targets": res.markdown_targets()}


def _read(path, flag):
    try:
        with open(path, encoding="utf-8") as fh:
            return fh.read()
    except OSError as exc:
        raise ValueError(f"{flag}: cannot read {path}: {exc.strerror}") from None


def check_doc(path, flag: str = "--doc") -> None:
    """Check before a run that ``path`` is readable and carries every marker of :data:`BLOCKS`.

    Raises
    ------
    ValueError — naming ``flag``, the file and the marker
    """
    replace_blocks(_read(path, flag), {name: "" for name in BLOCKS}, where=f"{flag} {path}")


def update_doc(path, res, flag: str = "--doc") -> None:
    """Write the run ``res`` into the Markdown file ``path`` between its markers (atomically).

    Raises
    ------
    ValueError — a quick or partial run (``flag`` named), or a document without the markers
    """
    from pdnn_circuit.bench.suite import SECTIONS
    from pdnn_circuit.core.atomic import atomic_write

    if res.quick:
        raise ValueError(f"{flag}: a quick run judges nothing; the document takes a full run (no --quick)")
    missing = [s for s in SECTIONS if s not in res.sections]
    if missing:
        raise ValueError(f"{flag}: the document takes a full run; sections not run: {', '.join(missing)}")
    new = replace_blocks(_read(path, flag), doc_blocks(res), where=f"{flag} {path}")
    with atomic_write(path) as fh:
        fh.write(new)

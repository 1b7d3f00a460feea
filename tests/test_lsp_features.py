"""The language server's features in-process, at every position of real scripts: never a crash.

(The protocol itself is tested over stdio in test_lsp.py.)
"""

from __future__ import annotations

from pathlib import Path

import pytest

from playful.lsp.analysis import analyse
from playful.lsp.completion import complete, context_at
from playful.lsp.server import Document, PlayfulServer, document_symbols

REPO = Path(__file__).parent.parent
SCRIPTS = sorted((REPO / "tests" / "data" / "paper").glob("*.play")) + sorted(
    (REPO / "examples").glob("*.play"))


@pytest.mark.parametrize("path", SCRIPTS, ids=lambda p: p.name)
def test_every_position_of_every_script(path):
    text = path.read_text("utf-8")
    broken = text.replace("priority of", "priority", 1).replace("_", "", 3)
    for variant in (text, broken):
        analysis = analyse(path, variant, imports=("nao",))
        for offset in range(len(variant) + 1):
            analysis.hover(offset)
            analysis.definition(offset)
            complete(analysis, variant, offset, path.parent)
        server = PlayfulServer()
        server.documents[path.as_uri()] = Document(path.as_uri(), path, variant, 1)
        symbols = document_symbols(server, analysis)
        assert len(symbols) >= len(analysis.root.module.definitions)


def test_completion_contexts_of_prefixes():
    text = (REPO / "tests" / "data" / "paper" / "algorithm2.play").read_text("utf-8")
    kinds = {context_at(text[:i], i).kind for i in range(len(text) + 1)}
    assert {"statement", "expression", "clause", "switch", "state", "if", "of", "operator", "key", "value",
            "scheme", "none"} == kinds


def test_hover_on_nothing_is_none():
    path = REPO / "examples" / "hello.play"
    text = path.read_text("utf-8")
    analysis = analyse(path, text)
    assert analysis.hover(text.index("#") + 1) is None  # inside a comment
    assert analysis.definition(text.index("#") + 1) == []

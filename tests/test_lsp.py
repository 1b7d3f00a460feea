"""``playc lsp`` driven over stdio by a real LSP client (pytest-lsp), as an editor would.

One server process per module (UTF-16, the protocol's default encoding, with VS
Code's capabilities); each test opens its own files in a temporary folder. The
servers negotiating UTF-8 and UTF-32 get a process each.
"""

from __future__ import annotations

import asyncio
import sys
import textwrap
from pathlib import Path

import pytest
import pytest_lsp
from lsprotocol import types as lsp
from pytest_lsp import ClientServerConfig, LanguageClient, client_capabilities
from pytest_lsp.client import DEFAULT_CLIENT_FEATURES, register_lsp_features
from pygls.protocol import default_converter

from playful.diagnostics.codes import REGISTRY

pytestmark = pytest.mark.asyncio(loop_scope="module")

REPO = Path(__file__).parent.parent
SERVER = [sys.executable, "-m", "playful.cli.playc", "lsp"]
TIMEOUT = 20.0

CHASE = textwrap.dedent("""\
    import nao

    ball_chase, switch to sit if battery_low
    sit, switch to ball_chase if battery_high

    ball_chase:
      ball_detection | out=ball
      targeting ball: following, whenever time_ago < 2, priority of 2 + 1/distance
      searching, priority of 1

    following | speed=0.1:
      look_at, whenever time_ago < 1, priority of 2
      walk_to, whenever far | speed=speed
      head_search, priority of 1

    searching:
      turning
      head_search
    """)


def make_client() -> LanguageClient:
    """pytest-lsp's client, also keeping every publishDiagnostics in order (with versions)."""
    client = LanguageClient(converter_factory=default_converter)
    client.published = []

    def publish(ls: LanguageClient, params: lsp.PublishDiagnosticsParams) -> None:
        ls.diagnostics[params.uri] = params.diagnostics
        ls.published.append(params)

    features = dict(DEFAULT_CLIENT_FEATURES)
    features[lsp.TEXT_DOCUMENT_PUBLISH_DIAGNOSTICS] = publish
    register_lsp_features(client, features)
    return client


async def initialize(client: LanguageClient, encodings: list[str] | None = None) -> lsp.InitializeResult:
    capabilities = client_capabilities("visual-studio-code")
    if encodings is not None:
        capabilities.general = lsp.GeneralClientCapabilities(
            position_encodings=[lsp.PositionEncodingKind(e) for e in encodings])
    return await client.initialize_session(lsp.InitializeParams(capabilities=capabilities))


@pytest_lsp.fixture(config=ClientServerConfig(server_command=SERVER, client_factory=make_client),
                    scope="module")
async def client(lsp_client: LanguageClient):
    result = await initialize(lsp_client)
    assert result.capabilities.position_encoding in (None, lsp.PositionEncodingKind.Utf16)
    yield
    await lsp_client.shutdown_session()


async def published(client: LanguageClient, uri: str, version: int | None = None,
                    after: int = 0) -> lsp.PublishDiagnosticsParams:
    """The first publishDiagnostics for ``uri`` (of ``version``, if given) after index ``after``."""
    deadline = asyncio.get_running_loop().time() + TIMEOUT
    while True:
        for params in client.published[after:]:
            if params.uri == uri and (version is None or params.version == version):
                return params
        if asyncio.get_running_loop().time() > deadline:
            raise AssertionError(f"no diagnostics for {uri} (version {version}); got "
                                 f"{[(p.uri, p.version) for p in client.published[after:]]}")
        await asyncio.sleep(0.01)


def open_doc(client: LanguageClient, path: Path, text: str, version: int = 1) -> str:
    path.write_text(text, "utf-8")
    uri = path.as_uri()
    client.text_document_did_open(lsp.DidOpenTextDocumentParams(
        text_document=lsp.TextDocumentItem(uri=uri, language_id="playful", version=version, text=text)))
    return uri


def change_doc(client: LanguageClient, uri: str, version: int, text: str | None = None,
               edit: tuple[lsp.Range, str] | None = None) -> None:
    change = (lsp.TextDocumentContentChangeWholeDocument(text=text) if edit is None else
              lsp.TextDocumentContentChangePartial(range=edit[0], text=edit[1]))
    client.text_document_did_change(lsp.DidChangeTextDocumentParams(
        text_document=lsp.VersionedTextDocumentIdentifier(uri=uri, version=version),
        content_changes=[change]))


def pos(text: str, needle: str, nth: int = 0, delta: int = 0) -> lsp.Position:
    """The position (UTF-16) of the ``nth`` occurrence of ``needle`` in ``text``, plus ``delta``."""
    offset = -1
    for _ in range(nth + 1):
        offset = text.index(needle, offset + 1)
    offset += delta
    line = text.count("\n", 0, offset)
    column = offset - (text.rfind("\n", 0, offset) + 1)
    prefix = text[offset - column:offset]
    return lsp.Position(line=line, character=len(prefix.encode("utf-16-le")) // 2)


def ident(uri: str) -> lsp.TextDocumentIdentifier:
    return lsp.TextDocumentIdentifier(uri=uri)


# ---------------------------------------------------------------------- diagnostics


async def test_broken_script_gets_its_diagnostics_and_the_fix_clears_them(client, tmp_path):
    text = "import nao\n\nlook_att, whenever battery_low\nwalk_to | sped=0.2\n"
    uri = open_doc(client, tmp_path / "broken.play", text)
    params = await published(client, uri, version=1)
    got = sorted((d.code, d.range.start.line, d.range.start.character, d.range.end.line,
                  d.range.end.character) for d in params.diagnostics)
    assert got == [("PF101", 2, 0, 2, 8), ("PF105", 3, 10, 3, 14), ("PF502", 3, 0, 3, 7)]
    by_code = {d.code: d for d in params.diagnostics}
    assert by_code["PF101"].severity == lsp.DiagnosticSeverity.Error
    assert by_code["PF101"].source == "playc"
    assert "unknown node 'look_att'" in by_code["PF101"].message
    assert "did you mean 'look_at'?" in by_code["PF101"].message

    fixed = "import nao\n\nturning, whenever battery_low\n"
    mark = len(client.published)
    change_doc(client, uri, 2, fixed)
    params = await published(client, uri, version=2, after=mark)
    assert list(params.diagnostics) == []


async def test_syntax_errors_and_warnings_with_severity_and_related_information(client, tmp_path):
    text = textwrap.dedent("""\
        import nao
        ball_chase, switch sit if battery_low
        a:
          turning
        a:
          head_search
        """)
    uri = open_doc(client, tmp_path / "syntax.play", text)
    params = await published(client, uri, version=1)
    by_code = {d.code: d for d in params.diagnostics}
    assert by_code["PF001"].range.start == pos(text, "sit")
    assert "expected 'to'" in by_code["PF001"].message
    dup = by_code["PF103"]
    assert dup.range.start == pos(text, "a:", nth=1)
    assert dup.related_information and dup.related_information[0].location.uri == uri
    assert dup.related_information[0].location.range.start == pos(text, "a:")
    assert "first defined here" in dup.related_information[0].message
    assert by_code["PF107"].severity == lsp.DiagnosticSeverity.Warning
    assert list(by_code["PF107"].tags) == [lsp.DiagnosticTag.Unnecessary]


async def test_non_ascii_before_the_culprit_utf16(client, tmp_path):
    # 'ü' is one UTF-16 unit, '😀' two: the culprit `volume` is 17 code points in, 18 units.
    text = 'import console\n# grüße 😀\nsay | text="ü😀", volume=3\n'
    uri = open_doc(client, tmp_path / "unicode.play", text)
    params = await published(client, uri, version=1)
    [d] = params.diagnostics
    assert d.code == "PF105"
    assert (d.range.start.line, d.range.start.character, d.range.end.character) == (2, 18, 24)

    # an incremental edit addressed in UTF-16 units, after the emoji: volume -> every
    mark = len(client.published)
    change_doc(client, uri, 2, edit=(lsp.Range(lsp.Position(2, 18), lsp.Position(2, 24)), "every"))
    params = await published(client, uri, version=2, after=mark)
    assert list(params.diagnostics) == []
    hover = await client.text_document_hover_async(lsp.HoverParams(
        text_document=ident(uri), position=lsp.Position(2, 19)))
    assert hover is not None and "every" in hover.contents.value
    assert (hover.range.start.character, hover.range.end.character) == (18, 23)


async def test_included_file_gets_the_diagnostics_found_in_it(client, tmp_path):
    (tmp_path / "part.play").write_text("turning, whenever batery_low\n", "utf-8")
    text = 'import nao\ninclude "part.play"\npart\n'
    uri = open_doc(client, tmp_path / "main.play", text)
    part_uri = (tmp_path / "part.play").as_uri()
    params = await published(client, part_uri)
    assert [(d.code, d.range.start.line, d.range.start.character) for d in params.diagnostics] == \
        [("PF102", 0, 18)]
    # fixed on disk and saved: a re-check clears it
    (tmp_path / "part.play").write_text("turning, whenever battery_low\n", "utf-8")
    mark = len(client.published)
    client.text_document_did_save(lsp.DidSaveTextDocumentParams(text_document=ident(part_uri)))
    params = await published(client, part_uri, after=mark)
    assert list(params.diagnostics) == []
    main = await published(client, uri, after=mark)
    assert list(main.diagnostics) == []


# ---------------------------------------------------------------------- hover


async def test_hover_on_a_leaf_shows_signature_resources_target_and_doc(client, tmp_path):
    uri = open_doc(client, tmp_path / "chase.play", CHASE)
    await published(client, uri, version=1)
    hover = await client.text_document_hover_async(lsp.HoverParams(
        text_document=ident(uri), position=pos(CHASE, "walk_to", delta=2)))
    value = hover.contents.value
    assert hover.contents.kind == lsp.MarkupKind.Markdown
    assert "**leaf** `walk_to`" in value
    assert "resources: `legs`" in value
    assert "needs a target" in value
    assert "speed: float" in value
    assert "aliases: `walking_to`" in value
    assert hover.range.start == pos(CHASE, "walk_to")


async def test_hover_on_an_evaluation_shows_return_type_and_parameters(client, tmp_path):
    uri = open_doc(client, tmp_path / "chase2.play", CHASE)
    await published(client, uri, version=1)
    hover = await client.text_document_hover_async(lsp.HoverParams(
        text_document=ident(uri), position=pos(CHASE, "time_ago")))
    value = hover.contents.value
    assert "time_ago(" in value and "-> number" in value
    assert "needs a target" in value
    assert "Seconds since the target was last seen" in value  # the docstring
    hover = await client.text_document_hover_async(lsp.HoverParams(
        text_document=ident(uri), position=pos(CHASE, "battery_low")))
    assert "-> bool" in hover.contents.value


async def test_hover_on_definitions_parameters_config_keys_and_scheme_types(client, tmp_path):
    uri = open_doc(client, tmp_path / "chase3.play", CHASE)
    await published(client, uri, version=1)

    async def hover_at(position):
        result = await client.text_document_hover_async(lsp.HoverParams(text_document=ident(uri),
                                                                         position=position))
        return result.contents.value if result else ""

    use = await hover_at(pos(CHASE, "following"))
    assert "**definition** `following`" in use and "speed: float = 0.1" in use
    assert "children: `look_at`, `walk_to`, `head_search`" in use
    param = await hover_at(pos(CHASE, "speed=speed", delta=7))
    assert "parameter of definition `following`" in param
    key = await hover_at(pos(CHASE, "out=ball"))
    assert "parameter of leaf `ball_detection`" in key and "SchemeType" in key
    scheme = await hover_at(pos(CHASE, "targeting ball", delta=11))
    assert "**scheme type** `ball`" in scheme and "`ball_detection`" in scheme


async def test_hover_on_a_diagnostic_shows_the_registry_explanation(client, tmp_path):
    text = "import nao\nlook_att\n"
    uri = open_doc(client, tmp_path / "explain.play", text)
    await published(client, uri, version=1)
    hover = await client.text_document_hover_async(lsp.HoverParams(
        text_document=ident(uri), position=lsp.Position(1, 3)))
    value = hover.contents.value
    assert "**PF101** `unknown-node`" in value
    assert REGISTRY["PF101"].explanation in value
    assert "did you mean 'look_at'?" in value


# ---------------------------------------------------------------------- definition


async def test_definition_into_play_definitions_python_vocabulary_and_includes(client, tmp_path):
    (tmp_path / "extra.play").write_text("turning\n", "utf-8")
    text = CHASE.replace("import nao\n", 'import nao\ninclude "extra.play"\n') + "extra\n"
    uri = open_doc(client, tmp_path / "goto.play", text)
    await published(client, uri, version=1)

    async def goto(position):
        result = await client.text_document_definition_async(lsp.DefinitionParams(
            text_document=ident(uri), position=position))
        return result or []

    [here] = await goto(pos(text, "following", delta=3))
    assert here.uri == uri and here.range.start == pos(text, "following |")

    [leaf] = await goto(pos(text, "look_at"))
    leaves = REPO / "stdlib" / "nao" / "leaves.py"
    assert Path(leaf.uri.removeprefix("file://")).resolve() == leaves.resolve()
    source = leaves.read_text("utf-8").splitlines()
    assert source[leaf.range.start.line].startswith("class LookAt")

    [evaluation] = await goto(pos(text, "battery_low"))
    assert evaluation.uri.endswith("/stdlib/nao/evaluations.py")
    line = (REPO / "stdlib/nao/evaluations.py").read_text("utf-8").splitlines()[evaluation.range.start.line]
    assert "def battery_low" in line or line.startswith("@evaluation")

    [included] = await goto(pos(text, "extra.play", delta=1))
    assert included.uri == (tmp_path / "extra.play").as_uri()
    [root] = await goto(pos(text, "\nextra", delta=2))
    assert root.uri == (tmp_path / "extra.play").as_uri()

    [state] = await goto(pos(text, "switch to sit", delta=11))
    assert state.range.start == pos(text, "sit, switch")

    [param] = await goto(pos(text, "speed=speed", delta=7))
    assert param.range.start == pos(text, "speed=0.1")


# ---------------------------------------------------------------------- completion


async def complete_at(client, uri, text, marker="@"):
    offset = text.index(marker)
    clean = text.replace(marker, "", 1)
    change_doc(client, uri, 100 + len(clean), clean)
    line = clean.count("\n", 0, offset)
    column = offset - (clean.rfind("\n", 0, offset) + 1)
    result = await client.text_document_completion_async(lsp.CompletionParams(
        text_document=ident(uri), position=lsp.Position(line, column)))
    items = result.items if isinstance(result, lsp.CompletionList) else result
    return {item.label: item for item in items}


async def test_completion_of_nodes_evaluations_keys_and_scheme_types(client, tmp_path):
    uri = open_doc(client, tmp_path / "complete.play", CHASE)
    await published(client, uri, version=1)

    nodes = await complete_at(client, uri, CHASE + "\nsearching_more:\n  loo@\n")
    assert {"look_at", "following", "searching", "head_search", "walk_to"} <= set(nodes)
    assert nodes["look_at"].kind == lsp.CompletionItemKind.Class
    assert nodes["following"].kind == lsp.CompletionItemKind.Module
    assert "battery_low" not in nodes  # an evaluation is no node

    evaluations = await complete_at(client, uri, CHASE + "\nx | gain=1.0:\n  turning, whenever @\n")
    assert {"battery_low", "far", "time_ago", "always", "gain"} <= set(evaluations)
    assert evaluations["battery_low"].kind == lsp.CompletionItemKind.Function
    assert "-> bool" in evaluations["battery_low"].detail
    assert "look_at" not in evaluations

    keys = await complete_at(client, uri, CHASE + "\nwalk_to, whenever far | @\n")
    assert "speed" in keys and keys["speed"].insert_text == "speed="
    assert "threshold" in keys  # far's parameter: config goes to the evaluations too
    assert "target" not in keys
    given = await complete_at(client, uri, CHASE + "\nwalk_to | speed=0.2, @\n")
    assert "speed" not in given and "stop_distance" in given

    schemes = await complete_at(client, uri, CHASE + "\ntargeting @\n")
    assert "ball" in schemes and schemes["ball"].kind == lsp.CompletionItemKind.Enum
    assert schemes["ball"].sort_text < schemes["filtered_ball"].sort_text  # produced first

    states = await complete_at(client, uri, CHASE.replace("switch to sit", "switch to @"))
    assert set(states) == {"sit"}

    clauses = await complete_at(client, uri, CHASE + "\nturning, @\n")
    assert {"whenever", "priority of", "switch to"} <= set(clauses)


# ---------------------------------------------------------------------- symbols


async def test_document_symbols_are_definitions_and_top_level_statements(client, tmp_path):
    uri = open_doc(client, tmp_path / "symbols.play", CHASE)
    await published(client, uri, version=1)
    symbols = await client.text_document_document_symbol_async(lsp.DocumentSymbolParams(
        text_document=ident(uri)))
    names = [(s.name, s.kind) for s in symbols]
    assert names == [("import nao", lsp.SymbolKind.Package), ("ball_chase", lsp.SymbolKind.Field),
                     ("sit", lsp.SymbolKind.Field), ("ball_chase", lsp.SymbolKind.Class),
                     ("following", lsp.SymbolKind.Class), ("searching", lsp.SymbolKind.Class)]
    following = symbols[4]
    assert [c.name for c in following.children] == ["look_at", "walk_to", "head_search"]
    assert following.detail == "following | speed=0.1:"
    assert symbols[1].detail == "switch to sit if battery_low"
    assert symbols[3].children[1].detail.startswith("targeting ball · whenever time_ago < 2")


# ---------------------------------------------------------------------- other encodings


@pytest.mark.parametrize("encoding,character", [("utf-32", 17), ("utf-8", 21)])
async def test_negotiated_position_encodings(encoding, character, tmp_path):
    config = ClientServerConfig(server_command=SERVER, client_factory=make_client)
    client = await config.start()
    try:
        result = await initialize(client, [encoding, "utf-16"])
        assert result.capabilities.position_encoding == encoding
        text = 'import console\nsay | text="ü😀", volume=3\n'
        uri = open_doc(client, tmp_path / "enc.play", text)
        params = await published(client, uri, version=1)
        [d] = params.diagnostics
        assert (d.code, d.range.start.line, d.range.start.character) == ("PF105", 1, character)
        assert d.range.end.character == character + len("volume")
        hover = await client.text_document_hover_async(lsp.HoverParams(
            text_document=ident(uri), position=lsp.Position(1, character + 1)))
        assert "PF105" in hover.contents.value
        await client.shutdown_session()
    finally:
        await client.stop()

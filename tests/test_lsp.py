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
from urllib.parse import unquote, urlparse

import pytest
import pytest_lsp
from lsprotocol import types as lsp
from pytest_lsp import ClientServerConfig, LanguageClient, client_capabilities
from pytest_lsp.client import DEFAULT_CLIENT_FEATURES, register_lsp_features
from pygls.protocol import default_converter

from playful.diagnostics.codes import REGISTRY

pytestmark = [pytest.mark.asyncio(loop_scope="module"),
              pytest.mark.xdist_group("lsp")]  # one worker: the module's server started once

REPO = Path(__file__).parent.parent
SERVER = [sys.executable, "-m", "playful.cli.playc", "lsp"]
TIMEOUT = 20.0

# A vocabulary of the tests' own, so what hover and completion must say does not depend on
# the details of the stdlib's (which follow the simulation).
VOCABULARY = textwrap.dedent('''\
    from playful import Key, Leaf, SchemeType, evaluation


    class Detector(Leaf):
        """Push one scheme per object seen, id = its colour."""
        out: SchemeType = "blob"


    class Tracker(Leaf):
        """Keep the target centred in the head camera."""
        resources = ("head",)
        aliases = ("tracking",)
        frequency = 20.0
        gain: float = 0.5
        target: Key


    class Stepper(Leaf):
        """Walk to the target; stop near it."""
        resources = ("legs",)
        speed: float = 0.1
        stop_distance: float = 0.25
        target: Key


    class Scan(Leaf):
        """Sweep the head."""
        resources = ("head",)
        period: float = 4.0


    class Spin(Leaf):
        resources = ("legs",)
        rate: float = 0.4


    class Rest(Leaf):
        resources = ("legs",)


    @evaluation
    def near(target: Key, memory, threshold: float = 0.3) -> bool:
        """True when the target is closer than `threshold` metres."""
        return False


    @evaluation
    def seen_ago(target: Key, memory, now: float) -> float:
        """Seconds since the target was last seen."""
        return 0.0


    @evaluation
    def tired(robot, level: float = 0.2) -> bool:
        """The battery is below `level`."""
        return False


    @evaluation
    def fresh(robot):
        return True
    ''')

CHASE = textwrap.dedent("""\
    import "robot_nodes.py"

    chase, switch to rest if tired
    rest, switch to chase if fresh

    chase:
      detector | out=blob
      targeting blob: following, whenever seen_ago < 2, priority of 2 + 1/seen_ago
      searching, priority of 1

    following | speed=0.1:
      tracker, whenever seen_ago < 1, priority of 2
      stepper, whenever not near | speed=speed
      scan, priority of 1

    searching:
      spin
      scan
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
    """Write ``text`` to ``path`` (with the tests' vocabulary beside it) and open it."""
    (path.parent / "robot_nodes.py").write_text(VOCABULARY, "utf-8")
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


async def test_crlf_line_endings_and_form_feeds(client, tmp_path):
    # LSP lines end at \r\n, \r or \n; a form feed (Python's str.splitlines would split there)
    # inside a comment ends nothing.
    text = "import nao\r\n# page\x0cbreak\r\nlook_att\r\n"
    uri = open_doc(client, tmp_path / "crlf.play", text)
    params = await published(client, uri, version=1)
    [d] = params.diagnostics
    assert (d.code, d.range.start.line, d.range.start.character, d.range.end.character) == ("PF101", 2, 0, 8)
    mark = len(client.published)
    change_doc(client, uri, 2, edit=(lsp.Range(lsp.Position(2, 7), lsp.Position(2, 8)), ""))  # look_at
    params = await published(client, uri, version=2, after=mark)
    assert [d.code for d in params.diagnostics] == ["PF502"]  # look_at needs a target


async def test_hover_and_definition_on_an_import(client, tmp_path):
    text = 'import "robot_nodes.py"\nspin\n'
    uri = open_doc(client, tmp_path / "imports.play", text)
    await published(client, uri, version=1)
    value = await hover_text(client, uri, pos(text, "robot_nodes", delta=2))
    assert "**vocabulary** `robot_nodes.py`" in value and "`tracker`" in value and "`tired`" in value
    [target] = await client.text_document_definition_async(lsp.DefinitionParams(
        text_document=ident(uri), position=pos(text, "robot_nodes", delta=2)))
    assert target.uri == (tmp_path / "robot_nodes.py").as_uri()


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


async def test_rapid_edits_are_coalesced_and_only_the_newest_text_is_published(client, tmp_path):
    uri = open_doc(client, tmp_path / "typing.play", "import nao\n")
    await published(client, uri, version=1)
    mark = len(client.published)
    text = "import nao\n"
    for version, char in enumerate("turnin", start=2):  # typing `turnin`: PF101 at the end
        text += char
        change_doc(client, uri, version, text)
    final = await published(client, uri, version=7, after=mark)
    assert [d.code for d in final.diagnostics] == ["PF101"]
    assert "did you mean 'turning'?" in final.diagnostics[0].message
    versions = [p.version for p in client.published[mark:] if p.uri == uri]
    assert versions == sorted(versions) and versions[-1] == 7


async def test_closing_a_buffer_clears_its_diagnostics(client, tmp_path):
    uri = open_doc(client, tmp_path / "closing.play", "import nao\nlook_att\n")
    params = await published(client, uri, version=1)
    assert params.diagnostics
    mark = len(client.published)
    client.text_document_did_close(lsp.DidCloseTextDocumentParams(text_document=ident(uri)))
    params = await published(client, uri, after=mark)
    assert list(params.diagnostics) == []


# ---------------------------------------------------------------------- hover


async def hover_text(client, uri, position) -> str:
    result = await client.text_document_hover_async(lsp.HoverParams(text_document=ident(uri),
                                                                     position=position))
    if result is None:
        return ""
    assert result.contents.kind == lsp.MarkupKind.Markdown
    return result.contents.value


async def test_hover_on_a_leaf_shows_signature_resources_target_and_doc(client, tmp_path):
    uri = open_doc(client, tmp_path / "chase.play", CHASE)
    await published(client, uri, version=1)
    hover = await client.text_document_hover_async(lsp.HoverParams(
        text_document=ident(uri), position=pos(CHASE, "tracker", delta=2)))
    value = hover.contents.value
    assert "```playful\ntracker | gain: float = 0.5\n```" in value  # the signature
    assert "**leaf** `tracker`" in value
    assert "resources: `head`" in value
    assert "needs a target" in value
    assert "aliases: `tracking`" in value
    assert "ticks at 20 Hz" in value
    assert "Keep the target centred in the head camera." in value  # the docstring
    assert hover.range.start == pos(CHASE, "tracker")
    assert hover.range.end == pos(CHASE, "tracker", delta=len("tracker"))
    scan = await hover_text(client, uri, pos(CHASE, "scan"))
    assert "resources: `head`" in scan and "needs a target" not in scan


async def test_hover_on_a_stdlib_leaf(client, tmp_path):
    text = "import nao\ntargeting ball: look_at\nball_detection\n"
    uri = open_doc(client, tmp_path / "nao.play", text)
    await published(client, uri, version=1)
    value = await hover_text(client, uri, pos(text, "look_at"))
    assert "**leaf** `look_at`" in value and "resources: `head`" in value and "needs a target" in value


async def test_hover_on_an_evaluation_shows_return_type_and_parameters(client, tmp_path):
    uri = open_doc(client, tmp_path / "chase2.play", CHASE)
    await published(client, uri, version=1)
    value = await hover_text(client, uri, pos(CHASE, "seen_ago"))
    assert "```playful\nseen_ago() -> number\n```" in value
    assert "needs a target" in value
    assert "passed by the engine: `target`, `memory`, `now`" in value
    assert "Seconds since the target was last seen." in value
    value = await hover_text(client, uri, pos(CHASE, "tired"))
    assert "tired(level: float = 0.2) -> bool" in value
    assert "needs a target" not in value
    value = await hover_text(client, uri, pos(CHASE, "fresh"))
    assert "returns: untyped" in value and "PF203" in value


async def test_hover_on_definitions_parameters_config_keys_and_scheme_types(client, tmp_path):
    uri = open_doc(client, tmp_path / "chase3.play", CHASE)
    await published(client, uri, version=1)
    use = await hover_text(client, uri, pos(CHASE, "following"))
    assert "```playful\nfollowing | speed=0.1:\n```" in use
    assert "**definition** `following`" in use and "`speed: float = 0.1`" in use
    assert "children: `tracker`, `stepper`, `scan`" in use
    header = await hover_text(client, uri, pos(CHASE, "following |"))
    assert header == use
    param = await hover_text(client, uri, pos(CHASE, "speed=speed", delta=7))
    assert "speed: float = 0.1" in param and "parameter of definition `following`" in param
    key = await hover_text(client, uri, pos(CHASE, "speed=speed"))
    assert "parameter of leaf `stepper`" in key and "speed: float = 0.1" in key
    out = await hover_text(client, uri, pos(CHASE, "out=blob"))
    assert 'out: SchemeType = "blob"' in out and "parameter of leaf `detector`" in out
    scheme = await hover_text(client, uri, pos(CHASE, "targeting blob", delta=11))
    assert "**scheme type** `blob`, produced by:" in scheme and "`detector` (line 7)" in scheme
    state = await hover_text(client, uri, pos(CHASE, "switch to rest", delta=11))
    assert "**state** `rest` (line 4)" in state


async def test_hover_on_a_diagnostic_shows_the_registry_explanation(client, tmp_path):
    text = "import nao\nlook_att\n"
    uri = open_doc(client, tmp_path / "explain.play", text)
    await published(client, uri, version=1)
    value = await hover_text(client, uri, lsp.Position(1, 3))
    assert "**PF101** `unknown-node` (error): unknown node 'look_att'" in value
    assert REGISTRY["PF101"].explanation in value
    assert "did you mean 'look_at'?" in value


# ---------------------------------------------------------------------- definition


async def test_definition_into_play_definitions_python_vocabulary_and_includes(client, tmp_path):
    (tmp_path / "extra.play").write_text("spin\n", "utf-8")
    text = CHASE.replace('import "robot_nodes.py"\n', 'import "robot_nodes.py"\ninclude "extra.play"\n') \
        + "extra\n"
    uri = open_doc(client, tmp_path / "goto.play", text)
    await published(client, uri, version=1)
    vocabulary = (tmp_path / "robot_nodes.py").as_uri()
    lines = VOCABULARY.splitlines()

    async def goto(position):
        result = await client.text_document_definition_async(lsp.DefinitionParams(
            text_document=ident(uri), position=position))
        return result or []

    [here] = await goto(pos(text, "following", delta=3))
    assert here.uri == uri and here.range.start == pos(text, "following |")

    [leaf] = await goto(pos(text, "tracker"))
    assert leaf.uri == vocabulary and lines[leaf.range.start.line] == "class Tracker(Leaf):"

    [evaluation] = await goto(pos(text, "tired"))
    assert evaluation.uri == vocabulary
    assert lines[evaluation.range.start.line] in ("@evaluation", "def tired(robot, level: float = 0.2) -> bool:")

    [key] = await goto(pos(text, "speed=speed"))  # a leaf parameter: its line in the class
    assert key.uri == vocabulary and lines[key.range.start.line].strip() == "speed: float = 0.1"
    assert key.range.start.character == 4

    [included] = await goto(pos(text, "extra.play", delta=1))
    assert included.uri == (tmp_path / "extra.play").as_uri()
    [root] = await goto(pos(text, "\nextra", delta=2))
    assert root.uri == (tmp_path / "extra.play").as_uri()

    [state] = await goto(pos(text, "switch to rest", delta=11))
    assert state.range.start == pos(text, "rest, switch")

    [param] = await goto(pos(text, "speed=speed", delta=7))
    assert param.range.start == pos(text, "speed=0.1")

    [producer] = await goto(pos(text, "targeting blob", delta=11))
    assert producer.range.start == pos(text, "blob")  # `out=blob` of the detector


async def test_definition_into_the_stdlib_vocabulary(client, tmp_path):
    text = "import nao\ntargeting ball: look_at\nball_detection\n"
    uri = open_doc(client, tmp_path / "nao_goto.play", text)
    await published(client, uri, version=1)
    [leaf] = await client.text_document_definition_async(lsp.DefinitionParams(
        text_document=ident(uri), position=pos(text, "look_at")))
    leaves = Path(unquote(urlparse(leaf.uri).path))
    assert leaves.resolve() == (REPO / "stdlib" / "nao" / "leaves.py").resolve()
    assert leaves.read_text("utf-8").splitlines()[leaf.range.start.line].startswith("class ")


# ---------------------------------------------------------------------- completion


async def complete_at(client, uri, text, marker="@"):
    """Completion items at ``marker`` once the buffer holds ``text`` (without the marker)."""
    offset = text.index(marker)
    clean = text.replace(marker, "", 1)
    complete_at.version += 1
    change_doc(client, uri, complete_at.version, clean)
    position = lsp.Position(clean.count("\n", 0, offset), offset - (clean.rfind("\n", 0, offset) + 1))
    result = await client.text_document_completion_async(lsp.CompletionParams(
        text_document=ident(uri), position=position))
    items = result.items if isinstance(result, lsp.CompletionList) else result
    return {item.label: item for item in items}


complete_at.version = 1


async def test_completion_of_nodes_evaluations_keys_and_scheme_types(client, tmp_path):
    uri = open_doc(client, tmp_path / "complete.play", CHASE)
    await published(client, uri, version=1)

    nodes = await complete_at(client, uri, CHASE + "\nsearching_more:\n  tra@\n")
    assert {"tracker", "tracking", "following", "searching", "scan", "stepper"} <= set(nodes)
    assert nodes["tracker"].kind == lsp.CompletionItemKind.Class
    assert nodes["following"].kind == lsp.CompletionItemKind.Module
    assert "tired" not in nodes  # an evaluation is no node
    assert "targeting" in nodes

    evaluations = await complete_at(client, uri, CHASE + "\nx | gain=1.0:\n  spin, whenever @\n")
    assert {"tired", "near", "seen_ago", "always", "never", "gain"} <= set(evaluations)
    assert evaluations["tired"].kind == lsp.CompletionItemKind.Function
    assert evaluations["tired"].detail == "tired(level: float = 0.2) -> bool"
    assert evaluations["gain"].kind == lsp.CompletionItemKind.Variable
    assert "tracker" not in evaluations

    keys = await complete_at(client, uri, CHASE + "\ntargeting blob: stepper, whenever near | @\n")
    assert {"speed", "stop_distance", "threshold"} <= set(keys)  # the leaf's and near's
    assert keys["speed"].insert_text == "speed="
    assert "target" not in keys and "level" not in keys
    given = await complete_at(client, uri, CHASE + "\nstepper | speed=0.2, @\n")
    assert "speed" not in given and "stop_distance" in given
    defined = await complete_at(client, uri, CHASE + "\nfollowing | @\n")
    assert set(defined) == {"speed"}

    schemes = await complete_at(client, uri, CHASE + "\ntargeting @\n")
    assert "blob" in schemes and schemes["blob"].kind == lsp.CompletionItemKind.Enum
    values = await complete_at(client, uri, CHASE + "\ndetector | out=@\n")
    assert "blob" in values

    states = await complete_at(client, uri, CHASE.replace("switch to rest", "switch to @"))
    assert set(states) == {"rest"}

    clauses = await complete_at(client, uri, CHASE + "\nspin, @\n")
    assert {"whenever", "priority of", "switch to"} <= set(clauses)

    nothing = await complete_at(client, uri, CHASE + "\nspin  # a comment @\n")
    assert nothing == {}

    (tmp_path / "other.play").write_text("spin\n", "utf-8")
    files = await complete_at(client, uri, 'include "@\n' + CHASE)
    assert "other.play" in files and files["other.play"].kind == lsp.CompletionItemKind.File
    vocabularies = await complete_at(client, uri, "import @\n" + CHASE)
    assert {"nao", "console"} <= set(vocabularies)


# ---------------------------------------------------------------------- symbols


async def test_document_symbols_are_definitions_and_top_level_statements(client, tmp_path):
    uri = open_doc(client, tmp_path / "symbols.play", CHASE)
    await published(client, uri, version=1)
    symbols = await client.text_document_document_symbol_async(lsp.DocumentSymbolParams(
        text_document=ident(uri)))
    names = [(s.name, s.kind) for s in symbols]
    assert names == [('import robot_nodes.py', lsp.SymbolKind.Package), ("chase", lsp.SymbolKind.Field),
                     ("rest", lsp.SymbolKind.Field), ("chase", lsp.SymbolKind.Class),
                     ("following", lsp.SymbolKind.Class), ("searching", lsp.SymbolKind.Class)]
    following = symbols[4]
    assert [c.name for c in following.children] == ["tracker", "stepper", "scan"]
    assert following.detail == "following | speed=0.1:"
    assert following.range.start == pos(CHASE, "following |")
    assert following.range.end == pos(CHASE, "scan, priority of 1", delta=len("scan, priority of 1"))
    assert symbols[1].detail == "switch to rest if tired"
    assert symbols[3].children[1].detail.startswith("targeting blob · whenever seen_ago < 2")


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


async def test_vocabularies_from_the_command_line_and_initialization_options(tmp_path):
    config = ClientServerConfig(server_command=SERVER + ["-I", "console"], client_factory=make_client)
    client = await config.start()
    try:
        capabilities = client_capabilities("neovim")
        await client.initialize_session(lsp.InitializeParams(
            capabilities=capabilities, initialization_options={"imports": ["nao"], "debounce": 0.01}))
        text = "say, priority of 2\nturning, priority of 1\n"  # no import: console from -I, nao from options
        uri = open_doc(client, tmp_path / "noimport.play", text)
        params = await published(client, uri, version=1)
        assert list(params.diagnostics) == []
        value = await hover_text(client, uri, lsp.Position(0, 1))
        assert "**leaf** `say`" in value
        await client.shutdown_session()
    finally:
        await client.stop()

"""The JSON IR: schema-valid, deterministic, round-trips, spans back to the sources."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import jsonschema
import pytest

from playful.pipeline import compile_file
from playful.ir.serialize import IRError, dump, load, schema

from helpers import PAPER

# The paper's robot scripts use the nao vocabulary; its abstract examples (a1, e1, ...) a test one.
# The one-line fragments about `following`/`looking` are parse-only (their names come from elsewhere).
PAPER_SCRIPTS = ["algorithm2.play", "script_description.play", "multiple_balls.play", "filtering.play",
                 "refactoring.play", "original_forms.play", "fragment_targeting.play",
                 "fragment_priorities.play", "fragment_state_machine.play", "fragment_configuration.play"]
ABSTRACT = str(PAPER / "abstract.py")


def imports_for(name: str) -> tuple[str, ...]:
    return ("nao",) if (PAPER / name).read_text().count("ball") else (ABSTRACT,)


def compiled(path: Path, **options) -> dict:
    result = compile_file(path, **options)
    assert result.ir is not None, [d.message for d in result.errors()]
    data = result.ir.to_json()
    jsonschema.validate(data, schema())
    return data


@pytest.mark.parametrize("name", PAPER_SCRIPTS)
def test_paper_scripts_compile_to_schema_valid_ir(name):
    ir = compiled(PAPER / name, display=name, imports=imports_for(name))
    text = dump(ir)
    assert dump(load(text)) == text
    assert load(text).to_json() == ir
    assert json.loads(text) == ir


def test_compile_is_deterministic():
    first = dump(compiled(PAPER / "algorithm2.play", display="a.play", imports=("nao",)))
    second = dump(compiled(PAPER / "algorithm2.play", display="a.play", imports=("nao",)))
    assert first == second


def test_algorithm_2_ir_shape():
    ir = compiled(PAPER / "algorithm2.play", display="algorithm2.play", imports=("nao",))
    assert ir["playful_ir"] == 2
    root = ir["root"]["statements"]
    assert [s["node"] for s in root] == ["ball_chase", "sit"]
    assert root[0]["switch"][0]["to"] == "sit"
    assert root[0]["switch"][0]["if"]["evaluation"] == "battery_low"
    definitions = {d["name"]: d for d in ir["definitions"]}
    assert list(definitions) == ["ball_chase", "following", "looking", "searching"]
    following = definitions["ball_chase"]["statements"][1]
    assert following["node"] == "following" and following["kind"] == "definition"
    assert following["targeting"] == "ball"
    assert following["whenever"][0]["op"] == "<"
    assert following["priority"][0]["value"] == {"number": 2, "span": [0, 6, 63, 6, 64]}
    detection = definitions["ball_chase"]["statements"][0]
    assert detection["kind"] == "leaf"
    assert detection["config"][0]["value"] == {"name": "ball"}
    # spans point back at the node token in the source
    source = ir["sources"][0]
    assert source["path"] == "algorithm2.play"
    _, line, col, _, end_col = following["span"]
    assert source["text"].splitlines()[line - 1][col - 1:end_col - 1] == "following"


def test_definition_parameters_are_params_in_the_ir(tmp_path):
    script = tmp_path / "p.play"
    script.write_text("import nao\nfollow | speed=0.1:\n  turning, whenever speed > 0 | speed=speed\n"
                      "follow | speed=0.2\n")
    ir = compiled(script)
    (follow,) = ir["definitions"]
    assert follow["params"][0]["value"] == {"number": 0.1}
    walk = follow["statements"][0]
    assert walk["config"][0]["value"] == {"param": "speed"}
    assert walk["whenever"][0]["args"][0]["param"] == "speed"


def test_included_root_is_a_definition_named_by_stem(tmp_path):
    shutil.copy(PAPER / "algorithm2.play", tmp_path / "ball_tracking.play")
    main = tmp_path / "main.play"
    main.write_text('include "ball_tracking.play"\nball_tracking, whenever always\n')
    ir = compiled(main, imports=("nao",))
    assert [s["path"] for s in ir["sources"]][0] == str(main)
    tracking = next(d for d in ir["definitions"] if d["name"] == "ball_tracking")
    assert tracking["origin"] == "include"
    assert [s["node"] for s in tracking["statements"]] == ["ball_chase", "sit"]
    assert ir["root"]["statements"][0]["kind"] == "definition"
    assert tracking["statements"][0]["span"][0] == 1  # spans into the included source


def test_errors_give_no_ir(tmp_path):
    script = tmp_path / "bad.play"
    script.write_text("a, whenever\n")
    assert compile_file(script).ir is None


@pytest.mark.parametrize("text, message", [
    ("not json", "not JSON"),
    ("[1, 2]", "version field is missing"),
    ('{"playful_ir": 99}', "version 99 is not supported"),
])
def test_bad_ir_documents_are_refused_clearly(text, message):
    with pytest.raises(IRError, match=message):
        load(text)


@pytest.mark.parametrize("name", sorted(p.name for p in (PAPER.parent.parent.parent / "examples").glob("*.play")))
def test_every_example_compiles_to_a_schema_valid_ir_that_reads_back_equal(name):
    path = PAPER.parent.parent.parent / "examples" / name
    data = compiled(path, imports=("nao",) if "ball" in path.read_text() else ())
    assert load(dump(data)).to_json() == data

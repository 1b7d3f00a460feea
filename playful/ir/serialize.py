"""Reading and writing IR documents.

``dump`` is deterministic (key order as built, two-space indent, UTF-8 kept), so
``dump(load(text)) == text`` for every IR this toolchain writes.
"""

from __future__ import annotations

import json
from importlib import resources
from typing import Any

from .lower import IR_VERSION


class IRError(Exception):
    """An IR document that cannot be used: not JSON, wrong version, wrong shape."""


def dump(ir: dict[str, Any]) -> str:
    return json.dumps(ir, indent=2, ensure_ascii=False) + "\n"


def load(text: str) -> dict[str, Any]:
    """Parse an IR document and check its version; raises :class:`IRError`."""
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise IRError(f"not JSON: {exc.msg} at line {exc.lineno}, column {exc.colno}") from exc
    if not isinstance(data, dict) or "playful_ir" not in data:
        raise IRError("not a Playful IR: the 'playful_ir' version field is missing")
    version = data["playful_ir"]
    if version != IR_VERSION:
        raise IRError(f"IR version {version!r} is not supported (this toolchain reads version {IR_VERSION}); "
                      "recompile the script with this playc")
    return data


def schema() -> dict[str, Any]:
    """The JSON Schema of the IR, shipped in the package."""
    return json.loads(resources.files(__package__).joinpath("schema.json").read_text("utf-8"))

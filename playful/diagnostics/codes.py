"""THE registry of diagnostic codes.

Every code the toolchain can report is created here, once: its short name,
severity, message template (``str.format`` fields), an explanation ("what it
does / why") and an example. Messages are worded nowhere else; the text
renderer, ``playc explain``, SARIF ``rules[]`` and the man page all read this
table.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum


class Severity(str, Enum):
    ERROR = "error"
    WARNING = "warning"


@dataclass(frozen=True, slots=True)
class Code:
    """One diagnostic code and everything said about it."""

    code: str
    name: str
    severity: Severity
    template: str
    explanation: str
    example: str = ""

    def format(self, **fields: object) -> str:
        return self.template.format(**fields)


_E, _W = Severity.ERROR, Severity.WARNING


def _reflow(text: str) -> str:
    """Join the source-wrapped lines of each paragraph into one line."""
    paragraphs = [" ".join(p.split()) for p in text.strip().split("\n\n")]
    return "\n\n".join(paragraphs)

REGISTRY: dict[str, Code] = {}


def _code(code: str, name: str, severity: Severity, template: str, explanation: str,
          example: str = "") -> Code:
    entry = Code(code, name, severity, template, _reflow(explanation), example.strip("\n"))
    REGISTRY[code] = entry
    return entry


PF001 = _code(
    "PF001", "syntax-error", _E, "{detail}",
    """
The text is not Playful: a token appears where the grammar does not allow it, a
string is not closed, a character is not part of the language, the file is not
UTF-8, or expressions are nested too deeply. The message says what was expected
there. Every syntax error of a file is reported, one per logical line.
""",
    """
ball_chase, switch sit if battery_low     # PF001: expected 'to' after 'switch'
""")

PF002 = _code(
    "PF002", "bad-indentation", _E, "{detail}",
    """
Blocks are given by indentation. All statements of one definition start with
exactly the same leading whitespace, deeper than the definition's header. Mixing
tabs and spaces between the lines of one block, indenting a line that follows no
definition header, or dedenting to a level that was never opened is an error,
because the tree you meant cannot be told from the text.
""",
    """
following:
  looking
    walk_to, whenever far     # PF002: unexpected indentation
""")

PF003 = _code(
    "PF003", "include-not-found", _E, "included file {path!r} not found (looked in {where})",
    """
An `include "file.play"` is resolved relative to the directory of the file that
holds it, then along the search path: the package's stdlib, then the
`include-path` of `[tool.playful]` in the nearest pyproject.toml.
""",
    """
include "ball_trackin.play"     # PF003: not found
""")

PF004 = _code(
    "PF004", "include-cycle", _E, "include cycle: {cycle}",
    """
A file includes itself, directly or through other files. The included root of a
file is a node of the including program, so a cycle would be an infinite tree.
""",
    """
# a.play
include "b.play"     # PF004 when b.play includes a.play
""")

PF101 = _code(
    "PF101", "unknown-node", _E, "unknown node {name!r}",
    """
A statement names a node that is no definition of the program, no included
file's root and no leaf of an imported vocabulary. Usually a typo or a missing
`import`.
""",
    """
import nao
look_att     # PF101: unknown node 'look_att'; did you mean 'look_at'?
""")

PF102 = _code(
    "PF102", "unknown-evaluation", _E, "unknown evaluation {name!r}",
    """
A name in an expression is neither a parameter of the enclosing definition nor
an evaluation of an imported vocabulary or the built-ins. The original
implementation silently treated such names as False; Playful reports them.
""",
    """
look_at, whenever time_agoo < 1     # PF102
""")

PF103 = _code(
    "PF103", "duplicate-name", _E, "{name!r} is defined more than once",
    """
One name means one thing in a program: a definition, an included root, a
vocabulary leaf, a vocabulary evaluation and a built-in may not share a name,
and an explicit `program:` may not stand beside top-level statements.
""",
    """
following:
  looking
following:          # PF103: 'following' is defined more than once
  walk_to
""")

PF104 = _code(
    "PF104", "recursive-composite", _E, "definition {name!r} contains itself: {cycle}",
    """
A definition uses itself, directly or through other definitions. Behavior trees
are finite; a recursive composite would expand forever.
""",
    """
looking:
  looking, whenever far     # PF104
""")

PF105 = _code(
    "PF105", "unknown-config-key", _E, "config key {key!r} {problem}",
    """
A `| key = value` pair is passed to the statement's node and to each of its
evaluations that declares a parameter of that name. A key that nobody declares
would be silently ignored, so it is an error.
""",
    """
walk_to | sped=0.2     # PF105
""")

PF106 = _code(
    "PF106", "vocabulary-not-found", _E, "vocabulary {name!r} not found or unreadable: {reason}",
    """
An `import` (or `-I`, `--sim`, or `vocabularies` in pyproject.toml) names a
vocabulary the checker cannot find as a file, or cannot read.
""",
    """
import naoo     # PF106
""")

PF107 = _code(
    "PF107", "unused-definition", _W, "definition {name!r} is never used",
    """
A definition in a file named on the command line is not reachable from the
program's root. Dead code in a behavior is usually a forgotten statement.
""",
    """
spare:          # PF107
  head_search
""")

PF108 = _code(
    "PF108", "unreadable-vocabulary-definition", _E, "{detail}",
    """
A leaf class or evaluation in a vocabulary cannot be read statically: a
non-literal `resources`, a parameter without a default, an unsupported
decorator form. Reported in the Python file, since the checker never runs it.
""",
    """
class look_at(Leaf):
    resources = tuple(HEAD)     # PF108: resources must be a literal tuple
""")

PF201 = _code(
    "PF201", "boolean-expected", _E, "Boolean expected: {what} is {got}",
    """
`whenever`, `if`, `not`, `and` and `or` need Boolean values; a number there is
almost always a missing comparison.
""",
    """
walk_to, whenever distance     # PF201: did you mean `distance > 1`?
""")

PF202 = _code(
    "PF202", "number-expected", _E, "number expected: {what} is {got}",
    """
`priority of`, arithmetic and comparisons need numbers; a Boolean there is a
mistake (Playful does not convert True to 1).
""",
    """
look_at, priority of far     # PF202
""")

PF203 = _code(
    "PF203", "untyped-evaluation", _W, "evaluation {name!r} has no return annotation; its type is not checked",
    """
An evaluation without a return annotation could return anything; the checker
cannot tell a Boolean from a number. Annotate it `-> bool` or `-> float`.
""",
    """
@evaluation
def happy(memory):     # used in a script: PF203 at each use
    ...
""")

PF204 = _code(
    "PF204", "config-type", _E, "config value for {key!r} must be {expected}, got {got}",
    """
A config value does not fit the parameter's annotation: int fits int and float,
float fits float, str fits str, bool fits bool, a bare name or a string fits a
SchemeType, and a definition's parameter fits where its type does.
""",
    """
walk_to | speed="fast"     # PF204: speed must be float
""")

PF301 = _code(
    "PF301", "resource-conflict", _W, "{leaf!r} and {other!r} can claim {resource} at the same time with equal priority",
    """
Two leaves that can be active together claim one resource, and where their paths
in the tree diverge both priorities are constants that can be equal. Which one
runs is then decided by declaration order alone: the paper's "undefined
behavior". Give the branches distinct priorities, or put them in a state machine.
""",
    """
walk_to, whenever far
turning              # PF301: both claim 'legs' at priority 1
""")

PF302 = _code(
    "PF302", "targeted-resource-tie", _W, "instances of {statement!r} tie for resource {resource!r}: no priority depends on the target",
    """
A leaf under `targeting T:` claims a resource, and no priority from the
targeting statement down to that leaf depends on the target. All instances then
tie and the oldest key always wins. Make a priority depend on the target (as the
paper's multiple-balls variant does with `2 + 1/distance`).
""",
    """
targeting ball: following, whenever time_ago < 2, priority of 2     # PF302
""")

PF401 = _code(
    "PF401", "bad-state-machine", _E, "{detail}",
    """
`switch to X` must name exactly one sibling statement of the same parent, and a
`targeting` statement cannot be a state of a machine.
""",
    """
ball_chase, switch to sleep if battery_low     # PF401: no sibling 'sleep'
""")

PF402 = _code(
    "PF402", "unreachable-state", _W, "state {name!r} is not reachable from the initial state {initial!r}",
    """
No chain of transitions leads from the machine's initial state (its first state
in declaration order) to this state, so it never becomes current.
""",
    """
a, switch to b if e1
b, switch to a if e2
c, switch to a if e3     # PF402
""")

PF501 = _code(
    "PF501", "no-producer", _W, "no leaf of the program produces schemes of type {type!r}",
    """
`targeting T` reacts to memory keys of scheme type T, which leaves with a
SchemeType parameter push (`ball_detection | out=ball`). If no leaf used in the
program produces T, the targeted branch can never exist.
""",
    """
targeting balls: following     # PF501 (the producer says out=ball)
""")

PF502 = _code(
    "PF502", "target-needed", _E, "{name!r} needs a target and is used outside any targeting branch",
    """
A leaf with `target: Key` or an evaluation with a `target` parameter without a
default only makes sense inside a `targeting T:` branch, which hands it the key.
""",
    """
look_at, whenever time_ago < 1     # PF502: look_at and time_ago need a target
""")

def lookup(code: str) -> Code | None:
    """The registry entry for ``code`` (case-insensitive), or None."""
    return REGISTRY.get(code.upper())

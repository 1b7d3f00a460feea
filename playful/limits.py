"""Limits shared by the parser, the checker, the IR and the engine (SPEC §14)."""

MAX_EXPRESSION_DEPTH = 256  # nested operators in one expression; a chain of n operands counts n - 1

"""Vocabularies: Python modules of leaves and evaluations (SPEC §4).

``static``/``loader`` read them without importing (for ``playc``);
``builtins`` holds the always-visible evaluations.
"""

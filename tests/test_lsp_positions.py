"""LSP positions <-> the checker's code-point offsets (playful.lsp.positions), no server."""

from __future__ import annotations

import pytest

from playful.lsp.positions import UTF8, UTF16, UTF32, LineIndex, column_of_units, normalise_encoding, units

LINE = 'say | text="ü😀", volume=3'  # 'ü': 1 UTF-16 unit, 2 UTF-8; '😀': 2 UTF-16 units, 4 UTF-8


def test_units_per_encoding():
    assert units("ü😀", UTF32) == 2
    assert units("ü😀", UTF16) == 3
    assert units("ü😀", UTF8) == 6
    assert units("abc", UTF16) == 3


@pytest.mark.parametrize("encoding,expected", [(UTF32, 17), (UTF16, 18), (UTF8, 21)])
def test_column_after_non_ascii(encoding, expected):
    column = LINE.index("volume")  # 17 code points in
    index = LineIndex("import console\n" + LINE + "\n")
    offset = len("import console\n") + column
    assert index.position(offset, encoding) == (1, expected)
    assert index.offset(1, expected, encoding) == offset


def test_inside_a_character_moves_to_its_start():
    # UTF-16 unit 13 is the second half of the emoji's surrogate pair (it starts at unit 12)
    start = LINE.index("😀")
    assert column_of_units(LINE, units(LINE[:start], UTF16) + 1, UTF16) == start
    assert column_of_units(LINE, units(LINE[:start], UTF8) + 2, UTF8) == start


def test_past_the_end_of_a_line_clamps_to_its_end():
    index = LineIndex("ab\ncd\n")
    assert index.offset(0, 99, UTF16) == 2
    assert index.offset(5, 0, UTF16) == len("ab\ncd\n")
    assert index.position(999, UTF16) == (2, 0)


def test_lsp_line_breaks_not_python_ones():
    text = "a\r\nb\rc\x0cd\u2028e\nf"
    index = LineIndex(text)
    assert index.line_count == 4  # \r\n, \r and \n end lines; form feed and U+2028 do not
    assert index.line_text(0) == "a"
    assert index.line_text(1) == "b"
    assert index.line_text(2) == "c\x0cd\u2028e"
    assert index.position(text.index("e"), UTF16) == (2, 4)
    assert index.offset(3, 0, UTF16) == text.index("f")
    assert index.position(text.index("\r"), UTF16) == (0, 1)  # the end of line 0


def test_encoding_names():
    assert normalise_encoding(None) == UTF16
    assert normalise_encoding("utf-32") == UTF32
    assert normalise_encoding("UTF-8") == UTF8
    assert normalise_encoding("latin-1") == UTF16

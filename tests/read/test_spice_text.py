"""SPICE deck text: logical lines, comments, continuations, tokens' positions, and SPICE's
numbers with their suffixes. Reference: SPICE's (ngspice's manual, section 2.1.3) rules,
values written out by hand; numbers exact (the suffix is a decimal exponent: `10u` == 1e-05)."""
from __future__ import annotations

import pytest

from netsim.errors import InputError
from netsim.read.spice_text import Token, cards, is_number, number, split_number


@pytest.mark.parametrize("text,value", [
    ("1k", 1e3), ("10p", 1e-11), ("1meg", 1e6), ("1MEG", 1e6), ("2.2u", 2.2e-6),
    ("4.7µ", 4.7e-6), ("10uF", 1e-5), ("1kohm", 1e3), ("3n", 3e-9), ("5f", 5e-15),
    ("1F", 1e-15), ("1M", 1e-3), ("2g", 2e9), ("1t", 1e12), ("10mil", 2.54e-4),
    (".5", 0.5), ("-3", -3.0), ("1e3", 1e3), ("1.5e-3k", 1.5), ("100", 100.0), ("10V", 10.0),
    ("0.1uF", 1e-7),
])
def test_numbers(text, value):
    assert number(Token(text, 1, 1), "d.cir") == value and is_number(text)


def test_a_suffix_then_digits_is_not_a_number():
    assert split_number("1x2") == (1.0, "x2") and not is_number("1x2") and not is_number("abc")
    with pytest.raises(InputError) as e:
        number(Token("1x2", 4, 9), "d.cir")
    assert str(e.value.pos) == "d.cir:4:9" and "got '1x2'" in e.value.message


def test_cards_title_comments_continuations():
    text = ("My title * not a comment\n"
            "* a comment line\n"
            "R1 a b 1k ; a comment\n"
            "   * an indented comment\n"
            "V1 a 0 PULSE(0 1\n"
            "+ 1m, 2m)\n"
            "\n"
            "C1 b 0 {r*2} $ ngspice comment\n"
            ".param x = 3\n")
    title, cs = cards(text)
    assert title == "My title * not a comment"
    assert [c.line for c in cs] == [3, 5, 8, 9]
    assert [t.text for t in cs[0].tokens] == ["R1", "a", "b", "1k"]
    v = cs[1].tokens
    assert [t.text for t in v] == ["V1", "a", "0", "PULSE", "(", "0", "1", "1m", "2m", ")"]
    assert (v[7].line, v[7].col) == (6, 3) and (v[8].line, v[8].col) == (6, 7)
    assert (v[3].line, v[3].col) == (5, 8)
    assert [t.text for t in cs[2].tokens] == ["C1", "b", "0", "{r*2}"]
    assert [t.text for t in cs[3].tokens] == [".param", "x", "=", "3"]
    assert cs[3].tokens[0].low == ".param" and Token("MID", 1, 1).low == "mid"


def test_a_first_line_continuation_is_its_own_card():
    _, cs = cards("t\n+ R1 a 0 1\n")
    assert [t.text for t in cs[0].tokens] == ["R1", "a", "0", "1"]

"""Ride comfort indices (netsim.studies.comfort) against closed forms and the standard's table.

Sperling's ride index: for a pure sine of peak amplitude A (m/s²) at f (Hz), the index
is the single component W = 0.896 · ((100 A)³ / f · F(f))^(1/10), with Sperling's vertical
weighting F(f) = 0.325 f² (0.5–5.9 Hz), 400/f² (5.9–20 Hz), 1 (above 20 Hz) (Sperling and
Betzhold, 1956; as given e.g. in Garg and Dukkipati, *Dynamics of Railway Vehicle
Systems*, 1984). Components combine as Wz = (Σ W_i¹⁰)^(1/10). The closed form is written
here from those formulas, not from netsim.

ISO 2631-1 Wk: the weighting factors of ISO 2631-1:1997, Table 3 ("principal frequency
weightings", Wk column, factors × 1000, at the nominal one-third-octave band centres),
widely reproduced in public sources. The filter of netsim (Annex A definitions) must give
them within one unit of the last printed digit (the table is rounded to 3-4 digits).
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from netsim.studies.comfort import describe, iso2631_aw, iso2631_weighted, sperling_weight, sperling_wz, wk

# ISO 2631-1:1997 Table 3, Wk, factor x 1000, as printed (the printed digits set the tolerance)
WK_TABLE = {
    0.1: "31.2", 0.125: "48.6", 0.16: "79.0", 0.2: "121", 0.25: "182", 0.315: "263", 0.4: "352",
    0.5: "418", 0.63: "459", 0.8: "477", 1.0: "482", 1.25: "484", 1.6: "494", 2.0: "531",
    2.5: "631", 3.15: "804", 4.0: "967", 5.0: "1039", 6.3: "1054", 8.0: "1036", 10.0: "988",
    12.5: "902", 16.0: "768", 20.0: "636", 25.0: "513", 31.5: "405", 40.0: "314", 50.0: "246",
    63.0: "186", 80.0: "132", 100.0: "88.7", 125.0: "54.0", 160.0: "28.5", 200.0: "15.2",
    250.0: "7.90", 315.0: "3.98", 400.0: "1.95",
}


def _F(f):
    """Sperling's vertical weighting, written from the formula above."""
    if f < 5.9:
        return 0.325 * f * f
    if f < 20.0:
        return 400.0 / (f * f)
    return 1.0


def _closed_form(A, f):
    return 0.896 * ((100.0 * A) ** 3 / f * _F(f)) ** 0.1


@pytest.mark.parametrize("A,f", [(0.7, 2.5), (1.3, 1.25), (0.2, 8.0), (2.0, 4.0), (0.05, 25.0)])
def test_sperling_pure_sine_closed_form(A, f):
    fs, T = 1000.0, 8.0                              # 8 s: a whole number of periods of each f
    t = np.arange(int(T * fs)) / fs
    a = A * np.sin(2 * np.pi * f * t + 0.4)
    assert sperling_wz(a, fs) == pytest.approx(_closed_form(A, f), rel=1e-9)


def test_sperling_offset_ignored_and_components_combine():
    fs = 500.0
    t = np.arange(int(10 * fs)) / fs
    a = 0.5 * np.sin(2 * np.pi * 1.5 * t) + 0.3 * np.cos(2 * np.pi * 7.0 * t) + 2.0
    expected = (_closed_form(0.5, 1.5) ** 10 + _closed_form(0.3, 7.0) ** 10) ** 0.1
    assert sperling_wz(a, fs) == pytest.approx(expected, rel=1e-9)


def test_sperling_weighting_pieces():
    assert sperling_weight(2.0) == pytest.approx(1.3)
    assert sperling_weight(10.0) == pytest.approx(4.0)
    assert sperling_weight(30.0) == 1.0
    assert sperling_weight(0.0) == 0.0


@pytest.mark.parametrize("f,printed", sorted(WK_TABLE.items()))
def test_wk_matches_iso_table(f, printed):
    digits = len(printed.split(".")[1]) if "." in printed else 0
    unit = 10.0 ** -digits                               # one unit of the last printed digit
    assert abs(1000.0 * float(wk(f)) - float(printed)) <= unit


def test_iso_aw_of_a_sine_is_its_weighted_rms():
    fs = 1000.0
    t = np.arange(int(10 * fs)) / fs
    for A, f in ((1.0, 5.0), (0.4, 1.0), (2.0, 16.0)):
        a = A * np.sin(2 * np.pi * f * t)
        assert iso2631_aw(a, fs) == pytest.approx(A / math.sqrt(2) * float(wk(f)), rel=1e-9)
    a = 1.0 * np.sin(2 * np.pi * 5.0 * t)                # the table: 1.039 at 5 Hz
    assert iso2631_aw(a, fs) == pytest.approx(1.039 / math.sqrt(2), rel=1e-3)


def test_iso_weighted_signal_and_dc():
    fs = 200.0
    t = np.arange(2000) / fs
    a = np.sin(2 * np.pi * 2.0 * t) + 3.0                 # the band-limiting high-pass removes DC
    w = iso2631_weighted(a, fs)
    assert np.sqrt(np.mean(w ** 2)) == pytest.approx(iso2631_aw(a, fs), rel=1e-9)
    assert abs(w.mean()) < 1e-9


def test_describe_scales():
    assert describe("sperling", 1.5) == "clearly noticeable"
    assert describe("sperling", 5.0) == "dangerous"
    assert describe("iso2631", 0.2) == "not uncomfortable"
    assert describe("iso2631", 3.0) == "extremely uncomfortable"

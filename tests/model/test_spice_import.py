"""SPICE deck -> netsim netlist YAML (netsim.model.spice_import): what each card becomes,
checked on the loaded netlist against the values written in the deck (exact: the SPICE numbers
are decimal, `10u` == 1e-05), SPICE's PULSE defaults (TD 0, TR = TF = TSTEP, PW = PER = TSTOP:
within the run one pulse that never ends), and the input errors at DECK:LINE:COL."""
from __future__ import annotations

import math

import numpy as np
import pytest

import netsim
from netsim.errors import InputError
from netsim.model.spice_import import to_yaml


def _net(deck: str):
    return netsim.loads(to_yaml(deck, "d.cir", "d"))


def test_elements_values_and_line_comments():
    y = to_yaml("t\nR1 a 0 2.2k\nl1 a b 10uH\nC1 b 0 10uF\nV1 a 0 DC 5\nI1 0 b 1m\n", "d.cir")
    assert '"R1": {type: resistor, nodes: ["a", "ground"], R: 2200.0}    # deck line 2' in y
    net = netsim.loads(y)
    e = net.elements
    assert (e["l1"].value, e["C1"].value, e["R1"].value) == (1e-05, 1e-05, 2200.0)
    assert e["l1"].etype.name == "inductor" and e["I1"].etype.name == "current_source"
    assert float(e["V1"].waveform(0.3)) == 5.0 and float(e["I1"].waveform(0.0)) == 1e-3


def test_pulse_spice_defaults():
    """PULSE(0 1): TD 0, TR = TF = TSTEP (1 us), PW and PER TSTOP: high from 1 us to the end."""
    net = _net("t\nV1 a 0 PULSE(0 2 1m)\nR1 a 0 1\n.tran 1u 5m\n")
    w = net.elements["V1"].waveform
    assert (w.low, w.high, w.delay, w.rise, w.fall) == (0.0, 2.0, 1e-3, 1e-6, 1e-6)
    assert math.isinf(w.width) and math.isinf(w.period)
    assert np.allclose(w(np.array([0.5e-3, 1e-3 + 0.5e-6, 4.999e-3])), [0.0, 1.0, 2.0], rtol=1e-12)
    given = _net("t\nV1 a 0 PULSE(0 1 0 1n 2n 3m 5m)\nR1 a 0 1\n").elements["V1"].waveform
    assert (given.rise, given.fall, given.width, given.period) == (1e-9, 2e-9, 3e-3, 5e-3)


def test_sin_and_pwl():
    net = _net("t\nV1 a 0 SIN(1 2 50 1m)\nI1 0 a PWL(0 0 1m 2 2m 2)\nR1 a 0 1\n")
    s = net.elements["V1"].waveform
    t = 1e-3 + 3e-3
    assert float(s(t)) == pytest.approx(1 + 2 * math.sin(2 * math.pi * 50 * 3e-3), rel=1e-14)
    assert float(s(0.5e-3)) == 1.0
    p = net.elements["I1"].waveform
    assert np.allclose(p(np.array([0.5e-3, 1.5e-3, 3e-3])), [1.0, 2.0, 2.0], rtol=1e-14)


def test_ac_and_tran_analyses():
    net = _net("t\nV1 in 0 AC 1\nR1 in out 1k\nC1 out 0 1u\n.ac dec 10 1 1meg\n.tran 1u 1m 0.1m\n")
    tr = net.analyses["transient"]
    assert (tr.step, tr.stop, tr.start) == (1e-6, 1e-3, 1e-4)
    y = to_yaml("t\nV1 in 0 AC 1\nR1 in out 1k\nC1 out 0 1u\n.ac dec 10 1 1meg\n", "d.cir")
    assert "  ac: {start: 1.0, stop: 1000000.0, points: 10, input: \"V1\"}" in y


def test_params_expressions_and_letter_case():
    """.param names fold to lower case (SPICE ignores case); `{R1*2}` of them; a node spelt
    `mid` and `MID` is one node (its first spelling); F's sense source and K's inductors found
    whatever their case."""
    deck = ("t\n.PARAM R1=1k\n.param rr={r1*2} cc=1n\nV1 IN 0 1\nRa IN MID {RR}\n"
            "Cb mid 0 {cc}\nVs MID x 0\nRx x 0 1\nF1 0 y vs 2\nRy y 0 1\nL1 y 0 1m\nL2 x 0 1m\n"
            "K1 l1 L2 0.5\n")
    net = _net(deck)
    e = net.elements
    assert e["Ra"].value == 2000.0 and e["Cb"].value == 1e-9
    assert e["Cb"].nodes[0] == "MID" and "mid" not in net.nodes
    assert e["F1"].control.ref.text == "i(Vs)" and e["K1"].coupled == ("L1", "L2")


def test_subckt_flattened_with_prefixed_names():
    deck = (".subckt sec a b\nR1 a m 1k\nVs m b 0\nF1 0 b Vs 1\nC1 b 0 1n\n.ends sec\n"
            "V1 in 0 1\nX1 in o1 sec\nX2 o1 o2 SEC\nR9 o2 0 1k\n")
    net = _net("t\n" + deck)
    e = net.elements
    assert set(e) >= {"R.X1.R1", "V.X1.Vs", "F.X2.F1", "C.X2.C1"}
    assert e["R.X1.R1"].nodes == ("in", "X1.m") and e["C.X2.C1"].nodes == ("o2", "ground")
    assert e["F.X2.F1"].control.ref.text == "i(V.X2.Vs)"


ERRORS = {
    "diode": ("t\nR1 a 0 1\n D1 a 0 dm\n", "d.cir:3:2", "D1 is a diode: not supported"),
    "bjt": ("t\nQ1 c b e npn\n", "d.cir:2:1", "bipolar transistor"),
    "model": ("t\n.model dm D\n", "d.cir:2:1", ".model is not supported"),
    "include": ("t\n.include models.lib\n", "d.cir:2:1", ".include is not supported"),
    "lib": ("t\n.lib x.lib tt\n", "d.cir:2:1", ".lib is not supported"),
    "ac lin": ("t\nV1 a 0 AC 1\nR1 a 0 1\n.ac lin 10 1 10\n", "d.cir:4:5", "only dec"),
    "unknown subckt": ("t\nX1 a b filt\n", "d.cir:2:8", "no .subckt named 'filt'"),
    "ports": ("t\n.subckt s a b\nR1 a b 1\n.ends\nX1 a s\n", "d.cir:5:1", "1 nodes for subcircuit"),
    "nested": ("t\n.subckt s a\n.subckt u b\n", "d.cir:3:1", "inside a .subckt"),
    "phase": ("t\nV1 a 0 AC 1 90\nR1 a 0 1\n", "d.cir:2:13", "AC phase other than 0"),
    "poly": ("t\nE1 a 0 poly(1) b 0 1\n", "d.cir:2:8", "polynomial"),
    "pulse no tran": ("t\nV1 a 0 PULSE(0 1)\nR1 a 0 1\n", "d.cir:2:8", "needs a .tran"),
    "unclosed": ("t\nV1 a 0 PULSE(0 1\nR1 a 0 1\n", "d.cir:2:8", "no closing"),
    "param": ("t\n.param x\n", "d.cir:2:8", "NAME = VALUE"),
    "no elements": ("t\n.tran 1u 1m\n", "d.cir", "no elements"),
}


@pytest.mark.parametrize("what", sorted(ERRORS))
def test_unsupported_at_line_col(what):
    text, where, message = ERRORS[what]
    with pytest.raises(InputError) as e:
        to_yaml(text, "d.cir")
    assert str(e.value.pos) == where and message in e.value.message, e.value.lines()


def test_notes_where_netsim_differs_from_the_deck():
    """.tran without UIC (SPICE starts from its operating point), an AC magnitude other than 1
    (netsim's ac is per unit input), skipped output cards: comments in the YAML; an element of
    a subcircuit names its body line and its instance's line."""
    y = to_yaml("t\nV1 in 0 AC 2\nR1 in 0 1k\n.ac dec 2 10 100\n.tran 1u 1m\n.save v(in)\n",
                "d.cir")
    assert "# deck line 5: .tran without UIC: SPICE starts from its operating point" in y
    assert "# deck line 2: V1 AC 2: netsim's ac analysis gives the response to a unit input" in y
    assert "# deck line 6: .save skipped" in y
    assert "without UIC" not in to_yaml("t\nR1 a 0 1\n.tran 1u 1m uic\n", "d.cir")
    y = to_yaml("t\n.subckt s a b\nR1 a b 1\nVs b 0 0\n.ends\nX1 in o s\nV1 in 0 1\n", "d.cir")
    assert '"V.X1.Vs": {type: voltage_source, nodes: ["o", "ground"], waveform: 0.0}' \
           '    # deck line 4 (X1, line 6)' in y

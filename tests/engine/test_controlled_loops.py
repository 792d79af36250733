"""Controlled sources that read their own or each other's through variables.

References by hand (Kirchhoff's laws on the small circuits below)."""
from __future__ import annotations

import numpy as np
import pytest

import netsim
from netsim.errors import SimulationError

SELF = """\
netsim: 1
name: self
elements:
  V1: {type: voltage_source, nodes: [in, ground], waveform: 1}
  H1: {type: ccvs, nodes: [c, ground], control: i(H1), gain: 2}
  R4: {type: resistor, nodes: [c, in], R: 1}
analyses: {transient: {stop: 1 ms, step: 0.5 ms}}
probes: [v(c), i(H1)]
"""


def test_a_ccvs_controlled_by_its_own_current_is_a_resistor():
    """v(c) = 2·i(H1), i(H1) = (1 V − v(c))/1 Ω from c to ground: v(c) = 2/3 V, i = 1/3 A
    (a 2 Ω resistor to ground), to 1e-12."""
    res = netsim.simulate(netsim.loads(SELF))
    assert np.allclose(res["v(c)"], 2 / 3, rtol=1e-12)
    assert np.allclose(res["i(H1)"], 1 / 3, rtol=1e-12)


def test_a_loop_of_current_controlled_current_sources_is_refused_naming_them():
    """F1 = 2·i(F2), F2 = 2·i(F1): netsim cannot write the loop; the message names both."""
    text = SELF.replace("  H1: {type: ccvs, nodes: [c, ground], control: i(H1), gain: 2}\n",
                        "  F1: {type: cccs, nodes: [ground, c], control: i(F2), gain: 2}\n"
                        "  F2: {type: cccs, nodes: [ground, d], control: i(F1), gain: 2}\n"
                        "  R5: {type: resistor, nodes: [d, ground], R: 1}\n")
    text = text.replace("probes: [v(c), i(H1)]", "probes: [v(c)]")
    with pytest.raises(SimulationError) as err:
        netsim.simulate(netsim.loads(text))
    assert "F2, F1" in err.value.message or "F1, F2" in err.value.message

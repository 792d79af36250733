"""A waveform's `gain` with a unit: bare numbers are SI of whatever unit makes the product
fit the source (the base contract: a bare number is SI); a waveform with its own unit must
fit exactly. Reference: the units by hand."""
from __future__ import annotations

import numpy as np
import pytest

import netsim
from netsim.errors import InputError

NET = """\
netsim: 1
name: g
elements:
  V1: {type: voltage_source, nodes: [a, ground], waveform: WAVE}
  R1: {type: resistor, nodes: [a, ground], R: 1}
analyses: {transient: {stop: 0.1 s, step: 0.05 s}}
probes: [v(a)]
"""


def test_bare_numbers_times_a_gain_with_a_unit():
    """{amplitude 2.0 (SI: m/s), gain 3 V*s/m}: 6 V at the sine's peak (t = 0.05 s at 5 Hz)."""
    wave = "{shape: sine, amplitude: 2.0, frequency: 5.0, gain: 3 V*s/m}"
    res = netsim.simulate(netsim.loads(NET.replace("WAVE", wave)))
    assert np.allclose(res["v(a)"], [0.0, 6.0, 0.0], atol=1e-12)


def test_a_waveform_with_its_own_unit_must_fit():
    wave = "{shape: sine, amplitude: 2 V, frequency: 5.0, gain: 3 V*s/m}"
    with pytest.raises(InputError, match="times the gain, but the source needs V"):
        netsim.loads(NET.replace("WAVE", wave))

"""The input messages of laws (contract extension B1): a missing parameter that a law may
stand for, and a law key on a type that has no law (a mass, a source, a stop).

Each case runs through the command line (`netsim check`): exit 2 and one line
``FILE:LINE:COL: error: ...``. The reference for the position is worked out from the
netlist text the test writes: for a law key, the line and column where that key is
written (an error at the key); for a missing parameter, the column where the element's
mapping opens (`{`), as for every missing parameter. The list of the types that take a law
is read from the library (`netsim.model.library.domains`), not written here.
"""
from __future__ import annotations

import re

import pytest

from conftest import run

from netsim.model.kinds import KINDS
from netsim.model.library import domains

BASE = """\
netsim: 1
name: msg
parameters: {k1: 400 N/m, k3: 2e6 N/m^3}
elements:
  M: {type: mass, nodes: [a], m: 1 kg, domain: translational}
  F: {type: force_source, nodes: [a, ground], waveform: 1 N}
  K: {type: spring, nodes: [a, ground], force: k1*x + k3*x^3}
  V: {type: voltage_source, nodes: [e, ground], waveform: 1 V}
  R: {type: resistor, nodes: [e, ground], R: 1 kohm}
  EXTRA
analyses:
  transient: {stop: 1 s, step: 1 ms}
"""

LINE = re.compile(r"^(?P<file>[^\n]*?):(?P<line>\d+):(?P<col>\d+): error: (?P<msg>.*)$")


def _check(tmp_path, extra: str):
    """`netsim check` of the base netlist with `extra` as one more element: (status, the
    error line parsed, the netlist's lines)."""
    text = BASE.replace("EXTRA", extra)
    path = tmp_path / "msg.yaml"
    path.write_text(text)
    status, out, err = run(["check", path])
    lines = [ln for ln in err.splitlines() if " error: " in ln]
    assert len(lines) == 1, err
    m = LINE.match(lines[0])
    assert m, lines[0]
    assert "Traceback" not in err
    return status, m, text.splitlines()


def _at(lines, first: str, token: str) -> tuple:
    """(line, column), 1-based, of `token` on the line that starts with `first`."""
    for i, ln in enumerate(lines):
        if ln.strip().startswith(first):
            return i + 1, ln.index(token) + 1
    raise AssertionError(first)


def _law_types(domain: str) -> list:
    """The types of `domain` the library gives a law key, with the key and variable."""
    return [(t.name, t.law, KINDS[t.kind].law_of) for t in domains()[domain].types.values()
            if t.law]


@pytest.mark.parametrize("extra, name, param, unit, key, var, var_unit, gives", [
    ("K2: {type: spring, nodes: [a, ground]}", "K2", "k", "N/m", "force", "x", "m", "N"),
    ("B2: {type: damper, nodes: [a, ground]}", "B2", "b", "N*s/m", "force", "v", "m/s", "N"),
    ("C2: {type: capacitor, nodes: [e, ground]}", "C2", "C", "F", "charge", "v", "V", "A*s"),
    ("L2: {type: inductor, nodes: [e, ground]}", "L2", "L", "H", "current", "x", "V*s", "A"),
])
def test_missing_parameter_or_law(tmp_path, extra, name, param, unit, key, var, var_unit, gives):
    """The message offers the law; its hint names the law's variable, its unit and the unit
    the law must give (B1's table: a spring's law of x in m gives N)."""
    status, m, lines = _check(tmp_path, extra)
    assert status == 2
    assert m["msg"] == (f"element {name}: missing parameter '{param}' ({unit}) or a law"
                        f" '{key}: ...' (write {param}: a value in {unit}, or {key}: an"
                        f" expression of {var} (in {var_unit}) giving {gives})")
    assert (int(m["line"]), int(m["col"])) == _at(lines, f"{name}:", "{")


def test_a_type_without_a_parameter_law_keeps_the_plain_message(tmp_path):
    """A type with a parameter and no law (a mass) says only what is missing."""
    _, m, _ = _check(tmp_path, "M2: {type: mass, nodes: [a]}")
    assert m["msg"] == "element M2: missing parameter 'm' (kg)"


@pytest.mark.parametrize("extra, name, tname, key, domain, takes", [
    ("M2: {type: mass, nodes: [a], m: 1 kg, force: k1*x}", "M2", "mass", "force",
     "translational", "its parameter 'm'"),
    ("F2: {type: force_source, nodes: [a, ground], force: 3 N}", "F2", "force_source", "force",
     "translational", "a waveform"),
    ("S2: {type: stop, nodes: [a, ground], k: 1e5 N/m, upper: 1 mm, force: k1*x}", "S2", "stop",
     "force", "translational", "k, b, lower, upper"),
    ("V2: {type: voltage_source, nodes: [e, ground], current: 1 A}", "V2", "voltage_source",
     "current", "electrical", "a waveform"),
    ("J2: {type: inertia, nodes: [r], J: 1 kg*m^2, torque: 3 N*m}", "J2", "inertia", "torque",
     "rotational", "its parameter 'J'"),
])
def test_law_key_on_a_type_without_a_law(tmp_path, extra, name, tname, key, domain, takes):
    status, m, lines = _check(tmp_path, extra)
    assert status == 2
    laws = ", ".join(f"{t} ({k}: a law of {var})" for t, k, var in _law_types(domain))
    assert laws                 # the library has law types in that domain
    art = "an" if tname[0] in "aeiou" else "a"
    assert m["msg"] == (f"element {name}: {art} {tname} has no law (extension B1); laws are for the"
                        f" {domain} {laws} ({art} {tname} takes {takes})"), m["msg"]
    assert (int(m["line"]), int(m["col"])) == _at(lines, f"{name}:", f"{key}:")


def test_other_keys_keep_the_generic_message(tmp_path):
    """A key that is no law key of the type's domain is the plain unknown-key error."""
    _, m, _ = _check(tmp_path, "M2: {type: mass, nodes: [a], m: 1 kg, torque: 3 N*m}")
    assert m["msg"].startswith("element M2: 'mass' has no key 'torque'")

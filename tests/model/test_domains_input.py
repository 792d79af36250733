"""The three domains of contract A1 as input: the library files, probe aliases, domain
checks, degC, `check`'s 0 K warning, and the commands that must refuse or accept them.

References: the contract's tables (domain symbols and ASCII units, type -> kind/parameter),
20 degC = 293.15 K and 5 delta_degC = 5 K by definition of the Celsius scale, and the line
and column of each offending YAML node, counted in the netlists written below.
"""
from __future__ import annotations

import textwrap

import pytest

from conftest import EXAMPLES, run, run_netsim

import netsim
from netsim.errors import InputError
from netsim.model.library import domains, element_types

TABLE = {   # contract A1: type -> (domain, kind, parameter, unit)
    "inertia": ("rotational", "A", "J", "kg*m^2"),
    "torsion_spring": ("rotational", "T", "k", "N*m/rad"),
    "rotary_damper": ("rotational", "D", "b", "N*m*s/rad"),
    "torque_source": ("rotational", "through_source", None, "N*m"),
    "angular_velocity_source": ("rotational", "across_source", None, "rad/s"),
    "angle_source": ("rotational", "across_source", None, "rad"),
    "fluid_capacitance": ("hydraulic", "A", "C", "m^3/Pa"),
    "fluid_inertance": ("hydraulic", "T", "I", "Pa*s^2/m^3"),
    "fluid_resistance": ("hydraulic", "D", "R", "Pa*s/m^3"),
    "pressure_source": ("hydraulic", "across_source", None, "Pa"),
    "flow_source": ("hydraulic", "through_source", None, "m^3/s"),
    "heat_capacity": ("thermal", "A", "C", "J/K"),
    "thermal_resistance": ("thermal", "D", "R", "K/W"),
    "temperature_source": ("thermal", "across_source", None, "K"),
    "heat_flow_source": ("thermal", "through_source", None, "W"),
}
UNITS = {   # contract A1: (across, through, integral, rate) units in ASCII
    "rotational": ("rad/s", "N*m", "rad", "rad/s^2"),
    "hydraulic": ("Pa", "m^3/s", "Pa*s", "Pa/s"),
    "thermal": ("K", "W", "K*s", "K/s"),
}


@pytest.mark.parametrize("tname", sorted(TABLE))
def test_library_types_as_the_contract_lists(tname):
    et = element_types()[tname]
    dom, kind, param, unit = TABLE[tname]
    assert (et.domain, et.kind, et.param, et.unit) == (dom, kind, param, unit)
    assert et.grounded == (kind == "A")
    assert et.derivative == (1 if tname == "angle_source" else 0)


@pytest.mark.parametrize("dom", sorted(UNITS))
def test_domain_units(dom):
    d = domains()[dom]
    assert tuple(d.probe_unit(x) for x in "vfxa") == UNITS[dom]


def net_text(body: str) -> str:
    return "netsim: 1\n" + textwrap.dedent(body)


ROT = """\
elements:
  J1: {type: inertia, nodes: [shaft], J: 0.5 kg*m^2}
  B1: {type: rotary_damper, nodes: [shaft, ground], b: 0.25 N*m*s/rad}
analyses:
  transient: {stop: 1 s, step: 0.1 s, initial: {INIT: 100 rad/s}}
probes: [PROBES]
"""


def test_aliases_equal_generic_letters():
    """w, phi, alpha, tau give the numbers of v, x, a, f bit for bit, with their units."""
    text = ROT.replace("PROBES", "w(shaft), phi(shaft), alpha(shaft), tau(B1), v(shaft),"
                                 " x(shaft), a(shaft), f(B1)")
    alias = netsim.simulate(netsim.loads(net_text(text.replace("INIT", "w(shaft)"))))
    generic = netsim.simulate(netsim.loads(net_text(text.replace("INIT", "v(shaft)"))))
    for a, g in (("w(shaft)", "v(shaft)"), ("phi(shaft)", "x(shaft)"),
                 ("alpha(shaft)", "a(shaft)"), ("tau(B1)", "f(B1)")):
        assert list(alias[a]) == list(generic[g])
        assert list(alias[a]) == list(alias[g])
    assert alias["w(shaft)"][0] == 100.0
    net = netsim.loads(net_text(text.replace("INIT", "w(shaft)")))
    assert [p.unit for p in net.probes][:4] == ["rad/s", "rad", "rad/s^2", "N*m"]


def errors_at(tmp_path, text, line, col, *words, command="check"):
    """`netsim COMMAND` of the netlist: exit 2, `FILE:LINE:COL: error:` naming `words`."""
    f = tmp_path / "bad.yaml"
    f.write_text(text)
    r = run_netsim([command, f])
    assert r.returncode == 2, (r.stdout, r.stderr)
    assert "Traceback" not in r.stderr
    first = r.stderr.strip().splitlines()[-1]
    assert first.startswith(f"{f}:{line}:{col}: error: "), r.stderr
    for w in words:
        assert w in first, first
    return first


def test_alias_of_another_domain_in_probes(tmp_path):
    text = net_text(ROT.replace("INIT", "w(shaft)").replace("PROBES", "w(shaft), T(shaft)"))
    # line 7 is "probes: [w(shaft), T(shaft)]"; T(shaft) starts at column 20
    errors_at(tmp_path, text, 7, 20, "T(shaft)", "thermal", "rotational")


def test_alias_of_another_domain_on_an_element(tmp_path):
    text = net_text(ROT.replace("INIT", "w(shaft)").replace("PROBES", "heat(B1)"))
    errors_at(tmp_path, text, 7, 10, "heat(B1)", "thermal", "rotational", "'B1'")


def test_alias_of_another_domain_in_initial(tmp_path):
    text = net_text(ROT.replace("INIT", "p(shaft)").replace("PROBES", "w(shaft)"))
    # line 6: "  transient: {stop: 1 s, step: 0.1 s, initial: {p(shaft): 100 rad/s}}"
    errors_at(tmp_path, text, 6, 49, "p(shaft)", "hydraulic")


def test_rotational_alias_on_a_translational_node(tmp_path):
    text = net_text("""\
        elements:
          M: {type: mass, nodes: [body], m: 1 kg}
          K: {type: spring, nodes: [body, ground], k: 1 N/m}
        probes: [v(body), w(body)]
        """)
    errors_at(tmp_path, text, 5, 19, "w(body)", "rotational", "translational")


def test_node_in_two_domains_names_both(tmp_path):
    text = net_text("""\
        elements:
          M: {type: mass, nodes: [hub], m: 1 kg}
          J: {type: inertia, nodes: [hub], J: 1 kg*m^2}
        """)
    errors_at(tmp_path, text, 4, 3, "'hub'", "translational", "rotational", "element M")


def test_element_domain_must_agree_with_its_type(tmp_path):
    text = net_text("""\
        elements:
          J: {type: inertia, nodes: [hub], J: 1 kg*m^2, domain: translational}
        """)
    errors_at(tmp_path, text, 3, 57, "inertia", "rotational", "not translational")


def test_netlist_domain_is_only_a_default(tmp_path):
    """`domain: rotational` with rotational elements loads; a translational type in it keeps
    its own domain (a type fixes its domain, the netlist's key is only a default), so on a
    node of its own it loads and on the shaft it is the two-domains error at the element."""
    good = net_text("domain: rotational\n" + ROT.replace("INIT", "w(shaft)").replace("PROBES", "w(shaft)"))
    assert netsim.loads(good).node_domain == {"shaft": "rotational"}
    apart = good.replace("  B1: {type: rotary_damper, nodes: [shaft, ground], b: 0.25 N*m*s/rad}",
                         "  B1: {type: rotary_damper, nodes: [shaft, ground], b: 0.25 N*m*s/rad}\n"
                         "  D1: {type: damper, nodes: [x1, ground], b: 0.25 N*s/m}")
    assert netsim.loads(apart).node_domain == {"shaft": "rotational", "x1": "translational"}
    bad = good.replace("  B1: {type: rotary_damper, nodes: [shaft, ground], b: 0.25 N*m*s/rad}",
                       "  B1: {type: damper, nodes: [shaft, ground], b: 0.25 N*s/m}")
    errors_at(tmp_path, bad, 5, 3, "node 'shaft' is rotational", "B1 is translational")


def test_degC_absolute_and_delta_degC_a_difference():
    net = netsim.loads(net_text("""\
        parameters:
          Ta: 20 degC
          dT: 5 delta_degC
          Tb: Ta + dT
        elements:
          amb: {type: temperature_source, nodes: [air, ground], waveform: Ta}
          R: {type: thermal_resistance, nodes: [case, air], R: 2 delta_degC/W}
          C: {type: heat_capacity, nodes: [case], C: 10 J/K}
        analyses:
          transient: {stop: 1 s, initial: {T(case): Tb}}
        """))
    assert net.elements["amb"].waveform(0.0, 0) == pytest.approx(293.15, rel=1e-15)
    assert net.elements["R"].value == pytest.approx(2.0, rel=1e-15)
    (pr, value, _), = net.analyses["transient"].initial
    assert pr.unit == "K" and value == pytest.approx(298.15, rel=1e-15)


THERMAL = """\
elements:
  amb: {type: temperature_source, nodes: [air, ground], waveform: 20 degC}
  R: {type: thermal_resistance, nodes: [case, air], R: 2 K/W}
  C: {type: heat_capacity, nodes: [case], C: 10 J/K}
analyses:
  transient: {stop: 100 s, step: 0.1 sINIT}
"""


def test_check_warns_thermal_start_at_zero_kelvin(tmp_path):
    f = tmp_path / "cold.yaml"
    f.write_text(net_text(THERMAL.replace("INIT", "")))
    status, out, err = run(["check", f])
    assert status == 0
    assert f"{f}:7:14: warning: the thermal network starts at 0 K: C (case)" in err
    f.write_text(net_text(THERMAL.replace("INIT", ", initial: {T(case): 20 degC}")))
    status, out, err = run(["check", f])
    assert status == 0 and "0 K" not in err


def test_no_zero_kelvin_warning_without_thermal_stores():
    status, out, err = run(["check", EXAMPLES / "spin_down.yaml"])
    assert status == 0 and "0 K" not in err


@pytest.mark.parametrize("name", ["spin_down", "hydraulic_rc", "thermal_rc"])
@pytest.mark.parametrize("analogy", ["mobility", "impedance"])
def test_dual_of_the_new_domains_compares(tmp_path, name, analogy):
    """A3: `netsim dual` writes the electrical analog of each one-domain example and
    `netsim compare` passes on every probe with no more input (exit 0, every row ok)."""
    out = tmp_path / "d.yaml"
    r = run_netsim(["dual", EXAMPLES / f"{name}.yaml", "--analogy", analogy, "-o", out])
    assert r.returncode == 0 and "Traceback" not in r.stderr, r.stderr
    assert netsim.load(str(out)).node_domain and set(netsim.load(str(out)).node_domain.values()) == {"electrical"}
    r = run_netsim(["compare", EXAMPLES / f"{name}.yaml", out, "--tol", "1e-9"])
    assert r.returncode == 0, r.stdout + r.stderr
    assert "every pair within tolerance" in r.stdout


@pytest.mark.parametrize("name", ["spin_down", "hydraulic_rc", "thermal_rc"])
def test_check_and_draw_on_the_examples(tmp_path, name):
    status, out, err = run(["check", EXAMPLES / f"{name}.yaml"])
    assert status == 0, err
    assert "ready for netsim run" in out
    r = run_netsim(["draw", EXAMPLES / f"{name}.yaml", "-o", tmp_path / "n.png"])
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "n.png").stat().st_size > 1000


def test_unknown_letter_still_refused():
    with pytest.raises(InputError, match="cannot read probe 'y\\(shaft\\)'"):
        netsim.loads(net_text(ROT.replace("INIT", "w(shaft)").replace("PROBES", "y(shaft)")))


def test_alias_of_ground_needs_a_node_of_its_domain(tmp_path):
    """w(ground) in a network with no rotational node is an alias of another domain too;
    in a rotational network it is 0 rad/s, as v(ground) is."""
    text = net_text("""\
        elements:
          M: {type: mass, nodes: [body], m: 1 kg}
          K: {type: spring, nodes: [body, ground], k: 1 N/m}
        probes: [w(ground)]
        """)
    errors_at(tmp_path, text, 5, 10, "w(ground)", "no rotational node")
    net = netsim.loads(net_text(ROT.replace("INIT", "w(shaft)").replace("PROBES", "w(ground)")))
    assert net.probes[0].unit == "rad/s" and net.probes[0].domain == "rotational"

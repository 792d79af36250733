"""`netsim dual` across domains (contract extension A3): rotational, hydraulic, thermal and
translational networks, with couplers and controlled sources, under both analogies.

Reference: the source netlist simulated by netsim. An analog is correct when every probe of
the source pairs with one of the analog and agrees after its per-domain scale to 1e-9 of the
source probe's RMS, both simulated with rtol 1e-10. A hand-written mobility analog of the DC
motor checks the generated one element by element; a gyrator with its sign turned must fail.
"""
from __future__ import annotations

import os

import pytest

import netsim
from netsim.analogies.compare import compare
from netsim.analogies.dual import build, write
from netsim.analogies.options import parse_domains, parse_scales
from netsim.errors import InputError
from netsim.model.kinds import CONTROLLED_ACROSS, CONTROLLED_THROUGH, GYRATOR, TRANSFORMER

HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "netlists")
TOL = 1e-9


def _path(name):
    return os.path.join(HERE, f"{name}.yaml")


def _dual(name, analogy, scale, tmp_path, domains=None):
    """(source, loaded analog, Dual, text) of one netlist of tests/analogies/netlists."""
    src = netsim.load(_path(name))
    d = build(src, analogy, scale, domains=domains)
    out = tmp_path / f"{name}_{analogy}.yaml"
    text = write(d, str(out))
    out.write_text(text)
    return src, netsim.load(str(out)), d, text


def _compare(a, b, tol=TOL):
    for net in (a, b):
        net.analyses["transient"].rtol = 1e-10
    return compare(a, b, tol=tol)


def _kinds(net):
    return {name: el.kind for name, el in net.elements.items()}


CASES = ["dcm_spring", "dcm_gear", "dcm_gear_sine", "loudspeaker", "cylinder", "thermal_rc", "skyhook"]


@pytest.mark.parametrize("name", CASES)
@pytest.mark.parametrize("analogy,scale", [("mobility", 1.0), ("impedance", 1.0),
                                           ("mobility", 100.0), ("impedance", 100.0)])
def test_dual_compares_on_every_probe(name, analogy, scale, tmp_path):
    """Every probe of the source pairs with the analog's and agrees to 1e-9 relative; the
    analog is all electrical; the units of every pair correspond through `scale:`."""
    src, dual, d, _ = _dual(name, analogy, scale, tmp_path)
    assert set(dual.node_domain.values()) == {"electrical"}
    assert not d.unpaired
    cmp = _compare(src, dual)
    assert not cmp.unpaired and not cmp.unit_warnings
    assert {p.a for p in cmp.pairs} == {p.text for p in src.probes}
    assert cmp.ok, cmp.table()
    assert max(p.rel_diff for p in cmp.pairs) <= TOL


def test_motor_with_gear_mobility_compares(tmp_path):
    """The DC motor + gear + inertias of the A2 example: its mobility analog compares."""
    src, dual, _, _ = _dual("dcm_gear", "mobility", 1.0, tmp_path)
    cmp = _compare(src, dual)
    assert cmp.ok and not cmp.unpaired, cmp.table()


def test_motor_with_gear_impedance_compares(tmp_path):
    """Its impedance analog (a gyrator, the gear a transformer joining two inductors)."""
    src, dual, _, _ = _dual("dcm_gear", "impedance", 1.0, tmp_path)
    cmp = _compare(src, dual)
    assert cmp.ok, cmp.table()


def test_inductors_through_transformer(tmp_path):
    """Reference: closed form. 1 V step into L1 = 1 H, an ideal transformer n = 2, then
    L2 = 4 H and R = 1 ohm: seen from the primary L = 1 + n²·4 = 17 H, R = n²·1 = 4 ohm, so
    i(L1) = (1/4)·(1 − exp(−4t/17))."""
    import numpy as np

    p = tmp_path / "lt.yaml"
    p.write_text("netsim: 1\nname: lt\nelements:\n"
                 "  V1: {type: voltage_source, nodes: [a, ground], waveform: {shape: step, value: 1 V}}\n"
                 "  L1: {type: inductor, nodes: [a, b], L: 1 H}\n"
                 "  N:  {type: transformer, nodes: [b, ground, c, ground], n: 2}\n"
                 "  L2: {type: inductor, nodes: [c, d], L: 4 H}\n"
                 "  R:  {type: resistor, nodes: [d, ground], R: 1 ohm}\n"
                 "probes: [i(L1)]\nanalyses:\n  transient: {stop: 1 s, step: 0.1 s, rtol: 1e-10}\n")
    net = netsim.load(str(p))
    res = netsim.simulate(net)
    t = np.asarray(res.t)
    want = 0.25 * (1 - np.exp(-4 * t / 17))
    assert np.max(np.abs(np.asarray(res["i(L1)"]) - want)) <= 1e-8


def test_motor_impedance_has_gyrator_where_mobility_has_transformer(tmp_path):
    """dc_motor: a transformer (v = K·w) whose rotational port alone is converted. Mobility
    keeps it a transformer with n = K; impedance makes it a gyrator, g = −1/K (worked out in
    netsim.analogies.coupler_dual); the gear (both ports converted) stays a transformer,
    n' = −1/n under impedance."""
    src = netsim.load(_path("dcm_gear"))
    K, n = src.elements["M"].p, src.elements["G"].p
    _, mob, _, _ = _dual("dcm_gear", "mobility", 1.0, tmp_path)
    _, imp, _, _ = _dual("dcm_gear", "impedance", 1.0, tmp_path)
    assert mob.elements["N_M"].kind == TRANSFORMER and mob.elements["N_M"].p == pytest.approx(K, rel=1e-15)
    assert imp.elements["R_M"].kind == GYRATOR and imp.elements["R_M"].p == pytest.approx(-1 / K, rel=1e-15)
    assert mob.elements["N_G"].kind == TRANSFORMER and mob.elements["N_G"].p == pytest.approx(n, rel=1e-15)
    assert imp.elements["N_G"].kind == TRANSFORMER and imp.elements["N_G"].p == pytest.approx(-1 / n, rel=1e-15)


@pytest.mark.parametrize("name,coupler", [("dcm_spring", "R_M"), ("loudspeaker", "R_VC")])
def test_gyrator_sign_is_proved_by_compare(name, coupler, tmp_path):
    """The impedance analog's gyrator with its constant's sign turned no longer compares:
    the sign written (g = −1/K, −1/Bl) is the one the correspondence needs."""
    src, good, _, text = _dual(name, "impedance", 1.0, tmp_path)
    assert good.elements[coupler].p < 0
    line = next(x for x in text.splitlines() if x.startswith(f"  {coupler}:"))
    bad_text = text.replace(line, line.replace("(-(", "((", 1))      # the constant negated
    assert bad_text != text
    out = tmp_path / "bad.yaml"
    out.write_text(bad_text)
    bad = netsim.load(str(out))
    assert bad.elements[coupler].p == pytest.approx(-good.elements[coupler].p, rel=1e-15)
    cmp = _compare(src, bad)
    assert max(p.rel_diff for p in cmp.pairs) > 1e-2


def _hand_check(hand_text, name, scale, tmp_path):
    """The generated analog of `name` against the hand-written one: the same elements in the
    same order, types, kinds, nodes, values (to 1e-12) and control probes."""
    hand = tmp_path / "hand.yaml"
    hand.write_text(hand_text)
    ref = netsim.load(str(hand))
    _, gen, _, _ = _dual(name, "mobility", scale, tmp_path)
    assert list(gen.elements) == list(ref.elements)
    for el, want in ref.elements.items():
        got = gen.elements[el]
        assert got.etype.name == want.etype.name and got.kind == want.kind, el
        assert got.nodes == want.nodes, el
        if want.value is not None:
            assert got.value == pytest.approx(want.value, rel=1e-12, abs=0), el
        assert (got.control is None) == (want.control is None), el
        if want.control is not None:
            assert got.control.text == want.control.text, el
    return ref, gen


_HAND_HEAD = """netsim: 1
name: hand
analog_of: {src!r}
elements:
  V1: {{type: voltage_source, nodes: [in, ground], waveform: {{shape: step, value: 12 V}}}}
  R1: {{type: resistor, nodes: [in, m1], R: 1 ohm}}
  L1: {{type: inductor, nodes: [m1, m2], L: 0.5 mH}}
  V_M_a: {{type: voltage_source, nodes: [m2, ground], control: v(rotor), gain: 0.05}}
  I_M_b: {{type: current_source, nodes: [rotor, ground], control: i(V_M_a), gain: -5e-4}}
  C_J1: {{type: capacitor, nodes: [rotor, ground], C: 1e-6 F}}
"""


def test_mobility_analog_of_the_motor_by_hand(tmp_path):
    """Reference: the mobility analog of dcm_spring at rotational S = 100 written by hand:
    C = J/S, R = S/b, L = S/k, and the motor, its ports at scales 1 and 100, as
    v(m2) = K·v(rotor) (an across source controlled by the other port's across) and
    i_b = −K·(1/100)·i_a (through' = through/S on the rotational side: a through source
    controlled by the other port's through). The generated analog is the same element by
    element, and the hand-written one compares with the source to 1e-9."""
    text = _HAND_HEAD.format(src=_path("dcm_spring")) + """  R_B: {type: resistor, nodes: [rotor, shaft], R: 1e5 ohm}
  L_K1: {type: inductor, nodes: [shaft, ground], L: 50 H}
map: {"v(rotor)": "w(rotor)", "v(shaft)": "w(shaft)", "i(L1)": "i(L1)", "i(I_M_b)": "tau(M.b)",
      "i(V_M_a)": "f(M.a)", "v(m2)": "v(M.a)", "i(L_K1)": "tau(K1)", "i(R_B)": "tau(B)"}
scale: {rotational: {across: 1 rad/s/V, through: 100 N*m/A}}
probes: [v(rotor), v(shaft), i(L1), i(I_M_b), i(V_M_a), v(m2), i(L_K1), i(R_B)]
analyses:
  transient: {stop: 0.2 s, step: 0.5 ms}
"""
    ref, _ = _hand_check(text, "dcm_spring", {"rotational": 100.0}, tmp_path)
    cmp = _compare(netsim.load(_path("dcm_spring")), ref)
    assert cmp.ok and not cmp.unpaired and len(cmp.pairs) == 8, cmp.table()


def test_mobility_analog_of_the_motor_and_gear_by_hand(tmp_path):
    """The same by hand for the A2 example (motor, gear n = 5, two inertias, a damper; the
    sine-driven copy) at rotational S = 100: the gear keeps n (both its ports at S),
    C = J/S, R = S/b; element by element, and the hand-written analog compares."""
    text = _HAND_HEAD.format(src=_path("dcm_gear_sine")).replace(
        "{shape: step, value: 12 V}", "{shape: sine, amplitude: 12 V, frequency: 5 Hz}") + """\
  N_G: {type: transformer, nodes: [rotor, ground, load, ground], n: 5}
  C_J2: {type: capacitor, nodes: [load, ground], C: 4e-5 F}
  R_B: {type: resistor, nodes: [load, ground], R: 1e5 ohm}
map: {"v(rotor)": "w(rotor)", "v(load)": "w(load)", "i(L1)": "i(L1)", "i(I_M_b)": "tau(M.b)",
      "i(V_M_a)": "f(M.a)", "v(m2)": "v(M.a)", "i(N_G.a)": "tau(G.a)", "i(N_G.b)": "tau(G.b)"}
scale: {rotational: {across: 1 rad/s/V, through: 100 N*m/A}}
probes: [v(rotor), v(load), i(L1), i(I_M_b), i(V_M_a), v(m2), i(N_G.a), i(N_G.b)]
analyses:
  transient: {stop: 0.5 s, step: 1 ms}
"""
    ref, _ = _hand_check(text, "dcm_gear_sine", {"rotational": 100.0}, tmp_path)
    cmp = _compare(netsim.load(_path("dcm_gear_sine")), ref)
    assert cmp.ok and not cmp.unpaired and len(cmp.pairs) == 8, cmp.table()


def _reflected_motor(drive, name):
    """netsim's w(rotor) of `name` and the reference: the gear reflected to the rotor,
    J = J1 + J2/n², b = b/n² (power balance), and the motor's two equations
    L·di/dt = V − R·i − K·w, J·dw/dt = K·i − b·w integrated by scipy (Radau, rtol 1e-12)."""
    import numpy as np
    from scipy.integrate import solve_ivp

    R, L, K, n = 1.0, 0.5e-3, 0.05, 5.0
    J, b = 1e-4 + 4e-3 / n**2, 1e-3 / n**2
    t = np.arange(0, 0.5 + 1e-12, 1e-3)
    sol = solve_ivp(lambda s, y: [(drive(s) - R * y[0] - K * y[1]) / L, (K * y[0] - b * y[1]) / J],
                    (0, 0.5), [0.0, 0.0], t_eval=t, rtol=1e-12, atol=1e-12, method="Radau")
    net = netsim.load(_path(name))
    net.analyses["transient"].rtol = 1e-10
    return np.asarray(netsim.simulate(net)["w(rotor)"]), sol.y[1]


def test_motor_and_gear_sine_against_reflected_inertia():
    """The sine-driven source the analogs above are compared with is itself right: its
    w(rotor) within 1e-8 of the reference's RMS."""
    import numpy as np

    w, ref = _reflected_motor(lambda t: 12 * np.sin(2 * np.pi * 5 * t), "dcm_gear_sine")
    assert np.max(np.abs(w - ref)) <= 1e-8 * np.sqrt(np.mean(ref**2))


def test_motor_and_gear_step_against_reflected_inertia():
    """The step-driven A2 example against the same reference: within 1e-6 of its RMS."""
    import numpy as np

    w, ref = _reflected_motor(lambda t: 12.0, "dcm_gear")
    assert np.max(np.abs(w - ref)) <= 1e-6 * np.sqrt(np.mean(ref**2))


@pytest.mark.parametrize("name,scale,coupler", [
    ("loudspeaker", {"translational": 100.0}, "VC"),
    ("dcm_spring", {"rotational": 100.0}, "M"),
    ("cylinder", {"hydraulic": 1.0, "translational": 100.0}, "P"),
])
@pytest.mark.parametrize("analogy", ["mobility", "impedance"])
def test_coupler_at_unequal_scales_is_a_controlled_source_pair(name, scale, coupler, analogy, tmp_path):
    """A coupler whose ports end at different scales is written as the pair of controlled
    sources it equals (transformer shape: an across source controlled by the other port's
    across and a through source controlled by the other port's through; gyrator shape: two
    through sources, each controlled by the other port's across), and the analog still
    compares; `scale:` is per domain. The voice coil and the motor (one port converted)
    have the transformer shape under mobility, the gyrator shape under impedance; the
    piston (both converted) the gyrator shape under both."""
    src, dual, d, text = _dual(name, analogy, scale, tmp_path)
    kinds = _kinds(dual)
    transformer_shape = analogy == "mobility" and src.elements[coupler].kind == TRANSFORMER
    want = {f"V_{coupler}_a": CONTROLLED_ACROSS} if transformer_shape else {f"I_{coupler}_a": CONTROLLED_THROUGH}
    want[f"I_{coupler}_b"] = CONTROLLED_THROUGH
    assert {k: kinds.get(k) for k in want} == want, kinds
    assert not [n for n, k in kinds.items() if k in (TRANSFORMER, GYRATOR)]
    ctrl_b = dual.elements[f"I_{coupler}_b"].control.text
    assert ctrl_b.startswith("i(") == transformer_shape
    for dom, S in scale.items():
        assert f"  {dom}: {{across: 1 " in text and f"through: {S:g} " in text
    cmp = _compare(src, dual)
    assert cmp.ok and not cmp.unpaired and not cmp.unit_warnings, cmp.table()


@pytest.mark.parametrize("analogy", ["mobility", "impedance"])
def test_equal_scales_keep_the_ideal_two_port(analogy, tmp_path):
    """`--scale 100` on a network whose couplers join only converted domains (the piston:
    hydraulic to translational) keeps them ideal two-ports: mobility g' = g/S, impedance
    g' = −S/g (both ports swapped)."""
    src, dual, _, _ = _dual("cylinder", analogy, 100.0, tmp_path)
    g = src.elements["P"].p
    assert dual.elements["R_P"].kind == GYRATOR
    want = g / 100 if analogy == "mobility" else -100 / g
    assert dual.elements["R_P"].p == pytest.approx(want, rel=1e-14)
    assert _compare(src, dual).ok


@pytest.mark.parametrize("analogy", ["mobility", "impedance"])
def test_only_named_domains_are_converted(analogy, tmp_path):
    """--domains translational: the hydraulic part is copied as it is, the piston (no type
    joins hydraulic and electrical) becomes a controlled-source pair, and it compares."""
    src, dual, _, _ = _dual("cylinder", analogy, 1.0, tmp_path, domains=["translational"])
    assert set(dual.node_domain.values()) == {"hydraulic", "electrical"}
    for name in ("Q1", "C1", "R1"):
        assert dual.elements[name].etype.name == src.elements[name].etype.name
    cmp = _compare(src, dual)
    assert cmp.ok and not cmp.unpaired, cmp.table()


def test_non_planar_sub_network_is_an_input_error(tmp_path):
    """K3,3 of springs in the translational part: no planar dual; the error names the part
    and suggests --analogy mobility (which still works)."""
    left, right = ("a1", "a2", "a3"), ("b1", "b2", "b3")
    lines = ["netsim: 1", "name: k33", "elements:",
             "  V1: {type: voltage_source, nodes: [in, ground], waveform: {shape: step, value: 1 V}}",
             "  R1: {type: resistor, nodes: [in, c], R: 1 ohm}",
             "  VC: {type: voice_coil, nodes: [c, ground, a1, ground], Bl: 2 T*m}"]
    lines += [f"  M_{n}: {{type: mass, nodes: [{n}], m: 1 kg}}" for n in left + right]
    lines += [f"  K_{a}{b}: {{type: spring, nodes: [{a}, {b}], k: 10 N/m}}" for a in left for b in right]
    lines += ["probes: [v(a1)]", "analyses:", "  transient: {stop: 1 s, step: 10 ms}"]
    p = tmp_path / "k33.yaml"
    p.write_text("\n".join(lines) + "\n")
    net = netsim.load(str(p))
    with pytest.raises(InputError) as err:
        build(net, "impedance", 1.0)
    assert "translational part of k33" in err.value.message and "not planar" in err.value.message
    assert "--analogy mobility" in err.value.hint
    assert err.value.pos is not None and err.value.pos.file == str(p)
    build(net, "mobility", 1.0)


def test_scale_options():
    assert parse_scales(None) == 1.0
    assert parse_scales(["100"]) == 100.0
    assert parse_scales(["translational=100", "rotational=2"]) == {"translational": 100.0, "rotational": 2.0}
    assert parse_scales(["10", "rotational=2"]) == {"*": 10.0, "rotational": 2.0}
    for bad in (["x=1"], ["0"], ["-3"], ["translational=a"], ["1", "2"]):
        with pytest.raises(InputError):
            parse_scales(bad)
    assert parse_domains("translational, rotational") == ["translational", "rotational"]
    assert parse_domains(None) is None
    for bad in ("electrical", "nope", ""):
        with pytest.raises(InputError):
            parse_domains(bad)


def test_scale_for_a_domain_the_network_lacks_is_an_input_error():
    net = netsim.load(_path("loudspeaker"))
    with pytest.raises(InputError) as err:
        build(net, "mobility", {"rotational": 100.0})
    assert "rotational" in err.value.message
    with pytest.raises(InputError):
        build(net, "mobility", 1.0, domains=["hydraulic"])


def test_per_domain_scale_in_compare_reads_each_domain(tmp_path):
    """compare applies each domain's `scale` to the source probes of that domain only: a
    wrong rotational through factor spoils the rotational through pairs alone."""
    src, dual, _, text = _dual("dcm_spring", "mobility", {"rotational": 100.0}, tmp_path)
    bad = tmp_path / "bad.yaml"
    bad.write_text(text.replace("through: 100 N·m·A^-1", "through: 50 N·m·A^-1"))
    cmp = _compare(src, netsim.load(str(bad)))
    off = {p.a for p in cmp.pairs if not p.ok}
    assert off == {"tau(M.b)", "tau(K1)", "tau(B)"}, cmp.table()
    wrong = tmp_path / "wrong.yaml"
    wrong.write_text(text.replace("  rotational: {across", "  nodomain: {across"))
    with pytest.raises(InputError) as err:
        _compare(src, netsim.load(str(wrong)))
    assert "nodomain" in err.value.message


def test_flat_scale_stays_valid_for_one_converted_domain(tmp_path):
    """The base contract's flat `scale: {across, through}` in an analog of a loudspeaker
    (translational converted at 100, electrical kept) applies to the converted domain's
    probes only: the analog still compares, with no unit warning."""
    src, _, _, text = _dual("loudspeaker", "mobility", {"translational": 100.0}, tmp_path)
    head, _, tail = text.partition("scale:")
    lines = tail.splitlines()
    entry = lines[1].strip()
    assert entry.startswith("translational: {across:")
    flat = head + "scale: " + entry.split(": ", 1)[1] + "\n" + "\n".join(lines[2:]) + "\n"
    out = tmp_path / "flat.yaml"
    out.write_text(flat)
    cmp = _compare(src, netsim.load(str(out)))
    assert cmp.ok and not cmp.unit_warnings, cmp.table()
    assert {p.a for p in cmp.pairs} == {p.text for p in src.probes}


def _examples():
    """The shipped examples that the multi-domain dual writes (several domains, couplers,
    controlled sources or a domain other than translational and electrical)."""
    import glob

    from netsim.analogies.multi import needs_multi

    root = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))),
                        "netlists", "examples")
    out = []
    for path in sorted(glob.glob(os.path.join(root, "*.yaml"))):
        net = netsim.load(path)
        if needs_multi(net, 1.0, None) and "transient" in net.analyses:
            out.append(path)
    return out


@pytest.mark.parametrize("path", _examples(), ids=os.path.basename)
@pytest.mark.parametrize("analogy,scale", [("mobility", 1.0), ("impedance", 1.0),
                                           ("mobility", 100.0), ("impedance", 100.0)])
def test_duals_of_the_shipped_examples(path, analogy, scale, tmp_path):
    """Every example of netlists/examples/ that is not one translational or electrical
    network (the DC motor, the loudspeaker, the cylinder, the rail vehicle with its
    rigid_bar parts, the hydraulic and thermal ones) compares with its analog to 1e-9
    (rtol 1e-9: the controlled sources of dc_motor_gear at S = 100 refuse 1e-10). Left
    unpaired only: under impedance, an across between two nodes no single element joins."""
    src = netsim.load(path)
    d = build(src, analogy, scale)
    out = tmp_path / "analog.yaml"
    out.write_text(write(d, str(out)))
    dual = netsim.load(str(out))
    for net in (src, dual):
        net.analyses["transient"].rtol = 1e-9
    cmp = compare(src, dual, tol=TOL)
    assert cmp.ok and not cmp.unit_warnings, cmp.table()
    assert sorted(cmp.unpaired) == sorted(d.unpaired)
    for text in d.unpaired:
        pr = next(p for p in src.probes if p.text == text)
        assert analogy == "impedance" and pr.ref.is_node and len(pr.ref.targets) == 2


@pytest.mark.parametrize("initial", ["{x(cone): 1 mm, v(cone): 0.1 m/s}",
                                     "{v(cone): 0.1 m/s, f(K1): 1 N, i(Lc): 0.2 A}"])
@pytest.mark.parametrize("analogy", ["mobility", "impedance"])
def test_initial_state_maps_into_the_analog(initial, analogy, tmp_path):
    """A loudspeaker released from an initial state: a velocity, a spring force, a coil
    current, or a displacement (under impedance it preloads the spring's dual capacitor and
    offsets the x probe). The analog at translational S = 10 starts in the same state and
    compares on every probe."""
    with open(_path("loudspeaker")) as fh:
        text = fh.read()
    old = "  transient: {stop: 50 ms, step: 0.1 ms}"
    assert old in text
    src_path = tmp_path / "ls.yaml"
    src_path.write_text(text.replace(old, old[:-1] + f", initial: {initial}}}"))
    src = netsim.load(str(src_path))
    d = build(src, analogy, 10.0)
    assert d.initial
    out = tmp_path / "ls_analog.yaml"
    out.write_text(write(d, str(out)))
    cmp = _compare(src, netsim.load(str(out)))
    assert cmp.ok and not cmp.unpaired, cmp.table()

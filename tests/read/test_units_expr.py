"""Tests of netsim.read.units and netsim.read.expr: units, the expression language, errors, limits."""
from __future__ import annotations

import math
import subprocess
import sys
import time

import pytest

from netsim.read import units as U
from netsim.read.expr import MAX_DEPTH, ExprError, evaluate, parse

REL = 1e-12


def approx(x):
    """pytest.approx with the module's tight relative tolerance."""
    return pytest.approx(x, rel=REL, abs=1e-300)


def si(text, unit, env=None):
    """SI magnitude of expression `text` for a parameter in `unit`."""
    return U.to_si(evaluate(text, env or {}), unit)


ENV = {
    "k1": U.Quantity(400.0, "N/m"),
    "m1": U.Quantity(0.794, "kg"),
    "speed": U.Quantity(74.0, "rpm"),
    "m2": U.Quantity(2.0, "kg"),
    "ms": U.Quantity(3.0, "kg"),
    "K": U.Quantity(5.0),
}


# ---------------------------------------------------------------- units.py

def test_import_does_not_import_pint():
    code = "import sys, netsim.read.units, netsim.read.expr; print('pint' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_registry_is_cached():
    assert U.ureg() is U.ureg()


@pytest.mark.parametrize("text, unit, value", [
    ("794 g", "kg", 0.794),
    ("0.4 N/mm", "N/m", 400.0),
    ("25 mm", "m", 0.025),
    ("57.53 N*s/m", "N*s/m", 57.53),
    ("57.53 N*s/m", "N·s/m", 57.53),
    ("8 mF", "F", 8e-3),
    ("1.7424 Ω", "ohm", 1.7424),
    ("1.7424 \u2126", "ohm", 1.7424),
    ("1.7424 ohm", "Ω", 1.7424),
    ("2 kΩ", "ohm", 2000.0),
    ("10 µF", "F", 10e-6),
    ("10 μF", "F", 10e-6),
    ("10 uF", "F", 10e-6),
    ("3 N·s/m", "N*s/m", 3.0),
    ("2 kg*m/s**2", "N", 2.0),
    ("2 kg*m/s^2", "N", 2.0),
    ("9.81 m/s^2", "m/s**2", 9.81),
    ("1 V*s/m", "V*s/m", 1.0),
    ("0.25 H", "H", 0.25),
    ("6 s", "s", 6.0),
    ("1 ms", "s", 1e-3),
    ("2 m²", "m^2", 2.0),
    ("5 N m", "J", 5.0),
])
def test_to_si(text, unit, value):
    assert si(text, unit) == approx(value)


def test_to_si_dimensionless_taken_as_si():
    assert U.to_si(evaluate(5), "N/m") == 5.0
    assert U.to_si(evaluate("2*3"), "kg") == 6.0
    assert U.to_si(7.5, "s") == 7.5
    assert si("2 mm/m", "") == approx(0.002)


def test_to_si_angle_converts_to_radians():
    assert si("90 deg", "") == approx(math.pi / 2)
    assert si("90 deg", "rad") == approx(math.pi / 2)
    assert si("90°", "rad") == approx(math.pi / 2)


def test_to_si_dimension_error():
    with pytest.raises(U.DimensionError) as info:
        si("57.53 N*s/m", "N/m")
    err = info.value
    assert isinstance(err, ValueError)
    assert err.expected == "N/m"
    assert err.given == "N*s/m"
    assert "N/m" in str(err) and "N*s/m" in str(err)


def test_to_si_angle_is_not_a_plain_frequency():
    with pytest.raises(U.DimensionError):
        si("20 rad/s", "Hz")
    with pytest.raises(U.DimensionError):
        si("90 deg", "N/m")


def test_to_si_dimensioned_for_dimensionless():
    with pytest.raises(U.DimensionError) as info:
        si("2 m", "")
    assert info.value.expected == "dimensionless"


def test_is_angular():
    q = U.Quantity
    assert not U.is_angular(q(1, "Hz"))
    assert not U.is_angular(q(1, "1/s"))
    assert not U.is_angular(q(1, ""))
    assert not U.is_angular(2.0)
    assert U.is_angular(q(1, "rad/s"))
    assert U.is_angular(q(74, "rpm"))
    assert U.is_angular(q(90, "deg"))
    assert U.is_angular(q(1, "turn"))
    assert U.is_angular(evaluate("20 rad/s"))


def test_frequency_hz():
    assert U.frequency_hz(evaluate("20 rad/s")) == approx(20 / (2 * math.pi))
    assert U.frequency_hz(evaluate("20 rad/s")) == pytest.approx(3.1831, abs=1e-4)
    assert U.frequency_hz(evaluate("60 rpm")) == approx(1.0)
    assert U.frequency_hz(evaluate("360 deg/s")) == approx(1.0)
    assert U.frequency_hz(evaluate("50 Hz")) == approx(50.0)
    assert U.frequency_hz(evaluate("2 kHz")) == approx(2000.0)
    assert U.frequency_hz(evaluate("50 / 1 s")) == approx(50.0)
    assert U.frequency_hz(evaluate(50)) == 50.0
    with pytest.raises(U.DimensionError) as info:
        U.frequency_hz(evaluate("2 m"))
    assert info.value.expected == "Hz" and info.value.given == "m"
    with pytest.raises(U.DimensionError):
        U.frequency_hz(evaluate("2 rad"))


def test_angular_speed():
    assert U.angular_speed(evaluate("74 rpm")) == approx(74 * 2 * math.pi / 60)
    assert U.angular_speed(evaluate("74 rpm")) == pytest.approx(7.7492, abs=1e-4)
    assert U.angular_speed(evaluate("3 rad/s")) == approx(3.0)
    assert U.angular_speed(evaluate("180 deg/s")) == approx(math.pi)
    assert U.angular_speed(evaluate("1 Hz")) == approx(2 * math.pi)
    assert U.angular_speed(evaluate("2 / 1 s")) == approx(4 * math.pi)
    assert U.angular_speed(evaluate(3)) == 3.0
    with pytest.raises(U.DimensionError):
        U.angular_speed(evaluate("3 m/s"))


def test_angle_rad():
    assert U.angle_rad(evaluate("90 deg")) == approx(math.pi / 2)
    assert U.angle_rad(evaluate("0.5")) == 0.5
    assert U.angle_rad(evaluate("pi/4 * 1 rad")) == approx(math.pi / 4)
    with pytest.raises(U.DimensionError) as info:  # pi / (4 rad): a number and its unit are one operand
        U.angle_rad(evaluate("pi/4 rad"))
    assert info.value.given == "1/rad"
    assert U.angle_rad(evaluate("1 turn")) == approx(2 * math.pi)
    with pytest.raises(U.DimensionError):
        U.angle_rad(evaluate("1 s"))


def test_unit_text():
    assert U.unit_text(evaluate("1 N/m")) == "N/m"
    assert U.unit_text(evaluate("1 N*s/m")) == "N*s/m"
    assert U.unit_text(evaluate("1")) == "dimensionless"


def test_gram_and_rpm():
    assert si("1 g", "kg") == approx(1e-3)
    assert si("60 rpm", "rad/s") == approx(2 * math.pi)


# ---------------------------------------------------------------- numbers, precedence

@pytest.mark.parametrize("text, value", [
    ("1e-9", 1e-9), ("1E3", 1000.0), (".5", 0.5), ("2", 2.0), ("2.", 2.0), ("1.5e+2", 150.0),
    ("2+3*4**2", 50.0), ("-2**2", -4.0), ("2^3", 8.0), ("2**3**2", 512.0), ("2^3^2", 512.0),
    ("2**-1", 0.5), ("(-2)**2", 4.0), ("-(3-5)", 2.0), ("+3", 3.0), ("--3", 3.0),
    ("10/4/5", 0.5), ("10-4-3", 3.0), ("2*(3+4)", 14.0), ("  7  ", 7.0),
    ("pi", math.pi), ("e", math.e), ("2*pi", 2 * math.pi),
    ("sqrt(16)", 4.0), ("exp(1)", math.e), ("log(e**2)", 2.0), ("sin(pi/2)", 1.0),
    ("cos(0)", 1.0), ("tan(pi/4)", math.tan(math.pi / 4)), ("abs(-3)", 3.0),
    ("min(3, 1, 2)", 1.0), ("max(3, 1, 2)", 3.0), ("max(-1, -2)", -1.0),
    ("sin(90 deg)", 1.0), ("cos(180 deg)", -1.0), ("sin(30°)", math.sin(math.pi / 6)),
    ("exp(500 mm/m)", math.exp(0.5)),
])
def test_dimensionless_values(text, value):
    q = evaluate(text)
    assert q.dimensionless
    assert U.to_si(q, "") == approx(value)


def test_numbers_are_quantities():
    assert U.unit_text(evaluate(3)) == "dimensionless"
    assert U.to_si(evaluate(3), "") == 3.0
    assert U.to_si(evaluate(2.5), "") == 2.5


# ---------------------------------------------------------------- units in expressions

@pytest.mark.parametrize("text, unit, value", [
    ("k1 + 500 N/m", "N/m", 900.0),
    ("2*pi*50 Hz", "Hz", 2 * math.pi * 50),
    ("2*pi*speed", "rad/s", 2 * math.pi * 74 * 2 * math.pi / 60),
    ("k1/2", "N/m", 200.0),
    ("sqrt(k1/m1)", "1/s", math.sqrt(400 / 0.794)),
    ("sqrt(4 m^2)", "m", 2.0),
    ("m1 * 9.81 m/s^2", "N", 0.794 * 9.81),
    ("k1 * 25 mm", "N", 10.0),
    ("1/2 s", "Hz", 0.5),
    ("2 m^2", "m**2", 2.0),
    ("2 m^-1", "1/m", 2.0),
    ("2 m**-1", "1/m", 2.0),
    ("2 s^ -1", "Hz", 2.0),
    ("3 m/s^2*kg", "N", 3.0),
    ("max(1 m, 50 cm)", "m", 1.0),
    ("min(1 m, 50 cm, 2 m)", "m", 0.5),
    ("abs(-3 N)", "N", 3.0),
    ("-3 N", "N", -3.0),
    ("(2 m)^2", "m^2", 4.0),
    ("2 m * 3", "m", 6.0),
    ("2 m / 4 s", "m/s", 0.5),
    ("20 °C", "K", 293.15),
])
def test_quantities(text, unit, value):
    assert si(text, unit, ENV) == approx(value)


def test_bare_name_is_never_a_unit():
    assert si("m2 * 2", "kg", ENV) == approx(4.0)
    assert si("ms", "kg", ENV) == approx(3.0)
    assert si("K + 1", "", ENV) == approx(6.0)
    assert si("mm + 1", "", {"mm": 1.0}) == approx(2.0)
    assert parse("m2 + ms + K").names() == {"m2", "ms", "K"}
    with pytest.raises(ExprError) as info:
        evaluate("s", {})
    assert info.value.message == "undefined parameter 's'"


def test_unit_right_after_number_is_a_unit_even_if_a_parameter():
    assert si("2 ms", "s", ENV) == approx(2e-3)


def test_name_after_operator_in_unit_depends_on_environment():
    assert si("2 m * s", "m*s") == approx(2.0)
    assert parse("2 m * s").names() == set()
    env = {"s": U.Quantity(3.0, "kg")}
    assert si("2 m * s", "m*kg", env) == approx(6.0)
    assert parse("2 m * s", {"s"}).names() == {"s"}
    assert parse("2 m * s", env).names() == {"s"}
    # the cached parse without names is still right afterwards
    assert si("2 m * s", "m*s") == approx(2.0)
    env = {"m": U.Quantity(4.0, "s")}
    # after '/', a unit word stays a unit even when a parameter has its name (k: 800 N/m beside m)
    assert si("57.53 N*s/m", "N*s/m", env) == approx(57.53)
    assert si("800 N/m", "N/m", {"m": U.Quantity(2.0, "kg")}) == approx(800.0)
    assert si("57.53 N*s/m", "N*s/m") == approx(57.53)


def test_physical_constants_are_not_units():
    env = {"k": U.Quantity(2.0)}
    assert si("500 N/m * k", "N/m", env) == approx(1000.0)
    with pytest.raises(ExprError) as info:
        evaluate("500 N/m * k", {})
    assert info.value.message == "undefined parameter 'k'"
    assert si("3 C * e", "C") == approx(3 * math.e)


def test_functions_after_units_are_calls():
    assert si("2 m * sqrt(4)", "m") == approx(4.0)
    env = {"t": U.Quantity(2.0)}
    assert si("1 m/s * t", "m/s", env) == approx(2.0)
    assert si("1 m/s * t", "m*kg/s") == approx(1e3)  # t: metric ton


def test_parameter_shadows_constant():
    assert si("2*e", "", {"e": U.Quantity(0.5)}) == approx(1.0)
    assert si("2*e", "") == approx(2 * math.e)
    assert parse("2*e").names() == set()
    assert parse("2*e", {"e"}).names() == {"e"}


def test_plain_numbers_in_env():
    assert si("a*2", "", {"a": 1.5}) == approx(3.0)


def test_sqrt_halves_unit_powers():
    q = evaluate("sqrt(k1/m1)", ENV)
    assert q.dimensionality == U.ureg().hertz.dimensionality


# ---------------------------------------------------------------- syntax errors

@pytest.mark.parametrize("text, message, offset", [
    ("1+2)", "unexpected ')'", 3),
    ("(1+2", "unclosed '('", 0),
    ("2 furlongz", "unknown unit 'furlongz'", 2),
    ("foo(2)", "unknown function 'foo'", 0),
    ("1 + foo(2)", "unknown function 'foo'", 4),
    ("", "empty expression", 0),
    ("   ", "empty expression", 0),
    ("1 +", "unexpected end of expression", 3),
    ("2 * * 3", "unexpected '*'", 4),
    ("3 # 4", "unexpected character '#'", 2),
    ("sqrt(1, 2)", "sqrt() takes 1 argument, given 2", 0),
    ("min(1)", "min() takes at least 2 arguments, given 1", 0),
    ("max()", "max() takes at least 2 arguments, given 0", 0),
    ("2 pi", "unexpected 'pi'", 2),
    ("2 m furlongz", "unknown unit 'furlongz'", 4),
    ("2 m·pi", "unexpected 'pi'", 4),
    ("a b", "unexpected 'b'", 2),
    ("1e999", "number out of range: 1e999", 0),
])
def test_syntax_errors(text, message, offset):
    with pytest.raises(ExprError) as info:
        evaluate(text, {})
    err = info.value
    assert isinstance(err, ValueError)
    assert err.message == message
    assert err.offset == offset


def test_unit_without_number():
    with pytest.raises(ExprError) as info:
        parse("Ω")
    assert info.value.offset == 0


def test_unknown_unit_in_chain_is_a_name():
    # "furlongz" after '/' is not a unit, so it is a parameter
    with pytest.raises(ExprError) as info:
        evaluate("3 N*s/furlongz")
    assert info.value.message == "undefined parameter 'furlongz'"
    assert info.value.offset == 6


def test_parameter_after_number_hint():
    with pytest.raises(ExprError) as info:
        parse("2 k1", {"k1"})
    assert info.value.message == "unknown unit 'k1'"
    assert "k1" in info.value.hint


def test_unknown_function_did_you_mean():
    with pytest.raises(ExprError) as info:
        parse("sqr(2)")
    assert info.value.hint == "did you mean 'sqrt'?"


# ---------------------------------------------------------------- evaluation errors

def test_undefined_parameter_did_you_mean():
    env = {"k1": ENV["k1"], "k2": ENV["k1"], "mass": ENV["m1"]}
    with pytest.raises(ExprError) as info:
        evaluate("2 * k3", env)
    err = info.value
    assert err.message == "undefined parameter 'k3'"
    assert err.offset == 4
    assert err.hint in ("did you mean 'k1'?", "did you mean 'k2'?")
    assert "did you mean" in str(err)
    with pytest.raises(ExprError) as info:
        evaluate("zzz", env)
    assert info.value.hint is None
    assert str(info.value) == "undefined parameter 'zzz'"


def test_dimension_mistake_names_both_units():
    with pytest.raises(ExprError) as info:
        evaluate("k1 + 1 N*s/m", ENV)
    err = info.value
    assert "N/m" in err.message and "N*s/m" in err.message
    assert err.offset == 3
    with pytest.raises(ExprError) as info:
        evaluate("1 m - 1 s")
    assert "m" in info.value.message and "s" in info.value.message


@pytest.mark.parametrize("text, fragment", [
    ("log(2 m)", "dimensionless"),
    ("exp(1 s)", "dimensionless"),
    ("sin(2 m)", "angle"),
    ("2 ** (1 m)", "exponent"),
    ("max(1 m, 1 s)", "incompatible"),
    ("1/0", "division by zero"),
    ("1 m / (2 - 2)", "division by zero"),
    ("0 ** -1", "division by zero"),
    ("sqrt(-1)", "negative"),
    ("log(0)", "positive"),
    ("(-8)**(1/3)", "fractional"),
    ("exp(1000)", "too large"),
    ("1e300 ** 2", "too large"),
    ("1e308 * 10", "finite"),
])
def test_evaluation_errors(text, fragment):
    with pytest.raises(ExprError) as info:
        evaluate(text)
    assert fragment in info.value.message


def test_division_by_zero_offset():
    with pytest.raises(ExprError) as info:
        evaluate("1 + 2/0")
    assert info.value.offset == 5


def test_bad_value_types():
    with pytest.raises(ExprError):
        evaluate(True)
    with pytest.raises(ExprError):
        evaluate([1, 2])
    with pytest.raises(ExprError):
        evaluate(float("nan"))


# ---------------------------------------------------------------- safety

def test_too_long():
    with pytest.raises(ExprError) as info:
        parse("1+" * 5000 + "1")
    assert "too long" in info.value.message
    assert si("+".join(["1"] * 4000), "") == 4000.0  # long flat chains are fine


def test_too_deep():
    with pytest.raises(ExprError) as info:
        parse("(" * (MAX_DEPTH + 1) + "1" + ")" * (MAX_DEPTH + 1))
    assert "nested" in info.value.message
    assert si("(" * 50 + "1" + ")" * 50, "") == 1.0
    with pytest.raises(ExprError):
        parse("-" * 500 + "1")
    with pytest.raises(ExprError):
        parse("2**" * 500 + "1")


def test_huge_exponents_do_not_hang():
    start = time.perf_counter()
    for text in ("10**10**10", "9**9**9**9", "2^2000", "(1 m)**100000"):
        with pytest.raises(ExprError) as info:
            evaluate(text)
        assert "exponent" in info.value.message
    assert time.perf_counter() - start < 1.0
    assert si("2**1000", "") == approx(2.0 ** 1000)


def test_no_python_eval():
    for text in ("__import__('os')", "().__class__", "open('x')", "lambda: 1", "[1]", "'a'"):
        with pytest.raises(ExprError):
            evaluate(text)


# ---------------------------------------------------------------- caching and speed

def test_parse_is_cached():
    assert parse("57.53 N*s/m") is parse("57.53 N*s/m")
    assert parse("2 m * s", {"s"}) is parse("2 m * s", {"s", "t"})


def test_cached_constant_is_not_shared():
    a = evaluate("1 ohm")
    a.ito("kiloohm")
    assert U.unit_text(evaluate("1 ohm")) == "Ω"


def test_repeated_values_are_parsed_once():
    """A value repeated over a large netlist is parsed once: the same text with the same names
    that matter gives the same parsed expression (its speed is measured by benchmarks/, not
    asserted here: a timed test fails on a loaded machine)."""
    env = {"k1": ENV["k1"]}
    for text in ("1 ohm", "k1 + 500 N/m"):
        assert parse(text, env) is parse(text, dict(env))
        assert U.to_si(evaluate(text, env), "ohm" if text == "1 ohm" else "N/m") == \
            approx(1.0 if text == "1 ohm" else 900.0)


def test_units_accept_unit_objects():
    assert U.is_angular(U.parse_unit("rpm"))
    assert not U.is_angular(U.parse_unit("Hz"))
    assert U.unit_text(U.parse_unit("N*s/m")) == "N*s/m"
    with pytest.raises(ValueError):
        U.parse_unit("furlongz")


def test_subtract_message_and_quantity_passthrough():
    with pytest.raises(ExprError) as info:
        evaluate("1 m - 1 s")
    assert info.value.message == "cannot subtract s from m"
    q = U.Quantity(2.0, "m")
    assert evaluate(q) is q


def test_an_integer_beyond_the_float_range_is_an_input_error(tmp_path):
    """`k: 111...1` (400 digits) is a YAML integer Python holds exactly but no float can:
    an input error at the value (it was an OverflowError and an internal error)."""
    import netsim

    big = "1" * 400
    text = ("netsim: 1\nname: a\ndomain: translational\nelements:\n"
            "  F: {type: force_source, nodes: [ground, m], waveform: 1}\n"
            f"  K: {{type: spring, nodes: [m, ground], k: {big}}}\n"
            "  M: {type: mass, nodes: [m], m: 1}\n")
    with pytest.raises(netsim.InputError) as exc:
        netsim.loads(text, "big.yaml")
    assert exc.value.pos.line == 6 and "not a finite number" in str(exc.value)


# ---- first-hour issue, item 17: unit spellings pint does not take, with the spelling it does


@pytest.mark.parametrize("text, hint", [
    ("4.7 kOhm", "did you mean 'kohm'?"),
    ("10 nf", "did you mean 'nF'?"),
    ("74 RPM", "did you mean 'rpm'?"),
    ("1k", "write 1000 (or 1e3), or 1 kohm"),
    ("2.2k", "write 2200 (or 2.2e3), or 2.2 kohm"),
    ("74 rev/min", "write rpm (74 rpm) or revolution/min"),
])
def test_unknown_unit_hints(text, hint):
    from netsim.read.expr import ExprError, parse

    with pytest.raises(ExprError) as info:
        parse(text)
    assert info.value.message.startswith("unknown unit") and info.value.hint == hint


def test_spice_suffix_beside_a_parameter_named_k():
    """`1k` glued to its number is SPICE's kilo even when a parameter is called k."""
    from netsim.read.expr import ExprError, parse

    with pytest.raises(ExprError) as info:
        parse("1k", {"k"})
    assert info.value.hint == "write 1000 (or 1e3), or 1 kohm"
    with pytest.raises(ExprError) as info:
        parse("2 k", {"k"})
    assert info.value.hint == "'k' is a parameter: write * k"


def test_number_out_of_range_message_is_short():
    from netsim.read.expr import ExprError, parse

    with pytest.raises(ExprError) as info:
        parse("1" * 5000).evaluate({})
    assert "out of range" in info.value.message and len(info.value.message) < 80


def test_unspaced_star_joins_units_beside_a_parameter_of_that_name():
    """`0.5 kg*m^2` is an inertia (kg·m²) in a netlist with a mass parameter `m`, and
    `57.53 N*s/m` a damping beside a parameter `s`; with spaces, `*` multiplies by the
    parameter, as before. Reference: the units by hand (1 kg·m² = 1 in SI)."""
    env = {"m": U.Quantity(10.0, "kg"), "s": U.Quantity(3.0, "")}
    assert si("0.5 kg*m^2", "kg*m^2", env) == approx(0.5)
    assert si("57.53 N*s/m", "N*s/m", env) == approx(57.53)
    assert parse("0.5 kg*m^2", env).names() == set()
    assert si("2 kg * m", "kg^2", env) == approx(20.0)       # spaced: times the parameter
    assert parse("2 kg * m", env).names() == {"m"}

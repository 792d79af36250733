"""The grammar's functions of extension B1 (sign tanh sinh cosh atan atan2 log10 heaviside),
unary minus and ``^`` in every expression.

References: Python's `math` module, evaluated separately on the same numbers (tolerance:
exact equality, or 1 ulp-level 1e-15 relative where pint converts a unit first); units:
the rules of the contract (tanh/sinh/cosh/atan/log10 of a dimensionless value, atan2 of
two values of one dimension giving rad as a plain number, sign and heaviside of anything
giving a plain number).
"""
from __future__ import annotations

import math

import pytest

from netsim.read.expr import FUNCTIONS, ExprError, evaluate

PLAIN = {"tanh": math.tanh, "sinh": math.sinh, "cosh": math.cosh, "atan": math.atan,
         "log10": math.log10}


def value(text, env=None):
    """(magnitude, dimensionless?) of an expression."""
    q = evaluate(text, env or {})
    return float(q.magnitude), not q.dimensionality


@pytest.mark.parametrize("name", sorted(PLAIN))
@pytest.mark.parametrize("x", [0.1, 0.5, 1.0, 2.5, 7.0])
def test_plain_functions_against_math(name, x):
    got, plain = value(f"{name}({x!r})")
    assert got == PLAIN[name](x) and plain                      # reference: math, exact


@pytest.mark.parametrize("name", ["tanh", "sinh", "cosh", "atan"])
def test_odd_and_even_functions_of_negative_values(name):
    got, _ = value(f"{name}(-0.75)")
    assert got == PLAIN[name](-0.75)                            # exact


def test_a_dimensionless_ratio_of_units_is_converted_first():
    got, plain = value("tanh(250 mm / 1 m)")
    assert plain and got == pytest.approx(math.tanh(0.25), rel=1e-15)


@pytest.mark.parametrize("name", sorted(PLAIN))
def test_plain_functions_refuse_a_unit(name):
    with pytest.raises(ExprError, match=f"{name} needs a dimensionless value, given m"):
        evaluate(f"{name}(2 m)")


def test_log10_of_a_value_that_is_not_positive():
    for arg in ("0", "-3"):
        with pytest.raises(ExprError, match="log10 of a value that is not positive"):
            evaluate(f"log10({arg})")


def test_cosh_overflow_is_an_error_not_inf():
    with pytest.raises(ExprError, match=r"cosh\(\) result too large"):
        evaluate("cosh(1000)")


@pytest.mark.parametrize("y, x", [(1, 1), (1, -1), (-1, -1), (-2, 3), (0, -1), (0, 0), (3, 0)])
def test_atan2_against_math(y, x):
    got, plain = value(f"atan2({y}, {x})")
    assert plain and got == math.atan2(y, x)                     # exact


def test_atan2_of_two_values_of_one_dimension_in_other_units():
    got, plain = value("atan2(1 m, 1000 mm)")
    assert plain and got == pytest.approx(math.pi / 4, rel=1e-15)
    got, _ = value("atan2(2 N, -3000 mN)")
    assert got == pytest.approx(math.atan2(2, -3), rel=1e-15)


def test_atan2_result_is_an_angle_for_sin():
    got, _ = value("sin(atan2(3 V, 4 V))")
    assert got == pytest.approx(0.6, rel=1e-15)                 # the 3-4-5 triangle


def test_atan2_of_two_dimensions_is_an_error():
    with pytest.raises(ExprError, match=r"atan2\(\) of incompatible units m and s") as exc:
        evaluate("1 + atan2(1 m, 1 s)")
    assert exc.value.offset == 4                                # at the function's name


def test_atan2_takes_exactly_two_arguments():
    for args in ("1", "1, 2, 3"):
        with pytest.raises(ExprError, match=r"atan2\(\) takes 2 arguments"):
            evaluate(f"atan2({args})")
    assert FUNCTIONS["atan2"] == 2


def test_single_argument_functions_refuse_two():
    for name in ("sign", "heaviside", "tanh", "log10"):
        with pytest.raises(ExprError, match=rf"{name}\(\) takes 1 argument, given 2"):
            evaluate(f"{name}(1, 2)")


@pytest.mark.parametrize("text, want", [
    ("sign(-3 m)", -1.0), ("sign(0 N)", 0.0), ("sign(2.5e-300)", 1.0), ("sign(-0.0)", 0.0),
    ("sign(4 N*s/m)", 1.0),
    ("heaviside(-1e-300 m)", 0.0), ("heaviside(0 m)", 1.0), ("heaviside(-0.0)", 1.0),
    ("heaviside(7 V)", 1.0), ("heaviside(-2)", 0.0),
])
def test_sign_and_heaviside_of_any_unit_are_plain_numbers(text, want):
    got, plain = value(text)
    assert got == want and plain


def test_functions_in_element_values_and_parameters():
    got, _ = value("k * (1 + tanh(0))", {"k": evaluate("400 N/m")})
    assert got == 400.0
    q = evaluate("k * heaviside(k - 1 N/m) + 1 N/m * sign(-k)", {"k": evaluate("400 N/m")})
    assert q.to("N/m").magnitude == 399.0


# ---------------------------------------------------------------- unary minus and ^

@pytest.mark.parametrize("text, want", [
    ("-2^2", -4.0), ("(-2)^2", 4.0), ("-2**2", -4.0), ("2^-1", 0.5), ("2**-1", 0.5),
    ("2*-3", -6.0), ("6/-3", -2.0), ("--2", 2.0), ("-(-2)", 2.0), ("2^3^2", 512.0),
    ("2^-2^2", 2.0 ** -4), ("-x^2", -9.0), ("x^-1", 1 / 3), ("-x*-x", 9.0), ("e^-x", math.exp(-3)),
    ("1 - -x", 4.0), ("-sqrt(x^2)", -3.0), ("+x", 3.0),
])
def test_unary_minus_and_power(text, want):
    got, _ = value(text, {"x": 3.0})
    assert got == pytest.approx(want, rel=1e-15)          # reference: Python's arithmetic


def test_power_and_minus_with_units():
    assert evaluate("-9.81 m/s^2").to("m/s**2").magnitude == -9.81
    assert evaluate("-k^2", {"k": evaluate("2 N/m")}).to("N**2/m**2").magnitude == -4.0
    assert evaluate("(3 m)^2").to("m**2").magnitude == 9.0
    assert evaluate("2 m^-1").to("1/m").magnitude == 2.0


def test_unary_minus_and_power_in_a_loaded_netlist():
    """Both in a parameter, an element value and a waveform's value: the same grammar."""
    import netsim

    net = netsim.loads(
        "netsim: 1\nname: t\ndomain: translational\n"
        "parameters: {a: -2 N/m, k: -a^2*-100 m/N}\n"
        "elements:\n"
        "  M: {type: mass, nodes: [n], m: 2^-1*1 kg}\n"
        "  K: {type: spring, nodes: [n, 0], k: -(-k)}\n"
        "  F: {type: force_source, nodes: [n, 0], waveform: {shape: step, value: -2^2*1 N}}\n",
        file="t.yaml")
    assert net.elements["M"].value == 0.5
    assert net.elements["K"].value == 400.0
    assert net.elements["F"].waveform(1.0) == -4.0

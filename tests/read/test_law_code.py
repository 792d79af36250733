"""Laws compiled for the engine (`netsim.read.law_code`): values, exact derivatives, shapes,
batches, the linearity test and the checks made at rest.

References: each law's value and derivative written out by hand below with numpy (never by
netsim's code), at 200 points; tolerance 1e-14 relative to the reference (the AD and the
hand formula differ only by the order of rounding). LawBatch against each law evaluated
alone: 4 ulp (numpy's power takes another path for an array exponent).
"""
from __future__ import annotations

import math
import time

import numpy as np
import pytest

from netsim.read.expr import ExprError, evaluate, parse
from netsim.read.law_code import LawBatch, LawCode, compile_law

ENV = {"k1": evaluate("400 N/m"), "k3": evaluate("2e6 N/m^3"), "c2": evaluate("30 N*s^2/m^2"),
       "b": evaluate("57.53 N*s/m"), "f0": evaluate("2 N"), "d0": evaluate("5 mm"),
       "is": evaluate("1e-14 A"), "vt": evaluate("25.85 mV"), "x": evaluate("3 N")}
K1, K3, C2, B, F0, D0, IS, VT = 400.0, 2e6, 30.0, 57.53, 2.0, 5e-3, 1e-14, 25.85e-3
REL = 1e-14


def law(text, variable="x", var_unit="m", out_unit="N", env=ENV) -> LawCode:
    return compile_law(parse(text, set(env) | {variable}), env, variable, var_unit, out_unit,
                       "a spring's law")


Z = np.linspace(-0.02, 0.02, 200)            # deflections, m (an even count: 0 is not one)
ZP = np.linspace(1e-4, 0.05, 200)            # positive deflections only

# text, variable, units, points, hand g, hand dg
CASES = [
    ("k1*x + k3*x^3", "x", ("m", "N"), Z, lambda z: K1 * z + K3 * z ** 3,
     lambda z: K1 + 3 * K3 * z ** 2),
    ("c2*v*abs(v)", "v", ("m/s", "N"), Z, lambda v: C2 * v * np.abs(v),
     lambda v: 2 * C2 * np.abs(v)),
    ("is*(exp(v/vt) - 1)", "v", ("V", "A"), np.linspace(-0.3, 0.7, 200),
     lambda v: IS * (np.exp(v / VT) - 1), lambda v: IS / VT * np.exp(v / VT)),
    ("f0*tanh(x/d0)", "x", ("m", "N"), Z, lambda z: F0 * np.tanh(z / D0),
     lambda z: F0 / D0 / np.cosh(z / D0) ** 2),
    ("f0*sinh(x/d0) - f0*cosh(x/d0) + f0", "x", ("m", "N"), Z,
     lambda z: F0 * np.sinh(z / D0) - F0 * np.cosh(z / D0) + F0,
     lambda z: F0 / D0 * np.cosh(z / D0) - F0 / D0 * np.sinh(z / D0)),
    ("f0*atan(x/d0)", "x", ("m", "N"), Z, lambda z: F0 * np.arctan(z / D0),
     lambda z: F0 / D0 / (1 + (z / D0) ** 2)),
    ("f0*atan2(x, d0)", "x", ("m", "N"), Z, lambda z: F0 * np.arctan2(z, D0),
     lambda z: F0 * D0 / (z ** 2 + D0 ** 2)),
    ("f0*atan2(d0, x + 1 m)", "x", ("m", "N"), Z, lambda z: F0 * np.arctan2(D0, z + 1),
     lambda z: -F0 * D0 / ((z + 1) ** 2 + D0 ** 2)),
    ("f0*log10(1 + x/d0 + (x/d0)^2)", "x", ("m", "N"), Z,
     lambda z: F0 * np.log10(1 + z / D0 + (z / D0) ** 2),
     lambda z: F0 * (1 / D0 + 2 * z / D0 ** 2) / ((1 + z / D0 + (z / D0) ** 2) * math.log(10))),
    ("f0*log(1 + (x/d0)^2)", "x", ("m", "N"), Z, lambda z: F0 * np.log(1 + (z / D0) ** 2),
     lambda z: F0 * 2 * z / D0 ** 2 / (1 + (z / D0) ** 2)),
    ("k1*d0*sin(x/d0) + k1*d0*cos(x/d0) - k1*d0", "x", ("m", "N"), Z,
     lambda z: K1 * D0 * (np.sin(z / D0) + np.cos(z / D0) - 1),
     lambda z: K1 * (np.cos(z / D0) - np.sin(z / D0))),
    ("k1*d0*tan(x/(10*d0))", "x", ("m", "N"), Z, lambda z: K1 * D0 * np.tan(z / (10 * D0)),
     lambda z: K1 / 10 / np.cos(z / (10 * D0)) ** 2),
    ("k1*sqrt(x^2 + d0^2) - k1*d0", "x", ("m", "N"), Z,
     lambda z: K1 * np.sqrt(z ** 2 + D0 ** 2) - K1 * D0,
     lambda z: K1 * z / np.sqrt(z ** 2 + D0 ** 2)),
    ("k1*x/(1 + x/d0)", "x", ("m", "N"), ZP, lambda z: K1 * z / (1 + z / D0),
     lambda z: K1 / (1 + z / D0) ** 2),
    ("k1*d0^2*(x + d0)^-1", "x", ("m", "N"), Z,
     lambda z: K1 * D0 ** 2 / (z + D0), lambda z: -K1 * D0 ** 2 / (z + D0) ** 2),
    ("k1*d0*(1 + x/d0)^(x/d0)", "x", ("m", "N"), ZP,     # a power with z in the exponent
     lambda z: K1 * D0 * (1 + z / D0) ** (z / D0),
     lambda z: K1 * D0 * (1 + z / D0) ** (z / D0)
     * (np.log(1 + z / D0) / D0 + (z / D0) / (1 + z / D0) / D0)),
    ("f0*2^(x/d0)", "x", ("m", "N"), Z, lambda z: F0 * 2 ** (z / D0),
     lambda z: F0 * 2 ** (z / D0) * math.log(2) / D0),
    ("k1*x*sign(x) + f0*heaviside(x)", "x", ("m", "N"), Z,
     lambda z: K1 * z * np.sign(z) + F0 * (z >= 0), lambda z: K1 * np.sign(z)),
    ("min(k1*x, f0) + max(k1*x, -f0, k3*x^3)", "x", ("m", "N"), Z,
     lambda z: np.minimum(K1 * z, F0)
     + np.maximum.reduce([K1 * z, np.full_like(z, -F0), K3 * z ** 3]),
     lambda z: np.where(F0 < K1 * z, 0.0, K1)
     + np.select([(K3 * z ** 3 > K1 * z) & (K3 * z ** 3 > -F0), K1 * z >= -F0],
                 [3 * K3 * z ** 2, K1], 0.0)),
    ("-(k1*x)^3/(1 N^2)", "x", ("m", "N"), Z, lambda z: -(K1 * z) ** 3,
     lambda z: -3 * K1 ** 3 * z ** 2),
]


@pytest.mark.parametrize("case", CASES, ids=[c[0] for c in CASES])
def test_value_and_exact_derivative_against_hand_written(case):
    text, var, (vu, ou), z, g_ref, dg_ref = case
    code = compile_law(parse(text, set(ENV) | {var}), ENV, var, vu, ou)
    g, dg = code(z)
    ref, dref = g_ref(z), dg_ref(z)     # (atol: where a law's value cancels to near 0)
    np.testing.assert_allclose(g, ref, rtol=REL, atol=REL * np.abs(ref).max())
    np.testing.assert_allclose(dg, dref, rtol=REL, atol=REL * np.abs(dref).max())
    g0, dg0 = code(float(z[7]))                       # a float in, floats out
    assert isinstance(g0, float) and isinstance(dg0, float)
    assert g0 == g[7] and dg0 == dg[7]


def test_the_variable_hides_a_parameter_of_its_name():
    code = law("k1*x")                                # ENV has x = 3 N: hidden
    assert code(0.01) == (4.0, 400.0)


def test_outside_the_domain_during_a_run_gives_nan_without_raising():
    code = law("k1*d0*log(1 + x/d0)")
    g, dg = code(np.array([-0.01, -D0, 0.001]))
    assert math.isnan(g[0]) and math.isnan(dg[0])     # no slope where there is no value
    assert g[1] == -math.inf                          # log(0): the limit
    assert g[2] == pytest.approx(K1 * D0 * math.log(1.2), rel=REL)
    g, dg = law("k1*d0*sqrt(1 + x/d0)")(-0.02)
    assert math.isnan(g) and math.isnan(dg)
    g, _ = law("k1*d0*(x/d0 + 1)^0.5")(-0.02)           # a fractional power of a negative
    assert math.isnan(g)
    g, _ = law("f0*cosh(x/d0)^0 + k1*x*exp(x/(1 um))")(1.0)  # overflow: inf, no exception
    assert g == math.inf


def test_one_text_one_shape_whatever_the_values():
    env2 = dict(ENV, k1=evaluate("9 kN/m"), k3=evaluate("1 N/mm^3"))
    a, b = law("k1*x + k3*x^3"), law("k1*x + k3*x^3", env=env2)
    assert a.shape == b.shape and hash(a.shape) == hash(b.shape)
    assert a.consts == (400.0, 2e6, 3.0)
    assert b.consts == pytest.approx((9000.0, 1e9, 3.0), rel=1e-15)    # (pint's mm^3 factor)
    assert law("(k1 + k3*1 m^2)*x").shape == law("k1*x").shape   # constants folded
    assert law("k1*x + k3*x^3").shape != law("k1*x - k3*x^3").shape
    assert a.text == "k1*x + k3*x^3" and a.variable == "x"


def test_batch_equals_each_law_alone():
    rng = np.random.default_rng(1)
    texts = ["k1*x + k3*x^3", "k1*x + k3*x^2*abs(x)", "f0*tanh(x/d0)", "k1*x + k3*x^3"]
    codes = []
    for i in range(40):
        env = dict(ENV, k1=evaluate(f"{rng.uniform(100, 900)} N/m"),
                   k3=evaluate(f"{rng.uniform(1e5, 1e7)} N/m^3"),
                   d0=evaluate(f"{rng.uniform(1, 9)} mm"))
        codes.append(law(texts[i % len(texts)], env=env))
    z = rng.uniform(-0.03, 0.03, len(codes))
    g, dg = LawBatch(codes).eval(z)
    alone = np.array([c(zi) for c, zi in zip(codes, z)])
    np.testing.assert_allclose(g, alone[:, 0], rtol=1e-15 * 4, atol=0)
    np.testing.assert_allclose(dg, alone[:, 1], rtol=1e-15 * 4, atol=0)
    assert len(LawBatch(codes).groups) == 3          # three shapes among four texts


def test_batch_of_ten_thousand_cubic_springs_is_one_pass():
    n = 10_000
    rng = np.random.default_rng(2)
    codes = [LawCode("k1*x + k3*x^3", "x", law("k1*x + k3*x^3").shape,
                     (rng.uniform(100, 900), rng.uniform(1e5, 1e7), 3.0)) for _ in range(n)]
    batch = LawBatch(codes)
    assert len(batch.groups) == 1
    z = rng.uniform(-0.03, 0.03, n)
    k1 = np.array([c.consts[0] for c in codes])
    k3 = np.array([c.consts[1] for c in codes])
    g, dg = batch.eval(z)
    np.testing.assert_allclose(g, k1 * z + k3 * z ** 3, rtol=REL)
    np.testing.assert_allclose(dg, k1 + 3 * k3 * z ** 2, rtol=REL)
    t0 = time.perf_counter()
    for _ in range(100):
        batch.eval(z)
    per = (time.perf_counter() - t0) / 100
    assert per < 0.05, f"eval of 10^4 cubic springs took {per * 1e3:.2f} ms"   # a pass, not a loop


@pytest.mark.parametrize("text, slope", [
    ("k1*x", 400.0), ("x*k1", 400.0), ("(k1 + k1)*x", 800.0), ("2*b*x/(1 s)", 2 * B),
    ("k1*x/2", 200.0), ("k1*(x - d0) + k1*d0", 400.0), ("-(-k1*x)", 400.0), ("k1*x^1", 400.0),
    ("-k1*x", -400.0), ("0*k1*x", 0.0),
])
def test_structurally_linear_laws_give_their_slope(text, slope):
    assert law(text).linear_slope == pytest.approx(slope, rel=1e-15)


@pytest.mark.parametrize("text", [
    "k1*x + 0*k3*x^3",          # chosen: the structure decides, a zero coefficient does not
    "k1*(x - 1 mm)",            # linear, but g(0) = -0.4 N
    "k1*x + f0",                # g(0) = 2 N
    "k3*x^3", "k1*abs(x)", "k1*x*x/(1 m)", "k1*d0*sin(x/d0)", "k1*x^2/(1 m)", "f0",
    "k1*x + k1*x*heaviside(x)",
])
def test_other_laws_are_not_linear(text):
    assert law(text).linear_slope is None


def test_damper_law_slope():
    assert law("2*b*v", "v", "m/s").linear_slope == pytest.approx(2 * B, rel=1e-15)


# ---------------------------------------------------------------- input errors

def test_wrong_dimension_names_both_units():
    with pytest.raises(ExprError) as exc:
        law("k1")
    assert exc.value.message == "the law gives N/m; a spring's law must give N for x in m"
    assert exc.value.hint == "N/m is a coefficient, the law gives N: write k1*x"
    with pytest.raises(ExprError) as exc:
        law("k1 + k3*x^2")
    assert exc.value.hint == "N/m is a coefficient, the law gives N: write (k1 + k3*x^2)*x"
    with pytest.raises(ExprError, match="the law gives a plain number; a spring's law must "
                                         "give N for x in m"):
        law("x/d0")
    with pytest.raises(ExprError, match="the law gives N; a capacitor's law must give A[*]s"):
        compile_law(parse("f0*v/(1 V)", set(ENV) | {"v"}), ENV, "v", "V", "A*s",
                    "a capacitor's law")


def test_a_dimension_mistake_inside_is_at_its_operator():
    with pytest.raises(ExprError, match="cannot add") as exc:
        law("f0*x/d0 + k1*x/d0")
    assert exc.value.offset == 8


def test_a_power_of_the_variable_needs_a_dimensionless_base():
    with pytest.raises(ExprError, match="a power of x needs a dimensionless base, given N") as exc:
        law("f0^(x/d0)")
    assert exc.value.offset == 2


@pytest.mark.parametrize("text, offset, what", [
    ("k1*d0*log(x/d0)", 6, "log of a value that is not positive"),
    ("f0*d0/x", 5, "division by zero"),
    ("f0*(x/d0 - 1)^0.5", 13, "negative number to a fractional power"),
    ("f0*exp(d0/(x + 1e-300 m))", 3, "exp() result too large"),
    ("f0*sqrt(x/d0 - 1)", 3, "sqrt of a negative value"),
    ("k1*x*log10(x/d0)", 5, "log10 of a value that is not positive"),
])
def test_undefined_at_rest(text, offset, what):
    with pytest.raises(ExprError) as exc:
        law(text)
    assert exc.value.message == f"the law is not defined at rest (x = 0): {what}"
    assert exc.value.offset == offset


def test_not_finite_at_rest():
    with pytest.raises(ExprError, match=r"slope at rest \(x = 0\) is not finite"):
        law("k1*sqrt(abs(x)*1 m)")          # g(0) = 0 but an infinite slope
    with pytest.raises(ExprError, match=r"the law is not finite at rest \(x = 0\): it gives inf"):
        law("f0*1e200*1e200 + k1*x")        # a constant beyond the float range


def test_undefined_parameter_with_a_hint():
    with pytest.raises(ExprError) as exc:
        law("k1*x + k4*x^3")
    assert exc.value.message == "undefined parameter 'k4'" and exc.value.offset == 7
    assert exc.value.hint == "did you mean 'k1'?" or exc.value.hint == "did you mean 'k3'?"

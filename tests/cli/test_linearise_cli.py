"""`netsim tf [--at rest|operating_point]` and `netsim run`'s transfer_function, ac and modes
of networks with laws or switched elements (B3): linearised, said on the first line and in
the JSON (``"linearised_at"``); a linear network's output unchanged, bit for bit.

References, computed here: the Duffing spring's static deflection d0 from brentq on
k·d + k3·d³ = F0, so the linearised G = 1/(m·s² + b·s + k + 3·k3·d0²); the Shockley
divider's small-signal resistance n·vt/(I_D + is) with I_D from brentq on its KCL; the
2-DOF rail model's modes from its M, B, K matrices by numpy (with the stop's k where it is in
contact). Where the netsim side comes from the operating-point solver (Newton converged to
1e-13 of the equilibrated residual) the tolerance is 1e-10 relative; at rest 1e-12.
"""
from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import brentq

from netsim.cli.main import main

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "analysis"))
from test_linearise import (DIODE, IS, N, R, RAIL, VS, VT, rail_modes_by_hand)  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
RAIL_LINEAR = ROOT / "netlists" / "rail2dof_mech.yaml"

K, K3, M, B, F0 = 400.0, 2e6, 1.5, 3.0, 30.0
DUFFING = f"""netsim: 1
name: duffing
domain: translational
parameters: {{k: {K} N/m, k3: {K3} N/m^3, m: {M} kg, b: {B} N*s/m, F0: {F0} N}}
elements:
  M: {{type: mass, nodes: [body], m: m}}
  K1: {{type: spring, nodes: [body, ground], force: k*x + k3*x^3}}
  B1: {{type: damper, nodes: [body, ground], b: b}}
  F: {{type: force_source, nodes: [ground, body], waveform: F0}}
analyses:
  modes:
  transfer_function: {{output: x(body)}}
  ac: {{start: 1 Hz, stop: 100 Hz, outputs: [x(body)]}}
probes: [x(body), f(K1)]
"""


def cli(capsys, *argv):
    status = main([str(a) for a in argv])
    out = capsys.readouterr()
    return status, out.out, out.err


def write(tmp_path, text, name="net.yaml"):
    path = tmp_path / name
    path.write_text(text)
    return path


def d0():
    return brentq(lambda d: K * d + K3 * d ** 3 - F0, 0.0, 1.0, xtol=1e-16, rtol=1e-15)


def test_tf_at_the_operating_point(tmp_path, capsys):
    path = write(tmp_path, DUFFING)
    status, out, _ = cli(capsys, "tf", path, "--json")
    assert status == 0
    d = json.loads(out)
    assert d["linearised_at"] == "operating_point"
    slope = K + 3 * K3 * d0() ** 2
    assert d["point"]["law_slopes"]["K1"] == pytest.approx(slope, rel=1e-10)
    assert d["point"]["law_args"]["K1"] == pytest.approx(d0(), rel=1e-10)
    np.testing.assert_allclose(d["den"], [1.0, B / M, slope / M], rtol=1e-10)
    np.testing.assert_allclose(d["num"], [1.0 / M], rtol=1e-10)
    status, out, _ = cli(capsys, "tf", path)
    first = out.splitlines()[0]
    assert first.startswith("linearised at the operating point: K1 x = 0.0")
    assert f"dF_K1/dx = {slope:.6g} N/m" in first


def test_tf_at_rest(tmp_path, capsys):
    path = write(tmp_path, DUFFING)
    status, out, _ = cli(capsys, "tf", path, "--at", "rest", "--json")
    assert status == 0
    d = json.loads(out)
    assert d["linearised_at"] == "rest" and d["point"] == {"law_slopes": {"K1": K},
                                                           "law_args": {"K1": 0.0}}
    np.testing.assert_allclose(d["den"], [1.0, B / M, K / M], rtol=1e-12)
    status, out, _ = cli(capsys, "tf", path, "--at", "rest")
    assert out.splitlines()[0] == "linearised at rest: K1 dF_K1/dx = 400 N/m"


def test_tf_symbolic_writes_the_slope(tmp_path, capsys):
    path = write(tmp_path, DUFFING)
    status, out, _ = cli(capsys, "tf", path, "--symbolic")
    assert status == 0
    assert "denominator: m*s**2 + b*s + dF_K1/dx" in out
    assert "check: with the parameter values it matches the numeric G(s)" in out


def test_run_modes_ac_and_tf_are_linearised(tmp_path, capsys):
    path = write(tmp_path, DUFFING)
    status, out, _ = cli(capsys, "run", path, "--json", "--out", tmp_path)
    assert status == 0
    an = json.loads(out)["analyses"]
    slope = K + 3 * K3 * d0() ** 2
    for kind in ("modes", "transfer_function", "ac"):
        assert an[kind]["linearised_at"] == "operating_point"
    (mode,) = an["modes"]["modes"]
    assert mode["natural_frequency_rad_s"] == pytest.approx(math.sqrt(slope / M), rel=1e-10)
    zeta = B / (2 * math.sqrt(slope * M))
    assert mode["damping_ratio"] == pytest.approx(zeta, rel=1e-10)
    # the ac's peak of |x/F| = 1/|k − m·ω² + j·b·ω| at ω = √(k/m − b²/(2m²))
    w = math.sqrt(slope / M - B * B / (2 * M * M))
    peak = 1 / abs(slope - M * w * w + 1j * B * w)
    got = an["ac"]["outputs"]["x(body)"]
    assert got["max_gain"] == pytest.approx(peak, rel=1e-8)
    assert got["max_at_hz"] == pytest.approx(w / (2 * math.pi), rel=1e-6)
    status, out, _ = cli(capsys, "run", path, "--out", tmp_path)
    lines = out.splitlines()
    heads = [i for i, line in enumerate(lines) if line.startswith("linearised at the operating")]
    assert len(heads) == 3          # the first line of each of the three analyses
    assert "natural mode(s)" in lines[heads[0] + 1]


def test_shockley_divider_dc_gain(tmp_path, capsys):
    path = write(tmp_path, DIODE)
    v0 = brentq(lambda v: (VS - v) / R - IS * (math.exp(v / (N * VT)) - 1), 0.0, VS,
                xtol=1e-15, rtol=1e-15)
    r_d = N * VT / (IS * (math.exp(v0 / (N * VT)) - 1) + IS)
    status, out, _ = cli(capsys, "tf", path, "--json")
    assert status == 0
    d = json.loads(out)
    assert d["num"][-1] / d["den"][-1] == pytest.approx(r_d / (R + r_d), rel=1e-10)
    status, out, _ = cli(capsys, "tf", path)
    assert out.splitlines()[0].startswith(f"linearised at the operating point: D1 v = {v0:.6g} V")
    assert "dI_D1/dv = " in out.splitlines()[0]


@pytest.mark.parametrize("extra", [[], ["--json"], ["--symbolic"], ["--ss"]])
def test_a_linear_network_ignores_at(capsys, extra):
    base = cli(capsys, "tf", RAIL_LINEAR, "--output", "v(body)", *extra)
    for at in ("rest", "operating_point"):
        assert cli(capsys, "tf", RAIL_LINEAR, "--output", "v(body)", "--at", at, *extra) == base
    assert "linearised" not in base[1]


def test_a_linear_law_gives_todays_tf_exactly(tmp_path, capsys):
    text = RAIL_LINEAR.read_text().replace("K1: {type: spring, nodes: [bogie, body], k: k1}",
                                           "K1: {type: spring, nodes: [bogie, body], force: k1*x}")
    assert "force: k1*x" in text
    path = write(tmp_path, text)
    for extra in ([], ["--json"]):
        status, out, _ = cli(capsys, "tf", path, "--output", "v(body)", *extra)
        _, ref, _ = cli(capsys, "tf", RAIL_LINEAR, "--output", "v(body)", *extra)
        assert status == 0 and out == ref


def rail_modes_json(capsys, tmp_path, text):
    path = write(tmp_path, text.replace("probes:", "analyses:\n  modes:\nprobes:"))
    status, out, err = cli(capsys, "run", path, "--json", "--out", tmp_path)
    assert status == 0, err
    entry = json.loads(out)["analyses"]["modes"]
    poles = [complex(*m["pole"]) for m in entry["modes"]]
    full = [p for p in poles for p in ((p,) if p.imag == 0 else (p, p.conjugate()))]
    return entry, np.sort_complex(np.array(full))


def test_rail_modes_at_the_gravity_point_equal_the_linear_models(tmp_path, capsys):
    """Under gravity the secondary spring sags 19.5 mm, inside the stop's ±50 mm."""
    entry, poles = rail_modes_json(capsys, tmp_path, RAIL.format(k1="force: k1*x", sb=0))
    assert entry["linearised_at"] == "operating_point"
    assert entry["point"]["modes"] == {"S1": "free"}
    np.testing.assert_allclose(poles, rail_modes_by_hand(), rtol=1e-12)
    # and the same as the shipped linear rail model's modes
    lin = write(tmp_path, RAIL_LINEAR.read_text().replace("analyses:", "analyses:\n  modes:"),
                "linear.yaml")
    status, out, _ = cli(capsys, "run", lin, "--json", "--out", tmp_path)
    ref = json.loads(out)["analyses"]["modes"]["modes"]
    np.testing.assert_allclose([m["pole"] for m in entry["modes"]],
                               [m["pole"] for m in ref], rtol=1e-12, atol=0)


def test_a_stop_in_contact_at_the_point_shows_its_k(tmp_path, capsys):
    """A stop whose upper bound (10 mm) the gravity sag passes is in contact at the point."""
    text = RAIL.format(k1="k: k1", sb=0).replace("upper: 0.05 m", "upper: 0.01 m")
    entry, poles = rail_modes_json(capsys, tmp_path, text)
    assert entry["point"]["modes"] == {"S1": "contact"}
    np.testing.assert_allclose(poles, rail_modes_by_hand(stop_k=5e4), rtol=1e-12)


def test_a_probe_the_linearisation_splits_is_refused(tmp_path, capsys):
    text = RAIL.format(k1="k: k1", sb=20).replace("upper: 0.05 m", "upper: 0.01 m")
    path = write(tmp_path, text)
    status, _, err = cli(capsys, "tf", path, "--input", "Y", "--output", "f(S1)")
    assert status == 2
    assert "S1 is linearised as a spring S1 ∥ a damper S1[b]" in err
    assert cli(capsys, "tf", path, "--input", "Y", "--output", "v(body)")[0] == 0


def test_at_takes_two_words(tmp_path, capsys):
    path = write(tmp_path, DUFFING)
    with pytest.raises(SystemExit) as exc:
        cli(capsys, "tf", path, "--at", "equilibrium")
    err = capsys.readouterr().err
    assert exc.value.code == 2 and "choose from 'operating_point', 'rest'" in err


def test_rail_hardening_spring_at_the_gravity_point(tmp_path, capsys):
    """k1·x + k3·x³ carries the body's weight m1·g at the point (the damper carries none,
    the stop is free): the modes of the linear model with k1 + 3·k3·d0²."""
    k3, m1g = 3e5, 0.794 * 9.81
    d = brentq(lambda x: 400.0 * x + k3 * x ** 3 - m1g, 0.0, 1.0, xtol=1e-16, rtol=1e-15)
    text = RAIL.format(k1=f"force: k1*x + {k3:g} N/m^3*x^3", sb=0)
    entry, poles = rail_modes_json(capsys, tmp_path, text)
    assert entry["point"]["law_args"]["K1"] == pytest.approx(d, rel=1e-10)
    np.testing.assert_allclose(poles, rail_modes_by_hand(400.0 + 3 * k3 * d * d), rtol=1e-10)

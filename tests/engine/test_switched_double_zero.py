"""Guards with a double zero at an instant just resolved (B2): judged by their next derivative.

* Two ideal diodes in series (D1: a -> m, D2: m -> p, knee vf, r_off each) feeding C ∥ R from
  a sine source V·sin ωt. Both on, u = v(p) = V·sin ωt − 2·vf and their one current
  i = C·u' + u/R falls to 0 just after the crest, where V·(Cω·cos θ + sin θ/R) = 2·vf/R
  (asin, exact). When one of them is released (its r_off in place), the one current is
  (V·sin ωt − u − 2·vf)/r_off: zero there, and so is its rate (u is kept, and so is u',
  C·u' = −u/R in both modes where the current is 0), while its second derivative,
  (−ω²·V·sin ωt − u/(R·C)²)/r_off, is negative: a double zero, and the partner is released
  at the same instant. Both off, the one current is (V·sin ωt − u − 2·vf)/(2·r_off),
  C·u' = i − u/R, i.e. u' = −a·u + (V·sin ωt − 2·vf)/(2·r_off·C), a = (1/(2·r_off) + 1/R)/C,
  solved in closed
  form (its sinusoidal particular solution and e^{−a·t}); they turn on together where that
  current turns positive (brentq on the closed form, 1e-15 s). Every event of both diodes at
  the closed form's instant to 1e-9 × stop, both of a pair at one instant, none besides them
  (the released diodes' voltages are zero with zero rate there too, and fall: they must not
  turn on again), u to 1e-9 of V.
* A mass at rest on a stop's bound (lower = −1 mm) with a constant force: free, the stop's
  guard k·(lower − d) is zero with zero rate at t = 0, its second derivative −k·a. Pressed
  into the stop (a < 0) it starts in contact, no event (before: free, then an event located
  at t = 0 by rounding), along the step response lower − (F/k)·(1 − e^{−σt}(cos ω_d t +
  σ/ω_d·sin ω_d t)) (σ = b/2m, closed form) to 1e-9 of F/k; with b = 0 the release guard in
  contact is itself zero with zero rate and second derivative −k·F/m < 0: it stays. Pulled
  away (a > 0) it stays free, x = lower + F·t²/(2m), no event. With a force c·t from 0
  instead, the third derivative decides (closed forms in the test).
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

import netsim
from netsim.engine.transient import simulate_transient

V, F, VF, ROFF, C, R = 12.0, 50.0, 0.7, 1e9, 470e-6, 1000.0
W = 2 * math.pi * F
STOP = 0.03
TOL = 1e-9

SERIES = f"""\
netsim: 1
name: series_pair
domain: electrical
elements:
  VS: {{type: voltage_source, nodes: [a, ground],
        waveform: {{shape: sine, amplitude: {V} V, frequency: {F} Hz}}}}
  D1: {{type: diode, nodes: [a, m], vf: {VF} V, r_off: {ROFF} ohm}}
  D2: {{type: diode, nodes: [m, p], vf: {VF} V, r_off: {ROFF} ohm}}
  C1: {{type: capacitor, nodes: [p, ground], C: {C} F}}
  RL: {{type: resistor, nodes: [p, ground], R: {R} ohm}}
probes: [v(p)]
analyses:
  transient: {{stop: {STOP} s, step: 0.1 ms, rtol: 1e-10}}
"""


def series_reference(t_stop):
    """The pair's changes [(t, mode)] and u(t) of the piecewise closed form."""
    rs = 2 * ROFF
    a, b, c = (1 / rs + 1 / R) / C, V / (rs * C), -2 * VF / (rs * C)

    def part(t):                # the off mode's particular solution
        return c / a + b * (a * math.sin(W * t) - W * math.cos(W * t)) / (a * a + W * W)

    def off_from(t0, u0):
        return lambda t: part(t) + (u0 - part(t0)) * math.exp(-a * (t - t0))

    m, psi = math.hypot(C * W, 1 / R), math.atan2(C * W, 1 / R)
    events, pieces = [], []
    t, u_off = 0.0, off_from(0.0, 0.0)
    while True:
        pieces.append((t, "off", u_off))
        # on where the one current, (V·sin ωt − 2·vf − u)/(2·r_off), turns positive: the
        # first sign change on a 10 µs scan, then brentq
        def gap(s, f=u_off):
            return V * math.sin(W * s) - 2 * VF - f(s)
        lo = t + 1e-6
        while gap(lo + 1e-5) <= 0 and lo < t_stop:
            lo += 1e-5
        if lo >= t_stop:
            break
        t_on = brentq(gap, lo, lo + 1e-5, xtol=1e-16, rtol=1e-15)
        events.append((t_on, "on"))
        pieces.append((t_on, "on", None))
        base = math.floor(t_on * F) / F
        t = base + (math.pi - math.asin(2 * VF / (R * V * m)) - psi) / W
        if t >= t_stop:
            break
        events.append((t, "off"))
        u_off = off_from(t, V * math.sin(W * t) - 2 * VF)

    def u(ts):
        out = np.empty_like(ts)
        for i, (t0, kind, f) in enumerate(pieces):
            t1 = pieces[i + 1][0] if i + 1 < len(pieces) else np.inf
            sel = (ts >= t0) & (ts < t1)
            out[sel] = (V * np.sin(W * ts[sel]) - 2 * VF if kind == "on"
                        else [f(s) for s in ts[sel]])
        return out
    return events, u


def listed(d2_first):
    """The series netlist, D2 listed before D1 if asked (the guards' order: which one is
    located first, and the rounding the partner's double zero is left with)."""
    if not d2_first:
        return SERIES
    lines = SERIES.splitlines(keepends=True)
    i = next(k for k, line in enumerate(lines) if line.lstrip().startswith("D1:"))
    lines[i], lines[i + 1] = lines[i + 1], lines[i]
    return "".join(lines)


@pytest.mark.parametrize("d2_first", [False, True])
def test_series_pair_changes_together(tmp_path, d2_first):
    """Measured: every event within 7e-17 s of the closed form, u within 6e-15 of V. Judged
    by value and rate alone (before), D2 listed first left D1's current a double zero of
    negative rounding, and D1 was released 1.1e-10 s (3.6e-9 × stop) after D2."""
    path = tmp_path / "series.yaml"
    path.write_text(listed(d2_first))
    net = netsim.load(str(path))
    res = simulate_transient(net, net.analyses["transient"])
    want, u = series_reference(STOP)
    assert [mo for _, mo in want] == ["on", "off", "on", "off"]
    assert res.initial_modes == {"D1": "off", "D2": "off"}
    for d in ("D1", "D2"):          # each diode: exactly the pair's changes, nothing besides
        got = [e for e in res.events if e["element"] == d]
        assert [e["to"] for e in got] == [mo for _, mo in want], res.events
        assert max(abs(e["t"] - t) for e, (t, _) in zip(got, want)) <= TOL * STOP
    ts = [e["t"] for e in res.events]
    assert ts[0::2] == ts[1::2]     # both of a pair at one instant
    assert np.max(np.abs(res["v(p)"] - u(res.t))) <= TOL * V


PRESS = """\
netsim: 1
name: press
domain: translational
elements:
  M1: {{type: mass, nodes: [m], m: 1 kg}}
  S1: {{type: stop, nodes: [m, ground], k: 1e4 N/m, b: {b} N*s/m, lower: -1 mm}}
  P1: {{type: force_source, nodes: [m, ground], waveform: {f} N}}
probes: [x(m)]
analyses:
  transient: {{stop: {stop} s, step: 1 ms, rtol: 1e-10, initial: {{x(m): -1 mm}}}}
"""
K, LO = 1e4, -1e-3


@pytest.mark.parametrize("b,stop", [(20.0, 0.5), (0.0, 0.05)])
def test_pressed_at_rest_starts_in_contact(tmp_path, b, stop):
    """A positive force source presses the mass towards −x (into the lower stop): the
    free guard's second derivative says contact at once; with b = 0 the contact's release
    guard is zero with zero rate too and its second derivative says it stays (the run ends
    before the undamped contact comes back to the bound, at 2π/ω = 63 ms, tangentially)."""
    path = tmp_path / "press.yaml"
    path.write_text(PRESS.format(b=b, f=10.0, stop=stop))
    net = netsim.load(str(path))
    res = simulate_transient(net, net.analyses["transient"])
    assert res.initial_modes == {"S1": "contact"} and res.events == []
    s = b / 2
    wd = math.sqrt(K - s * s)
    t = res.t
    ref = LO - 10.0 / K * (1 - np.exp(-s * t) * (np.cos(wd * t) + s / wd * np.sin(wd * t)))
    assert np.max(np.abs(res["x(m)"] - ref)) <= TOL * 10.0 / K


@pytest.mark.parametrize("b", [20.0, 0.0])
def test_pulled_at_rest_stays_free(tmp_path, b):
    """A force pulling the mass off the bound: the guard is zero with zero rate, its second
    derivative negative; it stays free, x = lower + F·t²/(2m) to 1e-9 of its end value."""
    path = tmp_path / "pull.yaml"
    path.write_text(PRESS.format(b=b, f=-10.0, stop=0.5))
    net = netsim.load(str(path))
    res = simulate_transient(net, net.analyses["transient"])
    assert res.initial_modes == {"S1": "free"} and res.events == []
    ref = LO + 10.0 * res.t ** 2 / 2
    assert np.max(np.abs(res["x(m)"] - ref)) <= TOL * abs(ref[-1])


RAMP = """\
netsim: 1
name: ramp
domain: translational
elements:
  M1: {{type: mass, nodes: [m], m: 1 kg}}
  S1: {{type: stop, nodes: [m, ground], k: 1e4 N/m, lower: -1 mm}}
  P1: {{type: force_source, nodes: [m, ground],
        waveform: {{shape: pwl, points: [[0 s, 0 N], [1 s, {c} N]]}}}}
probes: [x(m)]
analyses:
  transient: {{stop: 0.05 s, step: 1 ms, rtol: 1e-10, initial: {{x(m): -1 mm}}}}
"""


@pytest.mark.parametrize("c", [1000.0, -1000.0])
def test_ramp_at_rest_judged_by_the_third_derivative(tmp_path, c):
    """A force c·t from 0 on a mass at rest on the bound: the guard's value, rate and second
    derivative are 0 at t = 0, its third ±k·c/m decides. Pressing (c > 0): contact at once
    and it stays (the release guard k·(d − lower) has a triple zero too, third derivative
    −k·c/m), x = lower − (c/k)·(t − sin(ωt)/ω), ω = sqrt(k/m) (y'' + ω²y = −c·t/m from
    rest); pulling: free, x = lower + |c|·t³/(6m). To 1e-9 of the motion's largest
    excursion, no event (before: free, then contact at t = 0 by rounding)."""
    path = tmp_path / "ramp.yaml"
    path.write_text(RAMP.format(c=c))
    net = netsim.load(str(path))
    res = simulate_transient(net, net.analyses["transient"])
    t, w = res.t, math.sqrt(K / 1.0)
    if c > 0:
        mode, ref = "contact", LO - c / K * (t - np.sin(w * t) / w)
    else:
        mode, ref = "free", LO + abs(c) * t ** 3 / 6
    assert res.initial_modes == {"S1": mode} and res.events == []
    assert np.max(np.abs(res["x(m)"] - ref)) <= TOL * np.max(np.abs(ref - LO))

"""The nonlinear examples of netlists/examples/ (contract B5) against references written here.

Each reference is derived in this file from the physics, with numpy/scipy/math and no netsim
code (the netlists' comments derive the same):

* bump_stop: a mass m on a spring k between two stops ±g (stiffness ks, damping bs). Free:
  x = R·cos(w0·τ − φ), the next contact where |x| reaches g moving outwards (acos, exact);
  contact on side s: m·y'' + bs·y' + (k + ks)·y = 0 about x_e = s·ks·g/(k + ks) (a damped
  sinusoid, exact), released where the stop's force ks·(x − s·g) + bs·x' returns to 0 (Brent on
  that closed form to 1e-15 s). Contact and release times to 1e-9 relative; each rebound
  velocity (netsim's free motion after the release, carried back to netsim's release time by
  the free closed form) to 1e-9 relative; x and v over the run to 1e-9 of their peaks.
* stick_slip: a mass on a spring on a belt (Coulomb F_c, breakaway F_s). Slide from rest
  x = (F_c/k)(1 − cos ωt) until v = v_b; stuck until k·x = F_s; slide back about F_c/k for
  ω·Δ = 2π − 2·atan2((F_s − F_c)/k, v_b/ω); stuck for 2·(F_s − F_c)/(k·v_b); repeat. Every
  switching time to 1e-9 of the limit cycle's period.
* half_wave_rectifier: ideal diode (vf, r_on = 0, r_off = ∞), C ∥ R. On: v = V·sin ωt − vf until
  V·(Cω·cos ωt + sin ωt/R) = vf/R (asin, exact); off: v = v_off·e^{−(t − t_off)/RC} until the
  source catches up (Brent, 1e-15 s). v(out) and i(D1) to 1e-9 of their peaks, events 1e-9·stop.
* bridge_rectifier: four ideal diodes with r_off, C ∥ R between p and n, u = v(p) − v(n),
  G = 1/R + 1/r_off. On (a pair): u = |V·sin ωt| − 2·vf until the pair's current, C·u' + u/R
  plus a blocking diode's leak |v(a)|/r_off, falls to 0: V·(Cω·cos θ + G·sin θ) = 2·vf/R, θ the
  phase within the half-wave (asin, exact); off (all four): C·u' = −G·u − 2·vf/r_off (each side
  of the load leaks through two r_off) until |V·sin ωt| − 2·vf = u (Brent). u to 1e-9 of its
  peak, each change of a pair to 1e-9·stop.
* shockley_rectifier: the half-wave rectifier with i = is·(exp(v/(n·vt)) − 1) against ngspice's
  D model (IS, N; TEMP = TNOM so that kT/q = 25.85 mV), a deck written here.
* duffing: m·x'' + b·x' + k·x + k3·x³ = F·sin ωt. The harmonic balance (first harmonic) gives
  the amplitude at each ω and the backbone ω² = ω0²·(1 + 3/4·(k3/k)·A²): steady states at the
  peak checked against both to the first harmonic's accuracy (3e-4, the neglected third
  harmonic); the free period against the exact elliptic integral (1e-9) and the backbone.
"""
from __future__ import annotations

import math
import shutil
import subprocess

import numpy as np
import pytest
from scipy.optimize import brentq, minimize_scalar

import netsim
from conftest import EXAMPLES, rel_err, run

SWITCHED = ["bump_stop", "stick_slip", "half_wave_rectifier", "bridge_rectifier"]
LAWS = ["shockley_rectifier", "duffing"]
TOL = 1e-9


def simulate(name, probes=()):
    """An example's own transient, with its probes plus `probes`."""
    net = netsim.load(str(EXAMPLES / f"{name}.yaml"))
    return netsim.simulate(net, probes=list(dict.fromkeys([p.text for p in net.probes] + list(probes))))


@pytest.mark.parametrize("name", SWITCHED + LAWS)
def test_check_and_run(name, tmp_path):
    """`netsim check` passes with no warning, `netsim run` exits 0; the file starts with a comment."""
    path = EXAMPLES / f"{name}.yaml"
    assert path.read_text().startswith("# ")
    status, out, err = run(["check", path])
    assert status == 0, err
    assert "0 warnings; ready for netsim run" in out, out + err
    status, out, err = run(["run", path, "--out", tmp_path])
    assert status == 0, err
    assert "Traceback" not in err


# ------------------------------------------------------------------------------ bump stop

BUMP = dict(m=100.0, k=1e4, ks=1.5e5, bs=2400.0, g=0.03, v0=0.5)


W0 = math.sqrt(BUMP["k"] / BUMP["m"])                                   # free
SIG = BUMP["bs"] / (2 * BUMP["m"])                                       # in contact
WD = math.sqrt((BUMP["k"] + BUMP["ks"]) / BUMP["m"] - SIG * SIG)


def free(x0, v0, s):
    """x, v at s after (x0, v0) on the spring alone (numpy or floats)."""
    return (x0 * np.cos(W0 * s) + v0 / W0 * np.sin(W0 * s),
            -x0 * W0 * np.sin(W0 * s) + v0 * np.cos(W0 * s))


def contact(x0, v0, xe, s):
    """x, v at s after (x0, v0) in contact: y = x − xe a damped oscillation."""
    y0, e, c, sn = x0 - xe, np.exp(-SIG * s), np.cos(WD * s), np.sin(WD * s)
    b = (v0 + SIG * y0) / WD
    return xe + e * (y0 * c + b * sn), e * ((b * WD - SIG * y0) * c - (y0 * WD + SIG * b) * sn)


def bump_reference(t_stop):
    """The hits [(t_contact, t_release, side, v_release)] and the pieces [(t0, f(s) -> (x, v))]
    of the piecewise closed form."""
    k, ks, bs, g = (BUMP[n] for n in ("k", "ks", "bs", "g"))
    pieces, hits = [], []
    t, x, v = 0.0, 0.0, BUMP["v0"]
    while t < t_stop:
        # free: x = R cos(w0 τ − φ); outward through +g at θ = −acos(g/R), through −g at π − acos
        R, phi = math.hypot(x, v / W0), math.atan2(v / W0, x)
        pieces.append((t, lambda s, x=x, v=v: free(x, v, s)))
        if R <= g:
            break
        cands = []
        for side, th in ((1, -math.acos(g / R)), (-1, math.pi - math.acos(g / R))):
            tau = (th + phi) % (2 * math.pi) / W0
            if tau < 1e-12:                 # leaving that side (a release is inside the range)
                tau += 2 * math.pi / W0
            cands.append((tau, side))
        tau, side = min(cands)
        tc = t + tau
        x, v = free(x, v, tau)
        xe = side * ks * g / (k + ks)       # contact: release where the stop's force is 0 again

        def force(s, side=side, x=x, v=v, xe=xe):
            xs, vs = contact(x, v, xe, s)
            return side * (ks * (xs - side * g) + bs * vs)
        first = next(s for s in np.linspace(1e-9, math.pi / WD, 2001) if force(s) <= 0)
        tr = brentq(force, 1e-9, first, xtol=1e-16, rtol=1e-15)
        pieces.append((tc, lambda s, x=x, v=v, xe=xe: contact(x, v, xe, s)))
        x, v = contact(x, v, xe, tr)
        hits.append((tc, tc + tr, side, v))
        t = tc + tr
    return hits, pieces


def bump_eval(pieces, t):
    """x(t), v(t) from the pieces."""
    x, v = np.empty_like(t), np.empty_like(t)
    for i, (t0, f) in enumerate(pieces):
        sel = (t >= t0) & (t < (pieces[i + 1][0] if i + 1 < len(pieces) else np.inf))
        x[sel], v[sel] = f(t[sel] - t0)
    return x, v


def test_bump_stop_contacts_and_rebounds():
    res = simulate("bump_stop")
    hits, pieces = bump_reference(res.t[-1])
    assert res.initial_modes == {"S": "free"}
    want = [(tc, "contact") for tc, _, _, _ in hits] + [(tr, "free") for _, tr, _, _ in hits]
    want = sorted(p for p in want if p[0] < res.t[-1])
    assert len(want) >= 10                         # both stops met, several times each
    assert [(e["element"], e["to"]) for e in res.events] == [("S", m) for _, m in want]
    for e, (t, _) in zip(res.events, want):
        assert e["t"] == pytest.approx(t, rel=TOL, abs=0), e
    durations = [b["t"] - a["t"] for a, b in zip(res.events[::2], res.events[1::2])]
    assert durations == pytest.approx([tr - tc for tc, tr, _, _ in hits][:len(durations)], rel=TOL)
    # the rebound velocity: netsim's free motion just after each release, carried back to it
    for tc, tr, side, vr in hits:
        if tr > res.t[-1] - 0.01:
            continue
        te = next(e["t"] for e in res.events if e["to"] == "free" and abs(e["t"] - tr) < 1e-6)
        i = int(np.searchsorted(res.t, te, "right"))
        v_back = free(res["x(mass)"][i], res["v(mass)"][i], te - res.t[i])[1]
        assert v_back == pytest.approx(vr, rel=TOL), (tr, v_back, vr)
        assert side * vr < 0 and abs(vr) < BUMP["v0"]            # it comes back, slower
    x, v = bump_eval(pieces, res.t)
    assert rel_err(res["x(mass)"], x) < TOL
    assert rel_err(res["v(mass)"], v) < TOL
    f = res["f(S)"]
    up = x > 0
    assert f[up].min() >= -TOL * np.abs(f).max() and f[~up].max() <= TOL * np.abs(f).max()


# ------------------------------------------------------------------------------ stick–slip

def test_stick_slip_switching_times():
    m, k, fc, fs, vb = 0.5, 200.0, 1.5, 2.0, 0.1
    w = math.sqrt(k / m)
    t1 = math.asin(m * w * vb / fc) / w
    x1 = fc / k * (1 - math.cos(w * t1))
    assert k * x1 < fs                               # it sticks at t1
    slip = (2 * math.pi - 2 * math.atan2((fs - fc) / k, vb / w)) / w
    stick = 2 * (fs - fc) / (k * vb)
    res = simulate("stick_slip")
    want, t = [(t1, "stuck")], t1 + (fs / k - x1) / vb
    while t < res.t[-1]:
        want.append((t, "sliding"))
        t += slip
        if t < res.t[-1]:
            want.append((t, "stuck"))
        t += stick
    assert res.initial_modes == {"F": "sliding"}
    assert [e["to"] for e in res.events] == [mo for _, mo in want] and len(want) >= 8
    worst = max(abs(e["t"] - t) for e, (t, _) in zip(res.events, want))
    assert worst <= TOL * (slip + stick), worst
    # stuck: at the belt's speed, holding within F_s; the first slide against its closed form
    for a, b in zip(res.events, res.events[1:]):
        if a["to"] == "stuck":
            sel = (res.t > a["t"]) & (res.t < b["t"])
            assert np.abs(res["v(mass)"][sel] - vb).max() <= TOL * vb
            assert np.abs(res["f(K)"][sel]).max() <= fs * (1 + TOL)
    sel = res.t < t1
    assert np.abs(res["x(mass)"][sel] - fc / k * (1 - np.cos(w * res.t[sel]))).max() <= TOL * fs / k


# ------------------------------------------------------------------------------ rectifiers

V, W = 12.0, 2 * math.pi * 50.0


def rectifier_reference(t_stop, c, r, drop, g, leak):
    """The smoothed rectifier's events [(t, 'on'|'off')] and its output u(t).

    On, u = |V sin ωt| − drop until the diode current C·u' + G_on·… falls to 0: on the
    half-wave of sign σ, V·(Cω·cos ωt + g·sin ωt)·σ = drop/r (g the conductance the
    on-diode feeds besides C: 1/R, plus the leak of a blocking diode for the bridge);
    off, C·u' = −g·u − leak (u decays towards −leak/g), until |V sin ωt| − drop = u again."""
    full = leak is not None                         # the bridge: |V sin ωt| on both half-waves
    tau = c / g
    m = math.hypot(c * W, g)
    psi = math.atan2(c * W, g)
    def src(t):
        return abs(V * math.sin(W * t)) if full else V * math.sin(W * t)
    events, pieces = [], []
    t_on = math.asin(drop / V) / W                  # from rest: on when the source reaches drop
    pieces.append((0.0, "off0", 0.0))
    period = math.pi / W if full else 2 * math.pi / W
    while t_on < t_stop:
        events.append((t_on, "on"))
        pieces.append((t_on, "on", None))
        # within this half-wave (phase θ = ωt − k·π for the bridge): θ + ψ = π − asin(drop/(r V m))
        base = round(t_on / period - 0.25) * period if full else \
            math.floor(t_on / period) * period
        t_off = base + (math.pi - math.asin(drop / (r * V * m)) - psi) / W
        events.append((t_off, "off"))
        u_off = src(t_off) - drop
        ul = -(leak or 0.0) / g

        def u_dec(t, t_off=t_off, u_off=u_off, ul=ul):
            return ul + (u_off - ul) * math.exp(-(t - t_off) / tau)
        pieces.append((t_off, "off", u_dec))

        def gap(t, u_dec=u_dec):
            return src(t) - drop - u_dec(t)
        nxt = base + period + math.pi / (2 * W)         # the next crest
        t_on = brentq(gap, nxt - math.pi / (2 * W), nxt, xtol=1e-16, rtol=1e-15)

    def u(t):
        out = np.zeros_like(t)
        for i, (a, kind, f) in enumerate(pieces):
            b = pieces[i + 1][0] if i + 1 < len(pieces) else np.inf
            sel = (t >= a) & (t < b)
            if kind == "on":
                out[sel] = np.abs(V * np.sin(W * t[sel])) - drop
            elif kind == "off":
                out[sel] = [f(x) for x in t[sel]]
        return out
    return [e for e in events if e[0] < t_stop], u


def test_half_wave_rectifier():
    c, r, vf = 470e-6, 1000.0, 0.7
    res = simulate("half_wave_rectifier")
    events, u = rectifier_reference(res.t[-1], c, r, vf, 1 / r, None)
    assert res.initial_modes == {"D1": "off"}
    assert [e["to"] for e in res.events] == [mo for _, mo in events] and len(events) == 10
    assert max(abs(e["t"] - t) for e, (t, _) in zip(res.events, events)) <= TOL * res.t[-1]
    ref = u(res.t)
    assert rel_err(res["v(out)"], ref) < TOL
    assert rel_err(res["i(RL)"], ref / r) < TOL
    # the diode's current: C·u' + u/R while on (u' = V ω cos ωt), 0 while off
    on = np.zeros(res.t.shape, bool)
    for (a, _), (b, _) in zip(events[::2], events[1::2]):
        on |= (res.t > a) & (res.t < b)
    i_ref = np.where(on, c * V * W * np.cos(W * res.t) + ref / r, 0.0)
    assert rel_err(res["i(D1)"], i_ref) < TOL
    ripple = ref[res.t > 0.02].max() - ref[res.t > 0.02].min()
    assert 0.4 < ripple < 0.5                              # the comment's 0.45 V


def bridge_run():
    """The bridge's result, its reference events [(diode, mode, t)] and output u(t)."""
    c, r, vf, roff = 470e-6, 1000.0, 0.7, 1e9
    res = simulate("bridge_rectifier")
    events, u = rectifier_reference(res.t[-1], c, r, 2 * vf, 1 / r + 1 / roff, 2 * vf / roff)
    # each event of the reference is a pair's: D1 and D4 on the positive half-waves, D2 and D3
    pairs = [("D1", "D4") if math.sin(W * t) > 0 else ("D2", "D3") for t, _ in events]
    want = [(pr, mo, t) for (t, mo), pr in zip(events, pairs)]
    return res, want, u


def pair_errors(res, want):
    """For each reference change of a pair: the location errors of its two diodes' events."""
    out = []
    for pr, mo, t in want:
        out.append([min(abs(e["t"] - t) for e in res.events
                        if e["element"] == d and e["to"] == mo and abs(e["t"] - t) < 1e-3)
                    for d in pr])
    return out


def test_bridge_rectifier():
    """The output u = v(p,n) to 1e-9 of its peak (r_off counted: without its leak the closed
    form differs by 2e-8), each pair's change located to 1e-9 × stop (the first diode of it)."""
    res, want, u = bridge_run()
    assert res.initial_modes == {n: "off" for n in ("D1", "D2", "D3", "D4")}
    got = sorted((e["element"], e["to"]) for e in res.events)
    assert got == sorted((d, mo) for pr, mo, _ in want for d in pr) and len(want) == 20
    assert max(min(p) for p in pair_errors(res, want)) <= TOL * res.t[-1]
    ref = u(res.t)
    assert rel_err(res["v(p,n)"], ref) < TOL
    assert rel_err(res["i(RL)"], ref / 1000.0) < TOL


def test_bridge_pairs_change_together():
    """Both diodes of a pair change at the closed form's instant, to 1e-9 × stop (measured
    7.3e-13 s, 7e-12 × stop), and at one instant: in the mode between (the first released,
    its partner on) the partner's current has a double zero there and turns negative, so
    it is released at the same restart, judged by its second derivative (until that was
    done, 3.0e-8 s later, where rounding let the located zero fall)."""
    res, want, _ = bridge_run()
    for pr, mo, t in want:
        ts = {e["t"] for e in res.events if e["element"] in pr and e["to"] == mo
              and abs(e["t"] - t) < 1e-3}
        assert len(ts) == 1, (pr, mo, ts)
    worst = max(max(p) for p in pair_errors(res, want))
    assert worst <= TOL * res.t[-1], worst


# ------------------------------------------------------------------------------ Shockley vs ngspice

NGSPICE = shutil.which("ngspice")
K_OVER_Q = 1.38064852e-23 / 1.6021766208e-19      # ngspice's CONSTboltz / CHARGE (ngspice ≥ 27)
SHOCKLEY_DECK = """\
* shockley_rectifier: netsim comparison deck
VS in 0 SIN(0 12 50)
RS in a 1
D1 a out DMOD
C1 out 0 470u IC=0
RL out 0 1k
.model DMOD D(IS=2.52n N=1.752)
.options temp={tc!r} tnom={tc!r} reltol=1e-7 abstol=1e-15 vntol=1e-12 chgtol=1e-20 gmin=1e-15
.control
set wr_singlescale
set wr_vecnames
set numdgt=15
tran 1e-6 60e-3 0 1e-6 uic
wrdata {out} v(out) i(VS) v(a)
.endc
.end
"""


def shockley_ngspice(tmp_path):
    """ngspice's transient of the same circuit: its D model with IS and N, the temperature
    (TEMP = TNOM, so IS is not rescaled) set so that k·T/q = 25.85 mV; 1 µs steps, tight
    tolerances, GMIN 1e-15 S. {'time', 'v(out)', 'i(D1)', 'v(a)'}."""
    out = tmp_path / "shockley.txt"
    tc = 25.85e-3 / K_OVER_Q - 273.15
    cir = tmp_path / "shockley.cir"
    cir.write_text(SHOCKLEY_DECK.format(tc=tc, out=out))
    proc = subprocess.run([NGSPICE, "-b", str(cir)], capture_output=True, text=True, timeout=120,
                          cwd=tmp_path)
    log = proc.stdout + proc.stderr
    assert proc.returncode in (0, 1) and out.exists() and "error" not in log.lower(), log
    d = np.loadtxt(out, skiprows=1)
    return {"time": d[:, 0], "v(out)": d[:, 1], "i(D1)": -d[:, 2], "v(a)": d[:, 3]}


@pytest.fixture(scope="module")
def shockley(tmp_path_factory):
    if NGSPICE is None:
        pytest.skip("ngspice is not installed (no `ngspice` on PATH)")
    spice = shockley_ngspice(tmp_path_factory.mktemp("shockley"))
    return simulate("shockley_rectifier", ["v(a)"]), spice


@pytest.mark.parametrize("probe,tol", [("v(out)", 1e-6), ("i(D1)", 2e-5)])
def test_shockley_rectifier_against_ngspice(shockley, probe, tol):
    """v(out) and the diode's current against ngspice's diode, on netsim's output times
    (ngspice interpolated linearly from its 1 µs steps). Measured: v(out) 7e-8, i(D1) 1.8e-6 of
    the peak (the current's pulses are 0.4 ms wide: the interpolation of ngspice's samples is
    most of that); the tolerances are those with a margin, tighter than B5's "about 1e-4"."""
    res, spice = shockley
    ref = np.interp(res.t, spice["time"], spice[probe])
    assert rel_err(res[probe], ref) < tol
    if probe == "i(D1)":       # it conducts in pulses, carrying −is when reversed
        assert res[probe].max() > 1.0 and res[probe].min() == pytest.approx(-2.52e-9, rel=1e-6)


def test_shockley_rectifier_anode_against_ngspice(shockley):
    """The anode v(a) (the source's node less RS·i: quiet while the diode blocks, where the
    stepper's steps grow long) against ngspice to 1e-5 of its peak (measured 3.1e-6), and the
    source's node v(in) against its sine to 1e-12 between the steps too."""
    res, spice = shockley
    ref = np.interp(res.t, spice["time"], spice["v(a)"])
    assert rel_err(res["v(a)"], ref) < 1e-5
    assert np.abs(res["v(in)"] - V * np.sin(W * res.t)).max() <= 1e-12 * V


# ------------------------------------------------------------------------------ Duffing

DUF = dict(m=1.0, k=400.0, k3=2e4, b=4.0, F=4.0)


def duffing_hb(w):
    """Harmonic balance, first harmonic x = A·sin(ωt − φ) of m·x'' + b·x' + k·x + k3·x³ = F·sin ωt:
    [(Ω²(A) − ω²)² + (b·ω/m)²]·A² = (F/m)², Ω²(A) = ω0²·(1 + 3/4·(k3/k)·A²) the backbone.
    A cubic in A²: its positive roots (one, where the response is single-valued), and φ."""
    m, k, k3, b, F = (DUF[n] for n in ("m", "k", "k3", "b", "F"))
    a, d = 0.75 * k3 / m, k / m - w * w
    roots = np.roots([a * a, 2 * a * d, d * d + (b * w / m) ** 2, -(F / m) ** 2])
    amps = sorted(math.sqrt(r.real) for r in roots if abs(r.imag) < 1e-9 * abs(r) and r.real > 0)
    return amps, [math.atan2(b * w / m, k / m + a * A * A - w * w) for A in amps]


def duffing_steady(w, stop=2.5):
    """netsim's first-harmonic amplitude at ω, started at the harmonic-balance state (so the
    transient, decaying as e^{−ζ·ω0·t}, is about 3e-5 of A after `stop`), at rtol 1e-6 (the
    harmonic balance's own error is 3e-4): a least-squares fit of sin, cos of ω and 3ω and a
    constant over the last two periods."""
    (A,), (phi,) = duffing_hb(w)
    net = netsim.load(str(EXAMPLES / "duffing.yaml"), overrides={
        "wf": f"{float(w)!r} rad/s", "x0": f"{float(-A * math.sin(phi))!r} m", "v0": f"{float(A * w * math.cos(phi))!r} m/s"})
    net.analyses["transient"].stop = stop
    net.analyses["transient"].rtol = 1e-6
    res = netsim.simulate(net)
    sel = res.t >= res.t[-1] - 4 * math.pi / w
    t = res.t[sel]
    basis = np.c_[np.sin(w * t), np.cos(w * t), np.sin(3 * w * t), np.cos(3 * w * t), np.ones(t.size)]
    co = np.linalg.lstsq(basis, res["x(mass)"][sel], rcond=None)[0]
    return math.hypot(co[0], co[1]), math.hypot(co[2], co[3])


def test_duffing_peak_on_the_backbone():
    """Steady states at the harmonic balance's peak ω_p and ±0.5 % of it; the vertex of the
    parabola through netsim's three first-harmonic amplitudes is the peak (ω_v, A_v).

    References and tolerances: each amplitude against the harmonic balance to 6e-4 (measured
    1.8e-4 to 2.8e-4: the first harmonic neglects the third, here A3/A1 = 3.4e-3, whose feedback
    on the stiffness, about 3/4·(k3/k)·A²·A3/A1 = 3e-4, is the approximation's own error). The
    peak on the backbone: with damping the top of the response curve lies where
    ω² = Ω²(A) − 2ζ²ω0² (d/dω of the amplitude equation at fixed A), so ω_v² + 2ζ²ω0² against
    ω0²·(1 + 3/4·(k3/k)·A_v²) to 3e-4 relative, that first-harmonic error (measured 3e-5: the
    amplitude's and the frequency's errors partly cancel on the backbone; the 3-point parabola's
    bias is 2e-4 in ω² on the harmonic balance's own curve) — the linear oscillator's ω0² is 9 %
    away, and a k3 10 % off moves it by 0.9 %."""
    m, k, k3, b = (DUF[n] for n in ("m", "k", "k3", "b"))
    w0, zeta = math.sqrt(k / m), b / (2 * math.sqrt(k * m))
    ws = np.linspace(19.0, 23.0, 81)
    assert all(len(duffing_hb(w)[0]) == 1 for w in ws)          # single-valued: no jump
    wp = minimize_scalar(lambda w: -duffing_hb(w)[0][0], bounds=(19.0, 23.0), method="bounded",
                         options={"xatol": 1e-10}).x
    ws = wp * np.array([0.995, 1.0, 1.005])
    got = [duffing_steady(w) for w in ws]
    for w, (a1, a3) in zip(ws, got):
        assert a1 == pytest.approx(duffing_hb(w)[0][0], rel=6e-4)
        assert 1e-3 < a3 / a1 < 1e-2                          # the third harmonic is there
    p = np.polyfit(ws, [a1 for a1, _ in got], 2)
    wv = -p[1] / (2 * p[0])
    av = np.polyval(p, wv)
    assert ws[0] < wv < ws[-1]
    backbone = w0 ** 2 * (1 + 0.75 * k3 / k * av ** 2)
    assert wv ** 2 + 2 * zeta ** 2 * w0 ** 2 == pytest.approx(backbone, rel=3e-4)
    assert backbone / w0 ** 2 - 1 > 0.08                        # hardening: well off the linear


def test_duffing_free_period():
    """Undamped (b = 1e-9 N·s/m: ζ = 2.5e-11; F = 0) from x = A at rest: the period against the
    exact one, T = 4·∫₀^{π/2} dθ / sqrt(k/m + k3·A²·(1 + sin²θ)/(2m)) (energy conservation,
    x = A·sin θ; scipy's quad), to 1e-9 (measured 2e-11 at rtol 1e-7); and against the
    backbone 2π/Ω(A) to the first harmonic's error, which for the free oscillation is known: Ω_exact/Ω_HB − 1 ≈ −(3/256)·
    (k3/k·A²)²/(1 + 3/4·k3/k·A²) (the next term of the expansion: 3.3e-4), here 2.95e-4 by the
    exact period: tolerance 5e-4."""
    from scipy.integrate import quad

    m, k, k3 = DUF["m"], DUF["k"], DUF["k3"]
    A = 0.06
    net = netsim.load(str(EXAMPLES / "duffing.yaml"),
                      overrides={"b1": "1e-9 N*s/m", "F": "0 N", "x0": f"{A} m", "v0": "0 m/s"})
    tr = net.analyses["transient"]
    tr.stop, tr.step = 0.7, 1e-3
    res = netsim.simulate(net, probes=["x(mass)", "v(mass)", "a(mass)"])
    t, v, a = res.t, res["v(mass)"], res["a(mass)"]
    crossings = []                            # v = 0 from above (x at its top), Hermite cubic
    for i in np.nonzero((v[:-1] > 0) & (v[1:] <= 0))[0]:
        h = t[i + 1] - t[i]

        def herm(s, i=i, h=h):
            s2, s3 = s * s, s * s * s
            return ((2 * s3 - 3 * s2 + 1) * v[i] + (s3 - 2 * s2 + s) * h * a[i]
                    + (-2 * s3 + 3 * s2) * v[i + 1] + (s3 - s2) * h * a[i + 1])
        crossings.append(t[i] + h * brentq(herm, 0.0, 1.0, xtol=1e-15))
    assert len(crossings) >= 2
    period = np.diff(crossings).mean()
    exact = 4 * quad(lambda th: 1 / math.sqrt(k / m + k3 * A * A * (1 + math.sin(th) ** 2) / (2 * m)),
                     0, math.pi / 2, epsabs=0, epsrel=1e-13)[0]
    assert period == pytest.approx(exact, rel=1e-9)
    hb = 2 * math.pi / math.sqrt(k / m * (1 + 0.75 * k3 / k * A * A))
    assert period == pytest.approx(hb, rel=5e-4)
    assert abs(period / hb - 1) > 1e-5                       # the first harmonic is not exact

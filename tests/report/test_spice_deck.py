"""`netsim.report.spice.deck`: ngspice decks of netsim's networks, run by ngspice (`-b`).

References and tolerances:

- ngspice against the closed form of rc_step (v_C = V(1 − e^(−(t−t0)/τ))), at its own time
  points, with the deck's defaults (reltol 1e-7, TMAX = step/10 = 1 µs, the jump as two PWL
  points an ulp apart): measured 3.1e-8 of peak (6e-6 at TMAX = step, 5.6e-10 at step/100:
  trapezoidal, falling with TMAX²). That is ngspice's own error.
- netsim (rtol 1e-9) against ngspice's output linearly interpolated onto netsim's grid: that
  interpolation adds (ω·TMAX)²/8 of peak on an oscillation of ω. Measured: rc_step 1.2e-7,
  rlc_series 8.9e-6, rlc_ladder 9.5e-6, the rail analog 2e-6 of peak; tolerance `TOL` 2e-5.
  ngspice writes no row at t = 0: netsim's samples before its first one are not compared; at a
  waveform's jump netsim's sample (the value after it) is compared with ngspice's first
  sample at or after the jump.
- The same circuits as the hand-written decks of tests/engine/test_controlled_ngspice.py (E, G,
  H, F, K): the writer's deck and the hand deck, both run by ngspice with the same options,
  agree to 1e-9 of peak (`SAME`: the two decks are the same circuit; what differs is only
  ngspice's time steps, through the order of lines).
- A sampled PWL (crank-slider velocity): its linear interpolation within rtol × peak of the
  exact waveform at 2 million points.
"""
from __future__ import annotations

import math
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

import netsim
from netsim.report.spice import deck, electrical
from netsim.report.spice_waves import EDGE, sample, source_value

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "netlists" / "examples"
NGSPICE = shutil.which("ngspice")
TOL = 2e-5
SAME = 1e-9
needs_ngspice = pytest.mark.skipif(NGSPICE is None, reason="ngspice is not installed")


# ---------------------------------------------------------------- running ngspice

def run_deck(tmp_path, text: str, stem: str = "out") -> dict:
    """Run a deck whose .control block writes STEM_tran.txt; {'time': t, vector: values}."""
    cir = tmp_path / f"{stem}.cir"
    cir.write_text(text)
    proc = subprocess.run([NGSPICE, "-b", str(cir)], capture_output=True, text=True,
                          timeout=300, cwd=tmp_path)
    log = proc.stdout + proc.stderr
    out = tmp_path / f"{stem}_tran.txt"
    # batch mode with a .control block: ngspice notes "no simulations run" and exits 1
    assert proc.returncode in (0, 1) and out.exists() and "error" not in log.lower(), log[-3000:]
    with open(out) as fh:
        header = fh.readline().split()
    data = np.loadtxt(out, skiprows=1)
    return {h: data[:, k] for k, h in enumerate(header)}


def vectors(text: str) -> list:
    """The vectors a deck's wrdata line writes."""
    line = next(x for x in text.splitlines() if x.startswith("wrdata "))
    return line.split()[2:]


def breakpoints(net) -> list:
    stop = net.analyses["transient"].stop
    return sorted({float(b) for el in net.elements.values() if el.waveform is not None
                   for b in el.waveform.breakpoints(stop)})


def jumps(net) -> list:
    """The times in (0, stop] where a source's waveform jumps."""
    return [b for b in breakpoints(net) if any(
        el.waveform is not None and el.waveform(b) != el.waveform(b, left=True)
        for el in net.elements.values())]


def against(res, probe, spice, vec, bps, kinks=(), near=0.0) -> float:
    """max |netsim − ngspice| / peak on netsim's samples from ngspice's first row on; at a
    jump in `bps`, ngspice's first sample at or after it; samples within `near` of a time in
    `kinks` left out (a corner where ngspice takes no step: its SIN's delay)."""
    t, ts, ys = res.t, spice["time"], spice[vec]
    ref = np.interp(t, ts, ys)
    for b in bps:
        hit = np.nonzero(t == b)[0]
        if hit.size:
            ref[hit] = ys[min(np.searchsorted(ts, b), ts.size - 1)]
    keep = t >= ts[0]
    for k in kinks:
        keep &= np.abs(t - k) > near
    got = res[probe]
    return float(np.abs(got - ref)[keep].max() / np.abs(got).max())


def probe_vectors(net, text) -> list:
    """(probe text, ngspice vector) of the probes the deck saves: the deck says each probe
    whose vector is not written as the probe ("* probe i(R1) is @r1[i]")."""
    lost = {m.group(1) for m in re.finditer(r"^\* probe (.+?) is not saved", text, re.M)}
    named = dict(re.findall(r"^\* probe (.+?) is (\S+)$", text, re.M))
    pairs = [(p.text, named.get(p.text, p.text)) for p in net.probes if p.text not in lost]
    assert {v for _, v in pairs} == set(vectors(text))
    return pairs


# ---------------------------------------------------------------- the examples

def shortened(path: Path, stop: str) -> "netsim.Network":
    text = path.read_text()
    text = re.sub(r"stop: [^,}]+", f"stop: {stop}", text, count=1)
    return netsim.loads(text, file=str(path))


EXAMPLE_CASES = {
    "rc_step": lambda: netsim.load(str(EXAMPLES / "rc_step.yaml")),
    "rlc_series": lambda: netsim.load(str(EXAMPLES / "rlc_series.yaml")),
    "rlc_ladder": lambda: netsim.load(str(EXAMPLES / "rlc_ladder.yaml")),
    # the crank-slider as a sampled PWL: 2 s of the 6 (ngspice scans a PWL from its first
    # point at every step), TMAX 0.1 ms
    "rail2dof_elec": lambda: shortened(ROOT / "netlists" / "rail2dof_elec.yaml", "2 s"),
}


@needs_ngspice
@pytest.mark.parametrize("case", sorted(EXAMPLE_CASES))
def test_example_deck_vs_netsim(tmp_path, case):
    """Each electrical example: its deck run by ngspice agrees with netsim on every probe SPICE
    can name, to TOL of peak (ngspice's own error plus the interpolation of its output)."""
    net = EXAMPLE_CASES[case]()
    kw = {"tmax": 1e-4} if case == "rail2dof_elec" else {}
    text = deck(net, data="out", **kw)
    spice = run_deck(tmp_path, text)
    res = netsim.simulate(net)
    bps = breakpoints(net)
    pairs = probe_vectors(net, text)
    assert len(pairs) >= 3
    for probe, vec in pairs:
        err = against(res, probe, spice, vec, bps)
        assert err < TOL, f"{case}: {probe} vs ngspice {vec}: {err:.3g} of peak"


@needs_ngspice
def test_ngspice_own_error_on_rc_step(tmp_path):
    """ngspice on the writer's rc_step deck against the closed form at its own points: below
    2e-7 of peak (measured 1.0e-7: its trapezoidal error, 3e-8 at TMAX 1 µs, and the jump's
    ramp of 2e-4 TMAX = 0.2 ns, which leads by 0.1 ns: 1e-7 on τ = 1 ms); ngspice steps onto
    the jump's end, t0."""
    net = netsim.load(str(EXAMPLES / "rc_step.yaml"))
    spice = run_deck(tmp_path, deck(net, data="out"))
    t, v = spice["time"], spice["v(out)"]
    ref = np.where(t >= 1e-3, 5.0 * (1 - np.exp(-(t - 1e-3) / 1e-3)), 0.0)
    assert np.abs(v - ref).max() / 5.0 < 2e-7
    assert 1e-3 in t and spice["v(in)"][t == 1e-3][0] == 5.0


def test_step_and_jumps_written_exactly():
    """A step is a PWL ramp of `edge` ending at the jump, its last value held to the end; a
    pwl's repeated time likewise; a zero-edge pulse is the PWL of its corners, a long train of
    them a PULSE with `edge` ramps ending at the corners; a sine is SIN (phase in degrees)."""
    from netsim.model import waveforms as wf

    e = 1e-10
    text, note = source_value(wf.Step(5.0, at=1e-3), 8e-3, 1e-9, e)
    assert text == f"PWL(0.0 0.0 {1e-3 - e!r} 0.0 0.001 5.0 0.008 5.0)" and note is None
    text, _ = source_value(wf.PWL([0, 1, 1, 2], [0, 1, 3, 3]), 2.0, 1e-9, e)
    assert text == f"PWL(0.0 0.0 {1 - e!r} 1.0 1.0 3.0 2.0 3.0)"
    text, _ = source_value(wf.PWL([0, 0, 2], [1, 3, 3]), 2.0, 1e-9, e)   # a jump at 0
    assert text == "PWL(0.0 3.0 2.0 3.0)"
    text, note = source_value(wf.Pulse(0, 2, delay=1e-3, width=1e-3, period=4e-3), 5e-3, 1e-9, e)
    assert text.startswith(f"PWL(0.0 0.0 {1e-3 - e!r} 0.0 0.001 2.0 {2e-3 - e!r} 2.0 0.002 0.0")
    assert "zero edge" in note
    text, note = source_value(wf.Pulse(0, 2, delay=1e-3, width=1e-5, period=4e-5), 1.0, 1e-9, e)
    assert text == f"PULSE(0.0 2.0 {1e-3 - e!r} {e!r} {e!r} {1e-5 - e!r} 4e-05)"
    assert "rise and fall" in note
    text, _ = source_value(wf.Sine(2.0, 50.0, phase=math.pi / 2, offset=1.0, delay=0.1), 1.0, 1e-9)
    assert text == "SIN(1.0 2.0 50.0 0.1 0 90.0)"
    assert source_value(wf.Constant(3.5).derived(0, 2.0), 1.0, 1e-9)[0] == "DC 7.0"


def test_values_keep_every_digit_and_names():
    """Element values are the floats themselves (repr); a name without its SPICE letter gets
    it (a resistor B1 is RB1, said in a comment); a name SPICE reads as another (letter case)
    is changed; ground is 0."""
    net = netsim.loads("""
netsim: 1
name: names
parameters: {r: 1 ohm, c: 1 uF}
elements:
  V1: {type: voltage_source, nodes: [in, ground], waveform: 1 V}
  B1: {type: resistor, nodes: [in, Out], R: r/3}
  Rload: {type: resistor, nodes: [Out, out], R: 2.2 kohm}
  C1: {type: capacitor, nodes: [out, 0], C: c/7}
  c1: {type: capacitor, nodes: [Out, 0], C: 1 uF}
analyses:
  transient: {stop: 1 ms, step: 10 us}
probes: [v(out), i(B1), v(Out)]
""", file="names.yaml")
    text = deck(net)
    lines = text.splitlines()
    assert f"RB1 in Out {1 / 3!r}" in lines and "* element 'B1' is RB1" in lines
    c1 = next(x for x in lines if x.startswith("C1 out_2 0 "))
    assert c1 == f"C1 out_2 0 {net.elements['C1'].p!r}" and float(c1.split()[3]) == net.elements["C1"].p
    assert "Rload Out out_2 2200.0" in lines and "* node 'out' is out_2" in lines
    assert any(x.startswith("c1_2 ") for x in lines) and "V1 in 0 DC 1.0" in lines
    assert ".save v(out_2) @rb1[i] v(Out)" in lines


def test_not_electrical_and_unwritable_are_input_errors():
    from netsim.errors import InputError

    mech = netsim.load(str(ROOT / "netlists" / "rail2dof_mech.yaml"))
    with pytest.raises(InputError, match="not electrical"):
        deck(mech)


# ---------------------------------------------------------------- E, F, G, H, K vs the hand decks

PULSE = "PULSE(0 1 0.1m 20u 20u 0.5m 2m)"
PULSE_YAML = ("{shape: pulse, low: 0 V, high: 1 V, delay: 0.1 ms, rise: 20 us, fall: 20 us,"
              " width: 0.5 ms, period: 2 ms}")
STOP, TMAX = 4e-3, 1e-7
HAND_OPTS = ".options reltol=1e-7 abstol=1e-15 vntol=1e-12 chgtol=1e-20"

# tests/engine/test_controlled_ngspice.py's circuits (its netlist bodies and hand decks)
CIRCUITS = {
    "vcvs_vccs": ("""\
  R1: {type: resistor, nodes: [in, a], R: 1 kohm}
  C1: {type: capacitor, nodes: [a, 0], C: 100 nF}
  E1: {type: vcvs, nodes: [b, 0], control: v(a), gain: 3}
  R2: {type: resistor, nodes: [b, c], R: 200 ohm}
  L1: {type: inductor, nodes: [c, d], L: 10 mH}
  C2: {type: capacitor, nodes: [d, 0], C: 1 uF}
  G1: {type: vccs, nodes: [0, e], control: "v(c, d)", gain: 2 mA/V}
  R3: {type: resistor, nodes: [e, 0], R: 1 kohm}
  C3: {type: capacitor, nodes: [e, 0], C: 1 uF}""",
                  ["R1 in a 1k", "C1 a 0 100n", "E1 b 0 a 0 3", "R2 b c 200", "L1 c d 10m",
                   "C2 d 0 1u", "G1 0 e c d 2m", "R3 e 0 1k", "C3 e 0 1u"],
                  ["v(a)", "v(b)", "v(d)", "v(e)", "i(L1)", "i(E1)"]),
    "ccvs_cccs": ("""\
  R1: {type: resistor, nodes: [in, a], R: 100 ohm}
  L1: {type: inductor, nodes: [a, s], L: 10 mH}
  Vs: {type: voltage_source, nodes: [s, 0], waveform: 0 V}
  H1: {type: ccvs, nodes: [b, 0], control: i(Vs), gain: 50 ohm}
  R2: {type: resistor, nodes: [b, c], R: 100 ohm}
  C1: {type: capacitor, nodes: [c, 0], C: 1 uF}
  F1: {type: cccs, nodes: [0, d], control: i(L1), gain: 2}
  R3: {type: resistor, nodes: [d, 0], R: 100 ohm}
  C2: {type: capacitor, nodes: [d, 0], C: 1 uF}""",
                  ["R1 in a 100", "L1 a s 10m", "Vs s 0 0", "H1 b 0 Vs 50", "R2 b c 100",
                   "C1 c 0 1u", "F1 0 d Vs 2", "R3 d 0 100", "C2 d 0 1u"],
                  ["v(b)", "v(c)", "v(d)", "i(L1)", "i(Vs)", "i(H1)"]),
    "mutual": ("""\
  R1: {type: resistor, nodes: [in, a], R: 10.0 ohm}
  L1: {type: inductor, nodes: [a, 0], L: 0.01 H}
  L2: {type: inductor, nodes: [b, 0], L: 0.04 H}
  R2: {type: resistor, nodes: [b, 0], R: 100.0 ohm}
  C2: {type: capacitor, nodes: [b, 0], C: 1e-07 F}
  K1: {type: mutual_inductance, inductors: [L1, L2], k: -0.9}""",
               ["R1 in a 10.0", "L1 a 0 0.01", "L2 b 0 0.04", "R2 b 0 100.0", "C2 b 0 1e-07",
                "K1 L1 L2 -0.9"],
               ["v(a)", "v(b)", "i(L1)", "i(L2)"]),
}


def circuit(body, probes):
    return netsim.loads(f"""\
netsim: 1
name: controlled
elements:
  V1: {{type: voltage_source, nodes: [in, 0], waveform: {PULSE_YAML}}}
{body}
probes: [{', '.join(f'"{p}"' for p in probes)}]
analyses:
  transient: {{stop: {STOP!r} s, step: 2 us, rtol: 1e-10}}
""", file="controlled.yaml")


def hand_deck(lines, vecs) -> str:
    """test_controlled_ngspice's deck (its ngspice() helper), with a .tran line."""
    return "\n".join(["* hand", f"V1 in 0 {PULSE}", *lines, HAND_OPTS, ".save " + " ".join(vecs),
                      f".tran 2e-06 {STOP!r} 0 {TMAX!r} uic", ".control", "set wr_singlescale",
                      "set wr_vecnames", "set numdgt=15", "run",
                      f"wrdata out_tran.txt {' '.join(vecs)}", ".endc", ".end", ""])


@needs_ngspice
@pytest.mark.parametrize("name", sorted(CIRCUITS))
def test_controlled_and_coupled_as_the_hand_decks(tmp_path, name):
    """E, G, H, F (an H reading a voltage source, an F reading an inductor through a sense
    source) and K: the writer's deck gives ngspice's answer to the hand deck's (SAME of peak),
    and netsim's to 5e-6 (as test_controlled_ngspice)."""
    body, lines, vecs = CIRCUITS[name]
    net = circuit(body, vecs)
    mine = deck(net, tmax=TMAX, data="out")
    if name == "ccvs_cccs":
        assert "Vsense_L1 a Vsense_L1_node 0" in mine and "L1 Vsense_L1_node s 0.01" in mine
        assert "F1 0 d Vsense_L1 2.0" in mine and "H1 b 0 Vs 50.0" in mine
    (tmp_path / "mine").mkdir()
    (tmp_path / "hand").mkdir()
    a = run_deck(tmp_path / "mine", mine)
    b = run_deck(tmp_path / "hand", hand_deck(lines, [v for v in vecs]))
    res = netsim.simulate(net)
    for probe, vec in zip(vecs, vectors(mine)):
        ref = b[probe.lower() if probe.lower() in b else probe]
        mine_on_b = np.interp(b["time"], a["time"], a[vec])
        err = float(np.abs(mine_on_b - ref).max() / np.abs(ref).max())
        assert err < SAME, f"{name}: {vec} vs the hand deck's {probe}: {err:.3g}"
        assert against(res, probe, a, vec, breakpoints(net)) < 5e-6


@needs_ngspice
def test_transformer_and_gyrator_vs_netsim(tmp_path):
    """An ideal transformer (n = 2: E behind a sense source, F) and a gyrator (g = 0.01 S: two
    G) in one circuit: every node and both ports' currents agree with netsim to 5e-6."""
    net = netsim.loads(f"""\
netsim: 1
name: twoports
elements:
  V1: {{type: voltage_source, nodes: [in, 0], waveform: {PULSE_YAML}}}
  R1: {{type: resistor, nodes: [in, a], R: 50 ohm}}
  T1: {{type: transformer, nodes: [a, 0, b, 0], n: 2}}
  R2: {{type: resistor, nodes: [b, c], R: 10 ohm}}
  L2: {{type: inductor, nodes: [c, 0], L: 1 mH}}
  G1: {{type: gyrator, nodes: [c, 0, d, 0], r: 100 ohm}}
  C3: {{type: capacitor, nodes: [d, 0], C: 1 uF}}
  R3: {{type: resistor, nodes: [d, 0], R: 200 ohm}}
probes: [v(a), v(b), v(c), v(d), i(T1.a), i(T1.b), i(G1.a), i(G1.b), i(L2)]
analyses:
  transient: {{stop: {STOP!r} s, step: 2 us, rtol: 1e-10}}
""", file="twoports.yaml")
    text = deck(net, tmax=TMAX, data="out")
    spice = run_deck(tmp_path, text)
    res = netsim.simulate(net)
    for probe, vec in probe_vectors(net, text):
        err = against(res, probe, spice, vec, breakpoints(net))
        assert err < 5e-6, f"{probe} vs ngspice {vec}: {err:.3g} of peak"


# ---------------------------------------------------------------- analogs and sampled PWLs

@needs_ngspice
def test_mobility_analog_of_rail2dof_mech(tmp_path):
    """rail2dof_mech.yaml (2 s of it) → its mobility analog at S = 100 → deck → ngspice:
    v(body), v(bogie) against netsim's mechanical run, and 100·i(L_K2) against f(K2), to TOL."""
    mech = shortened(ROOT / "netlists" / "rail2dof_mech.yaml", "2 s")
    enet = electrical(mech, "mobility", 100.0)
    text = deck(enet, tmax=1e-4, data="out")
    assert "sampled as a PWL" in text
    spice = run_deck(tmp_path, text)
    res = netsim.simulate(mech)
    for probe, vec, s in [("v(body)", "v(body)", 1.0), ("v(bogie)", "v(bogie)", 1.0),
                          ("f(K2)", "i(L_K2)", 100.0)]:
        spice[vec + "*"] = s * spice[vec]
        err = against(res, probe, spice, vec + "*", [])
        assert err < TOL, f"{probe} vs ngspice {s:g}·{vec}: {err:.3g} of peak"


def test_sampled_crank_slider_within_rtol():
    """The rail's crank-slider velocity (derivative 1, gain 1 V·s/m) sampled at rtol 1e-7 over
    6 s: linear interpolation of the points within 1e-7 × peak of the exact waveform at 2
    million times (measured 5.0e-8: the sampler keeps half the tolerance), and the deck's PWL
    text holds the same points."""
    net = netsim.load(str(ROOT / "netlists" / "rail2dof_elec.yaml"))
    w = net.elements["V"].waveform
    t, v = sample(w, 6.0, 1e-7)
    tt = np.linspace(0.0, 6.0, 2_000_001)
    exact = w(tt)
    err = np.abs(np.interp(tt, t, v) - exact).max() / np.abs(exact).max()
    assert err <= 1e-7, err
    assert 10_000 < t.size < 200_000
    text, note = source_value(w, 6.0, 1e-7)
    nums = np.array([float(x) for x in re.findall(r"[-+0-9.e]+", text.replace("PWL(", " ").replace("\n+", " "))])
    assert np.array_equal(nums[0::2], t) and np.array_equal(nums[1::2], v)
    assert "crank_slider" in note and f"{t.size} points" in note


def test_sampled_pwl_keeps_jumps_and_corners():
    """A delayed step (sampled: not a shape SPICE has) keeps its jump as two points an ulp
    apart; a delayed pwl's corners are kept, so its PWL is the exact one."""
    from netsim.model import waveforms as wf
    from netsim.model.delayed import Delayed

    w = Delayed(wf.PWL([0, 1e-3, 2e-3], [0, 1, 1]), 1e-3)
    t, v = sample(w, 5e-3, 1e-9)
    assert list(t) == [0.0, 1e-3, 2e-3, 3e-3, 5e-3] and list(v) == [0, 0, 1, 1, 1]
    s = Delayed(wf.Step(2.0, at=1e-3), 1e-3)
    t, v = sample(s, 5e-3, 1e-9)
    assert list(t) == [0.0, 1e-3, 2e-3, 2e-3, 5e-3] and list(v) == [0, 0, 0, 2, 2]
    text, _ = source_value(s, 5e-3, 1e-9, 1e-10)
    assert text == f"PWL(0.0 0.0 0.001 0.0 {2e-3 - 1e-10!r} 0.0 0.002 2.0 0.005 2.0)"


# ---------------------------------------------------------------- the hand decks of the other tests

def engine_hand_deck(lines, tstop, tmax, vecs) -> str:
    """tests/engine/test_ngspice.py's ngspice() deck: its options, `tran TMAX TSTOP 0 TMAX uic`
    in the .control block, wrdata of the vectors."""
    return "\n".join(["* hand", *lines, HAND_OPTS, ".control", "set wr_singlescale",
                      "set wr_vecnames", "set numdgt=15", f"tran {tmax!r} {tstop!r} 0 {tmax!r} uic",
                      f"wrdata out_tran.txt {' '.join(vecs)}", ".endc", ".end", ""])


# test_ngspice.py's decks of the three examples (its lines, its TMAX)
ENGINE_DECKS = {
    "rc_step": (["V1 in 0 PWL(0 0 0.000999999 0 0.001 5.0)", "R1 in out 1000.0", "C1 out 0 1e-06"],
                8e-3, 1e-6, ["v(in)", "v(out)", "i(V1)"]),
    "rlc_series": (["V1 in 0 PWL(0 0 0.000999999 0 0.001 1.0)", "R1 in a 20.0", "L1 a out 0.01",
                    "C1 out 0 1e-06"], 11e-3, 5e-7, ["v(out)", "v(a)", "i(L1)", "i(V1)"]),
    "rlc_ladder": (["V1 in 0 PULSE(0 1 0.1m 20u 20u 0.5m 2m)", "R1 in a1 5.0", "L1 a1 n1 0.002",
                    "C1 n1 0 1e-06", "R2 n1 a2 5.0", "L2 a2 n2 0.002", "C2 n2 0 1e-06",
                    "R3 n2 a3 5.0", "L3 a3 out 0.002", "C3 out 0 1e-06", "RL out 0 50.0"],
                   6e-3, 1e-7, ["v(in)", "v(n1)", "v(out)", "i(L1)", "i(L3)", "i(V1)"]),
}


@needs_ngspice
@pytest.mark.parametrize("case", sorted(ENGINE_DECKS))
def test_examples_as_the_engine_hand_decks(tmp_path, case):
    """The writer's deck of each example, with test_ngspice.py's TMAX as output step and TMAX
    (so that ngspice takes the same steps), gives ngspice's answer to that test's hand deck to
    SAME of peak. The hand decks ramp a step over the 1 ns before it, the writer over
    EDGE·TMAX: to first order the hand deck's response leads by the difference of their
    halves, so the writer's is read that much later (measured without that shift: 2.8e-6 of
    peak on rlc_series). On rlc_series the two
    jumps still make ngspice take different steps after t0, and its trapezoidal error,
    (ω0·TMAX)²/12 = 2e-6 of peak, differs between them: measured 8.2e-7, tolerance 2e-6."""
    import dataclasses

    lines, tstop, tmax, vecs = ENGINE_DECKS[case]
    net = netsim.load(str(EXAMPLES / f"{case}.yaml"))
    net.analyses["transient"] = dataclasses.replace(net.analyses["transient"], step=tmax)
    net.probes = [p for p in net.probes if p.ref.letter in "vf"] + [
        netsim_probe(net, "i(V1)")]
    mine = deck(net, tmax=tmax, data="out")
    (tmp_path / "mine").mkdir()
    (tmp_path / "hand").mkdir()
    a = run_deck(tmp_path / "mine", mine)
    b = run_deck(tmp_path / "hand", engine_hand_deck(lines, tstop, tmax, vecs))
    named = dict(probe_vectors(net, mine))
    lead = 0.0 if case == "rlc_ladder" else 0.5e-9 - EDGE * tmax / 2   # the writer's ramp: EDGE·TMAX
    for vec in vecs:
        va = a[named.get(vec, vec)]
        keep = (b["time"] < 1e-3 - 2e-9) | (b["time"] > 1e-3 + 2e-9)   # not inside the ramps
        ref = b[vec][keep]
        got = np.interp(b["time"][keep] + lead, a["time"], va)
        err = float(np.abs(got - ref).max() / np.abs(ref).max())
        assert err < {"rlc_series": 2e-6, "rc_step": 1e-7}.get(case, SAME), \
            f"{case}: {vec}: {err:.3g} of peak"


def netsim_probe(net, text):
    from netsim.model.analyses import resolve_probe

    return resolve_probe(net, text, net.where())


AC_NET = """\
netsim: 1
name: rlc_ac
elements:
  V1: {type: voltage_source, nodes: [in, ground], waveform: {shape: step, value: 1 V, at: 1 ms}}
  R1: {type: resistor, nodes: [in, a], R: 20 ohm}
  L1: {type: inductor, nodes: [a, out], L: 10 mH}
  C1: {type: capacitor, nodes: [out, ground], C: 1 uF}
  T1: {type: transformer, nodes: [out, 0, sec, 0], n: 0.5}
  R2: {type: resistor, nodes: [sec, 0], R: 1 kohm}
analyses:
  transient: {stop: 2 ms, step: 5 us}
  ac: {start: 100 Hz, stop: 10 kHz, points: 10, input: V1, outputs: [v(out), i(L1), v(sec), i(R2)]}
probes: [v(out)]
"""


@needs_ngspice
def test_ac_against_netsim_frequency_response(tmp_path):
    """`.ac dec 10 100 10k` with AC 1 on the input, its outputs saved beside the transient's
    probes: ngspice's complex responses equal netsim's direct solve (analysis.responses) at
    every frequency to 1e-9 of their peak (both are one linear solve per frequency; measured
    below 1e-12)."""
    from netsim.analysis.responses import frequency_response

    net = netsim.loads(AC_NET, file="rlc_ac.yaml")
    text = deck(net, data="out")
    assert f"V1 in 0 PWL(0.0 0.0 {1e-3 - EDGE * 5e-7!r} 0.0 0.001 1.0 0.002 1.0) AC 1" in text
    assert ".ac dec 10 100.0 10000.0" in text
    run_deck(tmp_path, text)
    out = tmp_path / "out_ac.txt"
    head = out.read_text().splitlines()[0].split()
    data = np.loadtxt(out, skiprows=1)
    f = data[:, 0]
    assert f.size == 21 and f[0] == 100.0 and abs(f[-1] - 1e4) < 1e-9
    outputs = ["v(out)", "i(L1)", "v(sec)", "i(R2)"]
    H, _, _ = frequency_response(net, f, "V1", outputs)
    named = dict(re.findall(r"^\* probe (.+?) is (\S+)$", text, re.M))
    for k, probe in enumerate(outputs):
        col = head.index(named.get(probe, probe))
        z = data[:, col] + 1j * data[:, col + 1]
        err = np.abs(z - H[k]).max() / np.abs(H[k]).max()
        assert err < 1e-9, f"{probe}: {err:.3g}"


WAVES = """\
netsim: 1
name: waves
elements:
  V1: {type: voltage_source, nodes: [in, 0], waveform: {shape: sine, amplitude: 2 V,
       frequency: 1 kHz, phase: 30 deg, offset: 0.5 V, delay: 0.2 ms}}
  R1: {type: resistor, nodes: [in, a], R: 1 kohm}
  C1: {type: capacitor, nodes: [a, 0], C: 100 nF}
  I1: {type: current_source, nodes: [0, b], waveform: {shape: pulse, low: 0 A, high: 1 mA,
       delay: 0.3 ms, width: 0.4 ms, period: 1 ms}}
  R2: {type: resistor, nodes: [b, 0], R: 1 kohm}
  C2: {type: capacitor, nodes: [b, 0], C: 200 nF}
  V2: {type: voltage_source, nodes: [c, 0], waveform: {shape: pwl,
       points: [[0, 0], [0.5 ms, 1 V], [0.5 ms, -1 V], [1.5 ms, 0.5 V]]}}
  R3: {type: resistor, nodes: [c, d], R: 100 ohm}
  L3: {type: inductor, nodes: [d, 0], L: 10 mH}
analyses:
  transient: {stop: 3 ms, step: 2 us, rtol: 1e-10, initial: {v(a): 1 V, i(L3): 2 mA}}
probes: [v(in), v(a), "v(in, a)", i(I1), v(b), v(c), i(L3), i(V2), i(C1)]
"""


@needs_ngspice
def test_waveforms_and_initial_values_vs_netsim(tmp_path):
    """SIN with offset, delay and phase (held before the delay, as netsim), a current pulse
    train with zero edges (the PWL of its corners), a PWL with a jump (an ulp), `.ic v(a)` and
    an inductor's IC=, the current of a C (@c1[i]) and of an I source, a voltage difference:
    every probe agrees with netsim to 5e-6 of peak (TMAX 0.2 µs). ngspice takes no step at
    the SIN's delay (its corner falls between two steps): netsim's samples within 2 TMAX of
    it are left out. Measured: up to 1.2e-6 (v(in, a), i(C1))."""
    net = netsim.loads(WAVES, file="waves.yaml")
    text = deck(net, data="out")
    assert "V1 in 0 SIN(0.5 2.0 1000.0 0.0002 0 29.999999999999996)" in text
    assert f"I1 0 b PWL(0.0 0.0 {3e-4 - EDGE * 2e-7!r} 0.0 0.0003 0.001 " in text
    assert ".ic v(a)=1.0" in text and "L3 d 0 0.01 IC=0.002" in text
    spice = run_deck(tmp_path, text)
    res = netsim.simulate(net)
    errs = {}
    for probe, vec in probe_vectors(net, text):
        errs[probe] = against(res, probe, spice, vec, jumps(net), [2e-4], 4e-7)
    assert max(errs.values()) < 5e-6, errs


@needs_ngspice
@pytest.mark.parametrize("example, scale", [("dc_motor_gear", 1.0), ("loudspeaker", 1.0),
                                            ("dc_motor_gear", {"rotational": 2.0})])
def test_multi_domain_examples_vs_netsim(tmp_path, example, scale):
    """A multi-domain example (couplers between electrical and rotational/translational
    nodes) → its mobility analog (netsim.dual; at a rotational scale of 2 the motor's coupler
    becomes a pair of controlled sources, E and F here) → deck → ngspice: every probe SPICE can name
    agrees with netsim's run of the analog to TOL of peak, at TMAX = step/100 (at the default
    step/10 dc_motor_gear's armature current, τ = La/Ra = 0.5 ms against TMAX 10 µs, is off by
    ngspice's trapezoidal (TMAX/τ)²/12 = 3e-5: measured 2.5e-5). Measured at step/100:
    dc_motor_gear 2.9e-7, loudspeaker 4.1e-8."""
    enet = electrical(netsim.load(str(EXAMPLES / f"{example}.yaml")), "mobility", scale)
    tr = enet.analyses["transient"]
    text = deck(enet, data="out", tmax=tr.step / 100)
    spice = run_deck(tmp_path, text)
    res = netsim.simulate(enet)
    pairs = probe_vectors(enet, text)
    assert pairs
    errs = {p: against(res, p, spice, v, jumps(enet)) for p, v in pairs}
    assert max(errs.values()) < TOL, errs

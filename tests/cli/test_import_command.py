"""`netsim import DECK.cir [-o NET.yaml]`, then `netsim run`, against ngspice on the same deck.

Eleven decks of the kind textbooks and ngspice's examples of linear circuits show, written here
(not downloaded). Each is imported by `netsim import`, run by `netsim run` (its CSV read back),
and run by `ngspice -b` with a `.control` block appended (tight options reltol 1e-7,
abstol 1e-15, vntol 1e-12, TMAX a hundredth of the output step, `uic`: both start at rest),
as tests/engine/test_ngspice.py does (at a tenth, the parallel tank's ngspice error is 2.4e-4 of
peak; at a hundredth 2.4e-6, measured). Reference: ngspice. Tolerance: 1e-5 of each probe's
peak (transient, ngspice's samples linearly interpolated onto netsim's times: ngspice's own
error at these options, measured 2.4e-6 at worst, 4.5e-7 for every other deck) and 1e-12
relative on ac magnitudes (a linear solve at each frequency in both programs, no time-step
error; measured 2.4e-14). The round trip (import, `netsim spice`, import) is checked here too.
Unsupported decks exit 2 at their LINE:COL with the message saying what is not supported.
"""
from __future__ import annotations

import shutil
import subprocess

import numpy as np
import pytest

import importlib
from conftest import run

cli_main = importlib.import_module("netsim.cli.main")   # netsim.cli.main is also a function
NGSPICE = shutil.which("ngspice")
TOL_TRAN = 1e-5      # measured worst 2.4e-6 of peak (the PWL-driven tank), the rest <= 4.5e-7
TOL_AC = 1e-12       # measured worst 2.4e-14


@pytest.fixture(autouse=True)
def _import_command(monkeypatch):
    """The `import` plugin listed in the main parser (until the lead lists it in PLUGINS)."""
    if "netsim.cli.importer" not in cli_main.PLUGINS:
        monkeypatch.setattr(cli_main, "PLUGINS", cli_main.PLUGINS + ("netsim.cli.importer",))


# name -> (deck, tran probes (node names), ac probes)
DECKS = {
    "rc_lowpass": ("""RC low-pass, step response (textbook)
* a 1 V step at 1 ms through 1k into 1uF
V1 in 0 PULSE(0 1 1m 1n 1n 1 2)
R1 in out 1k
C1 out 0 1uF
.tran 10u 8m
.end
""", ["out"], []),
    "rl_sine": ("""RL driven by a sine
Vs in 0 SIN(0 10 1k)
R1 in a 100
L1 a 0 10mH
.tran 5u 3m
.end
""", ["in", "a"], []),
    "rlc_series_pulse_defaults": ("""series RLC, PULSE with SPICE's defaults (TR=TF=TSTEP, PW=PER=TSTOP)
V1 in 0 PULSE(0 1)
R1 in a 20
L1 a out 10m
C1 out 0 1u
.tran 5u 5m
.end
""", ["a", "out"], []),
    "rlc_parallel_pwl": ("""parallel RLC tank driven by a current ramp (PWL)
I1 0 top PWL(0 0 0.1m 1m 0.5m 1m 0.6m 0)
R1 top 0 1k
L1 top 0 1mH
C1 top 0 0.1uF
.tran 2u 2m
.end
""", ["top"], []),
    "sallen_key": ("""2nd-order Sallen-Key low-pass, unity gain, opamp as a VCVS (gain 1e5)
Vin in 0 PULSE(0 1 0.1m 1n 1n 1 2) AC 1
R1 in a 10k
R2 a b 10k
C1 a out 10n
C2 b 0 5n
Eop out 0 b out 100k
.tran 1u 1m
.ac dec 20 10 100k
.end
""", ["out"], ["out"]),
    "ladder": ("""3rd-order Butterworth LC ladder, 1 ohm terminations, 1 rad/s scaled to 1 kHz
.param f0=1k w0={2*3.141592653589793*f0}
Vs src 0 AC 1 PULSE(0 1 0 1u 1u 1 2)
Rs src n1 1
C1 n1 0 {1/w0}
L2 n1 n2 {2/w0}
C3 n2 0 {1/w0}
RL n2 0 1
.tran 10u 5m
.ac dec 20 10 100k
.end
""", ["n1", "n2"], ["n1", "n2"]),
    "bridge": ("""Wheatstone bridge, one arm's capacitor charging (DC source)
V1 top 0 DC 10
R1 top a 1k
R2 a 0 2k
R3 top b 1.5k
R4 b 0 2.5k
Rm a b 10k
Cm a b 100n
.tran 5u 3m
.end
""", ["a", "b"], []),
    "transformer": ("""coupled inductors (K 0.99) driving a load
Vp in 0 SIN(0 1 1k)
Rp in p 10
Lp p 0 10mH
Ls s 0 40mH
K1 Lp Ls 0.99
Rl s 0 1k
.tran 5u 3m
.end
""", ["p", "s"], []),
    "controlled": ("""current mirror of F sources, with G and H: sense sources are 0 V V's
Vin in 0 SIN(0 1 500)
Rin in x 1k
Vsense x 0 0
F1 0 m1 Vsense 1
Rm1 m1 0 2k
F2 0 m2 Vsense 2
Rm2 m2 0 500
G1 0 g m1 0 1m
Rg g 0 1k
H1 h 0 Vsense 100
Cg g 0 1u
Rh h 0 1k
.tran 10u 4m
.end
""", ["m1", "m2", "g", "h"], []),
    "subckt_filter": ("""three RC sections as a .subckt, cascaded
.subckt rcsec inp outp
R1 inp outp 1k
C1 outp 0 100n
.ends
V1 in 0 PULSE(0 1 0.1m 1n 1n 1 2)
X1 in n1 rcsec
X2 n1 n2 rcsec
X3 n2 out RCSEC
.tran 2u 2m
.end
""", ["n1", "n2", "out"], []),
    "params_case_continuation": ("""parameters, expressions, continuations, comments, letter case
.PARAM r1=1k c1=10n ; two parameters on one card
.param r2={R1*2}
vIN IN 0 pulse(0 1 10u 1n 1n
+ 1 2)
R_A IN MID {r1} $ the first resistor
r_b mid OUT {R2}
C_A MID 0 {C1}
c_b OUT 0 {c1/2}
.TRAN 1u 400u
.END
""", ["MID", "OUT"], []),
}


def _ngspice(tmp_path, name, deck, tran, ac):
    """ngspice on `deck` with a control block: {'tran': (t, {node: v})} and 'ac': (f, {node: |v|})."""
    text = deck.replace(".end\n", "").replace(".END\n", "")
    step, stop = tran
    control = [".options reltol=1e-7 abstol=1e-15 vntol=1e-12 chgtol=1e-20", ".control",
               "set wr_singlescale", "set wr_vecnames", "set numdgt=15"]
    nodes, acnodes = DECKS[name][1], DECKS[name][2]
    control += [f"tran {step!r} {stop!r} 0 {step / 100!r} uic",
                f"wrdata {name}_tran.txt " + " ".join(f"v({n})" for n in nodes)]
    if ac:
        control += [f"ac dec {int(ac[0])} {ac[1]!r} {ac[2]!r}",
                    f"wrdata {name}_ac.txt " + " ".join(f"vm({n})" for n in acnodes)]
    cir = tmp_path / f"{name}_ng.cir"
    cir.write_text(text + "\n".join(control + [".endc", ".end", ""]))
    proc = subprocess.run([NGSPICE, "-b", str(cir)], capture_output=True, text=True, timeout=120,
                          cwd=tmp_path)
    assert proc.returncode in (0, 1), proc.stderr
    out = {}
    d = np.loadtxt(tmp_path / f"{name}_tran.txt", skiprows=1, ndmin=2)
    out["tran"] = (d[:, 0], {n: d[:, 1 + k] for k, n in enumerate(nodes)})
    if ac:
        d = np.loadtxt(tmp_path / f"{name}_ac.txt", skiprows=1, ndmin=2)
        out["ac"] = (d[:, 0], {n: d[:, 1 + k] for k, n in enumerate(acnodes)})
    return out


def _csv(path):
    """(header, columns) of a netsim CSV."""
    with open(path) as fh:
        header = fh.readline().strip().split(",")
    return header, np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)


@pytest.mark.skipif(NGSPICE is None, reason="ngspice is not installed")
@pytest.mark.parametrize("name", sorted(DECKS))
def test_imported_deck_runs_as_ngspice_runs_it(tmp_path, name):
    deck, nodes, acnodes = DECKS[name]
    cir = tmp_path / f"{name}.cir"
    cir.write_text(deck)
    yaml_path = tmp_path / f"{name}.yaml"
    status, out, err = run(["import", cir, "-o", yaml_path])
    assert status == 0, err
    assert out == "" and f"wrote {yaml_path}" in err
    status, out, err = run(["run", yaml_path, "--out", tmp_path / "res"])
    assert status == 0, err
    from netsim.model.spice_import import read

    rec = read(deck, str(cir))
    ng = _ngspice(tmp_path, name, deck, rec.tran[:2], rec.ac)
    header, data = _csv(tmp_path / "res" / f"{name}.csv")
    t_ng, v_ng = ng["tran"]
    for n in nodes:
        col = header.index(f"v({n}) [V]")
        inside = data[:, 0] >= t_ng[0]      # ngspice's first sample is past 0 under uic
        assert inside.sum() > 0.9 * len(inside)
        ref = np.interp(data[inside, 0], t_ng, v_ng[n])
        peak = np.abs(v_ng[n]).max()
        assert peak > 1e-3
        assert np.abs(data[inside, col] - ref).max() / peak < TOL_TRAN, n
    if acnodes:
        header, data = _csv(tmp_path / "res" / f"{name}_ac.csv")
        f_ng, m_ng = ng["ac"]
        assert np.allclose(data[:, 0], f_ng, rtol=1e-12)
        for n in acnodes:
            col = header.index(f"|v({n})| [1]")
            assert np.abs(data[:, col] / m_ng[n] - 1).max() < TOL_AC, n


def test_stdout_is_the_yaml():
    """Without -o the netlist goes to stdout; it names the deck line of each element."""
    import tempfile
    from pathlib import Path

    with tempfile.TemporaryDirectory() as d:
        cir = Path(d) / "rc.cir"
        cir.write_text(DECKS["rc_lowpass"][0])
        status, out, err = run(["import", cir])
    assert status == 0 and err == ""
    assert '"R1": {type: resistor, nodes: ["in", "out"], R: 1000.0}    # deck line 4' in out


UNSUPPORTED = {
    "a diode": ("diode\nV1 a 0 1\nR1 a b 1k\nD1 b 0 dmod\n.tran 1u 1m\n.end\n", "4:1",
                "D1 is a diode: not supported"),
    "an include": ("inc\n.include models.lib\nR1 a 0 1\n.end\n", "2:1", ".include is not supported"),
    "a model card": ("m\nR1 a 0 1\n  .model dmod D(is=1e-14)\n", "3:3", ".model is not supported"),
    "a damped sine": ("s\nV1 a 0 SIN(0 1 1k 0 100)\nR1 a 0 1\n.tran 1u 1m\n", "2:8",
                      "THETA other than 0 is not supported"),
    "an EXP source": ("e\nV1 a 0 EXP(0 1)\nR1 a 0 1\n", "2:8", "EXP waveform is not supported"),
    "an initial condition": ("ic\nC1 a 0 1u IC=1\nR1 a 0 1\n", "2:11", "'IC' on C1 is not supported"),
    "a bad number": ("n\nR1 a 0 1x2\n", "2:8", "got '1x2'"),
}


@pytest.mark.parametrize("what", sorted(UNSUPPORTED))
def test_unsupported_exits_2_at_line_col(tmp_path, what):
    text, where, message = UNSUPPORTED[what]
    cir = tmp_path / "deck.cir"
    cir.write_text(text)
    status, out, err = run(["import", cir])
    assert status == 2 and out == ""
    assert err.startswith(f"{cir}:{where}: error: ") and message in err, err
    assert "Traceback" not in err


def test_missing_deck(tmp_path):
    status, _, err = run(["import", tmp_path / "none.cir"])
    assert status == 2 and "cannot read the deck" in err


def _waveform_samples(w, stop):
    """`w` at its breakpoints in [0, stop] (both sides) and 2001 even times: the function
    that drives the run."""
    if w is None:
        return np.zeros(1)
    t = np.unique(np.concatenate([np.linspace(0.0, stop, 2001), np.asarray(w.breakpoints(stop))]))
    t = t[(t >= 0) & (t <= stop)]
    return np.concatenate([np.asarray(w(t), float), np.asarray(w(t, left=True), float)])


@pytest.mark.parametrize("name", sorted(DECKS))
def test_round_trip_import_spice_import(name):
    """import, then `netsim spice` (netsim.report.spice.deck), then import again: the same
    elements (names, types, nodes, controls, couplings), values to 1e-15 relative, and the
    same source functions over the run to 1e-15 of their peak (the deck writes an infinite
    pulse width as one beyond the run, and holds a PWL's last value to the stop with a point:
    the same function over the run, not the same record)."""
    import netsim
    from netsim.model.spice_import import to_yaml
    from netsim.report.spice import deck

    first = netsim.loads(to_yaml(DECKS[name][0], f"{name}.cir", name))
    second = netsim.loads(to_yaml(deck(first), "again.cir", name))
    stop = first.analyses["transient"].stop
    one, two = first.elements, second.elements
    assert sorted(one) == sorted(two)
    for n, a in one.items():
        b = two[n]
        assert (a.etype.name, a.nodes, a.coupled) == (b.etype.name, b.nodes, b.coupled), n
        assert (a.control and a.control.ref.text) == (b.control and b.control.ref.text), n
        if a.value is not None:
            assert abs(b.value - a.value) <= 1e-15 * abs(a.value), n
        wa, wb = _waveform_samples(a.waveform, stop), _waveform_samples(b.waveform, stop)
        peak = max(np.abs(wa).max(), 1e-300)
        assert np.abs(wa - wb).max() <= 1e-15 * peak, n

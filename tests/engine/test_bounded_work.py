"""Hardening of the engine: bounded work at tight rtol and for fast drives (item 4), lazy
breakpoints and a bound on the number of segments (item 5).

Runs that used to take minutes and gigabytes run in a child process limited to 1 GiB of
address space (RLIMIT_AS) with a generous timeout, so the old code fails them quickly
(MemoryError) instead of taking the machine. References are closed forms written here or
netsim's own exponential integrator where it is known to be exact to rounding.
"""
from __future__ import annotations

import itertools
import json
import math
import os
import re
import resource
import subprocess
import sys
import textwrap
import tracemalloc
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg as la

import netsim
from netsim.errors import InputError

REPO = Path(__file__).resolve().parents[2]
LIMIT = 1 << 30             # bytes of address space a child may take
PKG = str(Path(netsim.__file__).resolve().parent.parent)   # the netsim under test


def _child(args, timeout=240):
    """A command in a child limited to LIMIT bytes of address space (netsim as imported here)."""
    def limit():
        resource.setrlimit(resource.RLIMIT_AS, (LIMIT, LIMIT))

    env = dict(os.environ, PYTHONPATH=PKG, OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1")
    return subprocess.run(args, capture_output=True, text=True, timeout=timeout, preexec_fn=limit,
                          env=env, cwd=PKG)


def _python(code, timeout=240):
    """Run Python code in a limited child; its last stdout line as JSON."""
    p = _child([sys.executable, "-c", textwrap.dedent(code)], timeout)
    assert p.returncode == 0, p.stderr[-2000:]
    return json.loads(p.stdout.strip().splitlines()[-1])


def _netlist(tmp_path, src, name, *edits):
    text = (REPO / src).read_text()
    for old, new in edits:
        assert old in text, old
        text = text.replace(old, new)
    path = tmp_path / f"{name}.yaml"
    path.write_text(text)
    return path


def _run(path, *extra):
    return _child([sys.executable, "-m", "netsim", "run", str(path), "--out",
                   str(path.parent / "out"), *extra])


# ------------------------------------------------------------------ item 4: the exponential integrator


def test_the_rail_model_at_rtol_1e12_runs_in_bounded_memory(tmp_path):
    """Was: past 120 s and 6.4 GB (halving to 2^12 substeps per output step, never
    converging: the weights' own rounding kept the estimate at 1e-12)."""
    path = _netlist(tmp_path, "netlists/rail2dof_mech.yaml", "rail12",
                    ("rtol: 1e-9", "rtol: 1e-12"))
    p = _run(path, "--json")
    assert p.returncode == 0, p.stderr[-2000:]
    rep = json.loads(p.stdout)["analyses"]["transient"]
    assert rep["method"] == "exponential"
    assert rep["seconds"] < 30                       # a hang guard only (about 0.1 s)


def _sdof_base_exact(t):
    """x and v of netlists/examples/sdof_base.yaml's mass, closed form: m x'' + b x' + k x =
    k y + b y', y = Y sin(w t), from rest: z = Im((iwI − A)⁻¹ (e^{iwt} − e^{At}) [0, F])."""
    m, k, b, Y, w = 1.0, 400.0, 4.0, 0.01, 30.0
    A = np.array([[0.0, 1.0], [-k / m, -b / m]])
    F = (k * Y + 1j * b * Y * w) / m
    inv = np.linalg.inv(1j * w * np.eye(2) - A)
    out = [np.imag(inv @ ((np.exp(1j * w * tt) * np.eye(2) - la.expm(A * tt)) @ [0.0, F]))
           for tt in t]
    return np.array(out).T


@pytest.mark.parametrize("rtol", [1e-12, 1e-13])
def test_tight_rtol_meets_the_closed_form_of_a_base_excited_sdof(rtol):
    """rtol 1e-12 and 1e-13 (the smallest allowed) on a sine-driven single DOF: each probe
    within 10·rtol of its peak of the closed form, in bounded memory and time."""
    got = _python(f"""
        import json, netsim
        net = netsim.load("{REPO / 'netlists/examples/sdof_base.yaml'}")
        tr = net.analyses["transient"]; tr.rtol = {rtol!r}
        r = netsim.simulate(net, tr)
        print(json.dumps({{"method": r.method, "t": r.t[::40].tolist(),
                           "x": r["x(mass)"][::40].tolist(), "v": r["v(mass)"][::40].tolist()}}))
    """)
    assert got["method"].startswith("exponential")
    ref = _sdof_base_exact(np.array(got["t"]))
    for i, probe in enumerate(("x", "v")):
        err = np.abs(np.array(got[probe]) - ref[i]).max() / np.abs(ref[i]).max()
        assert err < 10 * rtol, (probe, err)


def test_a_1ghz_sine_on_the_ladder_is_refused_with_a_reason(tmp_path):
    """Was: 133 s and 6 GB, then an internal MemoryError. Resolving 6·10⁶ periods is beyond
    the bounded work: exit 3 saying so, no traceback."""
    path = _netlist(tmp_path, "netlists/examples/rlc_ladder.yaml", "ghz",
                    ("shape: pulse, low: 0 V, high: 1 V, delay: 0.1 ms, rise: 20 us, fall: 20 us,\n"
                     "                  width: 0.5 ms, period: 2 ms}",
                     "shape: sine, amplitude: 1 V, frequency: 1 GHz}"))
    p = _run(path)
    assert p.returncode == 3, p.stderr[-2000:]
    assert "vary too fast" in p.stderr and "rtol 1e-09" in p.stderr
    assert "a larger rtol, a shorter stop, or a slower source" in p.stderr
    for bad in ("internal error", "MemoryError", "Traceback"):
        assert bad not in p.stderr


STIFF = """netsim: 1
name: stiffrc
domain: electrical
elements:
  V1: {type: voltage_source, nodes: [in, 0], waveform: {shape: sine, amplitude: 1 V, frequency: 10 Hz}}
  R1: {type: resistor, nodes: [in, a], R: 1 kohm}
  C1: {type: capacitor, nodes: [a, 0], C: 1 nF}
  L1: {type: inductor, nodes: [a, b], L: 1 H}
  C2: {type: capacitor, nodes: [b, 0], C: 10 uF}
  R2: {type: resistor, nodes: [b, 0], R: 100 ohm}
analyses:
  transient: {stop: 1 s, step: 1 ms, rtol: RTOL}
probes: [v(a), v(b), i(L1)]
"""


def test_a_stiff_network_at_rtol_1e13_stops_at_the_rounding_floor():
    """‖hA‖ ≫ 1 (a 1 µs RC with 1 ms steps): the weights' rounding, about 3e-12 of the
    peaks, is not lowered by halving; the result is accepted there and the method says so
    (was: halving to 2^12 substeps per output step in ever more memory)."""
    got = _python(f"""
        import json, netsim
        out = {{}}
        for rtol in ("1e-9", "1e-13"):
            r = netsim.simulate(netsim.loads({STIFF!r}.replace("RTOL", rtol)))
            out[rtol] = {{"method": r.method, "v": r.values.tolist()}}
        print(json.dumps(out))
    """)
    assert got["1e-9"]["method"] == "exponential"
    assert got["1e-13"]["method"].startswith("exponential (at the rounding floor, about ")
    a, b = np.array(got["1e-9"]["v"]), np.array(got["1e-13"]["v"])
    assert np.all(np.abs(a - b) <= 1e-9 * np.abs(a).max(axis=1, keepdims=True))


@pytest.mark.parametrize("method", ["dop853", "radau", "bdf", "lsoda"])
def test_scipy_methods_at_the_smallest_rtol_warn_of_nothing(method):
    """scipy raises rtol below 100·eps itself (the same numbers) but printed a UserWarning
    on the user's terminal for rtol 1e-13."""
    import warnings

    net = netsim.load(REPO / "netlists/examples/sdof_free.yaml")
    tr = net.analyses["transient"]
    tr.rtol, tr.method, tr.stop = 1e-13, method, 0.3
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        res = netsim.simulate(net, tr)
    w = math.sqrt(400.0 - 1.0)
    ref = 0.1 / w * np.exp(-res.t) * np.sin(w * res.t)
    assert np.abs(res["x(mass)"] - ref).max() < 1e-8 * np.abs(ref).max()


def _exponential(path, **tr_changes):
    from netsim.engine.assemble import assemble
    from netsim.engine.integrators.expo import Exponential
    from netsim.engine.reduce import reduce_system
    from netsim.engine.integrators.ode import Integrator

    net = netsim.load(REPO / path)
    tr = net.analyses["transient"]
    s = assemble(net, None, tr.initial)
    red = reduce_system(s.E, s.G, s.B, s.names)
    it = Integrator(s, red)
    return Exponential(it), it, tr.grid()


@pytest.mark.parametrize("m,irregular", [(2, False), (16, False), (64, False), (8, True)])
def test_the_blocked_pass_agrees_with_the_march_of_every_substep(m, irregular):
    """Many substeps per output step are summed per output step first (one Python step per
    output step): the same states as marching every substep, to rounding (also with output
    steps of hundreds of different lengths)."""
    ex, it, grid = _exponential("netlists/rail2dof_mech.yaml")
    knots = grid[:1001]
    if irregular:
        extra = np.random.default_rng(0).uniform(0.0, knots[-1], 300)
        knots = np.unique(np.concatenate([knots[::3], extra]))
    spans = np.array([float(f"{h:.11g}") for h in np.diff(knots)])
    y = it.start_state()
    seq = ex.march(y, (knots[:-1, None] + spans[:, None] * (np.arange(m) / m)).ravel(),
                   np.repeat(spans / m, m), 8)[:, ::m]
    blk = ex._blocked(y, knots, spans, m, 8)
    assert np.abs(blk - seq).max() <= 1e-12 * np.abs(seq).max()


def test_a_long_segment_is_marched_in_bounded_memory():
    """120 001 output points in one segment: the forcing is evaluated a chunk at a time
    (was: every node of every step at once, 154 MiB in one march; now 24 MiB), with the
    same numbers."""
    from netsim.engine.integrators.expo import Exponential

    net = netsim.load(REPO / "netlists/rail2dof_mech.yaml")
    tr = net.analyses["transient"]
    tr.step = 5e-5
    peak = []
    orig = Exponential.march

    def march(self, *a):
        base = tracemalloc.get_traced_memory()[0]
        tracemalloc.reset_peak()
        out = orig(self, *a)
        peak.append(tracemalloc.get_traced_memory()[1] - base)
        return out

    Exponential.march = march
    tracemalloc.start()
    try:
        res = netsim.simulate(net, tr)
    finally:
        tracemalloc.stop()
        Exponential.march = orig
    assert res.method == "exponential" and len(res.t) == 120001
    assert max(peak) < 64 << 20, max(peak)
    short = netsim.simulate(netsim.load(REPO / "netlists/rail2dof_mech.yaml"))
    np.testing.assert_allclose(res["x(body)"][::20], short["x(body)"], rtol=0,
                               atol=1e-8 * np.abs(short["x(body)"]).max())


# ------------------------------------------------------------------ item 5: lazy breakpoints


def _ladder_pulse(period, stop, step, rise="1 ns", width="3 ns", method="auto"):
    text = (REPO / "netlists/examples/rlc_ladder.yaml").read_text()
    text = text.replace("delay: 0.1 ms, rise: 20 us, fall: 20 us,", f"delay: 0 s, rise: {rise}, fall: {rise},")
    text = text.replace("width: 0.5 ms, period: 2 ms}}", f"width: {width}, period: {period}}}}}")
    return text.replace("stop: 6 ms, step: 2 us, rtol: 1e-9", f"stop: {stop}, step: {step}, method: {method}")


WHERE = re.compile(r"^(?P<file>.+):(?P<line>\d+):(?P<col>\d+): error: ")


def test_a_10ns_pulse_over_a_second_is_refused_at_the_waveform(tmp_path):
    """4·10⁸ breakpoints (was: 5.6 GB in 20 s, then MemoryError; `check` said ready): exit 2
    at the waveform, from `check` and from `run`, before anything is generated."""
    path = tmp_path / "pulse10ns.yaml"
    path.write_text(_ladder_pulse("10 ns", "1 s", "1 ms"))
    line = next(i for i, t in enumerate(path.read_text().splitlines(), 1) if "shape: pulse" in t)
    for cmd in ("check", "run"):
        args = [sys.executable, "-m", "netsim", cmd, str(path)]
        p = _child(args + (["--out", str(tmp_path / "out")] if cmd == "run" else []), timeout=120)
        assert p.returncode == 2, (cmd, p.stderr[-2000:])
        m = WHERE.match(p.stderr.strip().splitlines()[-1])
        assert m and m["file"] == str(path) and int(m["line"]) == line, p.stderr
        assert "400,000,004 breakpoints" in p.stderr and "more than the 10,000,000" in p.stderr
        assert "(a larger period or a shorter stop)" in p.stderr
        assert "MemoryError" not in p.stderr


def test_a_3ps_pulse_train_is_generated_lazily():
    """A 3 ps period over 1 s asked for 24 GiB to 29 TiB at once: now counted without being
    generated, and read from the front."""
    from netsim.model.breakpoints import LazyBreakpoints
    from netsim.model.waveforms import Pulse

    p = Pulse(low=0.0, high=1.0, rise=0.0, fall=0.0, width=1e-12, period=3e-12)
    assert abs(p.count_breakpoints(1.0) - 2 / 3e-12) < 1e3
    bps = p.breakpoints(1.0)
    assert isinstance(bps, LazyBreakpoints)
    np.testing.assert_allclose(bps[:4], [1e-12, 3e-12, 4e-12, 6e-12], rtol=1e-12)
    assert list(itertools.islice(p.iter_breakpoints(1.0), 3)) == bps[:3]


def test_a_3ps_displacement_pulse_is_refused_by_check():
    """check's impulse warning read breakpoints(stop)[:1000] of a displacement source: with
    3 ps that was a MemoryError; now the run is refused at the waveform, exit 2."""
    from netsim.report.check import explain

    net = netsim.loads("""netsim: 1
name: fastbase
domain: translational
elements:
  M: {type: mass, nodes: [x1], m: 1 kg}
  K: {type: spring, nodes: [base, x1], k: 100 N/m}
  Y: {type: displacement_source, nodes: [base, ground],
      waveform: {shape: pulse, low: 0 m, high: 1 mm, width: 1 ps, period: 3 ps}}
analyses:
  transient: {stop: 1 s, step: 1 ms}
probes: [x(x1)]
""")
    with pytest.raises(InputError) as exc:
        explain(net)
    assert exc.value.pos.line == 8 and "6.67e+11 breakpoints" in exc.value.message


def test_check_says_how_many_segments_when_very_many():
    """25 000 periods of four corners: check warns of about 100,001 segments (and stays
    quiet for the netlist's own 3 periods)."""
    from netsim.report.check import explain

    many = explain(netsim.loads(_ladder_pulse("20 us", "0.5 s", "1 ms", "1 us", "5 us")))
    notes = [w for w in many.warnings if "smooth segments" in w.message]
    assert len(notes) == 1 and "about 100,001 smooth segments" in notes[0].message
    assert notes[0].pos.line == 24 and notes[0].hint == "a larger period or a shorter stop"
    few = explain(netsim.load(REPO / "netlists/examples/rlc_ladder.yaml"))
    assert not [w for w in few.warnings if "smooth segments" in w.message]


def test_coinciding_breakpoints_of_several_sources_are_counted_once(monkeypatch):
    """Three sources with the same pulse train: their union is what the run integrates."""
    import netsim.engine.transient as tr

    monkeypatch.setattr(tr, "MAX_SEGMENTS", 25_000)
    wave = ("{shape: pulse, low: 0 A, high: 1 mA, delay: 0 s, rise: 1 us, fall: 1 us, width: 5 us,"
            " period: 20 us}")
    text = _ladder_pulse("20 us", "0.1 s", "1 ms", "1 us", "5 us").replace("  R1: ", (
        f"  I2: {{type: current_source, nodes: [0, n1], waveform: {wave}}}\n"
        f"  I3: {{type: current_source, nodes: [0, n2], waveform: {wave}}}\n  R1: "))
    net = netsim.loads(text)
    n, srcs = tr.segment_count(net, 0.1)     # 20 000 corners in (0, 0.1 s) each, the same
    assert n == 20_001 and [c for c, _ in srcs] == [20_000] * 3
    monkeypatch.setattr(tr, "MAX_SEGMENTS", 19_000)
    with pytest.raises(InputError, match="20,001 smooth segments"):
        tr.refuse_many_segments(net, 0.1)


def _old_merge(waves, t_stop):
    """Inputs.breakpoints as it was: every point sorted at once, rounding-close ones merged."""
    pts = sorted({b for w in waves for b in w.breakpoints(t_stop) if 0 < b < t_stop})
    out = []
    for b in pts:
        if not out or b - out[-1] > 1e-13 * t_stop:
            out.append(b)
    return out


def _waves(rng):
    from netsim.model.waveforms import PWL, Derived, Pulse, Sine, Step

    out = []
    for _ in range(rng.integers(1, 4)):
        kind = rng.integers(0, 4)
        if kind == 0:
            out.append(Pulse(0.0, 1.0, delay=float(rng.uniform(-0.3, 0.3)), rise=float(rng.choice([0, 1e-3])),
                             fall=float(rng.choice([0, 2e-3])), width=float(rng.choice([0.01, 0.1, math.inf])),
                             period=float(rng.choice([0.013, 0.05, 0.1, math.inf]))))
        elif kind == 1:
            out.append(PWL(np.sort(rng.uniform(0, 1.2, 30)), rng.normal(size=30)))
        elif kind == 2:
            out.append(Step(1.0, at=float(rng.choice([0.1, 0.25, 0.5]))))
        else:
            out.append(Derived(Sine(1.0, 3.0, delay=float(rng.choice([0.0, 0.25]))), 1))
    return out


def test_merged_lazy_breakpoints_are_the_old_list():
    from netsim.engine.signals import Inputs

    rng = np.random.default_rng(5)
    for _ in range(300):
        waves, t_stop = _waves(rng), float(rng.choice([0.5, 1.0, 3.0]))
        inp = Inputs(waves)
        want = _old_merge(waves, t_stop)
        assert list(inp.iter_breakpoints(t_stop)) == want
        assert inp.breakpoints(t_stop) == want
        chunks = list(inp.breakpoint_chunks(t_stop, size=7))
        assert [x for c in chunks for x in c.tolist()] == want and all(c.size <= 7 for c in chunks)


def test_snapping_a_chunk_at_a_time_is_snapping_onto_the_whole_list():
    from netsim.model.analyses import snap
    from netsim.engine.signals import Inputs

    rng = np.random.default_rng(6)
    for _ in range(100):
        waves = _waves(rng)
        inp = Inputs(waves)
        bps = inp.breakpoints(1.0)
        grid = np.linspace(0.0, 1.0, int(rng.integers(50, 3000)))
        if bps:   # put grid times within a few ulps of some breakpoints
            pick = rng.integers(0, len(bps), 10)
            for j, b in zip(rng.integers(0, grid.size, 10), pick):
                grid[j] = bps[b] + rng.integers(-4, 5) * np.spacing(bps[b])
            grid.sort()
        got = inp.snap(grid, 1.0)
        assert np.array_equal(got, snap(grid, bps))


def test_segments_are_slices_of_the_sorted_grid():
    """A stretch's output times are a slice (a view), not a mask of the whole grid built for
    every stretch (was: work of output points × segments); the same partition."""
    from netsim.engine.signals import Inputs
    from netsim.engine.integrators.ode import Integrator

    from netsim.engine.assemble import assemble
    from netsim.engine.reduce import reduce_system

    net = netsim.loads(_ladder_pulse("20 us", "2 ms", "1 us", "1 us", "5 us"))
    tr = net.analyses["transient"]
    s = assemble(net, None, tr.initial)
    it = Integrator(s, reduce_system(s.E, s.G, s.B, s.names))
    grid = tr.grid()
    edges = [0.0] + Inputs(s.inputs).breakpoints(tr.stop) + [tr.stop]
    segs = list(it.segments(grid, tr.stop))
    assert len(segs) == len(edges) - 1 == 400
    for i, a, b, sel in segs:
        assert isinstance(sel, slice) and (a, b) == (edges[i], edges[i + 1])
        last = i == len(edges) - 2
        mask = (grid >= a) & ((grid <= b) if last else (grid < b))
        assert np.array_equal(grid[sel], grid[mask])


def test_impulses_of_a_long_displacement_pulse_train_in_bounded_memory():
    """has_impulses() of 10⁶ breakpoints reads them a chunk at a time (was: a sorted set of
    all of them, and one Python call per point)."""
    from netsim.engine.signals import Inputs
    from netsim.model.waveforms import Derived, Pulse

    smooth = Derived(Pulse(0.0, 1.0, rise=1e-7, fall=1e-7, width=2e-7, period=1e-6), 1)
    sharp = Derived(Pulse(0.0, 1.0, rise=1e-7, fall=0.0, width=2e-7, period=1e-6), 1)
    tracemalloc.start()
    try:
        assert not Inputs([smooth]).has_impulses(0.25)          # ramps only: no jump
        assert Inputs([smooth, sharp]).has_impulses(0.25)        # a falling edge that jumps
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 16 << 20, peak


def test_a_modest_pulse_train_gives_the_same_numbers_by_every_method():
    """4 000 segments, 20 001 output points: auto (exponential) as fast as before, and the
    other integrators agree with it."""
    ref = netsim.simulate(netsim.loads(_ladder_pulse("20 us", "20 ms", "1 us", "1 us", "5 us")))
    assert ref.method == "exponential"
    sub = netsim.simulate(netsim.loads(_ladder_pulse("20 us", "20 ms", "1 ms", "1 us", "5 us",
                                                     "dop853")))
    peak = np.abs(ref.values).max(axis=1)
    err = np.abs(sub.values - ref.values[:, ::1000]).max(axis=1) / peak
    assert np.all(err < 1e-5), err


@pytest.mark.parametrize("method,tol", [("radau5", 1e-5), ("trapezoid", 1e-4)])
def test_the_sparse_pilot_sees_pulses_shorter_than_its_steps(method, tol):
    """7 µs pulses every 2 ms, output (and pilot) steps of 1 ms: the pilot saw no drive, its
    zero scales made radau5 5 % wrong (and trapezoid divide by zero with 200 µs periods)."""
    fine = netsim.simulate(netsim.loads(_ladder_pulse("2 ms", "20 ms", "1 us", "1 us", "5 us")))
    got = netsim.simulate(netsim.loads(_ladder_pulse("2 ms", "20 ms", "1 ms", "1 us", "5 us", method)))
    assert got.method.startswith(method)
    peak = np.abs(fine.values).max(axis=1)
    err = np.abs(got.values - fine.values[:, ::1000]).max(axis=1) / peak
    assert np.all(err < tol), err

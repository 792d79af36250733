"""The transient of a network with switched elements (B2): exact per mode, events located.

Between events every switched element keeps its mode, so the network is linear: its
configuration (`modes.Config`, built once per set of modes) is integrated by the
exponential integrator on the detection grid of `locate`; the first guard that turns
positive is located on the exact solution, the run lands there, switches, restarts
consistently (the stored quantities E·x kept) and goes on. A switch's changes are read
from its waveform: at its breakpoints, and where a smooth waveform crosses 0.5 (a time
guard, located like the others). Source breakpoints cut the run into stretches as for
every integrator (the inputs' jumps applied there).

At one instant the modes are resolved until no guard is positive, or positive and rising
from zero (`_resolve`): a friction that reaches v_rel = 0 sticks, and its stuck mode's
own breakaway guard says at once whether the holding force exceeds ±F_s (then it slides
on, the other way). Where an element would come back to a mode it left at the same
instant (stick and slip at once), it is held in the mode that admits the exact solution
(`HOLD`: stuck, contact, on) and the instant's resolution ends. More than 10⁵ mode changes
per second of simulated time (at least `MIN_BUDGET` in a run) is a SimulationError that
names the element that chatters.
"""
from __future__ import annotations

import itertools
from collections import Counter

import numpy as np

from ...errors import SimulationError
from ...model.kinds import DIODE, FRICTION, KINDS, STOP, SWITCH
from ..signals import Inputs
from .locate import XTOL, first_event, knots, spacing
from .modes import Configs
from .sample import TOL, Sampler
from .stamp import internal, values, word

MAX_RATE = 1e5          # mode changes per second of simulated time a run may need
MIN_BUDGET = 100        # ... but at least this many in a run (a 1 ms run may switch 100 times)
CHUNK = 256             # detection knots marched at a time
HOLD = {FRICTION: "stuck", STOP: "contact", DIODE: "on"}   # the held mode of a chattering element


class SwitchedRun:
    """One transient of a switched network; `run` gives the probe values on the grid and
    leaves `events`, `initial_modes` and `used` (the method's description)."""

    def __init__(self, net, tr, probes=None, progress=None):
        self.net, self.tr, self.progress = net, tr, progress
        self.initial = list(tr.initial)
        self.configs = Configs(net, probes, self.initial, self._start_d)
        self.els = self.configs.els
        self.by_name = {el.name: el for el in self.els}
        self.switches = [el for el in self.els if el.etype.kind == SWITCH]
        self.events: list = []
        self.initial_modes: dict = {}
        self.changes: Counter = Counter()
        self.sampler = Sampler(self.switches)
        self.held = (None, ())      # (t, names): the elements held at the last instant
        self.budget = max(MAX_RATE * tr.stop, MIN_BUDGET)
        self.used = "exponential"

    # ------------------------------------------------------------------ the start
    def _start_d(self, system):
        """A stop's deflection d starts at x0(p) − x0(n) where `initial` gives the nodes'
        displacements (its row ḋ = v(p) − v(n); E·x keeps it)."""
        if getattr(self.tr, "equilibrium", False):      # B3: start from the operating point
            from ..static_modes import start_at_equilibrium

            self._eq = start_at_equilibrium(self.net, system, self.initial,
                                            getattr(self, "_eq", None))
            return
        xinit = {pr.ref.targets[0]: value for pr, value, _ in self.initial
                 if pr.ref.letter == "x" and not pr.ref.element}
        if not xinit:
            return
        index = {nm: i for i, nm in enumerate(system.names)}
        for el in self.els:
            if el.etype.kind == STOP:
                i = index[f"f({el.name}#1)"]
                d = xinit.get(el.nodes[0], 0.0) - xinit.get(el.nodes[1], 0.0)
                system.x0[i] = d
                system.e0[i] = d

    def _switch_mode(self, el, t) -> str:
        return "closed" if el.waveform(float(t)) > 0.5 else "open"

    def _start(self):
        """The modes at t = 0 and the start state: given by `initial: state(E)`, else from
        the initial values (a stop beyond its range in contact, a friction at v_rel = 0
        stuck, else sliding its way, a diode on where v > vf, a switch by its waveform),
        then resolved (`_resolve`) without recording events."""
        given = dict(getattr(self.tr, "modes", None) or {})
        modes = {}
        for el in self.els:
            kind = el.etype.kind
            modes[el.name] = ("sliding+" if kind == FRICTION else
                              self._switch_mode(el, 0.0) if kind == SWITCH else
                              KINDS[kind].modes[0])
        probe = self.configs.get(modes, 0.0)
        x = probe.x_of(probe.first(), 0.0)
        index = {nm: i for i, nm in enumerate(probe.system.names)}

        def across(el):
            a, b = (index.get(f"v({n})") for n in el.nodes)
            return (x[a] if a is not None else 0.0) - (x[b] if b is not None else 0.0)

        for el in self.els:
            v, kind = values(el), el.etype.kind
            if el.name in given:
                modes[el.name] = internal(el, given[el.name])
                if modes[el.name] == "sliding+" and kind == FRICTION:
                    modes[el.name] = "sliding-" if across(el) < 0 else "sliding+"
                if given[el.name] == "contact" and kind == STOP and all(
                        np.isfinite([v["lower"], v["upper"]])):      # the side d is nearer
                    d = x[index[f"f({el.name}#1)"]]
                    modes[el.name] = "contact-" if 2 * d < v["lower"] + v["upper"] else "contact+"
            elif kind == STOP:
                d = x[index[f"f({el.name}#1)"]]
                modes[el.name] = ("contact+" if d > v["upper"] else
                                  "contact-" if d < v["lower"] else "free")
            elif kind == FRICTION:
                vr = across(el)
                small = TOL * max([abs(x[index[f"v({n})"]]) for n in el.nodes
                                   if f"v({n})" in index] + [0.0])
                modes[el.name] = ("sliding+" if vr > small else "sliding-" if vr < -small
                                  else "stuck")
            elif kind == DIODE:
                modes[el.name] = "on" if across(el) > v["vf"] else "off"
        cfg = self.configs.get(modes, 0.0)
        y = cfg.first()
        x0 = cfg.x_of(y, 0.0)
        self.sampler.start(cfg, x0)
        cfg, y, modes = self._resolve(cfg, y, modes, 0.0, x0, record=False, keep=tuple(given))
        self.initial_modes = {name: word(m) for name, m in modes.items()}
        return cfg, y, modes

    # ------------------------------------------------------------------ one instant
    def _held_mode(self, name, seen) -> str:
        """The mode a chattering element is held in (`HOLD`; a stop on the side it met)."""
        el = self.by_name[name]
        kind = el.etype.kind
        if kind == STOP:
            return next((m for m in sorted(seen) if m != "free"), "free")
        return internal(el, HOLD[kind]) if kind in HOLD else sorted(seen)[0]

    def _resolve(self, cfg, y, modes, t, x, trigger=None, forced=None, record=True, keep=()):
        """Change modes at instant t until no guard fires; the restarts keep E·x of the
        unknowns `x` just before t. `trigger` (element, mode): the event located there;
        `forced` {element: mode}: the switches' changes at a breakpoint, applied first.
        `keep`: elements whose mode stays (those `initial: state(E)` gives, at t = 0).
        Of several guards that fire at once the first whose configuration is solvable is
        taken (at a zero crossing of a bridge's source, turning one diode on before its
        partner turns off would put the source in a loop). Returns (cfg, y, modes)."""
        before = dict(modes)
        modes = dict(modes)
        if forced:
            for name, mode in forced.items():
                modes[name] = mode
                self._count(name, t)
            cfg = self.configs.get(modes, t)
            y = cfg.restart(x, t)
        seen = {name: {m} for name, m in modes.items()}
        held: set = set(keep)
        for step in range(4 * len(self.els) + 4):
            cands = self.sampler.firing(cfg, y, t, held)
            if step == 0 and trigger is not None:
                cands = [trigger] + [c for c in cands if c != trigger]
            if not cands:
                break
            error = None
            # each firing guard alone, then with one guard that is at zero (and not rising)
            # changing with it: two diodes of a bridge that trade places at a zero crossing
            zeros = self.sampler.firing(cfg, y, t, held, zero=True)
            tries = [[c] for c in cands] + [[c, z] for c in cands for z in zeros if z[0] != c[0]]
            for changes in tries:
                new, holds = dict(modes), []
                for name, target in changes:
                    hold = target in seen[name]      # back to a mode it left at this instant
                    new[name] = self._held_mode(name, seen[name]) if hold else target
                    holds.append(hold)
                try:
                    nxt = self.configs.get(new, t)
                except SimulationError as exc:
                    error = error or exc
                    continue
                break
            else:
                raise error
            modes = new
            for (name, target), hold in zip(changes, holds):
                if hold:
                    held.add(name)
                else:
                    seen[name].add(target)
                if record:
                    self._count(name, t)
            cfg = nxt
            y = cfg.first() if not record and t == 0.0 else cfg.restart(x, t)
        else:
            names = sorted(n for n in modes if modes[n] != before[n]) or sorted(modes)
            raise SimulationError(f"the switched element(s) {', '.join(names)} keep switching at"
                                  f" t = {t:.9g} s: no mode admits the solution there")
        self.held = (t, held - set(keep))
        if record:
            for el in self.els:
                a, b = word(before[el.name]), word(modes[el.name])
                if a != b:
                    self.events.append({"t": float(t), "element": el.name, "from": a, "to": b})
        return cfg, y, modes

    def _count(self, name, t):
        """Count one mode change; past the budget, the chattering element is named."""
        self.changes[name] += 1
        if sum(self.changes.values()) > self.budget:
            worst, n = self.changes.most_common(1)[0]
            raise SimulationError(
                f"{worst} chatters: {n} mode changes by t = {t:.6g} s, and the run may have at"
                f" most {MAX_RATE:.0e} per second of simulated time ({int(self.budget)} in a run"
                f" of {self.tr.stop:g} s)",
                hint="a switched element that keeps switching: damping (b), a finite r_off or"
                     " r_on, or a smooth law (B1) in its place")

    # ------------------------------------------------------------------ the run
    def run(self, grid, t_stop, rtol, atol=None):
        """Probe values on `grid` (sorted, snapped onto the breakpoints)."""
        self.grid = np.asarray(grid, float)
        self.rtol, self.atol, self.t_stop = rtol, atol, t_stop
        self.configs.shared.update(t_stop=t_stop, step=self.tr.step, rtol=rtol, atol=atol)
        cfg, y, modes = self._start()
        self.out = np.full((cfg.n_probes, self.grid.size), np.nan)
        waves = list(cfg.system.inputs) + [el.waveform for el in self.switches]
        ends = Inputs(waves).iter_breakpoints(t_stop) if waves else iter(())
        t = 0.0
        for b in itertools.chain(ends, [t_stop]):
            last = b == t_stop
            while True:
                t, y, fire = self._advance(cfg, y, t, b, last)
                if fire is None:
                    break
                if self.held[0] == t and fire[0] in self.held[1]:
                    raise SimulationError(
                        f"{fire[0]} chatters at t = {t:.9g} s: held in its mode"
                        f" {word(cfg.modes[fire[0]])}, it would leave it again at once",
                        hint="no mode of it admits the solution there: a finite r_on or r_off,"
                             " damping, or a smooth law (B1) in its place")
                x = cfg.x_of(y, t)
                cfg, y, modes = self._resolve(cfg, y, modes, t, x, trigger=fire)
            if last:
                break
            y = cfg.jump(y, b)
            x = cfg.x_of(y, b)
            forced = {el.name: self._switch_mode(el, b) for el in self.switches
                      if self._switch_mode(el, b) != modes[el.name]}
            cfg, y, modes = self._resolve(cfg, y, modes, b, x, forced=forced)
        self.events.sort(key=lambda e: e["t"])
        self.last_modes = modes
        built = [c for c in self.configs.cache.values() if not isinstance(c, Exception)]
        n = len(built)
        floor = max(c.floor for c in built)
        self.used = (f"{built[0].label if built else 'exponential'}, switched: {n} mode configuration{'s' * (n != 1)},"
                     f" {len(self.events)} event{'s' * (len(self.events) != 1)} located")
        if floor:
            self.used += f" (at the rounding floor, about {floor:.1g} of the peaks)"
        return self.out

    def _advance(self, cfg, y, t, b, last):
        """Integrate from t towards the breakpoint b in `cfg`, recording the output times
        before the first event; (t, y, fire) at that event, or (b, y(b), None)."""
        if not hasattr(cfg, "spacing"):
            cfg.spacing = spacing(cfg, self.tr.step, self.t_stop,
                                  [el.waveform for el in self.switches])
        h, h0 = cfg.spacing
        while True:
            ks = knots(t, b, h, h0, self.grid, CHUNK)
            h0 = h
            if ks.size < 2:
                self._record(cfg, y[:, None], ks, t, b, last)
                return b, y, None
            Y = cfg.segment(y, ks, self.rtol, self.atol)
            m = cfg.last_m
            G, dG = self.sampler.series(cfg, Y, ks)
            G[:, 0] = np.minimum(G[:, 0], 0.0)     # resolved at the start: none fires there
            funcs = self.sampler.funcs(cfg, Y, ks, m)
            ev = first_event(cfg, Y, ks, G, dG, funcs, XTOL * self.t_stop)
            if ev is not None and float(ks[ev[1]]) + ev[0] >= self.t_stop:
                ev = None                       # a change at stop itself changes no result
            if ev is not None:
                tau, i, j = ev
                te = float(ks[i]) + tau
                self._record(cfg, Y, ks, t, te, False)
                return te, cfg.evaluate(Y[:, i], float(ks[i]), tau, m), self.sampler.fire_of(cfg, j)
            end = float(ks[-1])
            if self.progress:
                self.progress(end)
            self._record(cfg, Y, ks, t, end, last and end >= b)
            t, y = end, Y[:, -1]
            if t >= b:
                return b, y, None

    def _record(self, cfg, Y, ks, a, b, closed):
        """The output times in [a, b) ([a, b] when `closed`) from the states at the knots."""
        g = self.grid
        lo = int(np.searchsorted(g, a, "left"))
        hi = int(np.searchsorted(g, b, "right" if closed else "left"))
        if hi <= lo:
            return
        te = g[lo:hi]
        pos = np.searchsorted(ks, te)
        pos = np.minimum(pos, ks.size - 1)
        if not np.all(ks[pos] == te):
            raise SimulationError("internal: an output time is not a detection knot")
        self.out[:, lo:hi] = cfg.probe_values(Y[:, pos], te)


def start_modes(net, tr):
    """(configuration, modes in the contract's words) the transient `tr` of `net` starts in: given by `initial:
    state(E)`, else from the initial values, then resolved at t = 0 (what `netsim check`
    counts the states of)."""
    run = SwitchedRun(net, tr)
    run.configs.shared.update(t_stop=tr.stop, step=getattr(tr, "step", tr.stop / 1000),
                              rtol=getattr(tr, "rtol", 1e-6), atol=getattr(tr, "atol", None))
    cfg, _, _ = run._start()
    return cfg, dict(run.initial_modes)


def simulate_switched(net, tr, probes=None, progress=None):
    """`engine.transient.simulate_transient` for a network with switched elements: the
    TransientResult with `events` and `initial_modes`; `method` says what ran."""
    import time as _time

    from ...errors import InputError
    from ...model.results import TransientResult

    from ..topology import check

    t0 = _time.perf_counter()
    check(net)                  # floating nodes, loops of across sources, cut-sets: named
    if tr.method != "auto":
        raise InputError(f"method {tr.method} cannot integrate switched elements (B2): netsim"
                         " integrates each mode exactly and locates the events itself",
                         tr.pos or net.where(), "use method auto")
    run = SwitchedRun(net, tr, probes, progress)
    grid = tr.grid()
    waves = [w for w in (getattr(el, "waveform", None) for el in net.elements.values()) if w]
    at = Inputs(waves).snap(grid, tr.stop) if waves else np.asarray(grid, float)
    values_ = run.run(at, tr.stop, tr.rtol, tr.atol)
    if not np.all(np.isfinite(values_)):
        raise SimulationError("the solution is not finite (the network is unstable)")
    prs = run.configs.get(run.last_modes, tr.stop).system.probes
    return TransientResult(net.name, net.title, grid, [p.text for p in prs], [p.unit for p in prs],
                           values_, method=run.used, seconds=_time.perf_counter() - t0,
                           events=run.events, initial_modes=run.initial_modes)

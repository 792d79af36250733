"""Transient analysis: which integrator runs (the method table), and the run itself.

Every integrator (netsim.engine.integrators, one module per method) integrates between the
sources' breakpoints, applies the jump the inputs cause there and restarts (the loop of
integrators.segments); each keeps the promise made to the user: each probe's error of the
order of `rtol` × its peak. This module says which one a netlist's `method` means, what
`auto` picks and why (`METHODS`, `choose`), and refuses runs of too many segments before
anything is generated.
"""
from __future__ import annotations

import time as _time

import numpy as np

from ..errors import InputError, SimulationError
from .signals import Inputs, prepare

# the method table: a netlist's `method` -> (integrator module, its scheme)
METHODS = {
    "dop853": ("ode", "DOP853"),       # scipy's solve_ivp on the reduced ODE
    "radau": ("ode", "Radau"),
    "bdf": ("ode", "BDF"),
    "lsoda": ("ode", "LSODA"),
    "radau5": ("sparse", "radau"),     # sparse Radau IIA on E·ẋ + G·x = B·u (index-1 only)
    "trapezoid": ("sparse", "trapezoid"),
    "exponential": ("expo", None),     # `auto` only: exact but for the forcing's quadrature
}
# what `auto` picks, in this order (`choose`):
SPARSE_MIN = 400        # 1. more unknowns than this, index 1, no impulse: radau5 before any
                        #    reduction (the reduction's dense SVDs grow as n³)
                        # 2. nothing moves after the reduction: dop853 (nothing to integrate)
MAX_EXPO_STATES = 150   # 3. up to this many states: exponential (stiffness costs nothing; beyond,
                        #    the block exponential costs more than an ODE solver)
                        # 4. index 1, no impulse: radau5 (scipy's DOP853 on the reduced ODE missed
                        #    rtol 1e-4 by 26x on a 100-mass chain, taking 12x as long)
                        # 5. else scipy's Radau if stiff (|λ|max·t_stop > ode.STIFF), else DOP853


MAX_SEGMENTS = 10 ** 7   # smooth stretches between breakpoints a run may have (each about 1 ms)
MANY_SEGMENTS = 10 ** 5  # `netsim check` says how many above this


def segment_count(net, t_stop):
    """(segments, [(breakpoints, element), ...] most first): the smooth stretches between
    source breakpoints a run of `net` to `t_stop` has, counted without generating them
    (about, for very many; sources whose breakpoints coincide are merged when the sum
    passes MAX_SEGMENTS)."""
    srcs = [(el.waveform.count_breakpoints(t_stop), el) for el in net.elements.values()
            if getattr(el, "waveform", None) is not None]
    srcs.sort(key=lambda p: -p[0])
    total = sum(c for c, _ in srcs)
    if total > MAX_SEGMENTS and len(srcs) > 1:   # several sources: their union counts
        if srcs[0][0] > MAX_SEGMENTS:
            total = srcs[0][0]                   # at least the largest's
        else:                                    # counted, up to the bound
            total = 0
            for _ in Inputs([el.waveform for _, el in srcs]).iter_breakpoints(t_stop):
                total += 1
                if total > MAX_SEGMENTS:
                    break
    return total + 1, srcs


def _count(n) -> str:
    """A count as people read it: 100,001 or 6.67e+11."""
    return f"{n:,}" if n < 10 ** 9 else f"{n:.3g}"


def refuse_many_segments(net, t_stop):
    """segment_count(), or an InputError at the waveform with the most breakpoints when the
    run would have more than MAX_SEGMENTS segments (refused before anything is generated)."""
    n, srcs = segment_count(net, t_stop)
    if n > MAX_SEGMENTS:
        c, el = srcs[0]
        raise InputError(f"{el.name}'s waveform has about {_count(c)} breakpoints before stop ="
                         f" {t_stop:g} s: the run would integrate {_count(n)} smooth segments one"
                         f" by one, more than the {_count(MAX_SEGMENTS)} netsim allows",
                         net.where_element(el, "waveform"), "a larger period or a shorter stop")
    return n, srcs


def _sparse_allowed(net, system, method, t_stop) -> bool:
    """May the sparse stepper run this network? Only an index-1 one, and not where an input
    carries a Dirac impulse (a displacement that jumps): only the reduced ODE applies those
    exactly (reduce.jump). An explicit radau5 or trapezoid that may not is an InputError."""
    from .topology import index_one

    if method == "auto":
        return index_one(net) and not Inputs(system.inputs).has_impulses(t_stop)
    if not index_one(net):
        raise InputError(f"method {method} needs an index-1 network: here an across source"
                         " meets an A-kind element, a through source a T-kind one, or couplers"
                         " tie stores together (two inertias on a gear)", net.where(),
                         "use method auto")
    if Inputs(system.inputs).has_impulses(t_stop):
        raise InputError(f"method {method} cannot apply the impulse of a source whose"
                         " waveform jumps while its derivative drives the network (a"
                         " displacement step)", net.where(), "use method auto")
    return True


def choose(net, prep, method, t_stop) -> tuple:
    """Which integrator runs: the asked method, or `auto`'s pick (the rules by `SPARSE_MIN`
    and `MAX_EXPO_STATES`).

    Parameters
    ----------
    net : Network
    prep : signals.Prepared
        The assembled network; reduced here unless the sparse stepper runs.
    method : str
        The netlist's `method` ("auto" or a key of `METHODS`).
    t_stop : float
        The end of the run (impulses are looked for before it).

    Returns
    -------
    (str, str or None)
        An entry of `METHODS`: the integrator module ("ode", "expo", "sparse") and its
        scheme (scipy's method name, "auto" for scipy by stiffness, the sparse scheme).

    Raises
    ------
    InputError
        radau5 or trapezoid asked for a network they cannot integrate.
    """
    system = prep.system
    if method != "auto" and METHODS[method][0] == "sparse":
        _sparse_allowed(net, system, method, t_stop)
        return METHODS[method]
    if method == "auto" and system.n > SPARSE_MIN and _sparse_allowed(net, system, method, t_stop):
        return METHODS["radau5"]
    r = prep.reduced().red.A.shape[0]
    if method != "auto":
        return METHODS[method]
    if r == 0:
        return METHODS["dop853"]
    if r <= MAX_EXPO_STATES:
        return METHODS["exponential"]
    if _sparse_allowed(net, system, method, t_stop):
        return METHODS["radau5"]
    return ("ode", "auto")


def integrator(net, prep, method, t_stop, progress=None):
    """The integrator object `choose` names, ready to `run(grid, t_stop, rtol, atol)`; its
    `used` says the method for the result."""
    if prep.system.laws is not None:        # laws (B1): Newton on the sparse stages
        return _law_stepper(net, prep, method, t_stop, progress)
    kind, scheme = choose(net, prep, method, t_stop)
    if kind == "sparse":
        from .integrators.sparse import Stepper

        return Stepper(prep.system, progress, scheme)
    from .integrators.ode import Integrator

    ode = Integrator(prep.system, prep.red, scheme or "auto", progress, prep.probe_map)
    if kind == "expo":
        from .integrators.expo import Exponential

        return Exponential(ode)
    return ode


def _law_stepper(net, prep, method, t_stop, progress):
    """The integrator of a network with laws: Radau IIA with simplified Newton on the sparse
    descriptor system (integrators.newton), for index-1 networks; `auto` and radau5 take it,
    the other methods are refused."""
    from .integrators.newton import LawStepper
    from .topology import index_one

    if method not in ("auto", "radau5"):
        raise InputError(f"method {method} cannot integrate a network with laws (extension B1)",
                         net.where(), "use method auto")
    if not index_one(net) or Inputs(prep.system.inputs).has_impulses(t_stop):
        raise InputError("netsim integrates a network with laws only where it is index 1: here"
                         " an across source meets an A-kind element, a through source a T-kind"
                         " one, couplers tie stores together, or a displacement step drives it",
                         net.where(), "put a through store or a dissipator between the"
                                      " source and the store, or smooth the step")
    return LawStepper(prep.system, progress)


def simulate_transient(net, tr, probes=None, progress=None):
    """Run one transient analysis of a network.

    Parameters
    ----------
    net : Network
    tr : analyses.Transient
        The analysis: output grid, rtol/atol, method, initial values.
    probes : list of Probe, optional
        What to record (default: the netlist's probes).
    progress : callable, optional
        Called now and then with the time reached.

    Returns
    -------
    results.TransientResult
        The probes on the output grid; `method` says which integrator ran.
    """
    from ..model.results import TransientResult

    t0 = _time.perf_counter()
    refuse_many_segments(net, tr.stop)
    from .switched import has_switched

    if has_switched(net):                   # switched elements (B2): exact per mode, events located
        from .switched.run import simulate_switched

        return simulate_switched(net, tr, probes, progress)
    prep = prepare(net, probes, tr.initial, reduce=False)
    system = prep.system
    if getattr(tr, "equilibrium", False):   # B3: start from the operating point
        from .static_modes import start_at_equilibrium

        start_at_equilibrium(net, system, tr.initial)
    grid = tr.grid()
    # a sample within ulps of a breakpoint is evaluated just after it (right-continuity),
    # while its time keeps its exact decimal value
    at = Inputs(system.inputs).snap(grid, tr.stop)
    integ = integrator(net, prep, tr.method, tr.stop, progress)
    values = integ.run(at, tr.stop, tr.rtol, tr.atol)
    if not np.all(np.isfinite(values)):
        raise SimulationError("the solution is not finite (the network is unstable or the solver diverged)")
    probes = system.probes
    return TransientResult(net.name, net.title, grid, [p.text for p in probes],
                           [p.unit for p in probes], values, method=integ.used,
                           seconds=_time.perf_counter() - t0)


def simulate(net, analysis=None, probes=None, progress=None):
    """The netlist's own transient analysis (or `analysis`), with probes given as text.

    What `netsim.simulate` (the README's) and the studies run. Parameters as
    `netsim.simulate`: `analysis` defaults to the netlist's `transient` (an InputError at the
    netlist when it has none), `probes` are probe texts resolved against the network.
    """
    from ..model.analyses import resolve_probe

    tr = analysis if analysis is not None else net.analyses.get("transient")
    if tr is None:
        raise InputError("the netlist has no transient analysis", net.where(),
                         "add analyses: {transient: {stop: 1 s, step: 1 ms}}")
    prs = None if probes is None else [resolve_probe(net, p, net.where()) for p in probes]
    return simulate_transient(net, tr, prs, progress)

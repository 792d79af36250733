"""netsim: acausal mechanical and electrical networks from YAML netlists, by modified nodal analysis.

The public API, used by the command line and meant for scripts and notebooks::

    import netsim
    net = netsim.load("netlists/rail2dof_mech.yaml", overrides={"b1": "45 N*s/m"})
    res = netsim.simulate(net)          # the netlist's transient analysis
    res["v(body)"], res.unit("v(body)"), res.t
    res.to_csv("results/rail.csv"); netsim.plot(res, "results/rail.png")
"""
from __future__ import annotations

__version__ = "0.1.0"

__all__ = ["load", "loads", "simulate", "plot", "InputError", "SimulationError", "__version__"]

from .errors import InputError, SimulationError  # noqa: E402  (light: no numpy)


def load(source, overrides=None, probes=None, *, base=None, confine=None):
    """Load and validate a netlist from a path (or YAML text); see `netsim.model.netlist.load`
    (`confine=FOLDER`: every file the netlist names must lie inside FOLDER)."""
    from .model.netlist import load as _load

    return _load(source, overrides=overrides, probes=probes, base=base, confine=confine)


def loads(text, file="<string>", overrides=None, probes=None, *, base=None, confine=None):
    """Load and validate a netlist from YAML text (`base`: the folder its file names are
    relative to; `confine`: the folder they must lie in)."""
    from .model.netlist import loads as _loads

    return _loads(text, file=file, overrides=overrides, probes=probes, base=base, confine=confine)


def simulate(net, analysis=None, probes=None, progress=None):
    """Run a transient analysis of a loaded network and return a `TransientResult`.

    Parameters
    ----------
    net : Network
        From `load` or `loads`.
    analysis : netsim.model.analyses.Transient, optional
        Default: the netlist's own `transient` analysis.
    probes : list of str, optional
        Probe texts to record instead of the netlist's.
    progress : callable, optional
        Called now and then with the simulated time reached (s).
    """
    from .engine.transient import simulate as _simulate

    return _simulate(net, analysis, probes, progress)


def plot(res, path):
    """Write the PNG of a transient result (one panel per probe)."""
    from .report.plotting import plot_transient

    return plot_transient(res, path)

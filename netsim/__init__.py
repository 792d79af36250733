"""netsim: acausal mechanical and electrical networks from YAML netlists, by modified nodal analysis.

The public API, used by the command line and meant for scripts and notebooks::

    import netsim
    net = netsim.load("netlists/rail2dof_mech.yaml", overrides={"b1": "45 N*s/m"})
    res = netsim.simulate(net)          # the netlist's transient analysis
    res["v(body)"], res.unit("v(body)"), res.t
    res.to_csv("results/rail.csv"); netsim.plot(res, "results/rail.png")
    sys = netsim.to_statespace(net, outputs=["v(body)"])   # scipy.signal.StateSpace
"""
from __future__ import annotations

__version__ = "0.1.0"

__all__ = ["load", "loads", "simulate", "plot", "transfer_function", "to_statespace", "to_control", "InputError",
           "SimulationError", "__version__"]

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


def to_statespace(net, input=None, outputs=None, *, input_as="drive", derivative=0, minimal=False):
    """The network as a ``scipy.signal.StateSpace`` from its exact reduction.

    Parameters
    ----------
    net : Network
        From `load` or `loads`.
    input : str or list of str, optional
        The source(s) driving it (default: the only source); each input is the source's
        drive, as for `netsim tf` (a displacement_source's velocity).
    outputs : str or list of str, optional
        Probe texts (default: the netlist's probes).
    input_as : {"drive", "waveform"}
        "waveform": the source's own waveform quantity (a displacement) is the input.
    derivative : int
        Take that time derivative of the input instead (for outputs that follow the input's
        rate, which have no state-space form otherwise).
    minimal : bool
        Keep only the controllable and observable states.

    See `netsim.analysis.statespace.state_space` for the model with names, units and the
    transient's start state.
    """
    from .analysis.statespace import to_statespace as _to

    return _to(net, input, outputs, input_as=input_as, derivative=derivative, minimal=minimal)


def transfer_function(net, input=None, output=None, *, input_as="drive"):
    """The exact transfer function G(s) from a source to a probe, as ``netsim tf`` prints it:
    numerator and denominator (``.num``, ``.den``), ``.poles``, ``.zeros``, ``.dc_gain``, and
    its Bode plot and LaTeX form in Jupyter.

    Parameters
    ----------
    net : Network
        From `load` or `loads` (a network with laws or switched elements is linearised at its
        operating point first).
    input : str, optional
        The source element's name (default: the only source); its drive is the input (a
        displacement_source's velocity), or with ``input_as="waveform"`` its own quantity.
    output : str, optional
        A probe such as ``"v(body)"`` (default: the netlist's first probe).
    """
    from .analysis.transfer import transfer_function as _tf

    return _tf(net, input, output, input_as=input_as)


def to_control(net, input=None, outputs=None, *, form="ss", input_as="drive", derivative=0,
               minimal=False):
    """The network as a python-control ``StateSpace`` (``form="ss"``) or ``TransferFunction``
    (``form="tf"``), inputs named by their sources and outputs by their probes; parameters as
    `to_statespace`. Needs python-control (``pip install 'netsim[control]'``)."""
    from .analysis.statespace import to_control as _to

    return _to(net, input, outputs, form=form, input_as=input_as, derivative=derivative,
               minimal=minimal)


def _notebook_display() -> None:
    """Rich display in Jupyter/IPython (`netsim.notebook`): registered when a shell is running;
    the check costs nothing elsewhere (IPython is not imported for it)."""
    import sys

    if "IPython" in sys.modules:
        from .notebook import activate

        activate()


_notebook_display()

"""A network as a linear state-space system ``ẋ = A·x + B·v``, ``y = C·x + D·v``, from the exact
reduction: for scipy (`StateSpaceModel.to_scipy`) and python-control (`to_control`).

The reduction (`netsim.engine.reduce`) gives ``ẏ = A·y + Σ_k B_k·u⁽ᵏ⁾`` and the probes
``P_y·y + Σ_k P_k·u⁽ᵏ⁾`` (`netsim.engine.signals.ProbeMap`), where u is each source's *drive*,
as for `netsim tf` (`netsim.analysis.drive`: a displacement_source counts as the velocity it
imposes). A state-space model takes no input derivatives, so they are removed exactly:

- in the state equation, by the change of state ``x = y − Σ_{k≥1} M_k·v⁽ᵏ⁻¹⁾`` with
  ``M_K = B_K``, ``M_k = B_k + A·M_{k+1}``: then ``ẋ = A·x + (B_0 + A·M_1)·v``;
- in the outputs they then read ``D_k + C·M_{k+1}`` per order k ≥ 1. Where that is not 0 the
  output follows the input's rate (the force a velocity source spends on a mass, m·dv/dt): the
  transfer function is improper and has no state-space form. That is refused, naming the
  output and the order; ``derivative=N`` takes the drive's N-th derivative as the input
  instead (the drive and its lower derivatives then become states, an integrator chain),
  which is proper again.

``input_as="waveform"`` makes the input the source's own waveform quantity (the displacement
Y of a displacement_source), as `netsim tf --input-as waveform` does. The state `x0` is the
transient's consistent start in the model's coordinates, so ``forced_response(sys, t,
model.input_signal(t), x0)`` reproduces `netsim run` (inputs that jump carry impulses there,
which sampled inputs do not).

``minimal=True`` keeps only the controllable and observable part
(`netsim.analysis.realization`: an orthogonal staircase, Kalman's decomposition, on the
balanced system): the poles left are those of the transfer functions; `without_modes` drops
chosen modes (the near pole-zero pairs `netsim tf` cancels).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError, MissingDependency, Pos
from .drive import drive_label, output_probe, pick_source
from .realization import drop_modes, dynamic_size, fastest, minimal_realization

PROPER_TOL = 1e-10     # an output derivative term below this × its terms (and × the proper
                       # part, at the fastest pole) is rounding of 0


@dataclass
class StateSpaceModel:
    """ẋ = A·x + B·v, y = C·x + D·v of a network, with the names of v and y.

    Attributes
    ----------
    A, B, C, D : ndarray
        n×n, n×m, p×n, p×m (SI units).
    inputs : list of str
        The source of each input (its element name).
    input_labels, input_units : list of str
        What each input is (``v(rail)``, ``Y``, ``d/dt v(in)``) and its ASCII unit.
    outputs, output_units : list of str
        The probe texts and their units.
    x0 : ndarray or None
        The transient's consistent start (t = 0) in these coordinates; None where a minimal
        realisation dropped a part of it that the outputs see.
    orders : list of int
        Per input, how many times the drive is differentiated to give it (``derivative``,
        less 1 for a displacement source's waveform: −1).
    removed : int
        States removed by the minimal realisation (and `without_modes`).
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    inputs: list
    input_labels: list
    input_units: list
    outputs: list
    output_units: list
    x0: np.ndarray | None = None
    orders: list = field(default_factory=list)
    removed: int = 0
    name: str = ""
    waves: list = field(default_factory=list, repr=False)

    @property
    def order(self) -> int:
        """Number of states."""
        return self.A.shape[0]

    @property
    def poles(self) -> np.ndarray:
        """Eigenvalues of A."""
        return np.linalg.eigvals(self.A) if self.order else np.zeros(0, complex)

    def input_signal(self, t) -> np.ndarray:
        """The inputs v(t) at times t (m × len(t)), exact (the waveforms' own derivatives)."""
        t = np.atleast_1d(np.asarray(t, float))
        return np.array([np.broadcast_to(_wave(w, t, q), t.shape) for w, q in
                         zip(self.waves, self.orders)], float).reshape(len(self.waves), t.size)

    def to_scipy(self):
        """A ``scipy.signal.StateSpace``."""
        from scipy import signal

        return signal.StateSpace(self.A, self.B, self.C, self.D)

    def to_control(self, form: str = "ss"):
        """A python-control ``StateSpace`` (form "ss") or ``TransferFunction`` ("tf"), its
        inputs and outputs named; MissingDependency (exit 2) without python-control."""
        if form not in ("ss", "tf"):
            raise InputError(f"form must be 'ss' or 'tf', not {form!r}")
        control = _control()
        names = {"inputs": list(self.inputs), "outputs": list(self.outputs)}
        ss = control.ss(self.A, self.B, self.C, self.D, name=self.name or None, **names)
        return ss if form == "ss" else control.ss2tf(ss, name=self.name or None, **names)

    def to_dict(self) -> dict:
        """{"A", "B", "C", "D"} as lists of rows (JSON-ready)."""
        rows = lambda M: [[float(v) + 0.0 for v in r] for r in M]  # noqa: E731
        return {"A": rows(self.A), "B": rows(self.B), "C": rows(self.C), "D": rows(self.D)}


def _wave(w, t, q):
    """The q-th derivative of a drive w at t; q < 0 (a waveform input) reads the waveform a
    derived drive is made of (`Derived`: gain × base⁽ᵈ⁾), base⁽ᵈ⁺ᵠ⁾."""
    if q >= 0:
        return w(t, q, False)
    return w.gain * np.asarray(w.base(t, q + w.derivative, False), float)


def _control():
    try:
        import control
    except ImportError:
        raise MissingDependency("python-control systems (netsim.to_control) need control, which"
                                " is not installed or cannot be imported", None,
                                "pip install 'netsim[control]'") from None
    return control


def state_space(net, input=None, outputs=None, *, input_as: str = "drive", derivative: int = 0,
                minimal: bool = False, pos: Pos | None = None) -> StateSpaceModel:
    """The exact state-space model of a network from its sources to its probes.

    Parameters
    ----------
    net : Network
        From `netsim.load`.
    input : str or list of str, optional
        Source name(s); default: the network's only source (as `netsim tf`); ``[]``: no
        input (the free response from `x0`, e.g. for ``initial_response``).
    outputs : str or list of str, optional
        Probe text(s) such as ``"v(body)"``; default: the netlist's probes.
    input_as : {"drive", "waveform"}
        What each input is, as in `netsim.analysis.transfer.transfer_function`.
    derivative : int
        Take that time derivative of it as the input instead (for an output that follows
        the input's rate: see the module docstring).
    minimal : bool
        Keep only the controllable and observable states.
    pos : Pos, optional
        Where `input`/`outputs` were written, for error messages.

    Raises
    ------
    InputError
        An unknown source or probe, or an output that follows the input's derivative.
    """
    if input_as not in ("drive", "waveform"):
        raise InputError(f"input_as must be 'drive' or 'waveform', not {input_as!r}", pos)
    if isinstance(derivative, bool) or not isinstance(derivative, int) or derivative < 0:
        raise InputError(f"derivative must be a whole number >= 0, not {derivative!r}", pos)
    from .linearise import linearise_for

    lin = linearise_for(net, None, pos)     # laws, switched elements: at the operating point
    if lin is not None:
        net = lin.net
    names = [input] if input is None or isinstance(input, str) else list(input)
    picked = [pick_source(net, nm, pos) for nm in names]
    if len({j for _, j in picked}) < len(picked):
        raise InputError(f"a source is named twice in the inputs ({', '.join(names)})", pos)
    outs = [None] if outputs is None else [outputs] if isinstance(outputs, str) else list(outputs)
    probes = list(net.probes) if outputs is None and net.probes else \
        [output_probe(net, o, pos, picked[0][0] if picked else None) for o in outs]
    from ..engine.signals import prepare

    tr = net.analyses.get("transient")
    initial = tr.initial if tr is not None and hasattr(tr, "initial") else ()
    prep = prepare(net, probes, initial)
    if lin is None and getattr(tr, "equilibrium", False):   # starts where `netsim run` starts
        from ..engine.static_modes import start_at_equilibrium

        start_at_equilibrium(net, prep.system, initial)
    cols = [j for _, j in picked]
    orders = [derivative - (src.etype.derivative if input_as == "waveform" else 0)
              for src, _ in picked]
    waves = [prep.system.inputs[j] for j in cols]
    A, Bs, C, Ds, nz = _augment(prep.red.A, prep.red.Bk, prep.probe_map, cols, orders)
    B, D, Ms, rest = proper_form(A, Bs, C, Ds)
    labels = [_label(net, src, input_as, derivative) for src, _ in picked]
    labels, units = [lab for lab, _ in labels], [u for _, u in labels]
    if rest:
        raise _improper(rest, probes, [f"{lab} (source {src.name})" for lab, (src, _) in
                                       zip(labels, picked)], derivative, pos)
    x0 = _start(prep, Ms, nz, waves, orders)
    model = StateSpaceModel(A, B, C, D, [src.name for src, _ in picked], list(labels), list(units),
                            [p.text for p in probes], [p.unit for p in probes], x0, orders,
                            name=net.name, waves=waves)
    return _minimal(model) if minimal else model


def _label(net, src, input_as, derivative):
    """(label, ASCII unit) of one input: the drive or waveform, differentiated `derivative` times."""
    label, unit = drive_label(net, src)
    if input_as == "waveform" and src.etype.derivative:
        label, unit = src.name, src.etype.unit
    if derivative:
        sup = "" if derivative == 1 else str(derivative)
        label, unit = f"d{sup}/dt{sup} {label}", f"({unit})/s" + (f"^{sup}" if sup else "")
    return label, unit


def _augment(A, Bk, pm, cols, orders):
    """The ODE and probes in terms of the inputs v_j = u_j⁽ⁿʲ⁾ (n_j = orders[j]).

    u_j⁽ᵏ⁾ = v_j⁽ᵏ⁻ⁿʲ⁾: a term of order k − n_j ≥ 0 is a derivative of v (B_m, D_m), one of
    order < 0 an integral of v, a state of the integrator chain z_{j,i} = v_j⁽⁻ⁱ⁾ (ż_{j,1} =
    v_j, ż_{j,i} = z_{j,i−1}), appended after y. Returns (A, [B_m], C, [D_m], chain) with
    chain = [(j, i)] for the appended states.
    """
    r, m = A.shape[0], len(cols)
    chain = [(j, i) for j, n in enumerate(orders) for i in range(1, n + 1)]
    N = r + len(chain)
    Pk = dict(pm.Pk)
    p = pm.Py.shape[0]
    K = max(0, max(len(Bk) - 1, max(Pk, default=0)) - min(orders, default=0))   # highest v⁽ᵐ⁾
    Bs = [np.zeros((N, m)) for _ in range(K + 1)]
    Ds = [np.zeros((p, m)) for _ in range(K + 1)]
    Aa = np.zeros((N, N))
    Aa[:r, :r] = A
    C = np.zeros((p, N))
    C[:, :r] = pm.Py
    for jj, (col, n) in enumerate(zip(cols, orders)):
        for k, Bmat in enumerate(Bk):
            if k - n >= 0:
                Bs[k - n][:r, jj] += Bmat[:r, col]
        for k, P in Pk.items():
            if k - n >= 0:
                Ds[k - n][:, jj] += P[:, col]
    for s, (jj, i) in enumerate(chain):
        col, n, row = cols[jj], orders[jj], r + s
        k = n - i                               # u⁽ᵏ⁾ = z_{j,i}
        if k < len(Bk):
            Aa[:r, row] += Bk[k][:r, col]
        if k in Pk:
            C[:, row] += Pk[k][:, col]
        if i == 1:
            Bs[0][row, jj] = 1.0                 # ż_{j,1} = v_j
        else:
            Aa[row, row - 1] = 1.0               # ż_{j,i} = z_{j,i−1}
    return Aa, Bs, C, Ds, chain


def proper_form(A, Bs, C, Ds):
    """Remove input derivatives from ẏ = A·y + Σ B_k v⁽ᵏ⁾, out = C·y + Σ D_k v⁽ᵏ⁾.

    With x = y − Σ_{k≥1} M_k v⁽ᵏ⁻¹⁾, M_K = B_K, M_k = B_k + A·M_{k+1}: ẋ = A·x + B·v with
    B = B_0 + A·M_1, and out = C·x + D·v + Σ_{k≥1} (D_k + C·M_{k+1})·v⁽ᵏ⁾, D = D_0 + C·M_1.

    Returns
    -------
    (B, D, Ms, rest)
        Ms = [M_1, ..., M_K] (x = y − Σ M_k v⁽ᵏ⁻¹⁾); `rest` = {k: matrix} of the output terms
        on v⁽ᵏ⁾, k ≥ 1, that are not rounding of 0 (empty for a proper system).
    """
    K = max(len(Bs), len(Ds)) - 1
    n, m = Bs[0].shape
    Bs = Bs + [np.zeros((n, m))] * (K + 1 - len(Bs))
    Ds = Ds + [np.zeros_like(Ds[0])] * (K + 1 - len(Ds))
    Ms = [np.zeros((n, m)) for _ in range(K + 2)]         # Ms[k] = M_k, Ms[K+1] = 0
    Mabs = [np.zeros((n, m)) for _ in range(K + 2)]       # the sizes of their terms
    for k in range(K, 0, -1):
        Ms[k] = Bs[k] + A @ Ms[k + 1]
        Mabs[k] = np.abs(Bs[k]) + np.abs(A) @ Mabs[k + 1]
    B, D = Bs[0] + A @ Ms[1], Ds[0] + C @ Ms[1]
    # the time scale: the fastest pole; a derivative term is judged at it against the proper
    # part's size there (rounding of an exact 0 in B_k is ~1e-16 of B_0/wᵏ)
    w = fastest(A)
    g0 = np.abs(D) + dynamic_size(A, B, C, w)
    rest = {}
    for k in range(1, K + 1):
        Dk = Ds[k] + C @ Ms[k + 1]
        size = np.abs(Ds[k]) + np.abs(C) @ Mabs[k + 1]
        ref = np.maximum(size, g0 / w ** k) if w > 0 else size
        big = np.abs(Dk) > PROPER_TOL * np.maximum(ref, 1e-300)
        if big.any():
            rest[k] = np.where(big, Dk, 0.0)
    return B, D, Ms[1:K + 1], rest


def _improper(rest, probes, labels, derivative, pos):
    """The InputError for outputs that follow an input's derivative."""
    k = max(rest)
    rows = sorted({int(i) for M in rest.values() for i in np.flatnonzero(np.any(M != 0, axis=1))})
    cols = sorted({int(j) for M in rest.values() for j in np.flatnonzero(np.any(M != 0, axis=0))})
    which = ", ".join(probes[i].text for i in rows)
    inputs = ", ".join(labels[j] for j in cols)
    return InputError(
        f"{which} follow{'s' if len(rows) == 1 else ''} the {'' if k == 1 else f'{k}th '}time"
        f" derivative of the input {inputs}:"
        " its transfer function is improper and has no state-space form", pos,
        f"take the input's derivative as the input (netsim.to_statespace(..., derivative="
        f"{derivative + k})) or choose another output")


def _start(prep, Ms, chain, waves, orders):
    """The transient's consistent start y0 in the model's coordinates: x = y0 − Σ M_k v⁽ᵏ⁻¹⁾(0),
    then the integrator chain z_{j,i} = u_j⁽ⁿʲ⁻ⁱ⁾(0)."""
    from ..engine.reduce import consistent_start
    from ..engine.signals import Inputs

    red, system = prep.red, prep.system
    need = max(len(red.Wk), len(red.Hk))
    inputs = Inputs(system.inputs)
    y0 = consistent_start(red, system.x0, [inputs.at(0.0, k) for k in range(need)], system.e0)
    r = red.A.shape[0]
    x = np.concatenate([y0, np.zeros(len(chain))]) if r else np.zeros(len(chain))
    for s, (j, i) in enumerate(chain):
        x[r + s] = float(_wave(waves[j], 0.0, orders[j] - i))
    for k, M in enumerate(Ms, start=1):
        v = np.array([float(_wave(w, 0.0, q + k - 1)) for w, q in zip(waves, orders)])
        x = x - M @ v
    return x


# ------------------------------------------------------------------ fewer states

def _restrict(model: StateSpaceModel, T, Ti) -> StateSpaceModel:
    """The model in the coordinates x_new = Ti·x (x = T·x_new); x0 carried over when the part
    of it left out is invisible to the outputs, else None."""
    A, B, C = Ti @ model.A @ T, Ti @ model.B, model.C @ T
    x0 = None
    if model.x0 is not None:
        x0 = Ti @ model.x0
        gone = model.x0 - T @ x0            # the dropped part of the start
        if np.any(gone) and _seen(model.A, model.C, gone):
            x0 = None
    return StateSpaceModel(A, B, C, model.D, model.inputs, model.input_labels, model.input_units,
                           model.outputs, model.output_units, x0, model.orders,
                           model.removed + model.order - A.shape[0], model.name, model.waves)


def _minimal(model: StateSpaceModel) -> StateSpaceModel:
    """The model restricted to its controllable, observable part (`minimal_realization`)."""
    T, Ti = minimal_realization(model.A, model.B, model.C, model.D)
    return model if T.shape[1] == model.order else _restrict(model, T, Ti)


def without_modes(model: StateSpaceModel, poles, rtol: float = 1e-6) -> StateSpaceModel:
    """The model without its modes at `poles` (`realization.drop_modes`): e.g. the pole-zero
    pairs a transfer function cancelled (``TransferFunction.cancelled``), so its matrices
    have exactly the poles `netsim tf` prints."""
    T, Ti = drop_modes(model.A, poles, rtol)
    return model if T.shape[1] == model.order else _restrict(model, T, Ti)


def _seen(A, C, x):
    """Do the outputs see the free response from x (observability matrix applied to x)?"""
    v, size = x.copy(), np.abs(C).sum() * np.abs(x).max()
    for _ in range(A.shape[0]):
        if np.abs(C @ v).max(initial=0.0) > 1e-9 * max(size, 1e-300):
            return True
        v = A @ v
        size = max(size, np.abs(C).sum() * np.abs(v).max())
    return False


def to_statespace(net, input=None, outputs=None, **kw):
    """`state_space(...)` as a ``scipy.signal.StateSpace``."""
    return state_space(net, input, outputs, **kw).to_scipy()


def to_control(net, input=None, outputs=None, *, form: str = "ss", **kw):
    """`state_space(...)` as a python-control ``StateSpace`` or ``TransferFunction`` (form="tf"),
    inputs named by their sources and outputs by their probes."""
    _control()
    return state_space(net, input, outputs, **kw).to_control(form)

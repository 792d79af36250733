"""Natural modes of a network: eigenvalues of the exactly reduced system, the imaginary axis
and s = 0 told apart from rounding, and the static states of spring loops left out.

Rounding moves an undamped pole off the imaginary axis by about ``n·eps·‖A‖·κ`` (κ the
eigenvalue's condition number): a real part below that, or below ``AXIS_TOL``·|λ| (but
never above ``AXIS_CAP``·|λ|, so damping ratios of 1e-7 and more are always kept), is 0.
netsim's element values are positive, so a network of passive elements and couplers (which
are lossless) is passive and such a pole is undamped, never unstable; a controlled source can
make a network active, and only a real part at rounding level is snapped there too.

A loop of T-kind elements through ground (a mass between two walls: two springs from the
mass to ground) keeps the combination Σ ±f/k of its forces constant: a state in which
nothing moves (A·y = 0, every node's across variable 0), a pre-stress and not a mode. `modes`
leaves such static states out; a free body (a pole at 0 with the body moving) stays `rigid`.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg as la

from ..model.kinds import A, D, T

ZERO_TOL = 1e-10        # |pole| below this × the fastest pole: the pole is at 0
CANCEL_TOL = 1e-6       # |p − z| below this × |p|: the pair cancels (or is a repeated pole)
AXIS_TOL = 1e-9         # |Re λ| below this × |λ| is rounding of a pole on the imaginary axis
AXIS_CAP = 1e-7         # ... and so is up to this × |λ| where λ's conditioning says so
STATIC_TOL = 1e-8       # a static state: A·y and the across variables below this (scaled)


def snapped_eigenvalues(A):
    """Eigenvalues of A with those within ZERO_TOL of the largest (or of ‖A‖) put at exactly 0
    and the real parts that are rounding of an imaginary-axis pole at exactly 0 (`on_axis`);
    also the raw eigenvalues and ‖A‖∞."""
    raw = np.linalg.eigvals(A) if A.size else np.zeros(0, complex)
    norm = np.abs(A).sum(axis=1).max(initial=0.0)
    lam = np.where(np.abs(raw) <= ZERO_TOL * max(np.abs(raw).max(initial=0.0), norm), 0.0, raw)
    return on_axis(lam, A), raw, norm


def pencil_scale(system) -> float:
    """A frequency scale of a descriptor system itself, ‖G‖∞/‖E‖∞ (1/s; 1 when either is 0):
    against it a reduced A that is all rounding (‖A‖ below ZERO_TOL of it: a mass held by
    two across sources, whose spring's force is a state of rate 1e-30) is told from 0."""
    e, g = (float(np.asarray(abs(M).sum(axis=1)).max(initial=0.0)) for M in (system.E, system.G))
    return g / e if e > 0 and g > 0 else 1.0


def on_axis(lam, A=None):
    """`lam` with Re λ = 0 where |Re λ| is rounding: ≤ AXIS_TOL·|λ|, or, given the matrix A
    they are eigenvalues of, ≤ n·eps·‖A‖_F·κ(λ) (capped at AXIS_CAP·|λ|)."""
    lam = np.array(lam, complex)
    near = (lam.imag != 0) & (np.abs(lam.real) <= AXIS_CAP * np.abs(lam))
    if not near.any():
        return lam
    tol = AXIS_TOL * np.abs(lam)
    if A is not None and A.size:
        w, vl, vr = la.eig(A, left=True, right=True)
        kappa = 1.0 / np.maximum(np.abs(np.sum(vl.conj() * vr, axis=0)), 1e-300)
        err = A.shape[0] * np.finfo(float).eps * np.linalg.norm(A) * kappa
        for i in np.flatnonzero(near):       # the same eigenvalue in la.eig's order
            tol[i] = max(tol[i], err[np.argmin(np.abs(w - lam[i]))])
    tol = np.minimum(tol, AXIS_CAP * np.abs(lam))
    return np.where(near & (np.abs(lam.real) <= tol), 1j * lam.imag, lam)


def moving_part(A, C):
    """A on the quotient by its static states (A·y = 0 and C·y = 0, C the across variables):
    the same eigenvalues less one 0 per static state."""
    r = A.shape[0]
    if r == 0:
        return A
    norm = np.abs(A).sum(axis=1).max(initial=0.0) or 1.0
    thr = ZERO_TOL * max(np.abs(np.linalg.eigvals(A)).max(initial=0.0), norm)
    try:
        T, Z, k = la.schur(A, output="real", sort=lambda re, im: math.hypot(re, im) <= thr)
    except la.LinAlgError:   # the ordering fails on rounding-level clusters (k = 1e40 N/m):
        return A             # keep every eigenvalue rather than guess which are static
    if k == 0:
        return A
    rows = np.linalg.norm(C, axis=1)
    Cn = C[rows > 0] / rows[rows > 0, None]
    Z0 = Z[:, :k]
    M = np.vstack([T[:k, :k] / norm, Cn @ Z0])       # the zero cluster's action and motion
    _u, s, vt = np.linalg.svd(M)
    s = np.concatenate([s, np.zeros(k - s.size)])
    static = Z0 @ vt[s <= STATIC_TOL].T
    if static.shape[1] == 0:
        return A
    Q = la.null_space(static.T)                      # orthonormal complement of the static states
    return Q.T @ A @ Q


@dataclass
class Mode:
    """One natural mode: a real pole or a conjugate pair (its Im ≥ 0 member), SI units.

    `damping_ratio` is −Re p/|p| (1 for a stable real pole, as in MATLAB's ``damp``; 0 for an
    undamped mode; None at 0); `time_constant` −1/Re p is the decay time (∞ for an undamped
    mode, None for a pole at 0 or an unstable one); `kind` is 'overdamped' (a real pole),
    'oscillating', 'undamped' (on the imaginary axis), 'rigid' (at 0) or 'unstable'.
    """

    pole: complex
    multiplicity: int = 1

    def __post_init__(self):
        p = self.pole = complex(self.pole.real + 0.0, self.pole.imag + 0.0)
        self.natural_frequency = abs(p)                       # rad/s
        self.frequency_hz = abs(p) / (2 * math.pi)
        self.damped_frequency_hz = abs(p.imag) / (2 * math.pi)
        self.damping_ratio = -p.real / abs(p) + 0.0 if p != 0 else None
        self.time_constant = -1.0 / p.real if p.real < 0 else math.inf if p.real == 0 and p else None
        self.kind = ("rigid" if p == 0 else "undamped" if p.real == 0 else "unstable" if p.real > 0
                     else "oscillating" if p.imag else "overdamped")

    def to_dict(self) -> dict:
        """The contract's mode entry (and more); an infinite time constant is null."""
        tau = self.time_constant if self.time_constant is not None and math.isfinite(self.time_constant) else None
        return {"pole": [self.pole.real, self.pole.imag], "kind": self.kind,
                "multiplicity": self.multiplicity, "natural_frequency_rad_s": self.natural_frequency,
                "natural_frequency_hz": self.frequency_hz, "damping_ratio": self.damping_ratio,
                "damped_frequency_hz": self.damped_frequency_hz, "time_constant_s": tau}


def group_modes(poles) -> list:
    """Modes from poles: conjugate pairs once, repeated poles counted, slowest first."""
    out: list[Mode] = []
    for p in sorted((complex(p) for p in poles if p.imag >= 0), key=lambda p: (abs(p), p.imag)):
        if out and abs(out[-1].pole - p) <= CANCEL_TOL * max(abs(p), 1e-300):
            out[-1].multiplicity += 1
        else:
            out.append(Mode(p))
    return out


def modes(net) -> list:
    """The natural modes of a network (every source at rest), slowest first; of a network
    with laws or switched elements, at its operating point (`netsim.analysis.linearise`)."""
    from ..engine.signals import prepare
    from .linearise import linearise_for

    lin = linearise_for(net, None)
    p = prepare(net if lin is None else lin.net, [])
    A, C = p.red.A, motion_rows(net, p)
    if A.size and np.abs(A).sum(axis=1).max() <= ZERO_TOL * pencil_scale(p.system):
        # all rounding: every state static or rigid, and it moves where C is more than
        # rounding of the states' map (a mass held by across sources does not)
        A = np.zeros_like(A)
        C = np.where(np.abs(C) <= ZERO_TOL * np.abs(p.red.T).max(initial=0.0), 0.0, C)
    return group_modes(snapped_eigenvalues(moving_part(A, C))[0])


def motion_rows(net, prep):
    """The rows of the reduced states' map that say whether something moves (`moving_part`'s
    C): every node's across variable; but across a gyrator (a piston) the roles of across and
    through swap, so in a part of the network an odd number of gyrators away from a
    mechanical domain (a velocity across) the through variables of its T-kind elements stand
    in for its nodes' across: a fluid capacitance on a piston is a spring of the rod, and a
    pressure held between it and the rod's spring is a pre-stress, not a motion."""
    system, T_ = prep.system, prep.red.T
    parity = _gyrator_parity(net)
    if not any(parity.values()):
        return T_[:system.n_nodes]
    rows = [T_[i] for i, n in enumerate(net.nodes) if not parity.get(n)]
    for el in net.elements.values():
        if el.kind == T and any(parity.get(n) for n in el.nodes):
            rows.append(T_[system.names.index(f"f({el.name})")])
    return np.array(rows).reshape(len(rows), T_.shape[1])


def _gyrator_parity(net) -> dict:
    """node -> True where the node is an odd number of gyrators away from the network's
    mechanical nodes (across quantity a velocity), False (or absent) elsewhere; {} where that
    is not one consistent answer (a loop of gyrators of both parities) or no gyrator is
    present. A part of the network joined to no mechanical node keeps every node False: with
    no motion to refer to, its across variables say what moves, as without gyrators."""
    from collections import deque

    from ..model.kinds import GYRATOR, KINDS
    from ..model.library import domains
    from ..model.probes import GROUND

    if not any(el.kind == GYRATOR for el in net.elements.values()):
        return {}
    edges: dict = {n: [] for n in net.nodes}

    def join(a_nodes, b_nodes, flip):
        for a in (n for n in a_nodes if n != GROUND):       # ground: every domain's reference
            for b in (n for n in b_nodes if n != GROUND and n != a):
                edges[a].append((b, flip))
                edges[b].append((a, flip))

    for el in net.elements.values():
        if KINDS[el.kind].coupler:                          # each port alike; a to b: flip
            join(el.nodes[:2], el.nodes[:2], False)
            join(el.nodes[2:], el.nodes[2:], False)
            join(el.nodes[:2], el.nodes[2:], el.kind == GYRATOR)
        else:
            join(el.nodes, el.nodes, False)
    doms = domains()
    mech = [n for n in net.nodes if "velocity" in str(doms[net.node_domain[n]].across.get("quantity"))]
    parity: dict = {}
    for start in mech:            # a part with no mechanical node keeps its across (no flip)
        if start in parity:
            continue
        parity[start] = False
        todo = deque([start])
        while todo:
            a = todo.popleft()
            for b, flip in edges[a]:
                want = parity[a] ^ flip
                if b not in parity:
                    parity[b] = want
                    todo.append(b)
                elif parity[b] != want:
                    return {}
    return parity


def stages(net) -> list:
    """Each mass (A-kind element) on its own spring ∥ damper (T ∥ D) stage: ζ = b / (2√(k·m)).

    The estimate treats the rest of the network as rigid; a stage is given to the mass at the
    end of the T ∥ D pair farther from ground (the carried mass). A mass on a coupler's port
    and an inductor of a mutual inductance have no such stage (the coupler reflects the other
    side's elements onto it): their damping is the modes' own, from the reduced system
    (`modes`). Returns dicts with the
    element names (keys "mass", "spring", "damper": the roles, whatever the domain; the
    words of the network's own domain are `netsim.analysis.drive.stage_labels`) and
    ``damping_ratio``, ``natural_frequency_hz``.
    """
    import networkx as nx

    from ..engine.topology import graph
    from ..model.kinds import KINDS

    g = graph(net, skip_kinds=(A,))
    dist = nx.single_source_shortest_path_length(g, "ground")
    els = list(net.elements.values())
    ported = {n for e in els if KINDS[e.kind].coupler for n in e.nodes} - {"ground"}
    coupled = {n for e in els if KINDS[e.kind].couples for n in e.coupled}
    mass_at = {e.nodes[0]: e for e in els if e.kind == A and e.nodes[1] == "ground"
               and e.nodes[0] not in ported}
    out = []
    for t in (e for e in els if e.kind == T and e.name not in coupled):
        for d in (e for e in els if e.kind == D and set(e.nodes) == set(t.nodes)):
            ends = sorted(t.nodes, key=lambda n: -dist.get(n, math.inf) if n != "ground" else 1)
            m = next((mass_at[n] for n in ends if n in mass_at), None)
            if m is None:
                continue
            zeta = (1.0 / d.p) / (2.0 * math.sqrt(m.p / t.p))
            out.append({"mass": m.name, "spring": t.name, "damper": d.name, "damping_ratio": zeta,
                        "natural_frequency_hz": 1.0 / math.sqrt(m.p * t.p) / (2 * math.pi)})
    return out

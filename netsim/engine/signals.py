"""The signals of one assembled network, shared by the transient integrators and the
frequency analyses: the drives (`Inputs`: u_k(t), their exact derivatives, their breakpoints
and impulses), the probe map of the reduced system (`ProbeMap`), and `prepare`, the one
"topology check -> assemble -> reduce" every analysis starts with.
"""
from __future__ import annotations

import heapq
import itertools
from dataclasses import dataclass

import numpy as np


class Inputs:
    """The drives u_k(t) and their exact derivatives, stacked by order."""

    def __init__(self, waves):
        self.waves = list(waves)

    def at(self, t, order, left=False):
        """u⁽ᵒʳᵈᵉʳ⁾(t): shape (nu,) for scalar t, (nu, len(t)) for an array."""
        if np.ndim(t) == 0:
            return np.array([w(float(t), order, left) for w in self.waves], dtype=float)
        t = np.asarray(t, float)
        return np.array([np.broadcast_to(w(t, order, left), t.shape) for w in self.waves],
                        dtype=float).reshape(len(self.waves), t.size)

    def impulses(self, t, depth=2):
        """Jumps at t of the inputs' antiderivatives, orders -1 .. -depth: (depth, nu).

        An input that is a waveform's derivative (a displacement source's velocity) carries a
        Dirac impulse Δw·δ where the waveform itself jumps by Δw; others carry none."""
        from ..model.waveforms import Derived

        out = np.zeros((depth, len(self.waves)))
        for j, w in enumerate(self.waves):
            if isinstance(w, Derived):
                for d in range(depth):
                    out[d, j] = w.antijump(float(t), -1 - d)
        return out

    def has_impulses(self, t_stop) -> bool:
        """Does any input carry a Dirac impulse (or its derivative) inside (0, t_stop)?
        Only a waveform's derivative can, at its own breakpoints: checked there, a chunk of
        them at a time."""
        from ..model.waveforms import Derived

        for w in self.waves:
            if not isinstance(w, Derived):
                continue
            for chunk in w.breakpoint_chunks(t_stop):
                chunk = chunk[(chunk > 0) & (chunk < t_stop)]
                if chunk.size and any(np.any(w.antijump(chunk, -1 - d)) for d in range(2)):
                    return True
        return False

    def iter_breakpoints(self, t_stop):
        """Every input's breakpoints in (0, t_stop), merged in order (heapq.merge) as they
        are read, never all at once; points closer than rounding (1e-13 × t_stop) to the
        one before count once."""
        its = [w.iter_breakpoints(t_stop) for w in self.waves]
        merged = its[0] if len(its) == 1 else heapq.merge(*its)
        tol = 1e-13 * t_stop
        last = None
        for b in merged:
            if b >= t_stop:
                break
            if b > 0 and (last is None or b - last > tol):
                yield b
                last = b

    def breakpoint_chunks(self, t_stop, size=1 << 16):
        """iter_breakpoints() as float arrays of at most `size`."""
        it = self.iter_breakpoints(t_stop)
        while True:
            chunk = np.fromiter(itertools.islice(it, size), float)
            if not chunk.size:
                return
            yield chunk

    def breakpoints(self, t_stop):
        """iter_breakpoints() as a list (the integrators read them lazily)."""
        return list(self.iter_breakpoints(t_stop))

    def snap(self, grid, t_stop):
        """analyses.snap of the grid onto every breakpoint, a chunk of breakpoints at a time
        (only the stretch of the sorted grid around each chunk is looked at)."""
        from ..model.analyses import snap

        grid = np.array(grid, float)
        if grid.size > 1 and np.any(grid[1:] < grid[:-1]):
            return snap(grid, self.breakpoints(t_stop))
        for chunk in self.breakpoint_chunks(t_stop):
            # a grid time snaps within 4 ulps of the larger of the two: 8 ulps of the point
            lo = np.searchsorted(grid, chunk[0] - 8 * np.spacing(abs(chunk[0])), "left")
            hi = np.searchsorted(grid, chunk[-1] + 8 * np.spacing(abs(chunk[-1])), "right")
            if hi > lo:
                grid[lo:hi] = snap(grid[lo:hi], chunk)
        return grid


class ProbeMap:
    """probe(t) = Py·y + Σ_k Pk[k]·u⁽ᵏ⁾(t), built from x = T·y + Σ W_k u⁽ᵏ⁾ and ẋ."""

    def __init__(self, system, red):
        Cx, Cd, Du = (m.toarray() for m in (system.Cx, system.Cd, system.Du))
        T, A = red.T, red.A
        self.Py = Cx @ T + Cd @ T @ red.A if A.size else Cx @ T
        K = len(red.Bk)
        m, nu = Du.shape
        Pk = [np.zeros((m, nu)) for _ in range(K + 1)]
        for k in range(K):
            Pk[k] += Cx @ red.Wk[k] + Cd @ T @ red.Bk[k]
            Pk[k + 1] += Cd @ red.Wk[k]
        Pk[0] += Du
        if system.Du1 is not None:
            Pk[1] += system.Du1.toarray()
        self.Pk = [(k, P) for k, P in enumerate(Pk) if np.any(P)]

    def values(self, Y, t, inputs: Inputs):
        """Probe values for states Y (r × m) at times t (m,)."""
        out = self.Py @ Y if Y.size else np.zeros((self.Py.shape[0], len(t)))
        for k, P in self.Pk:
            out = out + P @ inputs.at(t, k)
        return out


@dataclass
class Prepared:
    """An assembled network and, once asked for, its exact reduction and probe map."""

    system: object               # assemble.System
    red: object = None           # reduce.Reduced, or None until `reduced()`
    probe_map: ProbeMap | None = None

    def reduced(self) -> "Prepared":
        """Reduce the descriptor system exactly to an ODE (reduce.reduce_system) and build
        its probe map, once; returns self."""
        if self.red is None:
            from .reduce import reduce_system

            s = self.system
            self.red = reduce_system(s.E, s.G, s.B, s.names)
            self.probe_map = ProbeMap(s, self.red)
        return self


def prepare(net, probes=None, initial=(), reduce=True) -> Prepared:
    """Check a network's topology, assemble it and (unless `reduce` is False) reduce it.

    Parameters
    ----------
    net : Network
        A loaded network.
    probes : list of Probe, optional
        The probes to map (default: the netlist's own, as `assemble` takes them).
    initial : list of (Probe, value, pos), optional
        The transient's initial values (``Transient.initial``).
    reduce : bool
        Also reduce to the ODE and build the probe map; the transient asks for the reduction
        only once it knows it will not take the sparse path (large networks).

    Returns
    -------
    Prepared
        ``system``, ``red`` and ``probe_map`` (the last two None when not reduced).

    Raises
    ------
    TopologyError, SimulationError
        An ill-posed network (floating node, loop of across sources), or singular equations.
    """
    from .assemble import assemble
    from .topology import check

    check(net)
    out = Prepared(assemble(net, probes, initial))
    return out.reduced() if reduce else out

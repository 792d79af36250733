"""The static equations of a network (extension B3): its equilibrium, with the nodes' integrals.

Equilibrium: every source held at its value at t = 0 and every derivative zero, so the
assembled system E·ẋ + G·x − S·g(L·x) = B·u (`netsim.engine.assemble`) loses its E·ẋ:
A-kind elements carry no through (masses and capacitors are open), T-kind rows say that
their across difference is zero (springs and inductors are shorted). That alone leaves a
spring's force undetermined wherever springs share a load (parallel springs), and it says
nothing of displacements. So the static equations add, for the nodes that through stores
connect (springs, inductors, spring laws, stops, and the nodes that displacement sources
and couplers tie to them: the *X nodes*), the node integrals X (displacement, flux
linkage) as unknowns, and one row per stored integral:

- a T-kind element's stored quantity (its row of E times x: p·j, with mutual terms for
  coupled inductors) equals X(p) − X(n): the rest state has every deflection zero (no
  pre-stress), so parallel springs share a load by stiffness;
- a spring law's or a stop's deflection unknown d equals X(p) − X(n) (its law or its
  mode's row then gives the force);
- a displacement source fixes X(p) − X(n) to 0, its waveform's value at t = 0 being the
  rest place of its node, as in the transient (x(node) = x0 + ∫v) (its velocity is held
  at 0); a velocity source at 0 fixes it to 0; a transformer's across row holds for X too.

Whatever else (KCL with D-kind through = across/p, laws h(across), sources) is the
assembled G·x rows. The equations may have more rows than unknowns (loops of springs);
they are solved by least squares on the equilibrated matrix (LAPACK's rank-revealing QR
up to DENSE_STEP unknowns, the sparse LU of the augmented system [[I, J], [Jᵀ, 0]] beyond),
with the laws' exact slopes (damped Newton, then source stepping when plain Newton
fails). A residual that least squares cannot remove is no equilibrium: the left null
vector says where (a free body under a net force; a velocity source across springs).
Directions the equations leave free (a free body under zero net force: its position and
velocity) take the smallest solution (minimum norm in the equilibrated unknowns): a free
body stays at its rest place, at rest (`Static.free` names them).

Switched elements start in their most constrained mode (a stop in contact on the bound
nearer rest, a friction stuck, a diode off, a switch by its waveform at 0) and are
flipped until their modes are consistent (`solve_static`).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp

from ..errors import SimulationError
from ..model.kinds import ACROSS_SOURCE, LAW_T, STOP, T, TRANSFORMER
from ..model.probes import GROUND

MAX_DENSE = 3000        # unknowns the dense least squares takes (free directions, diagnosis)
DENSE_STEP = 400        # beyond this many unknowns a Newton step is a sparse LU first
NEWTON_ITER = 60        # damped Newton iterations at one source level
TOL = 1e-13             # converged: the equilibrated residual below this (relative)
RCOND = 1e-12           # rank: singular values (or R's diagonal) above this of the largest


@dataclass
class Static:
    """An equilibrium: the assembled system's unknowns `x` (names `system.names`), the X
    nodes' integrals `X` ({node: SI}), the switched elements' internal `modes`, and `free`
    (node probes whose value the equations left free and the smallest solution chose)."""

    net: object
    system: object
    x: np.ndarray
    X: dict
    modes: dict
    free: list = field(default_factory=list)
    law_args: dict = field(default_factory=dict)
    law_slopes: dict = field(default_factory=dict)


def inputs_at_rest(system) -> tuple:
    """(u0, held): each input's value at t = 0 with its waveform held there (a displacement
    source's velocity input is 0), and {column: waveform value} of the inputs that are a
    waveform's first derivative (their held integral: a displacement)."""
    from ..model.waveforms import Derived

    u0, held = np.zeros(len(system.inputs)), {}
    for k, w in enumerate(system.inputs):
        if isinstance(w, Derived) and w.derivative:
            if w.derivative == 1:       # displacements are measured from rest, as the
                held[k] = 0.0           # transient's x(node) = x0 + ∫v: the source's own
                                        # value at t = 0 is where its node rests
            continue
        u0[k] = float(w(0.0))
    return u0, held


def _x_nodes(net) -> list:
    """The nodes whose integral is an unknown: those of through stores, spring laws and
    stops, and, closed over, of the across sources and transformers that touch them."""
    stores = (T, LAW_T, STOP)
    nodes = {n for el in net.elements.values() if el.kind in stores for n in el.nodes}
    ties = [el for el in net.elements.values() if el.kind in (ACROSS_SOURCE, TRANSFORMER)]
    grow = True
    while grow:
        grow = False
        for el in ties:
            if any(n in nodes for n in el.nodes) and not set(el.nodes) <= nodes:
                nodes |= set(el.nodes)
                grow = True
    nodes.discard(GROUND)
    return [n for n in net.nodes if n in nodes]


class Equations:
    """The static equations of one assembled system: F(z) = A·z − S·g(L·x) − λ·b with
    z = (x, X), A sparse; `what` says what each row is about (for messages)."""

    def __init__(self, net, system):
        self.net, self.s = net, system
        n = system.n
        self.xn = _x_nodes(net)
        xi = {node: n + k for k, node in enumerate(self.xn)}
        self.xi = xi
        m = n + len(self.xn)
        u0, held = inputs_at_rest(system)
        G, E, B = system.G.tocsr(), system.E.tocsr(), system.B.tocsr()
        nodes = len(net.nodes)                  # the first unknowns: v of each node, in order
        col_x = {i: xi[nd] for i, nd in enumerate(net.nodes) if nd in xi}
        tr, tc, tv, rhs = [], [], [], []
        self.what = list(system.names)
        index = {nm: i for i, nm in enumerate(system.names)}

        def row_of(M, r):
            lo, hi = M.indptr[r], M.indptr[r + 1]
            return M.indices[lo:hi], M.data[lo:hi]

        def add_row(cols, vals, value, label):
            k = n + len(rhs)
            tr.extend([k] * len(cols))
            tc.extend(cols)
            tv.extend(vals)
            rhs.append(value)
            self.what.append(label)

        def integrated(r, value, label):
            """Row r of G over the nodes, its across columns read as X (and = value)."""
            cols, vals = row_of(G, r)
            at = [(c, v) for c, v in zip(cols.tolist(), vals.tolist()) if c < nodes and v != 0.0]
            if all(c in col_x for c, _ in at):
                add_row([col_x[c] for c, _ in at], [v for _, v in at], value, label)

        for el in net.elements.values():
            kind = el.kind
            if kind in (T, LAW_T, STOP):
                r = index[f"f({el.name})"] if kind == T else index[f"f({el.name}#1)"]
                cols, vals = row_of(E, r)                # its stored quantity (M terms too)
                ends = [(xi[nd], sgn) for nd, sgn in zip(el.nodes, (-1.0, 1.0)) if nd != GROUND]
                add_row(cols.tolist() + [c for c, _ in ends], vals.tolist() + [v for _, v in ends],
                        0.0, f"deflection of {el.name}")
            elif kind in (ACROSS_SOURCE, TRANSFORMER) and any(nd in xi for nd in el.nodes):
                r = index[f"f({el.name})"]
                if kind == TRANSFORMER:
                    integrated(r, 0.0, f"displacements across {el.name}")
                    continue
                cols, vals = row_of(B, r)
                k = int(cols[0]) if cols.size else None
                if k in held:
                    integrated(r, float(vals[0]) * held[k], f"displacement of {el.name}")
                elif k is not None and u0[k] == 0.0:
                    integrated(r, 0.0, f"displacement of {el.name}")
        rows = n + len(rhs)
        extra = sp.csr_matrix((np.asarray(tv, float), (np.asarray(tr, np.int64),
                               np.asarray(tc, np.int64))), shape=(rows, m))
        top = sp.csr_matrix((G.data, G.indices, G.indptr), shape=(n, m))
        self.A = (sp.vstack([top, sp.csr_matrix((rows - n, m))]) + extra).tocsr()
        self.b = np.concatenate([B @ u0, np.asarray(rhs, float)])
        self.n, self.m = n, m
        scale = abs(self.A).max(axis=1).toarray().ravel()
        self.rs = 1.0 / np.where(scale > 0, scale, 1.0)            # row equilibration
        laws = system.laws
        self.laws = laws
        if laws is not None:
            self.rs[laws.rows] = 1.0 / np.maximum(scale[laws.rows], 1.0)

    def residual(self, z, lam=1.0):
        """F(z) and its sparse Jacobian, the laws at x = z[:n]."""
        F = self.A @ z - lam * self.b
        J = self.A
        if self.laws is not None:
            _, g, dg = self.laws.values(z[: self.n])
            F[self.laws.rows] -= g
            Jl = self.laws.jacobian(dg).tocoo()
            J = (self.A - sp.csr_matrix((Jl.data, (Jl.row, Jl.col)), shape=self.A.shape)).tocsr()
        return F, J

    def _scaled(self, J):
        """The equilibrated Jacobian D_r·J·D_c (sparse) and the column scales D_c."""
        Js = sp.diags(self.rs) @ J
        cs = abs(Js).max(axis=0).toarray().ravel()
        cs = 1.0 / np.where(cs > 0, cs, 1.0)
        return (Js @ sp.diags(cs)).tocsc(), cs

    def step(self, F, J):
        """The least-squares (minimum-norm) Newton step on the equilibrated Jacobian and its
        rank: LAPACK's rank-revealing QR (gelsy) up to DENSE_STEP unknowns; beyond, the
        sparse LU of the augmented system [[I, J], [Jᵀ, 0]] (full column rank), and the
        dense QR where that LU is singular or inaccurate."""
        from scipy.linalg import lstsq

        Js, cs = self._scaled(J)
        rhs = -(self.rs * F)
        if self.m > DENSE_STEP:
            dz = _augmented(Js, rhs)
            if dz is not None:
                return cs * dz, self.m
        if self.m > MAX_DENSE:
            raise SimulationError(f"the operating point of {self.m} unknowns: the static"
                                  " equations leave some unknowns free, and netsim finds them"
                                  f" densely only up to {MAX_DENSE} unknowns")
        dz, _, rank, _ = lstsq(Js.toarray(), rhs, cond=RCOND, lapack_driver="gelsy",
                               check_finite=False)
        return cs * dz, int(rank)

    def spaces(self, J) -> tuple:
        """(left null basis, right null basis) of the equilibrated Jacobian, by its dense SVD
        (rank: singular values above RCOND of the largest); right null vectors in the
        unknowns' own scale."""
        Js, cs = self._scaled(J)
        U, sv, Vt = np.linalg.svd(Js.toarray(), full_matrices=True)
        rank = int(np.sum(sv > (sv[0] if sv.size else 1.0) * RCOND))
        right = cs[:, None] * Vt[rank:].T
        return U[:, rank:], right


def _augmented(Js, rhs):
    """The least-squares solution of Js·dz = rhs by the sparse LU of [[I, Js], [Jsᵀ, 0]], or
    None when that matrix is singular or the normal equations are not met to 1e-10."""
    import scipy.sparse.linalg as spla

    rows, m = Js.shape
    K = sp.bmat([[sp.identity(rows), Js], [Js.T, None]], format="csc")
    try:
        with np.errstate(all="ignore"):
            sol = spla.splu(K).solve(np.concatenate([rhs, np.zeros(m)]))
    except RuntimeError:
        return None
    dz = sol[rows:]
    if not np.all(np.isfinite(dz)):
        return None
    normal = Js.T @ (rhs - Js @ dz)
    if np.max(np.abs(normal), initial=0.0) > 1e-10 * max(np.max(np.abs(rhs), initial=0.0), 1e-300):
        return None
    return dz


def _norm(eqs, F) -> float:
    scale = max(np.max(np.abs(eqs.rs * eqs.b)) if eqs.b.size else 0.0, 1.0)
    return float(np.max(np.abs(eqs.rs * F)) / scale) if F.size else 0.0


class NewtonFailure(SimulationError):
    """Newton (damped, with source stepping) found no root: the message names the laws on
    the nodes where the residual stayed (all the laws when it cannot tell)."""

    def __init__(self, eqs, F):
        res = np.abs(eqs.rs * F)
        bad = {eqs.what[r][2:-1] for r in np.argsort(-res)[:5] if res[r] > 1e-9
               and r < len(eqs.net.nodes)}
        laws = eqs.laws.names if eqs.laws is not None else []
        near = [nm for nm in laws if bad & set(eqs.net.elements[nm].nodes)] or list(laws)
        super().__init__("the operating point: Newton did not converge (with damping and"
                         " source stepping); the laws of " + (", ".join(near[:5]) or "?") +
                         " kept it from converging",
                         hint="check that each law has an equilibrium under the sources (a"
                              " softening or saturating law may give way under the load)")


def _newton(eqs, z, lam):
    """Damped Newton at source level lam from z: (z, converged, F)."""
    F, J = eqs.residual(z, lam)
    r = _norm(eqs, F)
    for _ in range(NEWTON_ITER):
        dz, rank = eqs.step(F, J)
        if eqs.laws is None:                      # linear: the step is exact (and refined once)
            z = z + dz
            F, J = eqs.residual(z, lam)
            dz, _ = eqs.step(F, J)
            z = z + dz
            F, _ = eqs.residual(z, lam)
            return z, True, F
        t = 1.0
        while t > 1e-6:
            zt = z + t * dz
            Ft, Jt = eqs.residual(zt, lam)
            rt = _norm(eqs, Ft)
            if np.isfinite(rt) and (rt < r or rt <= TOL):
                break
            t *= 0.5
        else:
            return z, False, F
        moved = np.max(np.abs(t * dz) / np.maximum(np.abs(zt), 1e-300)) if zt.size else 0.0
        z, F, J, r = zt, Ft, Jt, rt
        if r <= TOL or (moved <= 1e-15 and t == 1.0):
            return _polish(eqs, z, F, J, lam)
    return z, r <= 1e-9, F


def _polish(eqs, z, F, J, lam, steps=2):
    """Converged z taken two more full Newton steps while they lower the residual (an exact
    zero, a velocity at rest, then comes out as rounding noise, not as Newton's tolerance)."""
    r = _norm(eqs, F)
    for _ in range(steps):
        dz, _ = eqs.step(F, J)
        Ft, Jt = eqs.residual(z + dz, lam)
        rt = _norm(eqs, Ft)
        if not rt < r:
            break
        z, F, J, r = z + dz, Ft, Jt, rt
    return z, r <= 1e-9, F      # (stagnated above that: no root here, not converged)


def _solve_levels(eqs):
    """Newton at full sources; when it fails, source stepping (sources scaled 0 → 1)."""
    z0 = np.zeros(eqs.m)
    z, ok, F = _newton(eqs, z0, 1.0)
    if ok:
        return z, F
    lam, dlam, z = 0.0, 0.1, z0
    z, ok, F = _newton(eqs, z, 0.0)
    while ok and lam < 1.0 and dlam > 1e-6:
        nxt = min(1.0, lam + dlam)
        zt, ok_t, Ft = _newton(eqs, z, nxt)
        if ok_t:
            lam, z, F = nxt, zt, Ft
            dlam *= 1.5
        else:
            dlam *= 0.25
    if not ok or lam < 1.0:
        raise NewtonFailure(eqs, F)
    return z, F



def start_state(st, system, initial=()) -> tuple:
    """(x0, e0) of an assembled `system` (a transient's: its own probes and integrals) at the
    equilibrium `st`, then the `initial` values [(Probe, value, pos)] applied on top: v(n),
    f(E), x(E) set, x(n) set with the springs and stops on n deflected to match."""
    from ..errors import InputError

    here = {nm: i for i, nm in enumerate(st.system.names)}
    x0 = np.zeros(system.n)
    X = dict(st.X)
    given = {}
    for pr, value, pos in initial:
        ref = pr.ref
        if ref.letter == "x" and not ref.element:
            X[ref.targets[0]] = value
        elif ref.letter == "v" and len(ref.targets) == 2:
            raise InputError(f"initial {ref.text}: a difference cannot be set on top of the"
                             " equilibrium", pos, "set v of each node instead")
        else:
            given[ref.text] = (ref, value)
    for i, nm in enumerate(system.names):
        if nm in here:
            x0[i] = st.x[here[nm]]
        elif nm.startswith("x(") and nm[2:-1] in X:
            x0[i] = X[nm[2:-1]]
    index = {nm: i for i, nm in enumerate(system.names)}
    moved = {pr.ref.targets[0] for pr, _, _ in initial
             if pr.ref.letter == "x" and not pr.ref.element}
    for el in st.net.elements.values():
        if moved & set(el.nodes) and el.kind in (T, LAW_T, STOP):
            d = X.get(el.nodes[0], 0.0) - X.get(el.nodes[1], 0.0)
            if el.kind == T:
                x0[index[f"f({el.name})"]] = d / el.p
            else:
                x0[index[f"f({el.name}#1)"]] = d
    for ref, value in given.values():
        if ref.element:
            x0[index[f"x({ref.targets[0]}{'' if ref.port is None else '#%d' % ref.port})"]] = value
        elif ref.letter == "v":
            x0[index[f"v({ref.targets[0]})"]] = value
        else:
            x0[index[f"f({ref.targets[0]})"]] = value
    return x0, system.E @ x0



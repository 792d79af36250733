"""Index 1 and singularity of E·ẋ + G·x = B·u judged on the matrices, for the networks whose
graph does not tell (couplers, controlled sources, couplings: `topology.index_one` and
`topology.check` call here).

`index_one` is the reduction's first test (`reduce.reduce_system`) made sparse: E's null
space found block by block, then one sparse LU of Nᵀ·G·N. `singular` finds a singular pencil
and the couplers and controlled sources in its null vectors' support.
"""
from __future__ import annotations

from ..model.kinds import KINDS

SMALL_BLOCK = 16      # E's blocks up to this size get a dense SVD for their null vectors
CANCEL = 1e-12       # an entry of Nᵀ·G·N this small beside its terms is a cancellation
PENCIL_TOL = 1e-13    # s·E + G this near singular at two values of s: a singular network
DENSE_NAMES = 1500    # up to this many unknowns the singular check names culprits from null vectors
COND_MAX = 1e10       # Nᵀ·G·N worse conditioned than this reads as singular (reduce.RANK_TOL)


def index_one(E, G) -> bool:
    """True when E·ẋ + G·x = B·u (sparse, square) has index ≤ 1; False when it cannot tell.

    Index ≤ 1 holds exactly when Nᵀ·G·Q is nonsingular, with Q a basis of ker E and N one of
    ker Eᵀ (the algebraic rows then fix the algebraic unknowns, given E·x): the test the
    reduction makes first (`reduce.reduce_system`: [E₁; G₂] of full rank). The stamps give a
    symmetric E whose graph falls apart into small blocks (an inductor, an inertia, two coupled
    inductors) and capacitor networks (Laplacians: a null vector of ones where no capacitor
    reaches ground), so N = Q is found block by block in O(nnz), and Nᵀ·G·N is judged by a
    sparse LU and a 1-norm condition estimate. A non-symmetric E (a source controlled by a
    capacitor's current) or a large block that is no Laplacian: False.
    """
    import numpy as np
    import scipy.sparse as sp

    E, G = sp.csr_matrix(E), sp.csr_matrix(G)
    E.eliminate_zeros()
    if (E - E.T).count_nonzero():
        return False
    N = _null_basis(E)
    if N is None:
        return False
    if N.shape[1] == 0:
        return True
    K = (N.T @ G @ N).tocoo()
    # an entry cancelled to rounding beside the largest term of its algebraic row is a zero
    size = (abs(N).T @ abs(G)).max(axis=1).toarray().ravel()
    keep = abs(K.data) > CANCEL * size[K.row]
    return _nonsingular(sp.csc_matrix((K.data[keep], (K.row[keep], K.col[keep])), K.shape))


def _null_basis(E):
    """A sparse basis of ker E (E symmetric) whose columns lie in E's separate blocks, or None."""
    import numpy as np
    import scipy.sparse as sp
    from scipy.sparse.csgraph import connected_components

    n = E.shape[0]
    _, lab = connected_components(abs(E), directed=False)
    sizes = np.bincount(lab, minlength=1)
    lone = np.flatnonzero((sizes[lab] == 1) & (E.diagonal() == 0.0))    # a zero row and column
    rows, vals, cols = [lone], [np.ones(lone.size)], [np.arange(lone.size)]
    k = lone.size
    order = np.argsort(lab, kind="stable")
    starts = np.concatenate([[0], np.cumsum(sizes)])
    for c in np.flatnonzero(sizes > 1).tolist():
        ix = order[starts[c]:starts[c + 1]]
        vecs = _block_null(E[ix][:, ix])
        if vecs is None:
            return None
        for v in vecs:
            rows.append(ix)
            vals.append(v)
            cols.append(np.full(ix.size, k))
            k += 1
    cat = np.concatenate
    return sp.csr_matrix((cat(vals), (cat(rows), cat(cols))), shape=(n, k))


def _block_null(B):
    """The null vectors of one connected block of E: by a dense SVD when small; for a
    capacitor network (a Laplacian: off-diagonal ≤ 0, row sums ≥ 0) the ones vector when no
    row sum is left (nothing to ground), none when one is (it is then nonsingular); None for
    a large block of another form."""
    import numpy as np
    import scipy.sparse as sp

    size = B.shape[0]
    if size <= SMALL_BLOCK:
        from .reduce import _rank_svd

        _p, Q, _u, _s, Vt, r = _rank_svd(B.toarray())
        null = Q[:, None] * Vt[r:].T                   # right null columns of the block
        return [col / np.abs(col).max() for col in null.T]
    d = B.diagonal()
    off = B - sp.diags(d)
    if (off > 0.0).count_nonzero() or (d <= 0.0).any():
        return None
    rowsum = np.asarray(B.sum(axis=1)).ravel()
    if (rowsum < -1e-12 * d).any():
        return None
    if (rowsum > 1e-12 * d).any():
        return []
    return [np.ones(size)]


def _nonsingular(K) -> bool:
    """Whether the sparse square matrix K is nonsingular to working accuracy: balanced, then
    a sparse LU (an exactly zero pivot: singular) and a 1-norm condition estimate."""
    import numpy as np
    import scipy.sparse as sp
    from scipy.sparse.linalg import LinearOperator, onenormest, splu

    K = sp.csc_matrix(K)
    K.eliminate_zeros()
    m = K.shape[0]
    if np.diff(K.indptr).min() == 0 or np.bincount(K.indices, minlength=m).min() == 0:
        return False                                   # a zero column or row
    for _ in range(8):                                 # Ruiz balancing, powers of two
        A = abs(K)
        r = 2.0 ** -np.round(np.log2(np.sqrt(A.max(axis=1).toarray().ravel())))
        c = 2.0 ** -np.round(np.log2(np.sqrt(A.max(axis=0).toarray().ravel())))
        K = sp.diags(r) @ K @ sp.diags(c)
    K = K.tocsc()
    try:
        lu = splu(K)
    except RuntimeError:                               # exactly singular
        return False
    inv = LinearOperator(K.shape, matvec=lu.solve, rmatvec=lambda y: lu.solve(y, trans="T"),
                         dtype=float)
    norm = abs(K).sum(axis=0).max()
    est = onenormest(inv) if m > 4 else np.abs(lu.solve(np.eye(m))).sum(axis=0).max()
    return bool(np.isfinite(est) and norm * est < COND_MAX)


def singular(net):
    """The couplers and controlled sources to name when the network's pencil is singular
    (det(s·E + G) vanishes for every s, tried at two values of s on the balanced matrices),
    else None. An index-1 network (the cheap sparse test) is regular at once."""
    import numpy as np

    from .assemble import assemble
    from .reduce import ruiz_scaling

    s = assemble(net, probes=[])
    if index_one(s.E, s.G):         # index 1 implies a regular pencil
        return None
    rows = cols = None
    if s.n <= DENSE_NAMES:
        import scipy.linalg as la

        E, G = s.E.toarray(), s.G.toarray()
        dr, dc = ruiz_scaling(E, G)
        E, G = E * dr[:, None] * dc[None, :], G * dr[:, None] * dc[None, :]
        for z in (0.6180339887, 1.4142135623):
            sv = la.svdvals(z * E + G)
            if sv.size == 0 or sv[-1] > PENCIL_TOL * sv[0]:
                return None
        U, _sv, Vt = la.svd(0.6180339887 * E + G)
        rows, cols = U[:, -1] * dr, Vt[-1] * dc
    else:                           # large: only an exactly singular LU is sure
        import scipy.sparse as sp
        from scipy.sparse.linalg import splu

        for z in (0.6180339887, 1.4142135623):
            try:
                splu(sp.csc_matrix(z * s.E + s.G))
                return None
            except RuntimeError:
                pass
    return _culprits(net, s.names, rows, cols)


def _culprits(net, names, rows, cols):
    """The couplers and controlled sources in the support of the null vectors: their own
    rows and unknowns ('f(X)'), and those at the nodes of the support ('v(node)')."""
    import numpy as np

    wanted = [e for e in net.elements.values()
              if KINDS[e.etype.kind].coupler or KINDS[e.etype.kind].controlled]
    if rows is None:
        return [e.name for e in wanted]
    hit_el, hit_nodes = set(), set()
    for vec in (rows, cols):
        vec = np.abs(vec)
        for i in np.flatnonzero(vec > 1e-8 * vec.max()).tolist():
            nm = names[i]
            inner = nm[nm.index("(") + 1:-1].split("#")[0]
            (hit_nodes if nm.startswith("v(") else hit_el).add(inner)
    for e in wanted:                # a controlled source's control, too
        ctl = getattr(e, "control", None)
        if ctl is not None and (set(ctl.ref.targets) & (hit_el | hit_nodes)):
            hit_el.add(e.name)
    out = [e.name for e in wanted if e.name in hit_el or set(e.nodes) & hit_nodes]
    return out or [e.name for e in wanted]

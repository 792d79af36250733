"""Sparse linear solves for the steppers: the matrices a·E + b·G on one pattern (`Pencil`),
their factorizations (`Factored`: tridiagonal LAPACK, KLU, banded LAPACK or SuperLU), the
reverse Cuthill–McKee ordering that makes ladders and chains banded, and how many
factorizations to keep. The choice of solver and its measurements: benchmarks/README.md.
"""
from __future__ import annotations

import functools

import numpy as np
import scipy.sparse as sp

from ...errors import SimulationError

MAX_BAND = 80


def cache_limit(nnz: int, words: int, budget: float = 2.5e8) -> int:
    """How many factorizations to keep: `budget` bytes of them, between 4 and 24 (`words`:
    8-byte words per stored matrix entry, fill included)."""
    return max(4, min(24, int(budget // (8 * words * max(nnz, 1)))))


@functools.cache
def klu_available() -> bool:
    """True when KLU (the PyPI wheel `pyklu`) can be imported (asked once: every
    factorization asks, and a failed import searches the path again each time)."""
    try:
        import PyKLU  # noqa: F401
    except ImportError:
        return False
    return True


def solver_name(band) -> str:
    """The sparse solver Factored picks for this bandwidth (for --json and the docs)."""
    if band == (1, 1):
        return "tridiagonal LAPACK"
    if klu_available():
        return "KLU"
    return "banded LAPACK" if band else "SuperLU"


class Pencil:
    """a·E + b·G for many (a, b) on one sparsity pattern: the pattern and both matrices'
    values on it are found once, so each new step size costs one vector operation before
    its factorization (building the sum with scipy took 80 ms at 3×10⁵ unknowns)."""

    def __init__(self, E, G):
        P = (abs(E) + abs(G)).tocsc()
        P.sort_indices()
        P.sum_duplicates()
        self.indptr, self.indices, self.shape = P.indptr.astype(np.int32), P.indices.astype(np.int32), P.shape
        cols = np.repeat(np.arange(P.shape[1]), np.diff(P.indptr))
        self.Ed = np.asarray(E.tocsr()[P.indices, cols]).ravel()
        self.Gd = np.asarray(G.tocsr()[P.indices, cols]).ravel()

    def combine(self, a, b) -> sp.csc_matrix:
        data = a * self.Ed
        data += b * self.Gd
        return sp.csc_matrix((data, self.indices, self.indptr), shape=self.shape)


class Factored:
    """A factorization of one sparse matrix (real or complex) with `solve(b)`: LAPACK's
    tridiagonal solver for bandwidth 1 (ladders), KLU otherwise when installed, else banded
    LAPACK up to bandwidth MAX_BAND and SuperLU beyond (the choice and its measurements:
    benchmarks/README.md). The unknowns come already in reverse Cuthill–McKee order."""

    def __init__(self, A: sp.spmatrix, band):
        cplx = np.iscomplexobj(A.data)
        if band == (1, 1) and A.shape[0] >= 3:   # scipy's ?gttrf wrapper rejects n = 2
            self._tridiagonal(A, cplx)
        elif klu_available():
            self._klu(A)
        elif band is not None:
            self._banded(A, band, cplx)
        else:
            self._superlu(A)

    def _tridiagonal(self, A, cplx):
        from scipy.linalg import lapack

        dl, d, du = A.diagonal(-1).copy(), A.diagonal(0).copy(), A.diagonal(1).copy()
        trf, trs = (lapack.zgttrf, lapack.zgttrs) if cplx else (lapack.dgttrf, lapack.dgttrs)
        dl_, d_, du_, du2, ipiv, info = trf(dl, d, du)
        if info != 0:
            raise SimulationError("the network's matrix is singular at this step size")
        self.solve = lambda b: trs(dl_, d_, du_, du2, ipiv, b)[0]
        self.kind = "tridiagonal"

    def _banded(self, A, band, cplx):
        from scipy.linalg import lapack

        kl, ku = band
        P = A.tocoo()
        ab = np.zeros((2 * kl + ku + 1, A.shape[0]), dtype=A.dtype)
        ab[kl + ku + P.row - P.col, P.col] = P.data
        trf, trs = (lapack.zgbtrf, lapack.zgbtrs) if cplx else (lapack.dgbtrf, lapack.dgbtrs)
        lu, piv, info = trf(ab, kl, ku)
        if info != 0:
            raise SimulationError("the network's matrix is singular at this step size")
        self.solve = lambda b: trs(lu, kl, ku, b, piv)[0]
        self.kind = "banded"

    def _superlu(self, A):
        from scipy.sparse.linalg import splu

        try:
            lu = splu(A.tocsc(), permc_spec="COLAMD")
        except RuntimeError:
            raise SimulationError("the network's matrix is singular at this step size") from None
        self.solve = lu.solve
        self.kind = "superlu"

    def _klu(self, A):
        """KLU, checked on one solve: the binding reports a singular matrix only by printing
        on stdout and returning the right-hand side, so that solve runs with stdout muted
        and a bad residual falls back to SuperLU, which raises the proper error."""
        import PyKLU

        Ac = A.tocsc()
        Ac.indices, Ac.indptr = Ac.indices.astype(np.int32, copy=False), Ac.indptr.astype(np.int32, copy=False)
        k = PyKLU.Klu(Ac)
        b = np.linspace(1.0, 2.0, A.shape[0]) * (1 + 1j if np.iscomplexobj(Ac.data) else 1)
        with _quiet_stdout():
            x = k.solve(b)
        r = Ac @ x - b
        scale = abs(Ac) @ np.abs(x) + np.abs(b)
        if not np.all(np.isfinite(x)) or np.any(np.abs(r) > 1e-8 * scale):
            self._superlu(A)
            return
        self.solve = k.solve
        self.kind = "klu"


class _quiet_stdout:
    """File descriptor 1 sent to /dev/null for the block (C code printing on it)."""

    def __enter__(self):
        import os
        import sys

        sys.stdout.flush()
        self.saved = os.dup(1)
        null = os.open(os.devnull, os.O_WRONLY)
        os.dup2(null, 1)
        os.close(null)

    def __exit__(self, *exc):
        import os

        os.dup2(self.saved, 1)
        os.close(self.saved)


def rcm_ordering(E, G):
    """RCM permutation and the (lower, upper) bandwidth it gives, or None if too wide."""
    from scipy.sparse.csgraph import reverse_cuthill_mckee

    pat = (abs(E) + abs(G)).tocsr()
    pat = (pat + pat.T).tocsr()
    perm = reverse_cuthill_mckee(pat, symmetric_mode=True)
    P = pat[perm][:, perm].tocoo()
    band = int(np.max(np.abs(P.row - P.col), initial=0))
    return perm, (band, band) if band <= MAX_BAND else None

"""The sparse solvers behind the steppers (netsim.engine.integrators.linsolve.Factored), real and complex,
against scipy's spsolve (SuperLU with its defaults) as the reference. Tolerance: 1e-10
relative to the solution's largest entry (the matrices are well conditioned)."""
import numpy as np
import pytest
import scipy.sparse as sp
from scipy.sparse.linalg import spsolve

from netsim.errors import SimulationError
from netsim.engine.integrators.linsolve import Factored, klu_available


def _banded(n, kl, cplx, seed=0):
    rng = np.random.default_rng(seed)
    diags = [rng.uniform(-1, 1, n - abs(k)) for k in range(-kl, kl + 1)]
    A = sp.diags(diags, list(range(-kl, kl + 1)), format="csr")
    A = A + sp.identity(n) * (2 * kl + 1)        # diagonally dominant: nonsingular
    if cplx:
        A = A + 1j * sp.diags([rng.uniform(-1, 1, n)], [0])
    return A.tocsr()


KINDS = [("tridiagonal", 1), ("banded", 2), ("superlu", None), ("klu", 2)]


@pytest.mark.parametrize("cplx", [False, True])
@pytest.mark.parametrize("kind,kl", KINDS)
def test_each_solver_matches_spsolve(kind, kl, cplx, monkeypatch):
    if kind == "klu" and not klu_available():
        pytest.skip("pyklu not installed")
    if kind != "klu":
        monkeypatch.setattr("netsim.engine.integrators.linsolve.klu_available", lambda: False)
    A = _banded(500, kl or 3, cplx)
    band = (kl, kl) if kl else None
    f = Factored(A, band)
    assert f.kind == kind
    b = np.linspace(-1, 1, 500) * (1 - 0.5j if cplx else 1)
    x = f.solve(b)
    ref = spsolve(A.tocsc(), b)
    assert np.abs(x - ref).max() <= 1e-10 * np.abs(ref).max()


@pytest.mark.parametrize("klu", [False, True])
def test_a_singular_matrix_is_a_simulation_error_and_prints_nothing(klu, monkeypatch, capfd):
    if klu and not klu_available():
        pytest.skip("pyklu not installed")
    if not klu:
        monkeypatch.setattr("netsim.engine.integrators.linsolve.klu_available", lambda: False)
    A = _banded(50, 2, False).tolil()
    A[10, :] = 0.0                       # a zero row
    with pytest.raises(SimulationError, match="singular"):
        Factored(A.tocsr(), (2, 2))
    out, err = capfd.readouterr()
    assert out == "" and err == ""

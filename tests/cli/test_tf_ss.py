"""`netsim tf --ss` (issue 17): the state-space matrices of the printed G(s).

The references are the printed transfer function itself (its poles and num/den, from netsim's
own exact G(s) algorithm, which does not use the matrices: poles from the reduction's
eigenvalues, zeros from the inverse system) and the paper's eq. (22): eig(A) must reproduce
the printed poles and C (sI − A)⁻¹ B + D the printed G(s) at points around the poles, to 1e-12.
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from netsim.cli.main import main

ROOT = Path(__file__).resolve().parents[2]
RAIL = str(ROOT / "netlists" / "rail2dof_mech.yaml")
RAIL4 = str(ROOT / "netlists" / "examples" / "rail4dof_mech.yaml")


def tf_json(capsys, *argv):
    assert main(["tf", *argv, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def check_matrices(d, gtol=1e-12):
    """A, B, C, D of the JSON reproduce its poles (1e-12) and its G(s) = num/den (`gtol`)."""
    n = len(d["den"]) - 1
    A, B, C, D = (np.array(d[k], float).reshape(shape) for k, shape in
                  zip("ABCD", ((n, n), (n, 1), (1, n), (1, 1))))
    assert A.shape == (n, n) and B.shape == (n, 1) and C.shape == (1, n) and D.shape == (1, 1)
    poles = np.array([complex(*p) for p in d["poles"]])
    lam = np.linalg.eigvals(A)
    np.testing.assert_allclose(np.sort_complex(lam), np.sort_complex(poles), rtol=1e-12, atol=0)
    scale = np.abs(poles).max(initial=1.0)
    for s in scale * np.array([0.01, 0.2, 1.0, 3.0]) * np.exp(1j * np.array([0.4, 1.0, 1.3, 1.5])):
        g = (C @ np.linalg.solve(s * np.eye(n) - A, B) + D)[0, 0]
        ref = np.polyval(d["num"], s) / np.polyval(d["den"], s)
        assert abs(g - ref) <= gtol * abs(ref), s
    return A, B, C, D


def test_rail_tf_json_ss(capsys):
    """The rail model's v(body)/v(rail): --ss adds exactly A, B, C, D (order 4) to the spec's object."""
    plain = tf_json(capsys, RAIL, "--output", "v(body)")
    d = tf_json(capsys, RAIL, "--output", "v(body)", "--ss")
    assert set(plain) == {"num", "den", "poles", "zeros"}
    assert set(d) == set(plain) | {"A", "B", "C", "D"}
    assert all(d[k] == plain[k] for k in plain)
    A, _B, _C, D = check_matrices(d)
    assert A.shape == (4, 4) and D[0, 0] == 0.0


def test_rail4dof_cancelled_pitch_is_gone(capsys):
    """The 4-DOF model's own transfer_function (front rail -> v(body)): tf cancels the pitch
    poles; the matrices are its minimal realisation, order 4 (the reduction has 8 states)."""
    d = tf_json(capsys, RAIL4, "--ss")
    A, *_ = check_matrices(d)
    assert A.shape == (4, 4)
    np.testing.assert_allclose(sorted(np.linalg.eigvals(A).real),
                               [-190.94, -15.541, -12.582, -7.2156], rtol=5e-5)


def test_waveform_input_and_text(capsys):
    """--input-as waveform: x(body)/Y is eq. (22) with the integrator cancelled, A of order 4;
    the text report gains the matrices."""
    d = tf_json(capsys, RAIL, "--output", "x(body)", "--input-as", "waveform", "--ss")
    A, *_ = check_matrices(d)
    assert A.shape == (4, 4)
    assert main(["tf", RAIL, "--output", "v(body)", "--ss"]) == 0
    out = capsys.readouterr().out
    assert "state space (minimal realisation, 4 state(s)), input v(rail) [m/s], output v(body)" in out
    for name in ("A = [[", "B = [[", "C = [[", "D = [[0.]]"):
        assert name in out, name


def test_improper_is_an_input_error(capsys):
    """a(rail) over the rail's velocity is s: no state-space form; exit 2, the reason at the
    command line, no traceback; without --ss the same G(s) prints as before."""
    assert main(["tf", RAIL, "--output", "a(rail)", "--json", "--ss"]) == 2
    cap = capsys.readouterr()
    assert cap.out == ""
    assert cap.err.startswith("<command line>: error: a(rail) follows the time derivative of the"
                              " input v(rail) (source Y)")
    assert "no state-space form" in cap.err and "Traceback" not in cap.err
    d = tf_json(capsys, RAIL, "--output", "a(rail)")
    np.testing.assert_allclose(d["num"], [1.0, 0.0], rtol=1e-12, atol=0)
    assert d["den"] == [1.0]


def test_cancelled_modes_are_dropped(capsys):
    """Where `tf` cancels pole-zero pairs the matrices lose those modes too: the loudspeaker's
    i(Le)/i(amp) = 1 (both cone poles cancel: A is empty, D = 1); the thermal ladder from the
    ambient temperature to the fins (the die's fast mode, a near pair: 3 poles of 4)."""
    d = tf_json(capsys, str(ROOT / "netlists" / "examples" / "loudspeaker.yaml"), "--output",
                "i(Le)", "--ss")
    assert d["poles"] == [] and d["A"] == [] and d["B"] == [] and d["C"] == [[]]
    assert d["D"][0][0] == pytest.approx(1.0, rel=1e-12)
    d = tf_json(capsys, str(ROOT / "netlists" / "examples" / "thermal_ladder.yaml"), "--input",
                "amb", "--output", "T(fins)", "--ss")
    A, *_ = check_matrices(d, gtol=1e-6)    # the pair cancels within CANCEL_TOL = 1e-6 (relative):
    assert A.shape == (3, 3)                # both G(s) drop a residue that small

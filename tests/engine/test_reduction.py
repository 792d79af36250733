"""The exact DAE -> ODE reduction (netsim.engine.reduce) against reduced systems derived by hand.

`reduce_system` turns the assembled E·ẋ + G·x = B·u into ẏ = A·y + Σ_k B_k·u⁽ᵏ⁾ with the
probes P_y·y + Σ_k P_k·u⁽ᵏ⁾ (signals.ProbeMap). Its coordinates y are its own (any basis of
the states will do), so what is compared is what no change of basis alters: the number of
states, the eigenvalues of A, and the transfer function C·(sI − A)⁻¹·B + D at several s,
against A, B, C, D written below for a mass-spring-damper on a velocity source and a series
RLC on a voltage source; states an across source fixes are removed (a mass on the driven
node, a capacitor across the source: their law only adds a u̇ term to the source's probe);
and the velocity jump a displacement step gives through a damper is the closed form b·Y/m.
"""
from __future__ import annotations

import numpy as np
import pytest

import netsim
from netsim.engine.signals import prepare

S = np.array([0.3j, 2.0 + 5.0j, -1.0 + 40.0j, 150.0, 700.0j])   # where G(s) is compared

M, K, B = 2.0, 800.0, 6.0          # kg, N/m, N*s/m
R, L, C = 20.0, 10e-3, 1e-6        # ohm, H, F

MSD = f"""netsim: 1
name: msd
domain: translational
elements:
  S: {{type: velocity_source, nodes: [base, ground], waveform: {{shape: step, value: 1 m/s, at: 0 s}}}}
  K: {{type: spring, nodes: [base, mass], k: {K} N/m}}
  B: {{type: damper, nodes: [base, mass], b: {B} N*s/m}}
  M: {{type: mass, nodes: [mass], m: {M} kg}}
EXTRA
probes: [v(mass), f(K), v(base)]
"""
# states (v(mass), f(K)): m·v̇ = f_K + b·(u − v), ḟ_K = k·(u − v); f(K) = k·(x(base) − x(mass))
MSD_ABCD = (np.array([[-B / M, 1 / M], [-K, 0.0]]), np.array([[B / M], [K]]),
            np.array([[1.0, 0.0], [0.0, 1.0], [0.0, 0.0]]), np.array([[0.0], [0.0], [1.0]]))

RLC = f"""netsim: 1
name: rlc
domain: electrical
elements:
  V1: {{type: voltage_source, nodes: [in, ground], waveform: {{shape: step, value: 1 V, at: 0 s}}}}
  R1: {{type: resistor, nodes: [in, a], R: {R} ohm}}
  L1: {{type: inductor, nodes: [a, out], L: {L} H}}
  C1: {{type: capacitor, nodes: [out, ground], C: {C} F}}
EXTRA
probes: [i(L1), v(out), v(in)]
"""
# states (i(L1), v(out)): L·i̇ = u − R·i − v, C·v̇ = i
RLC_ABCD = (np.array([[-R / L, -1 / L], [1 / C, 0.0]]), np.array([[1 / L], [0.0]]),
            np.array([[1.0, 0.0], [0.0, 1.0], [0.0, 0.0]]), np.array([[0.0], [0.0], [1.0]]))


def _reduced(text, extra=""):
    return prepare(netsim.loads(text.replace("EXTRA", extra)))


def _g_netsim(p, s):
    """G(s) of every probe for the one source from the reduced ODE and its probe map."""
    red, pm = p.red, p.probe_map
    r = red.A.shape[0]
    drive = sum(Bk[:, :1] * s ** k for k, Bk in enumerate(red.Bk))
    out = pm.Py @ np.linalg.solve(s * np.eye(r) - red.A, drive) if r else np.zeros((pm.Py.shape[0], 1))
    for k, P in pm.Pk:
        out = out + P[:, :1] * s ** k
    return out[:, 0]


def _g_hand(abcd, s):
    A, Bm, Cm, D = abcd
    return (Cm @ np.linalg.solve(s * np.eye(A.shape[0]) - A, Bm) + D)[:, 0]


@pytest.mark.parametrize("text,abcd", [(MSD, MSD_ABCD), (RLC, RLC_ABCD)], ids=["msd", "rlc"])
def test_the_reduced_system_is_the_hand_derived_one(text, abcd):
    p = _reduced(text)
    assert p.red.A.shape == abcd[0].shape
    lam = np.sort_complex(np.linalg.eigvals(p.red.A))
    np.testing.assert_allclose(lam, np.sort_complex(np.linalg.eigvals(abcd[0])), rtol=1e-10)
    for s in S:
        np.testing.assert_allclose(_g_netsim(p, s), _g_hand(abcd, s), rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize("text,abcd,extra", [
    (MSD, MSD_ABCD, "  M0: {type: mass, nodes: [base], m: 3 kg}"),          # moves with the source
    (RLC, RLC_ABCD, "  C0: {type: capacitor, nodes: [in, ground], C: 5 uF}"),  # across the source
], ids=["mass on the driven node", "capacitor across the source"])
def test_states_an_across_source_fixes_are_removed(text, abcd, extra):
    """The element stores nothing of its own (its across variable is the drive): three
    storing elements in E, the same two states, the same G(s) of every probe."""
    p = _reduced(text, extra)
    assert np.linalg.matrix_rank(p.system.E.toarray()) == 3   # it was assembled ...
    assert p.red.A.shape == abcd[0].shape                     # ... and reduced away
    for s in S:
        np.testing.assert_allclose(_g_netsim(p, s), _g_hand(abcd, s), rtol=1e-9, atol=1e-12)


def test_the_source_probe_carries_the_removed_element_as_a_derivative_term():
    """f(S), the force the velocity source delivers, gains m0·u̇ from the mass it drives
    directly: a first-order feedthrough of the input (P_1), not a state."""
    base = MSD.replace("probes: [v(mass), f(K), v(base)]", "probes: [f(S)]")
    without, with_m0 = _reduced(base), _reduced(base, "  M0: {type: mass, nodes: [base], m: 3 kg}")
    for s in S:
        diff = _g_netsim(with_m0, s) - _g_netsim(without, s)
        np.testing.assert_allclose(np.abs(diff), 3.0 * abs(s), rtol=1e-9)


def test_the_impulse_of_a_displacement_step_is_the_closed_form():
    """A displacement step Y under a spring ∥ damper: at the jump the damper passes the
    impulse b·Y, so v(mass) jumps by b·Y/m; the spring's force jumps by k·Y; x(mass) is
    continuous (reduce.jump through the integrator's across_jump)."""
    from netsim.engine.integrators.ode import Integrator

    Y, t_jump = 0.01, 0.2
    text = MSD.replace("velocity_source", "displacement_source").replace(
        "{shape: step, value: 1 m/s, at: 0 s}", f"{{shape: step, value: {Y} m, at: {t_jump} s}}")
    text = text.replace("probes: [v(mass), f(K), v(base)]", "probes: [v(mass), f(K), x(mass)]")
    p = _reduced(text)
    it = Integrator(p.system, p.red, probe_map=p.probe_map)
    dy = it.across_jump(np.zeros(p.red.A.shape[0]), t_jump)
    jump = p.probe_map.Py @ dy
    np.testing.assert_allclose(jump, [B * Y / M, K * Y, 0.0], rtol=1e-12, atol=1e-15)

# The half-wave rectifier with a real diode: Shockley's exponential law instead of a switch.
#
#         RS       D1
#  in o--/\/\/--a--|>|--o out ------+--------+
#     |                             |        |
#   (VS) 12 V, 50 Hz              === C1    RL
#     |                             |        |
#  ground --------------------------+--------+
#
# What it shows. A `diode` with `model: shockley` is no longer switched: it is the smooth law
# (extension B1) i = is (exp(v/(n vt)) - 1), v = v(a) - v(out), a D-kind law element that netsim
# integrates with its exact derivative (Radau IIA with Newton's method). Compare it with
# netlists/examples/half_wave_rectifier.yaml, whose ideal diode has a fixed 0.7 V drop: here the
# drop grows with the current, about n vt ln(i/is) (0.6 V at 10 mA, 0.85 V at 1 A), and the
# diode never quite blocks: reversed it carries -is.
#
# The numbers: a small-signal silicon diode (is = 2.52 nA, n = 1.752, the 1N4148's SPICE model
# without its resistance and capacitance), vt = kT/q = 25.85 mV (27 C). The source's resistance
# RS = 1 ohm limits the charging pulses. tau = RL C1 = 0.47 s as in the ideal rectifier.
# The first period charges C1 from 0 (a large pulse); then each crest tops it up: v(out) ripples
# about 0.45 V below V - (drop at the pulse's current) ~ 11.0 V. The drop and the pulse shape
# are those of the diode's law: see v(a,out) at the pulses and i(D1).
#
# Checked against ngspice's diode (its D model with IS, N and the temperature set so that
# vt = 25.85 mV) in tests/engine/test_examples_nonlinear.py.
netsim: 1
name: shockley_rectifier
title: Half-wave rectifier with a Shockley diode
domain: electrical
parameters:
  V: 12 V
  f: 50 Hz
  is: 2.52 nA             # saturation current
  n: 1.752                # emission coefficient
  RS: 1 ohm               # the source's resistance
  C: 470 uF
  R: 1 kohm
elements:
  VS: {type: voltage_source, nodes: [in, ground], waveform: {shape: sine, amplitude: V, frequency: f}}
  RS: {type: resistor, nodes: [in, a], R: RS}
  D1: {type: diode, nodes: [a, out], model: shockley, is: is, n: n}   # vt: 25.85 mV by default
  C1: {type: capacitor, nodes: [out, ground], C: C}
  RL: {type: resistor, nodes: [out, ground], R: R}
analyses:
  transient: {stop: 60 ms, step: 0.05 ms, rtol: 1e-8}
probes: [v(out), i(D1), "v(a,out)", v(in)]

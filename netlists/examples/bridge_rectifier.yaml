# A full-wave (bridge) rectifier with a smoothing capacitor: four ideal diodes.
#
#          +--|>|-- p --|<|--+          D1: a -> p,  D2: ground -> p   (into the + rail p)
#          |  D1    |   D2   |          D3: n -> a,  D4: n -> ground   (out of the - rail n)
#     a o--+        C1 RL    +--o ground
#          |  D3    |   D4   |          the load (C1 and RL) between p and n
#          +--|<|-- n --|>|--+
#     VS: 12 V, 50 Hz from ground to a
#
# What it shows. Each half period two diodes conduct in series with the load: D1 and D4 while
# v(a) > 0, D2 and D3 while v(a) < 0, so the load sees |v(a)| less two diode drops, 100 ripples
# a second instead of 50. Between the pulses all four block, and then the load (p, n) would be
# connected to nothing: with ideal diodes (r_off infinite) that mode has no solution (netsim
# says so, naming the diodes, the nodes and the time). A real diode leaks: r_off = 1 Gohm here.
#
# The physics, with u = v(p) - v(n), G = 1/R + 1/r_off, w = 2 pi 50 Hz:
#   on (D1, D4, or D2, D3): u = |V sin(w t)| - 2 vf; D1's current C u' + u/R + |v(a)|/r_off
#       (its share of the load, and the leak through the blocking D2) falls to 0 just after
#       the crest, where V (C w cos(w t) + G sin(w t)) = 2 vf/R on the positive half;
#   off (all four): each side of the load leaks through two r_off, C u' = -G u - 2 vf/r_off:
#       u decays with tau = C/G (0.47 s) until |V sin(w t)| - 2 vf catches up with it;
#   the first turn-on: V sin(w t) = 2 vf, t = 0.37 ms.
# The ripple is half the half-wave rectifier's (netlists/examples/half_wave_rectifier.yaml): the
# capacitor is recharged twice a period.
#
# Probes: v(p,n) (the load's voltage: the ripple on top of 10.6 V), i(D1) and i(D2) (the pulses
# of the two halves, one after the other), v(a), i(RL). `netsim run --json` lists the events:
# the D1-D4 pair and the D2-D3 pair each turn on and off once a period.
netsim: 1
name: bridge_rectifier
title: Bridge rectifier with a smoothing capacitor
domain: electrical
parameters:
  V: 12 V                 # the source's amplitude
  f: 50 Hz
  vf: 0.7 V               # each diode's forward drop
  roff: 1 Gohm            # each diode's leakage when blocking
  C: 470 uF
  R: 1 kohm
elements:
  VS: {type: voltage_source, nodes: [a, ground], waveform: {shape: sine, amplitude: V, frequency: f}}
  D1: {type: diode, nodes: [a, p], vf: vf, r_off: roff}
  D2: {type: diode, nodes: [ground, p], vf: vf, r_off: roff}
  D3: {type: diode, nodes: [n, a], vf: vf, r_off: roff}
  D4: {type: diode, nodes: [n, ground], vf: vf, r_off: roff}
  C1: {type: capacitor, nodes: [p, n], C: C}
  RL: {type: resistor, nodes: [p, n], R: R}
analyses:
  transient: {stop: 100 ms, step: 0.1 ms, rtol: 1e-10}
probes: ["v(p,n)", i(D1), i(D2), v(a), i(RL)]

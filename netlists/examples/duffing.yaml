# The Duffing oscillator: a mass on a hardening spring, driven by a sine force.
#
#   ground ///////
#          |     |
#          K     B        K: a spring whose force is a law, f = k1 x + k3 x^3 (stiffer as it
#          |     |           deflects: a rubber mount, a leaf spring, a pre-tensioned wire)
#         [  mass  ]  m   P: a force F sin(wf t) on the mass
#
# What it shows. A `force:` law on a spring (extension B1) instead of its `k`: netsim integrates
# m x'' + b x' + k1 x + k3 x^3 = F sin(wf t) with the law's exact derivative (Radau IIA with
# Newton's method), and `f(K)` is the law's force.
#
# The physics. Its free oscillation is faster the larger it is: to the first harmonic (harmonic
# balance, x = A sin(w t - phi), x^3 ~ 3/4 A^2 x) the spring acts as k1 + 3/4 k3 A^2, so
#     w^2 = w0^2 (1 + 3/4 (k3/k1) A^2),      w0 = sqrt(k1/m) = 20 rad/s,
# the backbone curve; driven, the amplitude A at each frequency w solves
#     [(w0^2 (1 + 3/4 (k3/k1) A^2) - w^2)^2 + (b w/m)^2] A^2 = (F/m)^2,
# whose peak leans to the right along the backbone: A = 48.2 mm at w = 20.66 rad/s (3.3 % above
# w0; with zeta = 0.1 the peak lies where w^2 = backbone - 2 zeta^2 w0^2). A linear spring would
# peak at w0 with F/(b w0) = 50 mm. Stronger forcing leans it further, until the curve folds
# over (from F = 10 N here) and the response jumps between two branches (hysteresis):
# try --set F=12 at several wf, from rest and from a large x0.
# The cubic term also makes a third harmonic (3 wf): 0.34 % of the first here.
#
# Probes: x(mass) (from rest, the oscillation builds up over 1/(zeta w0) = 0.5 s to about
# 48 mm), f(K) (the spring's force: 21.5 N at the crest, where a linear k1 would give 19.3 N),
# v(mass). tests/engine/test_examples_nonlinear.py checks the peak against the backbone and the
# free period against the exact (elliptic) one.
netsim: 1
name: duffing
title: Duffing oscillator, a hardening spring driven near resonance
domain: translational
parameters:
  m1: 1 kg
  k1: 400 N/m             # the linear stiffness: w0 = 20 rad/s
  k3: 2e4 N/m^3           # the cubic (hardening) stiffness
  b1: 4 N*s/m             # zeta = b1/(2 sqrt(k1 m1)) = 0.1
  F: 4 N                  # the force's amplitude
  wf: 20.66 rad/s         # its frequency, at the peak
  x0: 0 m                 # the start: from rest (the test starts it near its steady state)
  v0: 0 m/s
elements:
  M: {type: mass, nodes: [mass], m: m1}
  K: {type: spring, nodes: [mass, ground], force: k1*x + k3*x^3}
  B: {type: damper, nodes: [mass, ground], b: b1}
  P: {type: force_source, nodes: [ground, mass], waveform: {shape: sine, amplitude: F, frequency: wf}}
analyses:
  transient: {stop: 3 s, step: 5 ms, rtol: 1e-7, initial: {x(mass): x0, v(mass): v0}}
probes: [x(mass), v(mass), f(K)]

# Base step: the floor under a mass-spring-damper jumps up by 10 mm at t = 0.2 s.
#
#         [  mass  ]  m
#          |     |
#          K     B
#          |     |
#        ==== base ====   y(t) = 10 mm for t >= 0.2 s (a step of the displacement_source)
#
# At the jump the spring is compressed by the step at once: its force jumps by k*Y. The
# damper's ends move apart infinitely fast for an instant: it passes an impulse b*Y to the
# mass, whose velocity jumps from 0 to b*Y/m (here 4 * 0.01 / 1 = 0.04 m/s). Afterwards the
# mass rings down around its new rest position y = Y:
#   x(t) = Y + exp(-zeta wn s) (A cos(wd s) + B sin(wd s)),  s = t - 0.2 s,
#   A = -Y,  B = (b Y/m + zeta wn A) / wd,  wn = sqrt(k/m) = 20 rad/s,  zeta = 0.1,
#   wd = wn sqrt(1 - zeta^2).
# netsim simulates the impulse exactly (netsim check announces it); remove the damper and the
# mass starts from rest instead, x = Y (1 - cos(wn s)).
netsim: 1
name: base_step
title: SDOF base step (an impulse through the damper)
domain: translational
parameters:
  m1: 1 kg
  k1: 400 N/m
  b1: 4 N*s/m
  Y: 10 mm
elements:
  M: {type: mass, nodes: [mass], m: m1}
  K: {type: spring, nodes: [base, mass], k: k1}
  B: {type: damper, nodes: [base, mass], b: b1}
  Yb: {type: displacement_source, nodes: [base, ground],
       waveform: {shape: step, value: Y, at: 0.2 s}}
analyses:
  transient: {stop: 2 s, step: 1 ms}
probes: [x(base), x(mass), v(mass), f(K), f(B)]

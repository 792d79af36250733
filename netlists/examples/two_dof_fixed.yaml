# Two masses between two walls (a 2-DOF chain fixed at both ends), undamped.
#
#   |wall|--K1--[ m1 ]--K2--[ m2 ]--K3--|wall|
#
# With m1 = m2 = m and k1 = k2 = k3 = k the equations are
#   m x1'' = -2k x1 + k x2,   m x2'' = k x1 - 2k x2,
# and the two modes are the masses moving together, w1 = sqrt(k/m) = 10 rad/s (1.5915 Hz),
# and against each other, w2 = sqrt(3k/m) = 17.32 rad/s (2.7566 Hz). Undamped: both have
# zeta = 0 ("undamped" in netsim modes). The three springs form a loop through ground, so
# one combination of their forces is fixed by the others: that is not a mode (no 0 Hz here).
#
# Released from x1 = 10 mm, x2 = 0 (both at rest) the motion is half of each mode:
#   x1 = 5 mm (cos w1 t + cos w2 t),   x2 = 5 mm (cos w1 t - cos w2 t).
netsim: 1
name: two_dof_fixed
title: 2-DOF chain fixed at both ends, undamped
domain: translational
parameters:
  m1: 1 kg
  k1: 100 N/m
elements:
  M1: {type: mass, nodes: [x1], m: m1}
  M2: {type: mass, nodes: [x2], m: m1}
  K1: {type: spring, nodes: [ground, x1], k: k1}
  K2: {type: spring, nodes: [x1, x2], k: k1}
  K3: {type: spring, nodes: [x2, ground], k: k1}
analyses:
  transient: {stop: 5 s, step: 1 ms, initial: {x(x1): 10 mm}}
  modes:
probes: [x(x1), x(x2), v(x1), f(K2)]

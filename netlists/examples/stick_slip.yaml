# Stick-slip: a mass on a spring, dragged by a moving belt through Coulomb friction.
#
#   ground ///|--/\/\/\--[ mass ]        K: spring k to the wall
#                        ========> belt moves at vb (a velocity source)
#                           F: dry friction between the mass and the belt
#
# What it shows. A `friction` (extension B2) is a switched element with two modes: `stuck`
# (no relative velocity: the friction force is whatever holds the mass to the belt, as long as
# it stays within the breakaway force Fs) and `sliding` (the force is Fc sign(v_rel), Fc <= Fs).
# The belt drags the mass until the spring pulls harder than Fs, the mass slips back, and the
# belt catches it again: the squeal of a brake, a creaking door, a bowed violin string.
#
# The physics (w = sqrt(k/m) = 20 rad/s, x_e = Fc/k = 7.5 mm the slip's centre):
#   1. From rest the belt slides under the mass (v_rel = v - vb < 0): m x'' = -k x + Fc, so
#      x = x_e (1 - cos w t), v = (Fc/(m w)) sin w t, until v reaches vb at sin(w t1) = m w vb/Fc:
#      t1 = 36.5 ms. The spring then holds only k x1 = 0.38 N < Fs: the mass sticks.
#   2. Stuck, it rides with the belt, x grows at vb, until k x = Fs (x = 10 mm): t2 = 117.4 ms.
#   3. It slips back about x_e: with u0 = (Fs - Fc)/k and w0 = vb/w, x - x_e = u0 cos w s +
#      w0 sin w s, until v = vb again after w s = 2 pi - 2 atan2(u0, w0) (slip: 267.8 ms), at
#      x = 2 x_e - Fs/k = 5 mm, where the spring's 1 N is within Fs: it sticks again.
#   4. Stuck for 2 (Fs - Fc)/(k vb) = 50 ms, back to k x = Fs: a limit cycle of 317.8 ms
#      (slip 267.8 ms + stick 50 ms); the stick phase does not depend on the mass.
# Probes: v(mass) (flat at vb while stuck, a sine arc while slipping), x(mass) (ramps at vb while
# stuck, 5 to 10 mm; arcs between 1.9 and 13.1 mm while slipping), f(F) (the friction force: +-Fc while sliding, the holding force k x
# while stuck, breaking away when it reaches Fs). `netsim run --json` lists the events.
netsim: 1
name: stick_slip
title: Stick-slip of a mass on a moving belt
domain: translational
parameters:
  m1: 0.5 kg              # the mass
  k1: 200 N/m             # the spring to the wall: w = 20 rad/s
  Fc: 1.5 N               # sliding (Coulomb) friction
  Fs: 2 N                 # breakaway (static) friction, >= Fc
  vb: 0.1 m/s             # the belt's speed
elements:
  M:  {type: mass, nodes: [mass], m: m1}
  K:  {type: spring, nodes: [mass, ground], k: k1}
  F:  {type: friction, nodes: [mass, belt], coulomb: Fc, static: Fs}   # v_rel = v(mass) - v(belt)
  VB: {type: velocity_source, nodes: [belt, ground], waveform: vb}
analyses:
  transient: {stop: 1.5 s, step: 1 ms, rtol: 1e-10}
probes: [v(mass), x(mass), f(F), f(K)]

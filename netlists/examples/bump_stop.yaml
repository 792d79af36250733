# A suspended mass hitting its bump stops: contact, rebound and the energy each hit takes.
#
#            ground ////////////
#              |             |        S: a rubber stop, free while -g < x < g (the gap g),
#              K            [S]          a spring ks and a damper bs once it is touched
#              |             |
#           [        mass        ]  m   kicked from rest at x = 0 with v0 (a pothole)
#
# What it shows. A `stop` (extension B2) is a switched element: `free` (no force) inside its
# range [lower, upper] of the deflection d = x(mass) - x(ground), `contact` beyond it, where it
# pushes with f = ks (d - upper) + bs d' (above; the same with `lower` below) but never pulls.
# netsim locates each contact and each release exactly and integrates each mode exactly.
#
# The physics, piece by piece (each piece a linear oscillator, solved in closed form):
#   free:    m x'' = -k x,  w0 = sqrt(k/m) = 10 rad/s; from x = 0, v0 = 0.5 m/s the free
#            amplitude v0/w0 = 50 mm exceeds the gap g = 30 mm, so the mass reaches the stop at
#            t_c = asin(g w0/v0)/w0 = 64.35 ms, at v_c = v0 cos(w0 t_c) = 0.4 m/s;
#   contact: m x'' = -k x - ks (x - g) - bs x'  (stiffer: sqrt((k + ks)/m) = 40 rad/s,
#            damped by bs): a damped oscillation about ks g/(k + ks) = 28.1 mm;
#   release: when the stop's force ks (x - g) + bs x' falls to 0 (with bs > 0 while the stop
#            is still compressed, x > g: it cannot pull), the mass leaves it slower than it came:
#            the first hit, at 0.4 m/s, sends it back at 0.19 m/s (t = 117 ms).
# Each hit takes energy (bs works only in contact): the mass leaves each stop slower than it
# came (a coefficient of restitution below 1), so the free amplitude shrinks hit after hit, the
# upper stop and the lower one in turn. What shrinks is the part beyond the gap (A^2 - g^2 goes
# down by nearly the same factor each hit): the mass grazes the stops ever more lightly, and
# since nothing damps it between the stops its amplitude tends to g.
#
# Probes: x(mass) (its peaks clipped just beyond +-g), v(mass) (the rebound velocity after each hit),
# f(S) (half-sine force pulses, never negative on the upper stop, never positive on the lower).
# `netsim run --json` lists the events (contact, free) with their times; the summary counts them.
netsim: 1
name: bump_stop
title: A suspended mass hitting its bump stops
domain: translational
parameters:
  m1: 100 kg              # the mass
  k1: 10 kN/m             # its suspension spring: w0 = 10 rad/s (1.59 Hz)
  ks: 150 kN/m            # the stop's rubber stiffness
  bs: 2400 N*s/m          # the stop's damping (zeta = bs/(2 sqrt((k1 + ks) m1)) = 0.3 in contact)
  g: 30 mm                # the gap to each stop
  v0: 0.5 m/s             # the initial kick
elements:
  M: {type: mass, nodes: [mass], m: m1}
  K: {type: spring, nodes: [mass, ground], k: k1}
  S: {type: stop, nodes: [mass, ground], k: ks, b: bs, lower: -g, upper: g}
analyses:
  transient:
    stop: 2 s
    step: 1 ms
    rtol: 1e-10
    initial: {v(mass): v0}
probes: [x(mass), v(mass), f(S), f(K)]

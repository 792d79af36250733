# The paper's 2-DOF rail vehicle (netlists/rail2dof_mech.yaml) made nonlinear (extension B):
# a hardening secondary spring and bump stops on the primary suspension.
#
# - K1, the secondary spring, is progressive, as an air spring is: f = k1·x + k3·x³, where x
#   is its deflection x(bogie) − x(body) from rest. At the linear model's largest secondary
#   deflection (about 3 mm) the cubic term adds half of the linear force.
# - S2, the bump stops, limit the primary suspension's travel to ±4 mm: beyond it a stiff,
#   damped rubber stop (ks, bs) pushes back. The linear model's primary deflection reaches
#   about 5 mm, so the bogie strikes them every crank turn.
#
# Run it beside the linear model and compare the RMS of v(body) and a(body) (docs/paper.md
# lists both); `netsim run --json` lists every contact of S2 under analyses.transient.events.
netsim: 1
name: rail2dof_nonlinear
title: 2-DOF rail vehicle with a hardening secondary spring and primary bump stops
domain: translational
parameters:
  m1: 0.794 kg          # body (wagon)
  m2: 0.748 kg          # bogie
  b1: 57.53 N*s/m       # secondary suspension damping
  b2: 57.53 N*s/m       # primary suspension damping
  k1: 400 N/m           # secondary suspension stiffness at rest
  k3: 2.2e7 N/m^3       # ... and its hardening
  k2: 400 N/m           # primary suspension stiffness
  ks: 2e4 N/m           # bump stop stiffness (rubber)
  bs: 50 N*s/m          # ... and damping
  travel: 4 mm          # primary travel before the bump stops
  crank: 0.025 m        # crank length R
  rod: 0.084 m          # connecting rod length l
  speed: 74 rpm         # crank speed
elements:
  M1: {type: mass, nodes: [body], m: m1}
  M2: {type: mass, nodes: [bogie], m: m2}
  K1: {type: spring, nodes: [bogie, body], force: k1*x + k3*x^3}   # a law of its deflection x
  B1: {type: damper, nodes: [bogie, body], b: b1}
  K2: {type: spring, nodes: [rail, bogie], k: k2}
  B2: {type: damper, nodes: [rail, bogie], b: b2}
  S2: {type: stop, nodes: [rail, bogie], k: ks, b: bs, lower: -travel, upper: travel}
  Y:  {type: displacement_source, nodes: [rail, ground],
       waveform: {shape: crank_slider, crank: crank, rod: rod, speed: speed}}
analyses:
  transient: {stop: 6 s, step: 1 ms, rtol: 1e-6}
probes: [v(body), a(body), x(body), x(bogie), x(rail), f(K1), f(S2)]

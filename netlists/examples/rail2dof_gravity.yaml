# The paper's 2-DOF rail vehicle (netlists/rail2dof_mech.yaml) under gravity, started from its
# static equilibrium (extension B3).
#
# The weights are force sources of −m·g on each mass. The operating point is the static sag:
# the secondary spring carries the body's weight, the primary both, so the bogie sinks by
# (m1 + m2)·g/k2 and the body by that plus m1·g/k1. `initial: equilibrium` starts the run
# there, so the crank-slider's motion is added on top of the sag: the network is linear, and
# its response is the paper's plus a constant (compare x(body) here and in the linear model).
# `modes` is the same as the linear model's: gravity moves the point, not the dynamics.
netsim: 1
name: rail2dof_gravity
title: 2-DOF rail vehicle under gravity, from static equilibrium
domain: translational
parameters:
  m1: 0.794 kg          # body (wagon)
  m2: 0.748 kg          # bogie
  b1: 57.53 N*s/m       # secondary suspension damping
  b2: 57.53 N*s/m       # primary suspension damping
  k1: 400 N/m           # secondary suspension stiffness
  k2: 400 N/m           # primary suspension stiffness
  g: 9.81 m/s^2         # gravity
  crank: 0.025 m        # crank length R
  rod: 0.084 m          # connecting rod length l
  speed: 74 rpm         # crank speed
elements:
  M1: {type: mass, nodes: [body], m: m1}
  M2: {type: mass, nodes: [bogie], m: m2}
  K1: {type: spring, nodes: [bogie, body], k: k1}
  B1: {type: damper, nodes: [bogie, body], b: b1}
  K2: {type: spring, nodes: [rail, bogie], k: k2}
  B2: {type: damper, nodes: [rail, bogie], b: b2}
  W1: {type: force_source, nodes: [ground, body], waveform: -m1*g}    # the body's weight
  W2: {type: force_source, nodes: [ground, bogie], waveform: -m2*g}   # the bogie's weight
  Y:  {type: displacement_source, nodes: [rail, ground],
       waveform: {shape: crank_slider, crank: crank, rod: rod, speed: speed}}
analyses:
  operating_point: {}
  modes: {}
  transient: {stop: 6 s, step: 1 ms, rtol: 1e-9, initial: equilibrium}
probes: [v(body), a(body), x(body), x(bogie), f(K1), f(K2)]

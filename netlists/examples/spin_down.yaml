# A flywheel spinning down on a viscous bearing — the rotational cousin of an RC discharge.
#
#   shaft o-----+-----------+      A flywheel of inertia J spins at w0 = 100 rad/s at t = 0.
#               |           |      Nothing drives it; the bearing's viscous torque b*w slows it:
#            [J1] J      [B1] b        J dw/dt = -b w   =>   w(t) = w0 exp(-t/t_m),  t_m = J/b = 2 s
#               |           |      Its angle grows to phi(inf) = w0 t_m = 200 rad (about 32 turns).
#  ground ------+-----------+      A torque source `motor`, switched off, is the input of the
#                                  transfer function w/tau = 1/(J s + b).
#
# In the rotational domain the across variable is the angular velocity w (rad/s) and the
# through variable the torque tau (N*m); ground is the inertial frame (not turning). The
# domain's own symbols read as probes: w(node), phi(node) (its angle), alpha(node) (its
# angular acceleration), tau(element). The generic v, x, a, f work as well.
netsim: 1
name: spin_down
title: Flywheel spinning down on a viscous bearing
domain: rotational            # a default only: each element's type fixes its domain
parameters:
  J: 0.5 kg*m^2               # flywheel inertia
  b: 0.25 N*m*s/rad           # bearing damping
  w0: 100 rad/s               # initial speed (about 955 rpm)
  t_m: J/b                    # mechanical time constant, 2 s
elements:
  J1: {type: inertia, nodes: [shaft], J: J}                 # referenced to ground: one node
  B1: {type: rotary_damper, nodes: [shaft, ground], b: b}   # tau(B1) = b*(w(shaft) - 0)
  motor: {type: torque_source, nodes: [ground, shaft], waveform: 0}   # switched off: 0 N*m
analyses:
  transient:
    stop: 5*t_m               # five time constants: 10 s
    step: 10 ms
    rtol: 1e-9
    initial: {w(shaft): w0}   # the only state: the flywheel's speed
  # speed per motor torque: G(s) = 1/(J s + b), one pole at -1/t_m (netsim tf)
  transfer_function: {input: motor, output: w(shaft)}
probes: [w(shaft), phi(shaft), alpha(shaft), tau(B1)]

# A DC motor driving an inertia through a rotary damper into a hardening torsion spring: a
# law across a coupler (mobility through netsim.analogies.multi).
netsim: 1
name: dcm_law
parameters: {R: 1 ohm, L: 0.5 mH, K: 0.05 V*s/rad, J1: 1e-4 kg*m^2, b: 1e-3 N*m*s/rad, k: 2 N*m/rad, k3: 50 N*m/rad^3}
elements:
  V1: {type: voltage_source, nodes: [in, ground], waveform: {shape: sine, amplitude: 12 V, frequency: 20 Hz}}
  R1: {type: resistor, nodes: [in, m1], R: R}
  L1: {type: inductor, nodes: [m1, m2], L: L}
  M:  {type: dc_motor, nodes: [m2, ground, rotor, ground], K: K}
  J1: {type: inertia, nodes: [rotor], J: J1}
  B:  {type: rotary_damper, nodes: [rotor, shaft], b: b}
  K1: {type: torsion_spring, nodes: [shaft, ground], torque: k*x + k3*x^3}
probes: [w(rotor), w(shaft), i(L1), "tau(M.b)", tau(K1), tau(B)]
analyses:
  transient: {stop: 0.1 s, step: 0.2 ms}

# A DC motor (R, L, K) driving an inertia through a damper into a torsion spring: no gear.
netsim: 1
name: dcm_spring
parameters: {R: 1 ohm, L: 0.5 mH, K: 0.05 V*s/rad, J1: 1e-4 kg*m^2, b: 1e-3 N*m*s/rad, k: 2 N*m/rad}
elements:
  V1: {type: voltage_source, nodes: [in, ground], waveform: {shape: step, value: 12 V}}
  R1: {type: resistor, nodes: [in, m1], R: R}
  L1: {type: inductor, nodes: [m1, m2], L: L}
  M:  {type: dc_motor, nodes: [m2, ground, rotor, ground], K: K}
  J1: {type: inertia, nodes: [rotor], J: J1}
  B:  {type: rotary_damper, nodes: [rotor, shaft], b: b}
  K1: {type: torsion_spring, nodes: [shaft, ground], k: k}
probes: [w(rotor), w(shaft), i(L1), "tau(M.b)", "f(M.a)", "v(M.a)", tau(K1), tau(B)]
analyses:
  transient: {stop: 0.2 s, step: 0.5 ms}

# The DC motor + gear + inertias of contract A2, driven by a sine that starts at 0.
netsim: 1
name: dcm_gear_sine
parameters: {R: 1 ohm, L: 0.5 mH, K: 0.05 V*s/rad, J1: 1e-4 kg*m^2, J2: 4e-3 kg*m^2, n: 5, b: 1e-3 N*m*s/rad}
elements:
  V1: {type: voltage_source, nodes: [in, ground], waveform: {shape: sine, amplitude: 12 V, frequency: 5 Hz}}
  R1: {type: resistor, nodes: [in, m1], R: R}
  L1: {type: inductor, nodes: [m1, m2], L: L}
  M:  {type: dc_motor, nodes: [m2, ground, rotor, ground], K: K}
  J1: {type: inertia, nodes: [rotor], J: J1}
  G:  {type: gear, nodes: [rotor, ground, load, ground], n: n}
  J2: {type: inertia, nodes: [load], J: J2}
  B:  {type: rotary_damper, nodes: [load, ground], b: b}
probes: [w(rotor), w(load), i(L1), "tau(M.b)", "f(M.a)", "v(M.a)", "tau(G.a)", "tau(G.b)"]
analyses:
  transient: {stop: 0.5 s, step: 1 ms}

# A hydraulic cylinder: a flow source into a chamber (fluid capacitance), a leak orifice
# (fluid resistance), the piston (area A) pushing a mass on a spring and a damper.
netsim: 1
name: cylinder
parameters: {A: 2e-3 m^2, C: 1e-11 m^3/Pa, Rl: 5e10 Pa*s/m^3, m: 20 kg, k: 4e5 N/m, b: 800 N*s/m}
elements:
  Q1: {type: flow_source, nodes: [ground, chamber], waveform: {shape: step, value: 1e-4 m^3/s}}
  C1: {type: fluid_capacitance, nodes: [chamber], C: C}
  R1: {type: fluid_resistance, nodes: [chamber, ground], R: Rl}
  P:  {type: piston, nodes: [chamber, ground, rod, ground], A: A}
  M1: {type: mass, nodes: [rod], m: m}
  K1: {type: spring, nodes: [rod, ground], k: k}
  D1: {type: damper, nodes: [rod, ground], b: b}
probes: [p(chamber), q(R1), "q(P.a)", "f(P.b)", v(rod), x(rod), f(K1)]
analyses:
  transient: {stop: 0.3 s, step: 0.5 ms}

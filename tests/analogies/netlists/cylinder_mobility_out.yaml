# mobility analogy (force-current, the paper's "second similarity theory") of cylinder (cylinder.yaml), written by `netsim dual`.
# Converted into electrical: hydraulic S = 1, translational S = 1; each element says which element of cylinder it stands for.
netsim: 1
name: cylinder_mobility
title: "cylinder — mobility analog"
domain: electrical
analog_of: "cylinder.yaml"
parameters:                 # as in cylinder
  A: "2e-3 m^2"
  C: "1e-11 m^3/Pa"
  Rl: "5e10 Pa*s/m^3"
  m: "20 kg"
  k: "4e5 N/m"
  b: "800 N*s/m"
elements:
  I_Q1: {type: current_source, nodes: [ground, chamber], waveform: {shape: "step", value: "1e-4 m^3/s", gain: "1 A\u00b7s\u00b7m^-3"}}   # from Q1 (flow_source)
  C_C1: {type: capacitor, nodes: [chamber, ground], C: "(C) / (1 m^3\u00b7Pa^-1\u00b7F^-1)"}   # from C1 (fluid_capacitance)
  R_R1: {type: resistor, nodes: [chamber, ground], R: "(Rl) * (1 ohm\u00b7m^3\u00b7Pa^-1\u00b7s^-1)"}   # from R1 (fluid_resistance)
  R_P: {type: gyrator, nodes: [chamber, ground, rod, ground], r: "(1 ohm) / (((A) / (1 m^2)))"}   # from P (piston)
  C_M1: {type: capacitor, nodes: [rod, ground], C: "(m) / (1 kg\u00b7F^-1)"}   # from M1 (mass)
  L_K1: {type: inductor, nodes: [rod, ground], L: "(1 H\u00b7N\u00b7m^-1) / (k)"}   # from K1 (spring)
  R_D1: {type: resistor, nodes: [rod, ground], R: "(1 ohm\u00b7N\u00b7s\u00b7m^-1) / (b)"}   # from D1 (damper)
map:                        # this netlist's probes -> the source's
  "v(chamber)": "p(chamber)"
  "i(R_R1)": "q(R1)"
  "i(R_P.a)": "q(P.a)"
  "i(R_P.b)": "f(P.b)"
  "v(rod)": "v(rod)"
  "x(rod)": "x(rod)"
  "i(L_K1)": "f(K1)"
scale:                      # per converted domain: this value x scale = the source's
  hydraulic: {across: 1 Pa·V^-1, through: 1 m^3·A^-1·s^-1}
  translational: {across: 1 m·V^-1·s^-1, through: 1 N·A^-1}
analyses:
  transient: {stop: "0.3 s", step: "0.5 ms"}
probes:
  - "v(chamber)"
  - "i(R_R1)"
  - "i(R_P.a)"
  - "i(R_P.b)"
  - "v(rod)"
  - "x(rod)"
  - "i(L_K1)"

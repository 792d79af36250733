# impedance analogy (force-voltage, the paper's "first similarity theory") of cylinder (cylinder.yaml), written by `netsim dual`.
# Converted into electrical: hydraulic S = 1, translational S = 1; each element says which element of cylinder it stands for.
# Nodes DOMAIN_mK are the meshes of that domain's part of the source network:
#   hydraulic_m1: inside Q1, C1
#   hydraulic_m2: inside C1, R1
#   hydraulic_m3: inside R1, P.a
#   translational_m1: inside P.b, M1
#   translational_m2: inside M1, K1
#   translational_m3: inside K1, D1
netsim: 1
name: cylinder_impedance
title: "cylinder — impedance analog"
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
  V_Q1: {type: voltage_source, nodes: [ground, hydraulic_m1], waveform: {shape: "step", value: "1e-4 m^3/s", gain: "1 V\u00b7s\u00b7m^-3"}}   # from Q1 (flow_source)
  L_C1: {type: inductor, nodes: [hydraulic_m2, hydraulic_m1], L: "(C) / (1 m^3\u00b7Pa^-1\u00b7H^-1)"}   # from C1 (fluid_capacitance)
  R_R1: {type: resistor, nodes: [hydraulic_m3, hydraulic_m2], R: "1 / ((Rl) * (1 m^3\u00b7ohm^-1\u00b7Pa^-1\u00b7s^-1))"}   # from R1 (fluid_resistance)
  R_P: {type: gyrator, nodes: [ground, hydraulic_m3, ground, translational_m1], r: "(1 ohm) / (-1 / ((A) / (1 m^2)))"}   # from P (piston)
  L_M1: {type: inductor, nodes: [translational_m1, translational_m2], L: "(m) / (1 kg\u00b7H^-1)"}   # from M1 (mass)
  C_K1: {type: capacitor, nodes: [translational_m2, translational_m3], C: "(1 F\u00b7N\u00b7m^-1) / (k)"}   # from K1 (spring)
  R_D1: {type: resistor, nodes: [translational_m3, ground], R: "(b) / (1 N\u00b7s\u00b7m^-1\u00b7ohm^-1)"}   # from D1 (damper)
map:                        # this netlist's probes -> the source's
  "i(L_C1)": "p(chamber)"
  "v(hydraulic_m3,hydraulic_m2)": "q(R1)"
  "v(ground,hydraulic_m3)": "q(P.a)"
  "v(ground,translational_m1)": "f(P.b)"
  "i(L_M1)": "v(rod)"
  "x(L_M1)": "x(rod)"
  "v(translational_m2,translational_m3)": "f(K1)"
scale:                      # per converted domain: this value x scale = the source's
  hydraulic: {across: 1 Pa·A^-1, through: 1 m^3·V^-1·s^-1}
  translational: {across: 1 m·A^-1·s^-1, through: 1 N·V^-1}
analyses:
  transient: {stop: "0.3 s", step: "0.5 ms"}
probes:
  - "i(L_C1)"
  - "v(hydraulic_m3,hydraulic_m2)"
  - "v(ground,hydraulic_m3)"
  - "v(ground,translational_m1)"
  - "i(L_M1)"
  - "x(L_M1)"
  - "v(translational_m2,translational_m3)"

# impedance analogy (force-voltage, the paper's "first similarity theory") of skyhook (skyhook.yaml), written by `netsim dual`.
# Converted into electrical: translational S = 100; each element says which element of skyhook it stands for.
# Nodes DOMAIN_mK are the meshes of that domain's part of the source network:
#   translational_m1: inside Y, K2, M2
#   translational_m2: inside M2, D1, F1
#   translational_m3: inside K1, D1
#   translational_m4: inside M1, F1
netsim: 1
name: skyhook_impedance_s100
title: "skyhook — impedance analog"
domain: electrical
analog_of: "skyhook.yaml"
parameters:                 # as in skyhook
  m1: "400 kg"
  m2: "40 kg"
  k1: "2e4 N/m"
  k2: "2e5 N/m"
  b: "1500 N*s/m"
elements:
  I_Y: {type: current_source, nodes: [ground, translational_m1], waveform: {shape: "sine", amplitude: "0.05 m/s", frequency: "1.5 Hz", gain: "1 A\u00b7s\u00b7m^-1"}}   # from Y (velocity_source)
  C_K2: {type: capacitor, nodes: [translational_m1, ground], C: "(100 F\u00b7N\u00b7m^-1) / (k2)"}   # from K2 (spring)
  L_M2: {type: inductor, nodes: [translational_m1, translational_m2], L: "(m2) / (100 kg\u00b7H^-1)"}   # from M2 (mass)
  C_K1: {type: capacitor, nodes: [translational_m3, ground], C: "(100 F\u00b7N\u00b7m^-1) / (k1)"}   # from K1 (spring)
  R_D1: {type: resistor, nodes: [translational_m2, translational_m3], R: "(b) / (100 N\u00b7s\u00b7m^-1\u00b7ohm^-1)"}   # from D1 (damper)
  L_M1: {type: inductor, nodes: [translational_m4, ground], L: "(m1) / (100 kg\u00b7H^-1)"}   # from M1 (mass)
  V_F1: {type: voltage_source, nodes: [translational_m2, translational_m4], control: "i(L_M1)", gain: "20 V\u00b7A^-1"}   # from F1 (force_source)
  E1: {type: vcvs, nodes: [s, ground], control: "i(L_M1)", gain: "1 V\u00b7A^-1"}   # from E1 (as it is)
  Rs: {type: resistor, nodes: [s, ground], R: "1 kohm"}   # from Rs (as it is)
  G1: {type: cccs, nodes: [ground, t], control: "v(translational_m3)", gain: "0.1 A\u00b7V^-1"}   # from G1 (as it is)
  Rt: {type: resistor, nodes: [t, ground], R: "10 ohm"}   # from Rt (as it is)
map:                        # this netlist's probes -> the source's
  "i(L_M1)": "v(body)"
  "i(L_M2)": "v(wheel)"
  "v(translational_m3)": "f(K1)"
  "v(translational_m2,translational_m4)": "f(F1)"
  "v(s)": "v(s)"
  "v(t)": "v(t)"
scale:                      # per converted domain: this value x scale = the source's
  translational: {across: 1 m·A^-1·s^-1, through: 100 N·V^-1}
analyses:
  transient: {stop: "2 s", step: "2 ms"}
probes:
  - "i(L_M1)"
  - "i(L_M2)"
  - "v(translational_m3)"
  - "v(translational_m2,translational_m4)"
  - "v(s)"
  - "v(t)"

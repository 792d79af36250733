# mobility analogy (force-current, the paper's "second similarity theory") of skyhook (skyhook.yaml), written by `netsim dual`.
# Converted into electrical: translational S = 100; each element says which element of skyhook it stands for.
netsim: 1
name: skyhook_mobility_s100
title: "skyhook — mobility analog"
domain: electrical
analog_of: "skyhook.yaml"
parameters:                 # as in skyhook
  m1: "400 kg"
  m2: "40 kg"
  k1: "2e4 N/m"
  k2: "2e5 N/m"
  b: "1500 N*s/m"
elements:
  V_Y: {type: voltage_source, nodes: [road, ground], waveform: {shape: "sine", amplitude: "0.05 m/s", frequency: "1.5 Hz", gain: "1 V\u00b7s\u00b7m^-1"}}   # from Y (velocity_source)
  L_K2: {type: inductor, nodes: [road, wheel], L: "(100 H\u00b7N\u00b7m^-1) / (k2)"}   # from K2 (spring)
  C_M2: {type: capacitor, nodes: [wheel, ground], C: "(m2) / (100 kg\u00b7F^-1)"}   # from M2 (mass)
  L_K1: {type: inductor, nodes: [wheel, body], L: "(100 H\u00b7N\u00b7m^-1) / (k1)"}   # from K1 (spring)
  R_D1: {type: resistor, nodes: [wheel, body], R: "(100 ohm\u00b7N\u00b7s\u00b7m^-1) / (b)"}   # from D1 (damper)
  C_M1: {type: capacitor, nodes: [body, ground], C: "(m1) / (100 kg\u00b7F^-1)"}   # from M1 (mass)
  I_F1: {type: current_source, nodes: [body, ground], control: "v(body)", gain: "20 A\u00b7V^-1"}   # from F1 (force_source)
  E1: {type: vcvs, nodes: [s, ground], control: "v(body)", gain: "1 V\u00b7V^-1"}   # from E1 (as it is)
  Rs: {type: resistor, nodes: [s, ground], R: "1 kohm"}   # from Rs (as it is)
  G1: {type: cccs, nodes: [ground, t], control: "i(L_K1)", gain: "0.1 A\u00b7A^-1"}   # from G1 (as it is)
  Rt: {type: resistor, nodes: [t, ground], R: "10 ohm"}   # from Rt (as it is)
map:                        # this netlist's probes -> the source's
  "v(body)": "v(body)"
  "v(wheel)": "v(wheel)"
  "i(L_K1)": "f(K1)"
  "i(I_F1)": "f(F1)"
  "v(s)": "v(s)"
  "v(t)": "v(t)"
scale:                      # per converted domain: this value x scale = the source's
  translational: {across: 1 m·V^-1·s^-1, through: 100 N·A^-1}
analyses:
  transient: {stop: "2 s", step: "2 ms"}
probes:
  - "v(body)"
  - "v(wheel)"
  - "i(L_K1)"
  - "i(I_F1)"
  - "v(s)"
  - "v(t)"

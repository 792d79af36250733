# impedance analogy (force-voltage, the paper's "first similarity theory") of loudspeaker (loudspeaker.yaml), written by `netsim dual`.
# Converted into electrical: translational S = 1; each element says which element of loudspeaker it stands for.
# Nodes DOMAIN_mK are the meshes of that domain's part of the source network:
#   translational_m1: inside VC.b, M1
#   translational_m2: inside M1, K1
#   translational_m3: inside K1, D1
netsim: 1
name: loudspeaker_impedance
title: "loudspeaker — impedance analog"
domain: electrical
analog_of: "loudspeaker.yaml"
parameters:                 # as in loudspeaker
  Re: "6 ohm"
  Le: "0.5 mH"
  Bl: "7 T*m"
  m: "12 g"
  k: "2000 N/m"
  b: "1.5 N*s/m"
elements:
  V1: {type: voltage_source, nodes: [in, ground], waveform: {shape: "sine", amplitude: "2 V", frequency: "60 Hz"}}   # from V1 (as it is)
  Rc: {type: resistor, nodes: [in, a], R: "Re"}   # from Rc (as it is)
  Lc: {type: inductor, nodes: [a, b], L: "Le"}   # from Lc (as it is)
  R_VC: {type: gyrator, nodes: [b, ground, ground, translational_m1], r: "(1 ohm) / (-1 / ((Bl) / (1 T\u00b7m)))"}   # from VC (voice_coil)
  L_M1: {type: inductor, nodes: [translational_m1, translational_m2], L: "(m) / (1 kg\u00b7H^-1)"}   # from M1 (mass)
  C_K1: {type: capacitor, nodes: [translational_m2, translational_m3], C: "(1 F\u00b7N\u00b7m^-1) / (k)"}   # from K1 (spring)
  R_D1: {type: resistor, nodes: [translational_m3, ground], R: "(b) / (1 N\u00b7s\u00b7m^-1\u00b7ohm^-1)"}   # from D1 (damper)
map:                        # this netlist's probes -> the source's
  "i(L_M1)": "v(cone)"
  "x(L_M1)": "x(cone)"
  "i(Lc)": "i(Lc)"
  "v(ground,translational_m1)": "f(VC.b)"
  "v(b)": "v(VC.a)"
  "v(translational_m2,translational_m3)": "f(K1)"
  "v(translational_m3)": "f(D1)"
scale:                      # per converted domain: this value x scale = the source's
  translational: {across: 1 m·A^-1·s^-1, through: 1 N·V^-1}
analyses:
  transient: {stop: "50 ms", step: "0.1 ms"}
probes:
  - "i(L_M1)"
  - "x(L_M1)"
  - "i(Lc)"
  - "v(ground,translational_m1)"
  - "v(b)"
  - "v(translational_m2,translational_m3)"
  - "v(translational_m3)"

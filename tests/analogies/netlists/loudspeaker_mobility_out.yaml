# mobility analogy (force-current, the paper's "second similarity theory") of loudspeaker (loudspeaker.yaml), written by `netsim dual`.
# Converted into electrical: translational S = 1; each element says which element of loudspeaker it stands for.
netsim: 1
name: loudspeaker_mobility
title: "loudspeaker — mobility analog"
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
  N_VC: {type: transformer, nodes: [b, ground, cone, ground], n: "((Bl) / (1 T\u00b7m))"}   # from VC (voice_coil)
  C_M1: {type: capacitor, nodes: [cone, ground], C: "(m) / (1 kg\u00b7F^-1)"}   # from M1 (mass)
  L_K1: {type: inductor, nodes: [cone, ground], L: "(1 H\u00b7N\u00b7m^-1) / (k)"}   # from K1 (spring)
  R_D1: {type: resistor, nodes: [cone, ground], R: "(1 ohm\u00b7N\u00b7s\u00b7m^-1) / (b)"}   # from D1 (damper)
map:                        # this netlist's probes -> the source's
  "v(cone)": "v(cone)"
  "x(cone)": "x(cone)"
  "i(Lc)": "i(Lc)"
  "i(N_VC.b)": "f(VC.b)"
  "v(b)": "v(VC.a)"
  "i(L_K1)": "f(K1)"
  "i(R_D1)": "f(D1)"
scale:                      # per converted domain: this value x scale = the source's
  translational: {across: 1 m·V^-1·s^-1, through: 1 N·A^-1}
analyses:
  transient: {stop: "50 ms", step: "0.1 ms"}
probes:
  - "v(cone)"
  - "x(cone)"
  - "i(Lc)"
  - "i(N_VC.b)"
  - "v(b)"
  - "i(L_K1)"
  - "i(R_D1)"

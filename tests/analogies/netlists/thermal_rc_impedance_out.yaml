# impedance analogy (force-voltage, the paper's "first similarity theory") of thermal_rc (thermal_rc.yaml), written by `netsim dual`.
# Converted into electrical: thermal S = 1; each element says which element of thermal_rc it stands for.
# Nodes DOMAIN_mK are the meshes of that domain's part of the source network:
#   thermal_m1: inside Ta, Cs, Rb
#   thermal_m2: inside H1, Cd
#   thermal_m3: inside Cd, Ra, Cs
netsim: 1
name: thermal_rc_impedance
title: "thermal_rc — impedance analog"
domain: electrical
analog_of: "thermal_rc.yaml"
parameters:                 # as in thermal_rc
  P: "10 W"
  C1: "2 J/K"
  C2: "20 J/K"
  R1: "0.5 K/W"
  R2: "2 K/W"
elements:
  I_Ta: {type: current_source, nodes: [thermal_m1, ground], waveform: "(300 K) * 1 A\u00b7K^-1"}   # from Ta (temperature_source)
  V_H1: {type: voltage_source, nodes: [thermal_m2, ground], waveform: {shape: "step", value: "P", gain: "1 V\u00b7W^-1"}}   # from H1 (heat_flow_source)
  L_Cd: {type: inductor, nodes: [thermal_m2, thermal_m3], L: "(C1) / (1 J\u00b7K^-1\u00b7H^-1)"}   # from Cd (heat_capacity)
  R_Ra: {type: resistor, nodes: [thermal_m3, ground], R: "1 / ((R1) * (1 W\u00b7ohm^-1\u00b7K^-1))"}   # from Ra (thermal_resistance)
  L_Cs: {type: inductor, nodes: [thermal_m3, thermal_m1], L: "(C2) / (1 J\u00b7K^-1\u00b7H^-1)"}   # from Cs (heat_capacity)
  R_Rb: {type: resistor, nodes: [thermal_m1, ground], R: "1 / ((R2) * (1 W\u00b7ohm^-1\u00b7K^-1))"}   # from Rb (thermal_resistance)
map:                        # this netlist's probes -> the source's
  "i(L_Cd)": "T(die)"
  "i(L_Cs)": "T(sink)"
  "v(thermal_m3)": "heat(Ra)"
  "v(thermal_m1)": "heat(Rb)"
  "v(thermal_m1,ground)": "heat(Ta)"
scale:                      # per converted domain: this value x scale = the source's
  thermal: {across: 1 K·A^-1, through: 1 W·V^-1}
analyses:
  transient: {stop: "100 s", step: "0.1 s", initial: {"i(L_Cd)": 300.0, "i(L_Cs)": 300.0}}
probes:
  - "i(L_Cd)"
  - "i(L_Cs)"
  - "v(thermal_m3)"
  - "v(thermal_m1)"
  - "v(thermal_m1,ground)"

# mobility analogy (force-current, the paper's "second similarity theory") of thermal_rc (thermal_rc.yaml), written by `netsim dual`.
# Converted into electrical: thermal S = 1; each element says which element of thermal_rc it stands for.
netsim: 1
name: thermal_rc_mobility
title: "thermal_rc — mobility analog"
domain: electrical
analog_of: "thermal_rc.yaml"
parameters:                 # as in thermal_rc
  P: "10 W"
  C1: "2 J/K"
  C2: "20 J/K"
  R1: "0.5 K/W"
  R2: "2 K/W"
elements:
  V_Ta: {type: voltage_source, nodes: [amb, ground], waveform: "(300 K) * 1 V\u00b7K^-1"}   # from Ta (temperature_source)
  I_H1: {type: current_source, nodes: [ground, die], waveform: {shape: "step", value: "P", gain: "1 A\u00b7W^-1"}}   # from H1 (heat_flow_source)
  C_Cd: {type: capacitor, nodes: [die, ground], C: "(C1) / (1 J\u00b7K^-1\u00b7F^-1)"}   # from Cd (heat_capacity)
  R_Ra: {type: resistor, nodes: [die, sink], R: "(R1) * (1 ohm\u00b7W\u00b7K^-1)"}   # from Ra (thermal_resistance)
  C_Cs: {type: capacitor, nodes: [sink, ground], C: "(C2) / (1 J\u00b7K^-1\u00b7F^-1)"}   # from Cs (heat_capacity)
  R_Rb: {type: resistor, nodes: [sink, amb], R: "(R2) * (1 ohm\u00b7W\u00b7K^-1)"}   # from Rb (thermal_resistance)
map:                        # this netlist's probes -> the source's
  "v(die)": "T(die)"
  "v(sink)": "T(sink)"
  "i(R_Ra)": "heat(Ra)"
  "i(R_Rb)": "heat(Rb)"
  "i(V_Ta)": "heat(Ta)"
scale:                      # per converted domain: this value x scale = the source's
  thermal: {across: 1 K·V^-1, through: 1 W·A^-1}
analyses:
  transient: {stop: "100 s", step: "0.1 s", initial: {"v(die)": 300.0, "v(sink)": 300.0}}
probes:
  - "v(die)"
  - "v(sink)"
  - "i(R_Ra)"
  - "i(R_Rb)"
  - "i(V_Ta)"

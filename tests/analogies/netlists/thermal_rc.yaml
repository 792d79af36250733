# A thermal RC ladder: heat into a die, through two resistances and a heat capacity to an
# ambient held by a temperature source.
netsim: 1
name: thermal_rc
parameters: {P: 10 W, C1: 2 J/K, C2: 20 J/K, R1: 0.5 K/W, R2: 2 K/W}
elements:
  Ta: {type: temperature_source, nodes: [amb, ground], waveform: 300 K}
  H1: {type: heat_flow_source, nodes: [ground, die], waveform: {shape: step, value: P}}
  Cd: {type: heat_capacity, nodes: [die], C: C1}
  Ra: {type: thermal_resistance, nodes: [die, sink], R: R1}
  Cs: {type: heat_capacity, nodes: [sink], C: C2}
  Rb: {type: thermal_resistance, nodes: [sink, amb], R: R2}
probes: [T(die), T(sink), heat(Ra), heat(Rb), heat(Ta)]
analyses:
  transient: {stop: 100 s, step: 0.1 s, initial: {T(die): 300 K, T(sink): 300 K}}

# A heat capacity heated by a step of heat flow, cooled through a nonlinear thermal
# resistance (a heat law of the temperature difference v).
netsim: 1
name: thermal_law
domain: thermal
elements:
  Q: {type: heat_flow_source, nodes: [a, ground], waveform: {shape: step, value: 50 W}}
  C: {type: heat_capacity, nodes: [a], C: 200 J/K}
  R: {type: thermal_resistance, nodes: [a, ground], heat: 2 W/K*v + 0.01 W/K^2*v*abs(v)}
probes: [T(a), heat(R)]
analyses:
  transient: {stop: 200 s, step: 0.5 s}

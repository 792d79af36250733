# A pressure source filling a tank (a nonlinear fluid capacitance: volume law) through an
# orifice (a square-root-like flow law, smoothed) and a pipe inertance law.
netsim: 1
name: hydraulic_laws
domain: hydraulic
parameters: {c1: 1e-9 m^3/Pa, c3: 1e-20 m^3/Pa^3, g: 2e-8 m^3*s^-1*Pa^-1, i1: 1e6 Pa*s^2/m^3}
elements:
  P:  {type: pressure_source, nodes: [in, ground], waveform: {shape: sine, amplitude: 2e5 Pa, frequency: 5 Hz}}
  R:  {type: fluid_resistance, nodes: [in, a], flow: g*v*(1 + (v/1e5 Pa)^2)}
  I:  {type: fluid_inertance, nodes: [a, b], flow: x/i1 + x^3/(i1*1 Pa^2*s^2)*1e-6}
  C:  {type: fluid_capacitance, nodes: [b, ground], volume: c1*v + c3*v^3}
probes: [p(a), p(b), q(R), q(I), q(C)]
analyses:
  transient: {stop: 0.4 s, step: 0.5 ms}

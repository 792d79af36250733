# A mass on a linear spring with a quadratic damper (f = c2*v*|v|) between the mass and a
# driven base, released from an initial displacement.
netsim: 1
name: quad_damper
parameters: {m: 2 kg, k: 800 N/m, c2: 30 N*s^2/m^2}
elements:
  Y:  {type: velocity_source, nodes: [base, ground], waveform: {shape: sine, amplitude: 0.3 m/s, frequency: 3 Hz}}
  M:  {type: mass, nodes: [body], m: m}
  K:  {type: spring, nodes: [body, base], k: k}
  B:  {type: damper, nodes: [body, base], force: c2*v*abs(v)}
probes: [v(body), x(body), f(K), f(B), f(Y)]
analyses:
  transient: {stop: 1 s, step: 1 ms, initial: {x(body): 0.02 m}}

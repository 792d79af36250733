# A mass on a spring and a damper both given by laws that are linear (stamped as the linear
# elements).
netsim: 1
name: linear_law
parameters: {m: 1 kg, k1: 400 N/m, b: 3 N*s/m}
elements:
  F:  {type: force_source, nodes: [body, ground], waveform: {shape: step, value: 10 N}}
  M:  {type: mass, nodes: [body], m: m}
  K:  {type: spring, nodes: [body, ground], force: k1*x}
  B:  {type: damper, nodes: [body, ground], force: 2*b*v/2}
probes: [v(body), x(body), f(K), f(B)]
analyses:
  transient: {stop: 0.5 s, step: 1 ms}

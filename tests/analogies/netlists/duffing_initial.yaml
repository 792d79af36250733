# The Duffing oscillator released from a displaced, moving state: the spring law starts
# at g(x0), the inductor law of its dual at g(λ0).
netsim: 1
name: duffing_initial
parameters: {m: 1 kg, k1: 400 N/m, k3: 2e6 N/m^3, b: 2 N*s/m}
elements:
  F:  {type: force_source, nodes: [body, ground], waveform: {shape: sine, amplitude: 20 N, frequency: 4 Hz}}
  M:  {type: mass, nodes: [body], m: m}
  K:  {type: spring, nodes: [body, ground], force: k1*x + k3*x^3}
  B:  {type: damper, nodes: [body, ground], b: b}
probes: [v(body), x(body), f(K), f(B)]
analyses:
  transient: {stop: 1 s, step: 1 ms, initial: {x(body): 0.03 m, v(body): -0.2 m/s}}

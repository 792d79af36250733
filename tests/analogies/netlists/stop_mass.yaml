# A mass hitting a bump stop: a switched element, which has no analog.
netsim: 1
name: stop_mass
elements:
  F:  {type: force_source, nodes: [body, ground], waveform: {shape: step, value: 10 N}}
  M:  {type: mass, nodes: [body], m: 1 kg}
  K:  {type: spring, nodes: [body, ground], force: 400 N/m*x + 1e6 N/m^3*x^3}
  S:  {type: stop, nodes: [body, ground], k: 1e5 N/m, upper: 10 mm}
probes: [v(body)]
analyses:
  transient: {stop: 0.5 s, step: 1 ms}

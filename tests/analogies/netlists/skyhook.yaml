# A quarter car with a sky-hook damper (a force source controlled by the body's velocity)
# and an electrical sensor: a vcvs whose control is the body's velocity.
netsim: 1
name: skyhook
parameters: {m1: 400 kg, m2: 40 kg, k1: 2e4 N/m, k2: 2e5 N/m, b: 1500 N*s/m}
elements:
  Y:  {type: velocity_source, nodes: [road, ground], waveform: {shape: sine, amplitude: 0.05 m/s, frequency: 1.5 Hz}}
  K2: {type: spring, nodes: [road, wheel], k: k2}
  M2: {type: mass, nodes: [wheel], m: m2}
  K1: {type: spring, nodes: [wheel, body], k: k1}
  D1: {type: damper, nodes: [wheel, body], b: b}
  M1: {type: mass, nodes: [body], m: m1}
  F1: {type: force_source, nodes: [body, ground], control: v(body), gain: 2000 N*s/m}
  E1: {type: vcvs, nodes: [s, ground], control: v(body), gain: 1}
  Rs: {type: resistor, nodes: [s, ground], R: 1 kohm}
  G1: {type: cccs, nodes: [ground, t], control: f(K1), gain: 1e-3}
  Rt: {type: resistor, nodes: [t, ground], R: 10 ohm}
probes: [v(body), v(wheel), f(K1), f(F1), v(s), v(t)]
analyses:
  transient: {stop: 2 s, step: 2 ms}

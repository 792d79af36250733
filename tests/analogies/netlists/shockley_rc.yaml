# A half-wave rectifier with a Shockley diode (a law of B1, written by netsim from its
# model) and a resistor law diode, smoothing capacitor and load: its mechanical dual is a
# mass behind two nonlinear dampers.
netsim: 1
name: shockley_rc
parameters: {Rs: 10 ohm, C: 100 uF, Rl: 1 kohm, is2: 1e-14 A, vt: 25.85 mV}
elements:
  V1: {type: voltage_source, nodes: [in, ground], waveform: {shape: sine, amplitude: 5 V, frequency: 50 Hz}}
  R1: {type: resistor, nodes: [in, a], R: Rs}
  D1: {type: diode, nodes: [a, out], model: shockley, is: 1e-12 A, n: 1.5}
  D2: {type: resistor, nodes: [a, out], current: is2*(exp(v/vt) - 1)}
  C1: {type: capacitor, nodes: [out, ground], C: C}
  R2: {type: resistor, nodes: [out, ground], R: Rl}
probes: [v(out), v(a), i(D1), i(D2), i(R1)]
analyses:
  transient: {stop: 40 ms, step: 0.05 ms}

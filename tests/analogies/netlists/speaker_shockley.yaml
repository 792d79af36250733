# A loudspeaker driven through a Shockley diode (a law of the electrical part, copied as it
# is); only the mechanical part is converted.
netsim: 1
name: speaker_shockley
parameters: {Re: 6 ohm, Le: 0.5 mH, Bl: 7 T*m, m: 12 g, k: 2000 N/m, b: 1.5 N*s/m}
elements:
  V1: {type: voltage_source, nodes: [in, ground], waveform: {shape: sine, amplitude: 2 V, frequency: 60 Hz}}
  Rc: {type: resistor, nodes: [in, a0], R: Re}
  Dd: {type: diode, nodes: [a0, a], model: shockley, is: 1e-12 A}
  Rb: {type: resistor, nodes: [a, b], R: 1 ohm}
  VC: {type: voice_coil, nodes: [b, ground, cone, ground], Bl: Bl}
  M1: {type: mass, nodes: [cone], m: m}
  K1: {type: spring, nodes: [cone, ground], k: k}
  D1: {type: damper, nodes: [cone, ground], b: b}
probes: [i(Dd), v(cone), x(cone), i(Rb), "f(VC.b)", "v(VC.a)", f(K1), f(D1)]
analyses:
  transient: {stop: 50 ms, step: 0.1 ms}

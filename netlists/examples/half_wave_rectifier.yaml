# A half-wave rectifier with a smoothing capacitor: an ideal diode charging a reservoir.
#
#         D1 (vf)
#  in o----|>|----o out ------+--------+
#     |                       |        |
#   (VS) 12 V, 50 Hz        === C1    RL   the load
#     |                       |        |
#  ground --------------------+--------+
#
# What it shows. An ideal `diode` (extension B2) is a switched element: `on`, it holds
# v(in) - v(out) = vf (r_on = 0); `off`, it carries nothing (r_off = infinite). It turns off
# when its current falls to 0 and on when its voltage rises to vf. netsim finds each instant
# exactly and integrates the linear circuit of each mode exactly.
#
# The physics, one period after the other (w = 2 pi 50 Hz, tau = RL C1 = 0.47 s):
#   off at t = 0 (nothing across it); on when the source reaches vf: sin(w t) = vf/V, t = 0.19 ms;
#   on:  v(out) = V sin(w t) - vf follows the source, the diode's current
#        i = C V w cos(w t) + (V sin(w t) - vf)/R charges C1 and feeds the load, until it falls
#        to 0 just after the crest: V (C w cos(w t) + sin(w t)/R) = vf/R, w t = pi - asin(..) - psi
#        (psi = atan2(C w, 1/R)), 0.02 ms after the crest: v_off = 11.3 V;
#   off: C1 alone feeds the load, v(out) = v_off exp(-(t - t_off)/tau), until the rising source
#        catches up with it again, V sin(w t) - vf = v(out), 0.9 ms before the next crest.
# The ripple: about v_off (1 - exp(-T/tau)) = 0.45 V per period T = 20 ms (the usual estimate
# I_load/(f C) = 11.3 mA/(50 Hz 470 uF) = 0.48 V): a bigger capacitor or a bigger load
# resistance smooths more, and the diode conducts for an ever shorter time in ever higher pulses.
#
# Probes: v(out) (the saw-tooth ripple between 10.85 and 11.3 V), v(in), i(D1) (a current pulse
# of 0.9 ms a period, 1.77 A at its start, C V w cos(w t_on) with r_on = 0: 150 times the load's
# 11 mA: what a real diode's r_on and the source's resistance limit), i(RL). `netsim run --json` lists the events.
netsim: 1
name: half_wave_rectifier
title: Half-wave rectifier with a smoothing capacitor
domain: electrical
parameters:
  V: 12 V                 # the source's amplitude
  f: 50 Hz                # the mains frequency
  vf: 0.7 V               # the diode's forward drop (a silicon diode)
  C: 470 uF               # the reservoir capacitor
  R: 1 kohm               # the load
elements:
  VS: {type: voltage_source, nodes: [in, ground], waveform: {shape: sine, amplitude: V, frequency: f}}
  D1: {type: diode, nodes: [in, out], vf: vf}     # anode in, cathode out; ideal (r_on 0, r_off inf)
  C1: {type: capacitor, nodes: [out, ground], C: C}
  RL: {type: resistor, nodes: [out, ground], R: R}
analyses:
  transient: {stop: 100 ms, step: 0.1 ms, rtol: 1e-10}
probes: [v(out), v(in), i(D1), i(RL)]

# A moving-coil loudspeaker on an impedance bench: its electrical input impedance Z(f).
#
#  plus o--/\/\/--o coil --LLLL--o emf ==[ a  VC  b ]== cone ---+--------+--------+
#       |    Re               Le      |    (voice_coil, Bl)    |       |        |
#    (amp)                            |                      [Mms]   [Kms]    [Rms]
#       |                             |                        |       |        |
#  ground ----------------------------+          ground -------+-------+--------+
#  (electrical: the coil)                        (translational: the cone, its suspension)
#
# What it models. The voice coil is a resistance Re and an inductance Le; it sits in the magnet's
# gap, so it is a coupler of kind transformer between the electrical and the translational
# domain: the back-EMF is v(VC.a) = Bl*v(cone) and the force on the cone Bl*i(VC.a) (Bl, the
# "force factor", in T*m = N/A = V*s/m). The cone is a mass Mms on the suspension's stiffness
# Kms = 1/Cms (surround and spider) with the mechanical losses Rms: a damped single-DOF oscillator.
#
# How the impedance is measured. A bench drives the speaker with a known current and reads the
# voltage across its terminals: Z = v(plus)/i(amp). Here the current source `amp` is that
# bench: the transfer function and the ac analysis from `amp` to v(plus) ARE Z(f), in V/A = ohm.
#
# The analogy it shows. Seen from the electrical terminals the cone's mechanical impedance
# Zm = j w Mms + Rms + Kms/(j w) (force per velocity) becomes an electrical impedance (Bl)^2/Zm:
# the transformer (Bl) turns the mass into a capacitor Mms/Bl^2, the compliance into an inductor
# Cms*Bl^2 and the losses into a resistor Bl^2/Rms, all in PARALLEL (the mobility analogy: a series
# mechanical impedance is a parallel electrical one). So
#     Z(f) = Re + j w Le + (Bl)^2 / (j w Mms + Rms + Kms/(j w)),        w = 2 pi f,
# and Z peaks where Zm is smallest, at the mechanical resonance fs = 1/(2 pi sqrt(Mms Cms)):
#     fs = 45.94 Hz,   |Z(fs)| ~ Re + Bl^2/Rms = 40.81 ohm   (Re = 5.6 ohm far below and above it).
# Far above fs the cone no longer moves and the coil's inductance takes over: |Z| tends to
# |Re + j w Le| (11.4 ohm at 4 kHz).
#
# The numbers: the Thiele-Small parameters of a 6.5-inch woofer (a data sheet gives Re, Le, Bl,
# Mms, Cms and Rms, or Qms = 2 pi fs Mms/Rms = 2.89 and Qes = 2 pi fs Mms Re/Bl^2 = 0.459).
# The transient: a 0.1 A sine at fs from rest; the cone's oscillation builds up with the
# mechanical time constant 2 Mms/Rms = 20 ms to 0.1 A * Bl/Rms = 0.54 m/s, and the terminal
# voltage to 0.1 A * |Z(fs)| = 4.08 V (a current drive adds no electrical damping).
netsim: 1
name: loudspeaker
title: Moving-coil loudspeaker, input impedance
parameters:
  Re: 5.6 ohm                 # voice-coil resistance (DC)
  Le: 0.4 mH                  # voice-coil inductance
  Bl: 6.5 T*m                 # force factor
  Mms: 12 g                   # moving mass: cone, coil and the air it carries
  Cms: 1 mm/N                 # suspension compliance (stiffness 1000 N/m)
  Rms: 1.2 N*s/m              # mechanical losses
  ws: 1 rad/sqrt(Mms*Cms)     # the mechanical resonance, 288.7 rad/s (fs = 45.94 Hz)
  I: 0.1 A                    # the bench's test current
elements:
  amp: {type: current_source, nodes: [ground, plus],          # pushes i(amp) into `plus`
        waveform: {shape: sine, amplitude: I, frequency: ws}}
  Re:  {type: resistor, nodes: [plus, coil], R: Re}
  Le:  {type: inductor, nodes: [coil, emf], L: Le}
  VC:  {type: voice_coil, nodes: [emf, ground, cone, ground], Bl: Bl}   # a: the coil, b: the cone
  Mms: {type: mass, nodes: [cone], m: Mms}
  Kms: {type: spring, nodes: [cone, ground], k: 1/Cms}
  Rms: {type: damper, nodes: [cone, ground], b: Rms}
analyses:
  transient: {stop: 0.2 s, step: 0.1 ms, rtol: 1e-10}
  # Z(s) = v(plus)/i(amp): improper (it grows like s*Le), its poles the cone's resonance
  transfer_function: {input: amp, output: v(plus)}
  # |Z(f)| from 5 Hz to 5 kHz, 200 frequencies; v(cone) per ampere is Bl/Zm
  ac: {start: 5 Hz, stop: 5 kHz, points: 200 total, input: amp, outputs: [v(plus), v(cone)]}
probes: [v(plus), i(Le), v(cone), x(cone), "v(VC.a)", "f(VC.b)"]

# A 4-DOF rail vehicle: the paper's 2-DOF model (Pehlivan, Mizrak, Esen; Table II) grown into a
# car body that bounces AND pitches, on two bogies. Degrees of freedom: body bounce x(body),
# body pitch phi(body_pitch), front bogie x(bogie_front), rear bogie x(bogie_rear).
#
#            body_rear            body (centre of mass)          body_front
#   body:        o=====================+==========================o      rigid_bar: m, J, a, b
#                |   secondary (k1 || b1)                         |   secondary (k1 || b1)
#   bogies:  [bogie_rear] m2                                 [bogie_front] m2
#                |   primary (k2 || b2)                           |   primary (k2 || b2)
#   rails:   rail_rear  <- Y_rear = Y_front delayed          rail_front <- Y_front: crank-slider
#
# How the paper's 2-DOF values split over the 4-DOF model (all written out below):
#   - the paper's body mass m1 is HALF the car body: the body is 2*m1, shared by two bogies;
#   - each bogie is the paper's bogie m2, on its own primary suspension (k2 || b2), and
#     carries its half of the body through its own secondary suspension (k1 || b1).
#   So when both rails move together (delay 0) the body only bounces, and its bounce is
#   exactly the paper's 2-DOF response: each half is the paper's model. Pitch is what is new.
#
# Geometry: the rig is a laboratory model (the body is a 1.6 kg board), so the lengths are a
# 1:50 model of a 25 m coach on bogie centres 17.5 m: body length 0.5 m, bogie centres
# (the wheelbase here) 0.35 m, the centre of mass midway (a = b = 0.175 m). The body is a
# uniform board: J = m*L^2/12 about its centre of mass.
#
# Speed: the paper's crank turns at 74 rpm (1.2333 Hz) and the paper has no train speed. Read
# the crank as a track irregularity met once per rail length (jointed track: one dip per rail,
# 25 m rails at full scale, 0.5 m on the model): the train then runs at
#   train_speed = rail_length * (crank turns per second) = 0.5 m * 1.2333 1/s = 0.6167 m/s
# (30.8 m/s = 111 km/h at full scale, the same frequency). The rear bogie meets every dip
# wheelbase / train_speed = 0.5676 s after the front one: the rear rail's waveform is the
# front one with `delay:` that long (0.7 of a crank period).
#
# Sign conventions: displacements and velocities are upward; pitch is positive nose up (the
# front rises): v(body_front) = v(body) + a*w(body_pitch), v(body_rear) = v(body) - b*w(body_pitch).
# The rigid bar is linear (small angles). The rig's 25 mm crank on a 0.35 m wheelbase pitches the
# body up to 0.15 rad (8.7 deg), where sin(phi) and phi differ by 0.4 %: fine for a study.
#
# What to expect (`modes`, rails held still): eight real poles, every mode overdamped.
#   bounce: -7.2156, -12.582, -15.541, -190.94 1/s: exactly the paper's 2-DOF poles (eq. 22)
#   pitch:  -7.1836, -9.3303, -27.287, -216.53 1/s
# With a = b and equal halves the two never mix: the transfer function from the front rail to
# the bounce v(body) is half the paper's eq. (22) (DC gain 0.5: one rail lifts half the body's
# centre), and the pitch poles cancel out of it (`netsim tf` says so). The ac analysis drives the
# front rail alone: at 74 rpm the body's centre moves 0.58 times the rail and the body pitches
# 3.2 rad per metre of rail (1/(2a) = 2.86 rad/m at low frequency: the body tilts over its wheelbase).
#
#   netsim run netlists/examples/rail4dof_mech.yaml --plot   transient, transfer function, modes, ac
#   netsim check netlists/examples/rail4dof_mech.yaml         the network explained
netsim: 1
name: rail4dof_mech
title: 4-DOF rail vehicle (body bounce and pitch, two bogies) from the paper's Table II
domain: translational
parameters:
  m1: 0.794 kg          # the paper's body (wagon) mass: here HALF the car body
  m2: 0.748 kg          # the paper's bogie mass: each bogie
  b1: 57.53 N*s/m       # secondary suspension damping, each bogie
  b2: 57.53 N*s/m       # primary suspension damping, each bogie
  k1: 400 N/m           # secondary suspension stiffness, each bogie
  k2: 400 N/m           # primary suspension stiffness, each bogie
  crank: 0.025 m        # crank length R
  rod: 0.084 m          # connecting rod length l
  speed: 74 rpm         # crank speed
  body_mass: 2*m1                       # 1.588 kg
  body_length: 0.5 m                    # L (1:50 of 25 m)
  wheelbase: 0.35 m                     # bogie centres 2a (1:50 of 17.5 m)
  a: wheelbase/2                        # centre of mass to the front bogie (0.175 m)
  b: wheelbase/2                        # centre of mass to the rear bogie (0.175 m)
  body_J: body_mass*body_length**2/12   # uniform board: 0.033083 kg*m^2
  rail_length: 0.5 m                    # one crank turn per rail length (1:50 of 25 m)
  train_speed: rail_length*speed/(2*pi) # 0.6167 m/s (speed in rad/s over 2 pi rad per turn)
  rear_delay: wheelbase/train_speed     # 0.5676 s: the rear bogie meets each dip this much later
elements:
  body: {type: part, part: rigid_bar, m: body_mass, J: body_J, a: a, b: b,
         ports: {front: body_front, rear: body_rear, cg: body, pitch: body_pitch}}
  M_front: {type: mass, nodes: [bogie_front], m: m2}
  M_rear:  {type: mass, nodes: [bogie_rear], m: m2}
  secondary_front: {type: part, part: suspension, ports: {top: bogie_front, bottom: body_front}, k: k1, b: b1}
  secondary_rear:  {type: part, part: suspension, ports: {top: bogie_rear, bottom: body_rear}, k: k1, b: b1}
  primary_front:   {type: part, part: suspension, ports: {top: rail_front, bottom: bogie_front}, k: k2, b: b2}
  primary_rear:    {type: part, part: suspension, ports: {top: rail_rear, bottom: bogie_rear}, k: k2, b: b2}
  Y_front: {type: displacement_source, nodes: [rail_front, ground],
            waveform: {shape: crank_slider, crank: crank, rod: rod, speed: speed}}
  Y_rear:  {type: displacement_source, nodes: [rail_rear, ground],
            waveform: {shape: crank_slider, crank: crank, rod: rod, speed: speed, delay: rear_delay}}
analyses:
  transient: {stop: 6 s, step: 1 ms, rtol: 1e-9}
  transfer_function: {input: Y_front, output: v(body)}   # body bounce per front rail velocity
  modes:                                                # eight poles, rails held still
  ac: {start: 0.1 Hz, stop: 100 Hz, points: 50, input: Y_front,  # Bode plots per front rail velocity
       outputs: [v(body), w(body_pitch), v(bogie_front), v(bogie_rear)]}
probes: [x(body), a(body), phi(body_pitch), w(body_pitch), x(bogie_front), x(bogie_rear),
         v(rail_front), v(rail_rear)]        # bounce, pitch, both bogies, both excitations

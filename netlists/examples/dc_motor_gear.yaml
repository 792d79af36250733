# A permanent-magnet DC motor switched onto 12 V, driving a load inertia through a gearbox.
#
#         Ra        La          M (dc_motor, K)            G (gear, n)
#  in o--/\/\/--o--LLLL--o emf ==[ a | b ]== rotor ==[ a | b ]== load
#     |                  |       |       |    |       |       |    |
#   (Vs)                 |       |       |  [Jm]      |       |  [JL]  [BL]
#     |                  |       |       |    |       |       |    |
#  ground ---------------+-------+    ground --+------+    ground --+-----+
#  (electrical)                       (rotational: the motor's shaft and the load shaft)
#
# What it models. The armature is a resistance Ra and an inductance La in series. The motor is
# an ideal two-port, a coupler of kind transformer: its back-EMF is v(M.a) = K*w(rotor) and the
# torque it puts on the rotor is K*i(M.a) (for a DC motor the torque constant in N*m/A and the
# EMF constant in V*s/rad are the same number K: the coupler is lossless). The gearbox is a
# second transformer, w(rotor) = n*w(load): the load turns n times slower and feels n times the
# torque. The load has an inertia JL and viscous friction BL; the rotor has its own inertia Jm.
#
# The analogy it shows. In the mobility analogy angular velocity is a voltage and torque a
# current: an inertia is a capacitor to ground, a viscous friction a resistor, a gear an ideal
# transformer, and the motor itself a transformer of ratio K between the armature and the shaft.
# Seen from the armature, the whole mechanism is a capacitor Jeff/K^2 in parallel with a resistor
# K^2/Beff, where everything is referred to the motor shaft through the gear:
#     Jeff = Jm + JL/n^2 = 2.5e-5 kg*m^2,     Beff = BL/n^2 = 1e-5 N*m*s/rad.
#
# The numbers (a small 12 V gearmotor; the catalogue gives Ra, La, K and Jm):
#     electrical time constant   tau_e = La/Ra          = 0.5 ms
#     mechanical time constant   tau_m = Ra*Jeff/K^2    = 20 ms  (the rotor's start-up)
# With i the armature current and w the rotor speed, the step response obeys the 2x2 system
#     La di/dt = Vs - Ra i - K w,        Jeff dw/dt = K i - Beff w,
# whose characteristic polynomial s^2 + (Ra/La + Beff/Jeff) s + (Ra Beff + K^2)/(La Jeff) has the
# real roots s1 = -51.73 1/s and s2 = -1948.67 1/s (about -1/tau_m and -1/tau_e: tau_e << tau_m).
# From rest, w(t) = w_inf [1 + (s2 e^(s1 t) - s1 e^(s2 t))/(s1 - s2)] with the final speed
#     w_inf = K Vs/(Ra Beff + K^2) = 238.1 rad/s at the rotor (2274 rpm), 23.81 rad/s at the load.
# The current jumps towards Vs/Ra = 6 A within a few tau_e (peak 5.58 A at 1.92 ms), then falls as
# the back-EMF builds, to the friction's share Beff w_inf/K = 47.6 mA.
#
# Probes: the speeds; the current; the motor's two ports (v(M.a) is the back-EMF, tau(M.b) the
# torque the motor's port b takes from the rotor: minus the torque it drives it with); the gear's
# torques. A coupler's probes name the port (f(M) alone is an input error).
netsim: 1
name: dc_motor_gear
title: DC motor driving a load through a gear (12 V step)
parameters:
  Vs: 12 V                    # supply, switched on at t = 0
  Ra: 2 ohm                   # armature resistance
  La: 1 mH                    # armature inductance
  K: 0.05 V*s/rad             # torque (N*m/A) = back-EMF (V*s/rad) constant
  Jm: 5e-6 kg*m^2             # rotor inertia
  n: 10                       # gear ratio: the rotor turns 10 times per turn of the load
  JL: 2e-3 kg*m^2             # load inertia
  BL: 1e-3 N*m*s/rad          # load's viscous friction
  tau_e: La/Ra                # electrical time constant, 0.5 ms
  tau_m: Ra*(Jm + JL/n^2)/K^2 # mechanical time constant, 20 ms
elements:
  Vs: {type: voltage_source, nodes: [in, ground], waveform: {shape: step, value: Vs}}
  Ra: {type: resistor, nodes: [in, arm], R: Ra}
  La: {type: inductor, nodes: [arm, emf], L: La}            # i(La): the armature current
  M:  {type: dc_motor, nodes: [emf, ground, rotor, ground], K: K}   # port a electrical, b the shaft
  Jm: {type: inertia, nodes: [rotor], J: Jm}
  G:  {type: gear, nodes: [rotor, ground, load, ground], n: n}      # w(rotor) = n*w(load)
  JL: {type: inertia, nodes: [load], J: JL}
  BL: {type: rotary_damper, nodes: [load, ground], b: BL}
analyses:
  transient:
    stop: 5*tau_m             # five mechanical time constants: 100 ms
    step: tau_e/5             # 0.1 ms, 1001 samples: the current's fast rise is resolved
    rtol: 1e-10
  # load speed per supply volt, in (rad/s)/V: two real poles, near -1/tau_m and -1/tau_e
  transfer_function: {input: Vs, output: w(load)}
probes: [w(rotor), w(load), i(La), "v(M.a)", "tau(M.b)", "tau(G.a)", "tau(G.b)", phi(load)]

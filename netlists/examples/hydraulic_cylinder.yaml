# A hydraulic cylinder lifting a spring-loaded mass: a valve opens onto a 10 bar supply.
#
#             ORF (orifice, R)                  P (piston, A)
#  supply o-----/\/\/\-----o chamber ==[ a      b ]== rod ----+--------+
#         |                |          (gyrator)               |        |
#      (pump)           [ACC] C                             [M] m    [K] k
#         |                |                                  |        |
#  ground +----------------+              ground -------------+--------+
#  (hydraulic: ground is the tank, at ambient pressure)  (translational: the fixed frame)
#
# What it models. At t = 0 a valve connects the cylinder to a supply held at ps = 10 bar (gauge).
# Oil flows through a laminar orifice R into the cylinder's chamber, where a gas-charged
# accumulator of capacitance C (dV/dp: a 25 mL gas volume near 10 bar, isothermal, V/p) stores it
# and the piston of area A turns pressure into force: the piston is a coupler of kind GYRATOR,
#     q(P.a) = A*v(rod)      (the flow it displaces),     force on the rod = A*p(chamber).
# The rod carries a mass m held down by a spring k. In equilibrium A*ps = k*x: x = 50 mm.
#
# The analogy it shows. A gyrator turns an across variable into a through one: pressure (across)
# into force (through), velocity (across) into flow (through). So seen from the oil, the mass is
# an inertance m/A^2 and the spring a capacitance A^2/k in series (where a transformer would keep
# a mass a capacitance, the gyrator swaps the kinds). The same network is the hydraulic cousin of
# the air suspension with an auxiliary chamber of the paper's ref. [21]: there an air spring
# breathes through an orifice into a second volume; here the accumulator's gas is the spring
# (hydraulic stiffness A^2/C = 40 kN/m on the rod, twice k), and the orifice, which throttles the
# flow in and out of it, is the damper, as in a hydropneumatic suspension.
#
# With p = p(chamber), v = v(rod), x = x(rod) the hand-derived state-space model is
#     C dp/dt = (ps - p)/R - A v,      m dv/dt = A p - k x,      dx/dt = v,
# third order: one real pole -28.81 1/s (the accumulator filling through the orifice, near
# -1/(R C) = -40 1/s) and one oscillating pair -5.594 +- 15.696j 1/s (2.65 Hz, zeta 0.336: the
# mass on the spring and the gas; the orifice damps it). netsim's `modes` lists them.
#
# The numbers: a 36 mm bore (A = 10 cm^2), a 100 kg load on a 20 kN/m spring, an orifice that
# drops 10 bar at 1 L/s (R = 1e9 Pa*s/m^3).
netsim: 1
name: hydraulic_cylinder
title: Hydraulic cylinder with an accumulator and an orifice, lifting a mass on a spring
parameters:
  ps: 10 bar                  # supply pressure (gauge: ground is the tank at ambient)
  R: 1e9 Pa*s/m^3             # laminar orifice
  C: 2.5e-11 m^3/Pa           # accumulator (and oil) capacitance dV/dp
  A: 10 cm^2                  # piston area
  m: 100 kg                   # the load
  k: 20 kN/m                  # the spring holding it down
elements:
  pump: {type: pressure_source, nodes: [supply, ground], waveform: {shape: step, value: ps}}
  ORF:  {type: fluid_resistance, nodes: [supply, chamber], R: R}    # q(ORF): supply -> chamber
  ACC:  {type: fluid_capacitance, nodes: [chamber], C: C}           # to the tank (ambient)
  P:    {type: piston, nodes: [chamber, ground, rod, ground], A: A} # a: the oil, b: the rod
  M:    {type: mass, nodes: [rod], m: m}
  K:    {type: spring, nodes: [rod, ground], k: k}                  # f(K) = k*x(rod)
analyses:
  transient: {stop: 1.5 s, step: 1 ms, rtol: 1e-10}
  # rod travel per supply pascal, in m/Pa: A/k = 5e-8 m/Pa at DC (50 mm for 10 bar)
  transfer_function: {input: pump, output: x(rod)}
  modes:
probes: [p(chamber), q(ORF), "q(P.a)", v(rod), x(rod), f(K), "f(P.b)"]

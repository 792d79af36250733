# A hydraulic accumulator emptying through an orifice — an RC discharge in pressure and flow.
#
#  chamber o------+------------+       A gas-charged accumulator of capacitance C holds
#                 |            |       p0 = 2 bar (gauge) at t = 0 and empties into the tank
#              [ACC] C      [ORF] R    (ambient pressure, ground) through a laminar
#                 |            |       restriction R:
#   ground -------+------------+
#   (ambient)                             C dp/dt = -p/R   =>   p(t) = p0 exp(-t/(R C))
#                                          q(ORF) = p/R  (flow from chamber to tank)
#
# Hydraulic across variable: pressure p (Pa, gauge: ground is ambient); through variable:
# volume flow q (m^3/s). Probes: p(node), q(element); x(node) is the pressure impulse (Pa*s),
# a(node) the pressure rate (Pa/s). The volume that left by time t is x(ORF) (m^3).
# An idle pump (a flow source at 0) is the input of the transfer function p/q.
netsim: 1
name: hydraulic_rc
title: Accumulator emptying through an orifice
parameters:
  C: 2e-11 m^3/Pa             # accumulator capacitance (dV/dp)
  R: 5e9 Pa*s/m^3             # laminar orifice resistance
  p0: 2 bar                   # initial gauge pressure
  tau: R*C                    # 0.1 s
elements:
  ACC: {type: fluid_capacitance, nodes: [chamber], C: C}             # to ambient
  ORF: {type: fluid_resistance, nodes: [chamber, ground], R: R}
  pump: {type: flow_source, nodes: [ground, chamber], waveform: 0}   # idle: 0 m^3/s
analyses:
  transient:
    stop: 5*tau               # five time constants: 0.5 s
    step: 1 ms
    rtol: 1e-9
    initial: {p(chamber): p0}
  # pressure per pump flow: G(s) = R/(R C s + 1), one pole at -1/tau (netsim tf)
  transfer_function: {input: pump, output: p(chamber)}
probes: [p(chamber), q(ORF), a(chamber), x(ORF)]

# A heated part cooling to the room through a thermal resistance — a thermal RC.
#
#            P (heat_flow_source)       Rth                amb (temperature_source)
#   ground ----(->)---- case o----/\/\/\----o air ----(+ -)---- ground
#                           |
#                        [Cth] C             A part of heat capacity C, at room temperature
#                           |                Ta = 20 degC at t = 0, is heated by P = 10 W from
#   ground -----------------+                t = 0. Heat leaves through Rth to the room:
#
#       C dT/dt = P - (T - Ta)/Rth   =>   T(t) = Ta + P Rth (1 - exp(-t/tau)),  tau = Rth C = 20 s
#
# and settles P*Rth = 20 K above the room, at 40 degC = 313.15 K.
#
# Thermal across variable: temperature T (K); through variable: heat flow heat (W).
# Ground is ABSOLUTE ZERO, so T(node) reads in kelvin and the room is a temperature source
# from ground. A value in degC is absolute (20 degC = 293.15 K); a difference is written in K
# or delta_degC. Heat capacities start at 0 K unless `initial:` says otherwise, so give them
# a start temperature (netsim check warns when you forget).
netsim: 1
name: thermal_rc
title: Heated part cooling through a thermal resistance
parameters:
  C: 10 J/K                   # heat capacity of the part
  Rth: 2 K/W                  # part-to-room thermal resistance
  P: 10 W                     # heating power
  Ta: 20 degC                 # room temperature (absolute: 293.15 K)
  tau: Rth*C                  # 20 s
elements:
  amb: {type: temperature_source, nodes: [air, ground], waveform: Ta}
  Rth: {type: thermal_resistance, nodes: [case, air], R: Rth}   # heat(Rth) flows case -> air
  Cth: {type: heat_capacity, nodes: [case], C: C}               # referenced to 0 K
  P:   {type: heat_flow_source, nodes: [ground, case], waveform: P}   # 10 W into case
analyses:
  transient:
    stop: 5*tau               # five time constants: 100 s
    step: 0.1 s
    rtol: 1e-9
    initial: {T(case): Ta}    # start at room temperature, not 0 K
  # temperature per heating power: G(s) = Rth/(tau s + 1), in K/W (netsim tf)
  transfer_function: {input: P, output: T(case)}
probes: [T(case), heat(Rth), "T(case, air)", a(case)]

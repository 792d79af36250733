# A power transistor on a heat sink: a four-section thermal RC ladder (a Cauer network).
#
#            R1           R2            R3             R4
#  die o---/\/\/---o case ---/\/\/---o base ---/\/\/---o fins ---/\/\/---o air --(+ amb -)-- ground
#      |               |                 |                 |                 (20 degC)
#    [C1]            [C2]              [C3]              [C4]
#      |               |                 |                 |
#  ground ---------+---+-----------------+-----------------+        P (heat_flow_source) pushes
#  (absolute zero)                                                  20 W from ground into `die`
#
# What it models. From t = 0 the transistor dissipates P = 20 W in its die. The heat flows
# through the package (die -> case, R1), the thermal grease (case -> sink base, R2), the sink's
# base into its fins (R3) and from the fins into the air by convection (R4); each body on the way
# stores heat in its heat capacity C1..C4. The room is an ideal temperature source of 20 degC.
# Everything starts at room temperature (`initial:`; a heat capacity would otherwise start at 0 K).
#
# The analogy it shows. Temperature is the across variable (a voltage), heat flow the through one
# (a current): a heat capacity is a capacitor to ground (its reference is absolute zero), a
# thermal resistance a resistor. The thermal domain has no T-kind (inductive) element, so the
# response never oscillates: with theta = T - 20 degC the four temperatures obey
#     C dtheta/dt = -G theta + P e1,   G the 4x4 conductance matrix of the ladder (tridiagonal),
# whose four real eigenvalues (of -C^-1 G) are minus the inverses of the time constants 0.221 s,
# 0.982 s, 9.77 s and 169.5 s (the slowest: the whole sink warming against R4). In steady state
# every watt crosses every resistance:
#     T(die) = 20 degC + P (R1 + R2 + R3 + R4) = 20 + 20 W * 2 K/W = 60 degC  (333.15 K),
# which the die approaches with the slowest time constant (0.12 K short of it after 15 minutes).
# The transfer function T(die)/P is the thermal impedance Zth(s) of a data sheet, its DC gain
# the junction-to-ambient resistance 2 K/W.
#
# The numbers: a TO-220 package (C1 = 0.5 J/K die and tab, R1 = 0.5 K/W junction to case), a
# greased pad (C2 = 5 J/K, R2 = 0.2 K/W), an aluminium extrusion of about 0.2 kg (base C3 = 40 J/K,
# fins C4 = 120 J/K, R3 = 0.3 K/W, R4 = 1 K/W to still air).
netsim: 1
name: thermal_ladder
title: Power transistor on a heat sink (4-section thermal RC ladder)
parameters:
  P: 20 W                     # dissipated power, switched on at t = 0
  Ta: 20 degC                 # room (absolute: 293.15 K)
  C1: 0.5 J/K                 # die and tab
  C2: 5 J/K                   # case and pad
  C3: 40 J/K                  # heat-sink base
  C4: 120 J/K                 # heat-sink fins
  R1: 0.5 K/W                 # junction to case
  R2: 0.2 K/W                 # case to sink (grease)
  R3: 0.3 K/W                 # sink base to fins
  R4: 1 K/W                   # fins to air (natural convection)
elements:
  P:   {type: heat_flow_source, nodes: [ground, die], waveform: {shape: step, value: P}}
  C1:  {type: heat_capacity, nodes: [die], C: C1}
  R1:  {type: thermal_resistance, nodes: [die, case], R: R1}      # heat(R1): die -> case
  C2:  {type: heat_capacity, nodes: [case], C: C2}
  R2:  {type: thermal_resistance, nodes: [case, base], R: R2}
  C3:  {type: heat_capacity, nodes: [base], C: C3}
  R3:  {type: thermal_resistance, nodes: [base, fins], R: R3}
  C4:  {type: heat_capacity, nodes: [fins], C: C4}
  R4:  {type: thermal_resistance, nodes: [fins, air], R: R4}      # heat(R4): what the air takes
  amb: {type: temperature_source, nodes: [air, ground], waveform: Ta}
analyses:
  transient:
    stop: 900 s               # five of the slowest time constant (15 minutes)
    step: 0.2 s               # the die's own rise (0.22 s) shows in the first samples
    rtol: 1e-10
    initial: {T(die): Ta, T(case): Ta, T(base): Ta, T(fins): Ta}   # at room temperature
  # the thermal impedance Zth(s) = T(die)/P in K/W: four real poles, DC gain R1 + R2 + R3 + R4
  transfer_function: {input: P, output: T(die)}
probes: [T(die), T(case), T(base), T(fins), heat(R1), heat(R4), "T(die, air)"]

# Heat transfer as a linear graph: temperature across, heat flow through (contract extension
# A1). Ground is absolute zero, so T(node) reads in kelvin and an ambient is a
# temperature_source from ground (waveform: 20 degC). There is no T kind (no thermal
# inertance). Read as data.
domain: thermal
across:   {quantity: temperature, symbol: T,    unit: K}
through:  {quantity: heat flow,   symbol: heat, unit: W}
integral: {quantity: temperature integral, unit: K*s}   # x(node) = x0 + integral of T
rate:     {quantity: temperature rate,     unit: K/s}   # a(node) = dT/dt
# x(E) and a(E) on an element: the integral and the rate of its through variable
through_integral: {quantity: heat,           unit: J}
through_rate:     {quantity: heat flow rate, unit: W/s}
# nodes: two per port, [p, n]: the heat flows from p to n through the element,
# its across is T(p) - T(n). A grounded type may be written with its first node alone.
elements:
  heat_capacity:            # heat = C * dT(node)/dt, flowing node -> ground (0 K)
    kind: A
    parameter: {name: C, unit: J/K}
    p: direct
    nodes: [node, ground]
    grounded: true          # referenced to absolute zero
  thermal_resistance:       # heat = (T(p) - T(n)) / R
    kind: D
    law: heat             # a law of v may stand for the parameter (extension B1)
    parameter: {name: R, unit: K/W}
    p: direct
    nodes: [p, n]
  temperature_source:
    kind: across_source
    unit: K
    nodes: [p, n]
  heat_flow_source:
    kind: through_source
    unit: W
    nodes: [p, n]

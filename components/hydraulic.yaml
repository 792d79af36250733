# Hydraulics (incompressible lumped fluid) as a linear graph: pressure across, volume flow
# through (contract extension A1). Ground is the ambient pressure. Read as data.
domain: hydraulic
across:   {quantity: pressure,         symbol: p, unit: Pa}
through:  {quantity: volume flow,      symbol: q, unit: m^3/s}
integral: {quantity: pressure impulse, unit: Pa*s}     # x(node) = x0 + integral of p
rate:     {quantity: pressure rate,    unit: Pa/s}     # a(node) = dp/dt
# x(E) and a(E) on an element: the integral and the rate of its through variable
through_integral: {quantity: volume,    unit: m^3}
through_rate:     {quantity: flow rate, unit: m^3/s^2}
# nodes: two per port, [p, n]: the flow goes from p to n through the element,
# its across is p(p) - p(n). A grounded type may be written with its first node alone.
elements:
  fluid_capacitance:        # q = C * dp(node)/dt, flowing node -> ambient
    kind: A
    law: volume             # a law of v may stand for the parameter (extension B1)
    parameter: {name: C, unit: m^3/Pa}
    p: direct
    nodes: [node, ground]
    grounded: true          # referenced to the ambient pressure
  fluid_inertance:          # dq/dt = (p(p) - p(n)) / I
    kind: T
    law: flow             # a law of x may stand for the parameter (extension B1)
    parameter: {name: I, unit: Pa*s^2/m^3}
    p: direct
    nodes: [p, n]
  fluid_resistance:         # q = (p(p) - p(n)) / R
    kind: D
    law: flow             # a law of v may stand for the parameter (extension B1)
    parameter: {name: R, unit: Pa*s/m^3}
    p: direct
    nodes: [p, n]
  pressure_source:
    kind: across_source
    unit: Pa
    nodes: [p, n]
  flow_source:
    kind: through_source
    unit: m^3/s
    nodes: [p, n]

# Translational mechanics as a linear graph: velocity across, force through.
# The engine reads this file as data; it never names "mass" or "spring" itself.
domain: translational
across:   {quantity: velocity,     symbol: v, unit: m/s}
through:  {quantity: force,        symbol: f, unit: N}
integral: {quantity: displacement, symbol: x, unit: m}       # x(node) = x0 + integral of v
rate:     {quantity: acceleration, symbol: a, unit: m/s^2}   # a(node) = dv/dt
# x(E) and a(E) on an element: the integral and the rate of its through variable
# (a netsim extension of the probe table; impedance duals pair x(node) and a(node) with them)
through_integral: {quantity: impulse, unit: N*s}
through_rate:     {quantity: force rate, unit: N/s}
# nodes: an element type's terminals, two per port: [p, n] is one port, its through variable
# flowing from p to n through the element, its across v(p) - v(n) (netsim.model.library).
# A grounded type (a mass) may be written with its first node alone: its second is ground.
elements:
  mass:                     # f = m * a(node), flowing node -> ground
    kind: A
    parameter: {name: m, unit: kg}
    p: direct               # the kind's coefficient p = m
    nodes: [node, ground]
    grounded: true          # referenced to the inertial frame: the second node is always ground
  spring:                   # f = f0 + k * (x(p) - x(n)), i.e. df/dt = (v(p) - v(n)) / (1/k)
    kind: T
    law: force             # a law of x may stand for the parameter (extension B1)
    parameter: {name: k, unit: N/m}
    p: reciprocal           # p = compliance 1/k
    nodes: [p, n]
  damper:                   # f = b * (v(p) - v(n))
    kind: D
    law: force             # a law of v may stand for the parameter (extension B1)
    parameter: {name: b, unit: N*s/m}
    p: reciprocal           # p = 1/b
    nodes: [p, n]
  force_source:
    kind: through_source
    unit: N
    nodes: [p, n]
  velocity_source:
    kind: across_source
    unit: m/s
    nodes: [p, n]
  displacement_source:      # drives velocity with the exact time derivative of its waveform
    kind: across_source
    unit: m
    derivative: 1
    nodes: [p, n]

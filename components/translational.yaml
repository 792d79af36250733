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
  # Switched elements (extension B2): piecewise linear, one linear row per mode, the modes
  # changing at events located exactly (netsim.engine.switched knows the kinds, not these
  # names). A switched type lists `parameters:` (netsim.model.switched reads it), a mapping
  # name -> spec, each spec a mapping of:
  #   unit:     the parameter's unit ("" dimensionless); the netlist may write any value of it
  #   default:  its value when absent, a value of `unit` (.inf, -.inf: unbounded)
  #   same_as:  when absent it takes this other parameter's value (a static friction: coulomb)
  #   required: true: the netlist must give it
  #   sign:     positive (> 0) or nonnegative (>= 0)
  #   waveform: true: a waveform as a source's (`unit` its unit), e.g. a switch's `closed`
  #   word:     [w1, w2, ...]: one of these words, not a value (a diode's model), `default` one
  #   for:      a word of the type's word parameter: the parameter belongs to that model only
  #             (given with another model it is an input error); `required` then holds there
  # Each parameter has one of default, same_as, required, or is a `for:` one left out. The
  # cross-checks (lower < upper, static >= coulomb, r_off > r_on) are the kind's, in code.
  stop:                     # f = 0 inside [lower, upper] of d = x(p) - x(n); beyond, a contact
    kind: stop              #   f = max(0, k*(d - upper) + b*dd/dt) above, min(0, ...) below
    nodes: [p, n]
    parameters:
      k:     {unit: N/m, required: true, sign: positive}
      b:     {unit: N*s/m, default: 0, sign: nonnegative}
      lower: {unit: m, default: -.inf}   # -inf: no lower stop; lower, upper: one at least
      upper: {unit: m, default: .inf}    # inf: no upper stop
  friction:                 # sliding: f = coulomb*sign(v) + b*v; stuck: v = 0, |f| <= static
    kind: friction
    nodes: [p, n]
    parameters:
      coulomb: {unit: N, required: true, sign: positive}
      static:  {unit: N, same_as: coulomb, sign: positive}    # breakaway, >= coulomb
      b:       {unit: N*s/m, default: 0, sign: nonnegative}

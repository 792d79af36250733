# Rotational mechanics as a linear graph: angular velocity across, torque through
# (Modelica.Mechanics.Rotational; contract extension A1). The engine reads this file as data.
domain: rotational
drawing: mechanical       # netsim draw: inertias as masses, springs and dampers as in mechanics
across:   {quantity: angular velocity,     symbol: w,     unit: rad/s}
through:  {quantity: torque,               symbol: tau,   unit: N*m}
integral: {quantity: angle,                symbol: phi,   unit: rad}       # phi(node) = phi0 + integral of w
rate:     {quantity: angular acceleration, symbol: alpha, unit: rad/s^2}   # alpha(node) = dw/dt
# x(E) and a(E) on an element: the integral and the rate of its through variable
through_integral: {quantity: angular impulse, unit: N*m*s}
through_rate:     {quantity: torque rate,     unit: N*m/s}
# nodes: two per port, [p, n]: the torque flows from p to n through the element,
# its across is w(p) - w(n). A grounded type may be written with its first node alone.
elements:
  inertia:                  # tau = J * alpha(node), flowing node -> ground
    kind: A
    parameter: {name: J, unit: kg*m^2}
    p: direct
    nodes: [node, ground]
    grounded: true          # referenced to the inertial frame
  torsion_spring:           # d(tau)/dt = k * (w(p) - w(n))
    kind: T
    law: torque             # a law of x may stand for the parameter (extension B1)
    parameter: {name: k, unit: N*m/rad}
    p: reciprocal           # p = compliance 1/k
    nodes: [p, n]
  rotary_damper:            # tau = b * (w(p) - w(n))
    kind: D
    law: torque             # a law of v may stand for the parameter (extension B1)
    parameter: {name: b, unit: N*m*s/rad}
    p: reciprocal           # p = 1/b
    nodes: [p, n]
  torque_source:
    kind: through_source
    unit: N*m
    nodes: [p, n]
  angular_velocity_source:
    kind: across_source
    unit: rad/s
    nodes: [p, n]
  angle_source:             # drives w with the exact time derivative of its waveform
    kind: across_source
    unit: rad
    derivative: 1
    nodes: [p, n]
  # Switched elements (extension B2): the `parameters:` format is described in
  # translational.yaml (netsim.model.switched reads it).
  rotary_stop:              # tau = 0 inside [lower, upper] of the angle d = phi(p) - phi(n)
    kind: stop
    nodes: [p, n]
    parameters:
      k:     {unit: N*m/rad, required: true, sign: positive}
      b:     {unit: N*m*s/rad, default: 0, sign: nonnegative}
      lower: {unit: rad, default: -.inf}   # -inf: no lower stop; lower, upper: one at least
      upper: {unit: rad, default: .inf}    # inf: no upper stop
  rotary_friction:          # sliding: tau = coulomb*sign(w) + b*w; stuck: w = 0, |tau| <= static
    kind: friction
    nodes: [p, n]
    parameters:
      coulomb: {unit: N*m, required: true, sign: positive}
      static:  {unit: N*m, same_as: coulomb, sign: positive}  # breakaway, >= coulomb
      b:       {unit: N*m*s/rad, default: 0, sign: nonnegative}

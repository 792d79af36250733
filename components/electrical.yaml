# Electrical circuits as a linear graph: voltage across, current through.
domain: electrical
across:   {quantity: voltage,       symbol: v, unit: V}
through:  {quantity: current,       symbol: i, unit: A}
integral: {quantity: flux linkage,  symbol: x, unit: V*s}    # x(node) = x0 + integral of v
rate:     {quantity: voltage rate,  symbol: a, unit: V/s}    # a(node) = dv/dt
# x(E) and a(E) on an element: the integral and the rate of its through variable
# (a netsim extension of the probe table; impedance duals pair x(node) and a(node) with them)
through_integral: {quantity: charge, unit: A*s}
through_rate:     {quantity: current rate, unit: A/s}
# nodes: an element type's terminals, two per port: [p, n] is one port, its through variable
# flowing from p to n through the element, its across v(p) - v(n) (netsim.model.library).
elements:
  capacitor:                # i = C * d(v(p) - v(n))/dt
    kind: A
    law: charge             # a law of v may stand for the parameter (extension B1)
    parameter: {name: C, unit: F}
    p: direct
    nodes: [p, n]
  inductor:                 # di/dt = (v(p) - v(n)) / L
    kind: T
    law: current             # a law of x may stand for the parameter (extension B1)
    parameter: {name: L, unit: H}
    p: direct
    nodes: [p, n]
  resistor:                 # i = (v(p) - v(n)) / R
    kind: D
    law: current             # a law of v may stand for the parameter (extension B1)
    parameter: {name: R, unit: ohm}
    p: direct
    nodes: [p, n]
  voltage_source:
    kind: across_source
    unit: V
    nodes: [p, n]
  current_source:
    kind: through_source
    unit: A
    nodes: [p, n]
  # SPICE's controlled sources (E, G, H, F): a source with `control: PROBE` and `gain:` in
  # place of a waveform, its value gain * PROBE(t) (contract extension A2)
  vcvs:                     # E: v(p) - v(n) = gain * v(cp, cn)
    kind: across_source
    unit: V
    control: true
    nodes: [p, n]
  vccs:                     # G: i = gain * v(cp, cn), flowing p -> n through the source
    kind: through_source
    unit: A
    control: true
    nodes: [p, n]
  ccvs:                     # H: v(p) - v(n) = gain * i(Vsense)
    kind: across_source
    unit: V
    control: true
    nodes: [p, n]
  cccs:                     # F: i = gain * i(Vsense)
    kind: through_source
    unit: A
    control: true
    nodes: [p, n]
  mutual_inductance:        # SPICE's K: M = k*sqrt(L1*L2), 0 < |k| <= 1, dots on first nodes
    kind: mutual
    parameter: {name: k, unit: ""}
    p: direct
    signed: true
    couples: inductors

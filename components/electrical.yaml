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
  # Switched elements (extension B2): the `parameters:` format is described in
  # translational.yaml (netsim.model.switched reads it).
  diode:                    # ideal: on i = (v - vf)/r_on, off i = (v - vf)/r_off; or Shockley's law
    kind: diode
    nodes: [p, n]           # anode, cathode
    parameters:
      model: {word: [ideal, shockley], default: ideal}
      vf:    {unit: V, default: 0, for: ideal}
      r_on:  {unit: ohm, default: 0, sign: nonnegative, for: ideal}   # 0: v = vf when on
      r_off: {unit: ohm, default: .inf, sign: positive, for: ideal}   # inf: i = 0 when off
      is:    {unit: A, required: true, sign: positive, for: shockley}  # i = is*(exp(v/(n*vt)) - 1)
      n:     {unit: "", default: 1, sign: positive, for: shockley}
      vt:    {unit: V, default: 25.85 mV, sign: positive, for: shockley}
  switch:                   # closed where the waveform `closed` is > 0.5, by time (breakpoints)
    kind: switch
    nodes: [p, n]
    parameters:
      closed: {waveform: true, unit: "", required: true}
      r_on:   {unit: ohm, default: 0, sign: nonnegative}    # 0: v = 0 when closed
      r_off:  {unit: ohm, default: .inf, sign: positive}    # inf: i = 0 when open

# Couplers: ideal two-port elements joining two domains (contract extension A2).
# nodes: [a_p, a_n, b_p, b_n]: port a is (a_p, a_n), port b is (b_p, b_n); each port's
# through variable flows from its p node to its n node through the coupler, its across is
# across(p) - across(n). The engine knows two kinds (netsim.model.kinds):
#   transformer, ratio n:    across(a) = n*across(b),  through(b) = -n*through(a)
#   gyrator, constant g:     through(a) = g*across(b), through(b) = -g*across(a)
# Both are lossless: across(a)*through(a) + across(b)*through(b) = 0 at every instant.
# A ratio or constant may be negative (a lever with its pivot between the ends), never 0.
couplers:
  transformer:              # turns ratio: v(a) = n*v(b), i(b) = -n*i(a)
    kind: transformer
    parameter: {name: n, unit: ""}
    p: direct
    signed: true
    nodes: [a_p, a_n, b_p, b_n]
    ports: {a: electrical, b: electrical}
  lever:                    # a rigid lever about a fixed pivot: v(a) = n*v(b)
    kind: transformer
    parameter: {name: n, unit: ""}
    p: direct
    signed: true
    nodes: [a_p, a_n, b_p, b_n]
    ports: {a: translational, b: translational}
  gear:                     # w(a) = n*w(b): n turns of port a per turn of port b
    kind: transformer
    parameter: {name: n, unit: ""}
    p: direct
    signed: true
    nodes: [a_p, a_n, b_p, b_n]
    ports: {a: rotational, b: rotational}
  rack_pinion:              # v(a) = r*w(b); also a rigid arm of length r
    kind: transformer
    parameter: {name: r, unit: m}
    p: direct
    signed: true
    nodes: [a_p, a_n, b_p, b_n]
    ports: {a: translational, b: rotational}
  dc_motor:                 # back-EMF v(a) = K*w(b); torque on the shaft K*i(a)
    kind: transformer
    parameter: {name: K, unit: V*s/rad}
    p: direct
    signed: true
    nodes: [a_p, a_n, b_p, b_n]
    ports: {a: electrical, b: rotational}
  voice_coil:               # back-EMF v(a) = Bl*v(b); force Bl*i(a)
    kind: transformer
    parameter: {name: Bl, unit: T*m}
    p: direct
    signed: true
    nodes: [a_p, a_n, b_p, b_n]
    ports: {a: electrical, b: translational}
  piston:                   # flow q(a) = A*v(b); force on the rod A*p(a)
    kind: gyrator
    parameter: {name: A, unit: m^2}
    p: direct
    signed: true
    nodes: [a_p, a_n, b_p, b_n]
    ports: {a: hydraulic, b: translational}
  gyrator:                  # i(a) = v(b)/r, i(b) = -v(a)/r: g = 1/r
    kind: gyrator
    parameter: {name: r, unit: ohm}
    p: reciprocal
    signed: true
    nodes: [a_p, a_n, b_p, b_n]
    ports: {a: electrical, b: electrical}

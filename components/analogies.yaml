# The electro-mechanical analogies of the paper's Table I, as data for `netsim dual`.
# Each analogy pairs a translational element type with an electrical one and says how the
# electrical value follows from the mechanical one with the impedance scale S:
#   divide: electrical = mechanical / S        invert: electrical = S / mechanical
# and how a source's signal converts (electrical signal = mechanical signal x factor).
# `scale` is what the generated netlist declares: electrical value x scale = mechanical value.
mobility:
  title: mobility analogy (force-current, the paper's "second similarity theory")
  topology: same              # kind to kind, series stays series
  across: {translational: velocity, electrical: voltage}
  through: {translational: force, electrical: current}
  elements:
    mass:                {electrical: capacitor, value: divide}       # C = m / S
    spring:              {electrical: inductor, value: invert}        # L = S / k
    damper:              {electrical: resistor, value: invert}        # R = S / b
    velocity_source:     {electrical: voltage_source, signal: across} # voltage = velocity
    displacement_source: {electrical: voltage_source, signal: across, derivative: 1}
    force_source:        {electrical: current_source, signal: through} # current = force / S
impedance:
  title: impedance analogy (force-voltage, the paper's "first similarity theory")
  topology: planar dual       # series <-> parallel; the inertial ground becomes the outer mesh
  across: {translational: velocity, electrical: current}
  through: {translational: force, electrical: voltage}
  elements:
    mass:                {electrical: inductor, value: divide}        # L = m / S
    spring:              {electrical: capacitor, value: invert}       # C = S / k
    damper:              {electrical: resistor, value: divide}        # R = b / S
    velocity_source:     {electrical: current_source, signal: across} # current = velocity
    displacement_source: {electrical: current_source, signal: across, derivative: 1}
    force_source:        {electrical: voltage_source, signal: through} # voltage = force / S
# The rotational, hydraulic and thermal rows of the classical tables (contract extension A3),
# one entry per domain and analogy, read as the translational rows above are. Mobility keeps
# the kind (across -> voltage, through -> current / S); impedance swaps it (across -> current,
# through -> voltage / S). The value rules, with x the element's parameter and S the scale:
#   divide: x / S    multiply: x * S    invert: S / x    reciprocal: 1 / (S * x)
# Thermal has no T kind: its mobility analog is an RC network, its impedance analog maps a
# heat capacity to an inductor.
rotational:
  mobility:
    across: {rotational: angular velocity, electrical: voltage}
    through: {rotational: torque, electrical: current}
    elements:
      inertia:                 {electrical: capacitor, value: divide}       # C = J / S
      torsion_spring:          {electrical: inductor, value: invert}        # L = S / k
      rotary_damper:           {electrical: resistor, value: invert}        # R = S / b
      angular_velocity_source: {electrical: voltage_source, signal: across} # voltage = w
      angle_source:            {electrical: voltage_source, signal: across, derivative: 1}
      torque_source:           {electrical: current_source, signal: through} # current = tau / S
  impedance:
    across: {rotational: angular velocity, electrical: current}
    through: {rotational: torque, electrical: voltage}
    elements:
      inertia:                 {electrical: inductor, value: divide}        # L = J / S
      torsion_spring:          {electrical: capacitor, value: invert}       # C = S / k
      rotary_damper:           {electrical: resistor, value: divide}        # R = b / S
      angular_velocity_source: {electrical: current_source, signal: across} # current = w
      angle_source:            {electrical: current_source, signal: across, derivative: 1}
      torque_source:           {electrical: voltage_source, signal: through} # voltage = tau / S
hydraulic:
  mobility:
    across: {hydraulic: pressure, electrical: voltage}
    through: {hydraulic: volume flow, electrical: current}
    elements:
      fluid_capacitance: {electrical: capacitor, value: divide}        # C = C_h / S
      fluid_inertance:   {electrical: inductor, value: multiply}       # L = I * S
      fluid_resistance:  {electrical: resistor, value: multiply}       # R = R_h * S
      pressure_source:   {electrical: voltage_source, signal: across}  # voltage = p
      flow_source:       {electrical: current_source, signal: through} # current = q / S
  impedance:
    across: {hydraulic: pressure, electrical: current}
    through: {hydraulic: volume flow, electrical: voltage}
    elements:
      fluid_capacitance: {electrical: inductor, value: divide}         # L = C_h / S
      fluid_inertance:   {electrical: capacitor, value: multiply}      # C = I * S
      fluid_resistance:  {electrical: resistor, value: reciprocal}     # R = 1 / (S * R_h)
      pressure_source:   {electrical: current_source, signal: across}  # current = p
      flow_source:       {electrical: voltage_source, signal: through} # voltage = q / S
thermal:
  mobility:
    across: {thermal: temperature, electrical: voltage}
    through: {thermal: heat flow, electrical: current}
    elements:
      heat_capacity:      {electrical: capacitor, value: divide}        # C = C_th / S
      thermal_resistance: {electrical: resistor, value: multiply}       # R = R_th * S
      temperature_source: {electrical: voltage_source, signal: across}  # voltage = T
      heat_flow_source:   {electrical: current_source, signal: through} # current = heat / S
  impedance:
    across: {thermal: temperature, electrical: current}
    through: {thermal: heat flow, electrical: voltage}
    elements:
      heat_capacity:      {electrical: inductor, value: divide}         # L = C_th / S
      thermal_resistance: {electrical: resistor, value: reciprocal}     # R = 1 / (S * R_th)
      temperature_source: {electrical: current_source, signal: across}  # current = T
      heat_flow_source:   {electrical: voltage_source, signal: through} # voltage = heat / S

# The paper's rail actuator: a crank-slider mechanism moving the rail (eq. 13),
# as a displacement source between the rail port and the inertial frame.
part: crank_slider_rail
domain: translational
ports: [rail]
parameters:
  crank: 25 mm
  rod: 84 mm
  speed: 74 rpm
  phase: 0 rad
  delay: 0 s          # a rear axle: the same rail, wheelbase / speed later (extension A4)
elements:
  Y: {type: displacement_source, nodes: [rail, ground],
      waveform: {shape: crank_slider, crank: crank, rod: rod, speed: speed, phase: phase,
                delay: delay}}

# A rigid bar moving in a vertical plane: bounce of its centre of mass and pitch about it
# (contract extension A2, "Rigid bodies in the plane"). A car body on two bogies, a bogie
# on two wheelsets, a half car.
#
#        rear                cg                 front
#         o--------b---------+---------a----------o      -> the bar, length a + b
#
# Ports: `front` and `rear` are the attachment points (translational: their vertical
# velocity), `cg` is the centre of mass (translational), `pitch` the bar's angular velocity
# (rotational, positive when the front rises). For small angles the bar's kinematics are
#     v(front) = v(cg) + a*w(pitch)        v(rear) = v(cg) - b*w(pitch)
# and each is one ideal `rack_pinion` (a rigid arm: across(a) = r*across(b)). Its port a
# is the translational difference v(end) - v(cg), its port b the rotation w(pitch); the arm
# passes the end's force to the centre of mass and its moment r*f to the pitch inertia, so
# the mass sees the sum of the end forces and the inertia the sum of their moments.
part: rigid_bar
domain: translational        # the default of the inner elements; the inertia is rotational
ports: [front, rear, cg, pitch]
parameters:                  # null: the instance must give it
  m: null                    # mass (kg)
  J: null                    # moment of inertia about the centre of mass, pitch axis (kg*m^2)
  a: null                    # distance from the centre of mass to the front point (m)
  b: null                    # distance from the centre of mass to the rear point (m)
elements:
  M: {type: mass, nodes: [cg], m: m}
  J: {type: inertia, nodes: [pitch], J: J}
  front_arm: {type: rack_pinion, nodes: [front, cg, pitch, ground], r: a}
  rear_arm: {type: rack_pinion, nodes: [rear, cg, pitch, ground], r: -b}

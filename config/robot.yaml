# The robot's geometry, defined once: every node that plans on the map or checks
# clearance reads it (teleop_common.robot). The Husky's footprint is Clearpath's figure.
robot:
  length: 0.99              # m, footprint along base_link x
  width: 0.67               # m, across
  # Planning grids inflate obstacles by this (m): between the inscribed (0.335 m) and the
  # circumscribed (0.60 m) radius, so that a route may use a door the robot passes when
  # it is aligned with it; the navigator's laser check keeps the real footprint clear.
  planning_radius: 0.45

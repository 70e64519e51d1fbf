# MI test world for the conflict for control: the robot starts facing goal A; the operator
# later turns away from A and drives to B.
name: mi_conflict
world:
  bounds: [-10.0, -6.0, 10.0, 6.0]
robot:
  start: {x: -8.0, y: -4.0, yaw: 0.0}
goals:
  - {name: A, x: 8.0, y: -4.0}
  - {name: B, x: -4.0, y: 4.5}

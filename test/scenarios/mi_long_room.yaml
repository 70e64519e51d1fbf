# MI test world: a 20 m x 6 m hall, the robot at one end facing the goal at the other.
name: mi_long_room
world:
  bounds: [-10.0, -3.0, 10.0, 3.0]
robot:
  start: {x: -8.0, y: 0.0, yaw: 0.0}
goals:
  - {name: A, x: 8.0, y: 0.0}

# Test world for the intent filter: an open 10 m room, the robot at the origin facing A.
name: three_goals
world:
  bounds: [-5.0, -5.0, 5.0, 5.0]
robot:
  start: {x: 0.0, y: 0.0, yaw: 0.7188}
goals:
  - {name: A, x: 4.0, y: 3.5}
  - {name: B, x: 4.0, y: -3.5}
  - {name: C, x: -4.0, y: 0.0}

# An empty 10 m x 10 m room, walls all round; the robot starts in the middle facing +x.
name: empty_room
description: Empty 10 m x 10 m room enclosed by walls.
world:
  bounds: [-5.0, -5.0, 5.0, 5.0]
robot:
  start: {x: 0.0, y: 0.0, yaw: 0.0}
goals:
  - {name: A, x: 4.0, y: 3.5}
  - {name: B, x: 4.0, y: 0.0}
  - {name: C, x: 4.0, y: -3.5}

# A 10 m x 10 m room with a wall across part of it and two boxes.
name: wall_and_boxes
description: Room with an interior wall and two boxes between the start and the goals.
world:
  bounds: [-5.0, -5.0, 5.0, 5.0]
  walls:
    - {from: [1.0, -5.0], to: [1.0, 1.5], thickness: 0.2}
  boxes:
    - {center: [-1.5, 2.5], size: [1.0, 1.0]}
    - {center: [3.0, -1.0], size: [0.8, 1.6], yaw: 0.5}
robot:
  start: {x: -3.5, y: -3.0, yaw: 0.0}
goals:
  - {name: A, x: 3.5, y: 3.5}
  - {name: B, x: 3.5, y: -3.5}
  - {name: C, x: -3.5, y: 3.5}

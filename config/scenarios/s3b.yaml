# S3b (thesis scenario 3b): three sub-areas joined by doors, one goal in each; the
# operator visits A, then B, then C, clicking on the goal at each change.
name: s3b
description: Three sub-areas; A then B then C, click at each change.
world:
  bounds: [-9.0, -6.0, 9.0, 6.0]
  walls:
    - {from: [-3.0, -6.0], to: [-3.0, -1.0], thickness: 0.2}
    - {from: [-3.0, 1.2], to: [-3.0, 6.0], thickness: 0.2}
    - {from: [3.0, -6.0], to: [3.0, -1.0], thickness: 0.2}
    - {from: [3.0, 1.2], to: [3.0, 6.0], thickness: 0.2}
  boxes:
    - {center: [0.0, 2.0], size: [1.2, 0.8]}
robot:
  start: {x: 0.0, y: -4.0, yaw: 1.5708}
goals:
  - {name: A, x: -6.5, y: 3.5}
  - {name: B, x: 0.0, y: 4.5}
  - {name: C, x: 6.5, y: 3.5}
task:
  clicks: true
  legs:
    - {goal: A}
    - {goal: B}
    - {goal: C}

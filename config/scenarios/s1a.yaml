# S1a (thesis scenario 1a): a simple, open room with three goals side by side; the
# operator drives to B.
name: s1a
description: Simple open room, goals A B C side by side; drive to B.
world:
  bounds: [-7.0, -5.0, 7.0, 5.0]
robot:
  start: {x: 0.0, y: -4.0, yaw: 1.5708}
goals:
  - {name: A, x: -4.0, y: 3.5}
  - {name: B, x: 0.0, y: 3.5}
  - {name: C, x: 4.0, y: 3.5}
task:
  legs:
    - {goal: B}

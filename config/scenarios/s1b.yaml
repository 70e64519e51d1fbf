# S1b (thesis scenario 1b): the S1 room; the operator heads for B, then changes to A part
# way (after 10 s).
name: s1b
description: Simple open room; head for B, change to A part way.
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
    - {goal: B, until: {time: 10.0}}
    - {goal: A}

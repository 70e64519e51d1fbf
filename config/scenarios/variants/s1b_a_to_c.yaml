# S1B with other goals (docs/results/s1_variants.md): the S1 room; the operator heads for
# A, then changes to C, across the room, part way (after 10 s).
name: s1b_a_to_c
description: Simple open room; head for A, change to C part way.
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
    - {goal: A, until: {time: 10.0}}
    - {goal: C}

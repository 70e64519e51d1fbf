# S1A with the other goals as the target (docs/results/s1_variants.md): the S1 room; the
# operator drives to A, a side goal, not to B, the nearest and straight ahead.
name: s1a_goal_a
description: Simple open room, goals A B C side by side; drive to A.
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
    - {goal: A}

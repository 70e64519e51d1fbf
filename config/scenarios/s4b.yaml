# S4b (thesis scenario 4b): the large ERL arena (its real map) with five points of
# interest; the operator drives between two goals drawn from the seed, clicking at each change.
name: s4b
description: Large arena, five goals; between two random goals with clicks.
world:
  map: ../maps/erl_arena.yaml
robot:
  start: {x: 12.7, y: -15.8, yaw: 1.57}
goals:
  - {name: A, x: -5.1, y: -1.9}
  - {name: B, x: 6.2, y: -2.4}
  - {name: C, x: 17.2, y: -9.3}
  - {name: D, x: 22.0, y: -5.0}
  - {name: E, x: 20.6, y: -16.3}
task:
  clicks: true
  reach_distance: 1.0
  random_legs: {count: 2}

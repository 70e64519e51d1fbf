# S2 (thesis scenario 2): a complex room where the goals hide behind obstacles. C is right
# behind a long wall north of the start: the way there leads east round the wall's end,
# towards A and B at first, then back west.
name: s2
description: Goals behind obstacles; drive to C around them.
world:
  bounds: [-8.0, -6.0, 8.0, 6.0]
  walls:
    - {from: [-8.0, 0.0], to: [0.0, 0.0], thickness: 0.2}
    - {from: [3.0, -6.0], to: [3.0, -2.5], thickness: 0.2}
  boxes:
    - {center: [4.5, 2.0], size: [1.5, 1.0]}
    - {center: [-4.0, 3.0], size: [1.0, 1.0]}
robot:
  start: {x: -6.0, y: -4.0, yaw: 0.0}
goals:
  - {name: A, x: 3.0, y: 4.5}
  - {name: B, x: 6.0, y: -4.0}
  - {name: C, x: -6.0, y: 3.0}
task:
  legs:
    - {goal: C}

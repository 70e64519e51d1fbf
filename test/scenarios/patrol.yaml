# Fault-campaign world: the intent test room, with an operator who keeps going from goal
# to goal (24 legs: longer than
# every injection, kill and restart of the full campaign).
name: patrol
world:
  bounds: [-5.0, -5.0, 5.0, 5.0]
robot:
  start: {x: 0.0, y: 0.0, yaw: 0.7188}
goals:
  - {name: A, x: 4.0, y: 3.5}
  - {name: B, x: 4.0, y: -3.5}
  - {name: C, x: -4.0, y: 0.0}
task:
  legs:
    - {goal: A}
    - {goal: B}
    - {goal: C}
    - {goal: A}
    - {goal: B}
    - {goal: C}
    - {goal: A}
    - {goal: B}
    - {goal: C}
    - {goal: A}
    - {goal: B}
    - {goal: C}
    - {goal: A}
    - {goal: B}
    - {goal: C}
    - {goal: A}
    - {goal: B}
    - {goal: C}
    - {goal: A}
    - {goal: B}
    - {goal: C}
    - {goal: A}
    - {goal: B}
    - {goal: C}

# MI scenario 1, operator degradation: in teleoperation the operator drives toward A, then
# stops for 20 s as if distracted (t = 12 s to 32 s), then carries on.
name: m1_operator_distraction
description: Operator stops for 20 s on the way to A; autonomy should take over.
world:
  bounds: [-8.0, -5.0, 8.0, 5.0]
  walls:
    - {from: [0.0, -5.0], to: [0.0, 1.5], thickness: 0.2}
  boxes:
    - {center: [-3.5, 2.5], size: [1.0, 1.0]}
robot:
  start: {x: -6.0, y: -3.0, yaw: 0.0}
goals:
  - {name: A, x: 6.0, y: -3.0}
  - {name: B, x: -6.0, y: 3.5}
task:
  legs:
    - {goal: A}
  pauses:
    - {window: [12.0, 32.0], kind: stop}

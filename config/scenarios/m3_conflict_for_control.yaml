# MI scenario 3, conflict for control: in teleoperation the operator heads for A, then
# deliberately changes its mind and drives to B. An MI serving the assigned goal A fights
# it; the intent-aware MI follows the inferred goal and leaves it alone.
name: m3_conflict_for_control
description: Operator turns away from A to B in teleoperation.
world:
  bounds: [-10.0, -6.0, 10.0, 6.0]
  boxes:
    - {center: [2.0, 1.0], size: [1.0, 1.0]}
robot:
  start: {x: -8.0, y: -4.0, yaw: 0.0}
goals:
  - {name: A, x: 8.0, y: -4.0}
  - {name: B, x: -4.0, y: 4.5}
  - {name: C, x: 6.0, y: 4.0}
task:
  legs:
    - {goal: A, until: {time: 8.0}}
    - {goal: B}

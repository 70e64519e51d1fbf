# MI scenario 4, a change of mind while autonomy drives: the operator heads for A and stops
# (distracted) from 6 s to 16 s, so that the MI hands control to autonomy, which drives on
# toward A; at 18 s, while autonomy still drives, the operator decides on B. It can say so
# only with its own stick (an operator profile with watch_steer > 0) or by taking control
# back.
name: m4_change_under_autonomy
description: Operator stops on the way to A, autonomy takes over, operator changes to B.
world:
  bounds: [-8.0, -5.0, 8.0, 5.0]
  boxes:
    - {center: [0.0, 0.5], size: [1.0, 1.0]}
robot:
  start: {x: -6.0, y: -3.0, yaw: 0.0}
goals:
  - {name: A, x: 6.0, y: -3.0}
  - {name: B, x: 5.0, y: 3.5}
  - {name: C, x: -6.0, y: 3.5}
task:
  legs:
    - {goal: A, until: {time: 18.0}}
    - {goal: B}
  pauses:
    - {window: [6.0, 16.0], kind: stop}

# End-to-end test world: scenario S1B's open room (head for B, change to A after 10 s),
# with a click on A at the change, so that a session exercises the click model live.
name: change_with_click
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
    - {goal: A, click: true}

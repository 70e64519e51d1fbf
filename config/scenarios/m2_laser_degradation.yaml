# MI scenario 2, robot degradation: in autonomy the robot crosses an area where the laser
# is noisy and drops most beams, and where two boxes stand that are not on the map (the
# planners route through them). The navigator slows where it cannot see and stops for
# what it sees; the MI should hand control back to the operator.
name: m2_laser_degradation
description: Laser noise and dropouts in the middle of the route, unmapped boxes there; autonomy degrades.
world:
  bounds: [-10.0, -4.0, 10.0, 4.0]
  boxes:
    - {center: [0.5, 0.2], size: [0.6, 0.8], mapped: false}
    - {center: [2.5, -1.0], size: [0.6, 0.6], mapped: false}
robot:
  start: {x: -8.0, y: 0.0, yaw: 0.0}
goals:
  - {name: A, x: 8.0, y: 0.0}
  - {name: B, x: -8.0, y: 3.0}
task:
  legs:
    - {goal: A}
degradation:
  - {type: laser_noise, sigma: 0.3, area: {min: [-3.0, -4.0], max: [4.0, 4.0]}}
  - {type: laser_dropout, probability: 0.7, area: {min: [-3.0, -4.0], max: [4.0, 4.0]}}

# MI scenario 2, robot degradation: in autonomy the robot crosses an area where the laser
# is noisy and drops beams; the navigator slows and stops for phantom obstacles, and the MI
# should hand control back to the operator.
name: m2_laser_degradation
description: Laser noise and dropouts in the middle of the route; autonomy degrades.
world:
  bounds: [-10.0, -4.0, 10.0, 4.0]
robot:
  start: {x: -8.0, y: 0.0, yaw: 0.0}
goals:
  - {name: A, x: 8.0, y: 0.0}
  - {name: B, x: -8.0, y: 3.0}
task:
  legs:
    - {goal: A}
degradation:
  - {type: laser_noise, sigma: 0.6, area: {min: [-3.0, -4.0], max: [4.0, 4.0]}}
  - {type: laser_dropout, probability: 0.3, area: {min: [-3.0, -4.0], max: [4.0, 4.0]}}

# MI test world: the long hall; from x = -1 m on the laser drops 70 % of its beams.
name: blind_area
world:
  bounds: [-10.0, -3.0, 10.0, 3.0]
robot:
  start: {x: -8.0, y: 0.0, yaw: 0.0}
goals:
  - {name: A, x: 8.0, y: 0.0}
degradation:
  - {type: laser_dropout, probability: 0.7, area: {min: [-1.0, -3.0], max: [10.0, 3.0]}}

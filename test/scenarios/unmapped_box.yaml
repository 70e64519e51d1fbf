# MI test world: the long hall with a box in the way that is not on the map, so the
# planners route straight through it; only the navigator's laser check can stop autonomy.
name: unmapped_box
world:
  bounds: [-10.0, -3.0, 10.0, 3.0]
  boxes:
    - {center: [0.0, 0.0], size: [0.8, 1.2], mapped: false}
robot:
  start: {x: -8.0, y: 0.0, yaw: 0.0}
goals:
  - {name: A, x: 8.0, y: 0.0}

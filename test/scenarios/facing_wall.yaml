# Test world: the robot at the origin facing +x, a wall whose near face is exactly 2.00 m
# ahead of base_link, a box behind the robot (near face at x = -1.70 m).
name: facing_wall
world:
  bounds: [-5.0, -5.0, 5.0, 5.0]
  walls:
    - {from: [2.05, -1.5], to: [2.05, 1.5], thickness: 0.1}
  boxes:
    - {center: [-2.0, 0.0], size: [0.6, 0.6]}
robot:
  start: {x: 0.0, y: 0.0, yaw: 0.0}
goals:
  - {name: A, x: 4.0, y: 4.0}

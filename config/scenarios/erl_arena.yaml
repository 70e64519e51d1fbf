# The ERL search-and-rescue arena (a real SLAM map, see config/maps/README.md) with five
# points of interest. The world is the map's occupied cells; /map is the map file itself.
name: erl_arena
description: ERL arena from its occupancy map, five goals in different sub-areas.
world:
  map: ../maps/erl_arena.yaml
robot:
  start: {x: 12.7, y: -15.8, yaw: 1.57}
goals:
  - {name: A, x: -5.1, y: -1.9}
  - {name: B, x: 6.2, y: -2.4}
  - {name: C, x: 17.2, y: -9.3}
  - {name: D, x: 22.0, y: -5.0}
  - {name: E, x: 20.6, y: -16.3}

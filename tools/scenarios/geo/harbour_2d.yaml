name: harbour exit at 3 m depth (georeferenced)
description: >
  A 300 m x 200 m basin in 5 m cells, off Monaco; two breakwaters and a
  moored hull. Mission export: docs/geo.md.
grid: {size: [60, 40]}
start: [4, 4]
goal: [55, 35]
obstacles:
  - box: [[15, 0], [18, 27]]     # west breakwater
  - box: [[32, 12], [35, 39]]    # east breakwater
  - box: [[44, 20], [47, 23]]    # moored hull
cost:
  obstacle: {c: 0.5, r_min: 1.0, r_max: 3.0}
  turn: {k: 0.5}
vehicle: {speed: 1.2}
geo: {origin: [43.7350, 7.4250], cell_size: 5.0, z0_depth: 3.0}

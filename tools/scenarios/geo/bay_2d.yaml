# The bathymetry example (docs/geo.md, "Bathymetry"): bay_grid.yaml plus the
# obstacles `auvplan bathy import` wrote to bay_bathy.txt (generate it first:
# the file is not in the repository).
name: bay at 10 m
grid: {size: [120, 80]}
geo: {origin: [43.7, 7.3], cell_size: 10, z0_depth: 10}
start: [5, 30]
goal: [114, 40]
cost: {obstacle: {c: 1, r_min: 1, r_max: 3}}
obstacles:
  - {bathymetry: bay_bathy.txt}

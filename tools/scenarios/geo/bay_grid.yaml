# The grid of the bathymetry example (docs/geo.md, "Bathymetry"): 1.2 km x
# 0.8 km in 10 m cells at 10 m depth, for `auvplan bathy import --grid`.
# bay_2d.yaml is the same with the imported obstacles.
name: bay at 10 m (grid)
grid: {size: [120, 80]}
geo: {origin: [43.7, 7.3], cell_size: 10, z0_depth: 10}
start: [5, 30]
goal: [114, 40]

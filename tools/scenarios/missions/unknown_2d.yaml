# A 2D mission in unknown water: the vehicle knows none of the obstacles
# (prior: none) and discovers them with a forward-looking sonar of range 5
# cells and a 120-degree field of view; every discovery is an incremental
# replan. Map: tests/tools/missions/make_random_mission.py --size 40 32
# --density 0.18 --range 5 --fov 120 --seed 3 (the .map moved to ../maps/).
grid: {size: [40, 32], corner_cutting: false}
start: [0, 0]
goal: [39, 31]
sensor: {range: 5, fov: 120, prior: none}
obstacles:
  - movingai: ../maps/mission_unknown_2d.map

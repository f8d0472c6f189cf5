{
  "": [24, 12], "corner_cutting": false},
  "start": [2, 1],
  "goal": [22, 10],
  "obstacles": [
    {"box": [[4, 3], [lse},
  "start": [2, 1],
  "goal": [22, 10],
  "obstacles": [
    {"box": [[4, 3], [9, 8]]},
    {"cell": [16, 6]}
  ],
  "cost": {
    "obstacle": {"c": 0.5, "r_min": 0.0, "r_max": 2.0},
    "turn": {"k": 1.0, "mode": "greedy"},
    "current": {"a": 0.0, "model": "paper", "weights": [0, 2, 3.3, 4, 3.3, 3, 1]}
  },
 "vehicle": {"speed": 1.5},
  "current": {"double_gyre": {"amplitude": 0.25, "length": 24}},
  "events": [
    {"after_moves": 5, "add": [{"box": [[12, 0], [13, 5]]}]}
  ]
}

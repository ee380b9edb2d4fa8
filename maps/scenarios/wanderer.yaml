# Issue 13: a person wandering at random (a seeded random walk, the same every run) in the large room of map1.
map: ../map1.yaml
duration: 4000
obstacles:
  - name: wanderer
    type: disc
    radius: 0.2
    speed: 0.3
    random_walk: {start: [3.0, 3.0], seed: 7, leg: [0.5, 2.5]}

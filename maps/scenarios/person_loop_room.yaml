# Issue 13: a person walking a loop in the large room of map1, next to the robot's start, all the time (a 3 m square between the tables).
map: ../map1.yaml
obstacles:
  - name: person
    type: disc
    radius: 0.2
    speed: 0.4
    yields: true           # gives way to the robot (waits, then turns back) instead of walking into it
    waypoints: [[3.0, 4.6], [6.0, 4.6], [6.0, 7.6], [3.0, 7.6]]

# Issue 13: a chair pushed into the area around the robot's start in map1 after 150 s, when that area has been
# covered; it stays there.
map: ../map1.yaml
obstacles:
  - name: chair
    type: box
    min: [5.3, 5.9]
    max: [5.7, 6.3]
    appear_at: 150

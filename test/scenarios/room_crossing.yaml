# A person crossing the test room (maps/test/empty_room: 12 x 8 free tiles) east and back, across the lanes, and a box that
# appears for a while; coverage_bench --dynamic's determinism test.
map: ../../maps/test/empty_room.yaml
obstacles:
  - name: person
    type: disc
    radius: 0.15
    speed: 0.3
    start_time: 3
    waypoints: [[0.45, 1.1], [2.35, 1.1]]
  - name: box
    type: box
    min: [0.5, 1.2]
    max: [0.8, 1.5]
    appear_at: 10
    disappear_at: 40

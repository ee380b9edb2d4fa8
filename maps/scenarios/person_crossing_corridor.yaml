# Issue 13: a person crossing the hallway of map6 (the apartment) from the bedroom door in the south wall to
# the living-room door in the north wall and back, again and again, across the lanes the robot drives along
# the hallway. Times in simulated seconds, lengths in metres, map frame.
map: ../map6.yaml
obstacles:
  - name: person
    type: disc
    radius: 0.2
    speed: 0.5
    yields: true           # gives way to the robot (waits, then turns back) instead of walking into it
    start_time: 5
    waypoints: [[3.84, 4.9], [3.84, 8.0]]

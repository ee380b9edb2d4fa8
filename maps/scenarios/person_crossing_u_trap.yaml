# The person-crossing rostest (test/rostest/person_crossing.test): a person walking to and fro across the top
# of u_trap (4.4 x 3.6 m), along y = 3 m between x = 0.5 m and x = 3.9 m at 0.3 m/s (one round in 22.7 s), again
# and again, through the lanes the robot drives there. The person waits for the robot rather than walking into
# it (yields), as people in an office do. Times in simulated seconds, lengths in metres, map frame.
map: ../test/u_trap.yaml
obstacles:
  - name: person
    type: disc
    radius: 0.2
    speed: 0.3
    yields: true
    waypoints: [[0.5, 3.0], [3.9, 3.0]]

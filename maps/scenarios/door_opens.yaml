# Issue 13: the door of the middle south room of map6 (the doorway x 6.0-6.84 m in the hallway's south wall) is
# closed for the first 5 minutes and then opens: the room behind it is covered after that.
map: ../map6.yaml
obstacles:
  - name: door
    type: box
    min: [5.98, 5.62]
    max: [6.86, 5.86]
    disappear_at: 300

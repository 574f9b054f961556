# A hammer lying on the plane z = 0: a wooden cylinder handle, 30 mm across and 280 mm long along
# x, and a box head, 35 x 120 x 35 mm, across its end (one material for the object: wood). No true
# mesh: mesh.ply planner works on the primitives' tessellation. A benchmark model (docs/results.md).
units: m
frame: world
objects:
  - name: hammer
    material: wood
    primitives:
      - name: handle
        type: cylinder
        position: [0, 0, 0.0175]
        orientation: [0, 0.70710678118654752, 0, 0.70710678118654752]
        radius: 0.015
        height: 0.28
      - name: head
        type: box
        position: [0.1575, 0, 0.0175]
        orientation: [0, 0, 0, 1]
        size: [0.035, 0.12, 0.035]
obstacles: []

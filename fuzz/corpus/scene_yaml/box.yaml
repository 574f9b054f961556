# A wooden box, 220 x 110 x 90 mm, turned 30 degrees about z, standing on the plane z = 0 (no true
# mesh: mesh.ply planner works on the box's own tessellation). Every grasp of it lies flat on its faces:
# the benchmark of contact reduction and of the quality's hull (docs/results.md).
units: m
frame: world
objects:
  - name: box
    material: wood
    primitives:
      - name: box
        type: box
        position: [0, 0, 0.045]
        orientation: [0, 0, 0.25881904510252074, 0.96592582628906831]
        size: [0.22, 0.11, 0.09]
obstacles: []
